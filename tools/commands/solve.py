"""``strider solve``: solve a JSON list of step-timing problems (eq. 7) and print the solutions."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("solve",)
HELP = "solve step-timing + CoP problems from a JSON list (FILE or - for stdin)"

METHODS = ("analytic", "exact", "fixed")


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--method",
        choices=METHODS,
        default="analytic",
        help="analytic: the paper's line fit (default); exact: the reference optimum; "
        "fixed: eq. 5 at remaining_time_nominal",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON list to stdout")
    parser.add_argument(
        "--plot", metavar="PNG", default=None, help="draw the first solution's geometry to PNG"
    )
    parser.add_argument("file", metavar="FILE", help="JSON list of problems, or - for stdin")


def run(args: argparse.Namespace) -> int:
    from firmware_py.step_timing import solve_analytic, solve_exact, solve_fixed
    from tools.errors import CliError
    from tools.solve_io import parse_problems, solution_to_json, solutions_table

    if args.file == "-":
        text, source = sys.stdin.read(), "<stdin>"
    else:
        try:
            with open(args.file, encoding="utf-8") as f:
                text = f.read()
        except OSError as exc:
            raise CliError(f"{args.file}: cannot read: {exc.strerror}") from None
        source = args.file
    problems = parse_problems(text, source, need_nominal=args.method == "fixed")
    solve = {"analytic": solve_analytic, "exact": solve_exact, "fixed": solve_fixed}[args.method]
    solutions = [solve(p) for p in problems]
    human = sys.stderr if args.json else sys.stdout
    if args.json:
        print(json.dumps([solution_to_json(s) for s in solutions]))
    else:
        print(solutions_table(solutions), file=human)
    if args.plot is not None:
        if not problems:
            raise CliError("--plot: the problem list is empty")
        from tools.plots.solution_geometry import plot_solution_geometry

        try:
            plot_solution_geometry(problems[0], solutions[0], args.plot, method=args.method)
        except OSError as exc:
            raise CliError(f"--plot {args.plot}: cannot write: {exc.strerror}") from None
        print(f"wrote {args.plot}", file=human)
    return 0
