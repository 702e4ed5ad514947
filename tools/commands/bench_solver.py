"""``strider bench solver``: speed of the step-timing solvers and the analytic optimality gap."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("bench", "solver")
HELP = (
    "time the analytic, exact and SLSQP step-timing solvers on random post-push states; "
    "analytic-vs-exact cost gap"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument(
        "--n", type=int, default=10_000, help="feasible random cases for the gap (default 10000)"
    )
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument(
        "--timed", type=int, default=1000, help="cases timed for the exact solver (default 1000)"
    )
    parser.add_argument(
        "--slsqp", type=int, default=200, help="cases solved by SLSQP (default 200)"
    )


def _report(figures: dict[str, object]) -> str:
    f = figures
    return "\n".join(
        [
            f"step-timing solvers on {f['cases']} feasible random post-push states "
            f"(seed {f['seed']}; {f['cases_infeasible_dropped']} infeasible draws dropped)",
            f"  analytic ({f['implementation']}): median {f['analytic_median_us']:.2f} us, "
            f"p99 {f['analytic_p99_us']:.2f} us, max {f['analytic_max_us']:.2f} us "
            f"(median {f['analytic_median_us_when_optimal']:.2f} us when no bound is active)",
            f"  exact (numpy grid + Brent): median {f['exact_median_us']:.1f} us, "
            f"p99 {f['exact_p99_us']:.1f} us",
            f"  SLSQP ({f['slsqp_starts']} starts): median {f['slsqp_median_us']:.0f} us, "
            f"p99 {f['slsqp_p99_us']:.0f} us",
            f"  speed-up SLSQP/analytic {f['speedup_slsqp_over_analytic']:.0f}x, "
            f"exact/analytic {f['speedup_exact_over_analytic']:.0f}x",
            f"  analytic-vs-exact relative cost gap: median {f['gap_median']:.2e}, "
            f"p90 {f['gap_p90']:.2e}, p99 {f['gap_p99']:.2e}, max {f['gap_max']:.2e}; "
            f"within 1 %: {100 * f['fraction_within_1pct']:.2f} % of cases",
            f"  without the repair's final root search: p99 "
            f"{f['gap_p99_without_root_search']:.2e}, max {f['gap_max_without_root_search']:.2e}, "
            f"within 1 %: {100 * f['fraction_within_1pct_without_root_search']:.2f} %",
            f"  analytic infeasible where exact is feasible: "
            f"{f['analytic_infeasible_where_exact_feasible']}; analytic answers violating a "
            f"constraint: {f['analytic_constraint_violations']}; no bound active in "
            f"{100 * f['fraction_analytic_optimal']:.1f} %",
            f"  SLSQP better than exact (> 1e-9) in {f['slsqp_better_than_exact_count']} of "
            f"{f['slsqp_cases']} cases; max advantage {f['slsqp_max_advantage_over_exact']:.2e}",
        ]
    )


def run(args: argparse.Namespace) -> int:
    from tools.benchmarks.solver import run_solver_benchmark
    from tools.errors import CliError

    if args.n < 1 or args.timed < 1 or args.slsqp < 1:
        raise CliError("--n, --timed and --slsqp must be >= 1")
    figures = run_solver_benchmark(
        n=args.n, seed=args.seed, timed=min(args.timed, args.n), slsqp_n=min(args.slsqp, args.n)
    )
    human = sys.stderr if args.json else sys.stdout
    print(_report(figures), file=human)
    if args.json:
        print(json.dumps(figures))
    return 0
