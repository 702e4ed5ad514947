"""``strider sim table1``'s table, bisection and fall-level column, on a scripted runner (no
walk: each timing falls at and above a force threshold)."""

from __future__ import annotations

import math

import pytest

from tools.commands.sim_table1 import render, to_json
from tools.sim_walk.table1 import Runner, SimTableConfig, WalkOutcome, make_table1


class ScriptedRunner(Runner):
    """Walks that fall at ``falls_from_n[timing]`` and above; RMS grows with the force (the
    command's is half the measured one's with fixed timing, a third with optimized)."""

    def __init__(self, config: SimTableConfig, falls_from_n: dict[str, float]) -> None:
        self.config, self.progress, self.pool = config, None, None
        self.falls_from_n = falls_from_n
        self.batches: list[tuple[str, tuple[float, ...]]] = []

    def batch(self, timing, forces):
        forces = tuple(forces)
        self.batches.append((timing, forces))
        c = self.config
        share = 0.5 if timing == "fixed" else 1.0 / 3.0
        return [WalkOutcome(timing, f, p, s, f >= self.falls_from_n[timing], 11,
                            0.05 + f * 1e-4, share * (0.05 + f * 1e-4), 0.6)
                for f in forces for p in (c.phases if f > 0.0 else (0.0,))
                for s in range(c.seeds)]


CONFIG = SimTableConfig(tolerance_n=10.0, max_force_n=200.0, jobs=1)


def test_both_timings_are_reported_at_the_level_where_fixed_timing_starts_to_fall() -> None:
    runner = ScriptedRunner(CONFIG, {"fixed": 130.0, "optimized": 160.0})
    table = make_table1(CONFIG, runner=runner)
    assert table.fixed_max_survived_n < 130.0 <= table.fixed_fall_force_n
    assert table.fixed_fall_force_n - table.fixed_max_survived_n <= CONFIG.tolerance_n
    fall = table.fixed_fall_force_n
    assert runner.batches[-1] == ("optimized", (fall,))  # run at exactly the fall level
    assert table.at_fixed_fall["fixed"].fell == table.at_fixed_fall["fixed"].walks == 2
    assert table.at_fixed_fall["optimized"].fell == 0
    assert table.optimized_survives_fixed_fall is True
    out = to_json(table)
    assert out["optimized_survives_fixed_fall_force"] is True
    assert out["optimized_at_fixed_fall_fell"] == 0 and out["fixed_at_fixed_fall_fell"] == 2
    assert math.isclose(out["optimized_at_fixed_fall_rms_cop_error_m"], 0.05 + fall * 1e-4)
    assert f"at {fall:.0f} N" in render(table) and "optimized timing survives it" in render(table)


def test_an_optimized_fall_at_that_level_is_reported_as_such() -> None:
    table = make_table1(CONFIG, runner=ScriptedRunner(CONFIG, {"fixed": 130.0,
                                                               "optimized": 120.0}))
    assert table.optimized_survives_fixed_fall is False
    assert table.at_fixed_fall["optimized"].rms_cop_error_m is None
    assert "does NOT survive it" in render(table)
    assert to_json(table)["optimized_survives_fixed_fall_force"] is False


def test_without_a_finite_fall_level_there_is_no_such_column() -> None:
    runner = ScriptedRunner(CONFIG, {"fixed": math.inf, "optimized": math.inf})
    table = make_table1(CONFIG, runner=runner)
    assert math.isinf(table.fixed_fall_force_n) and table.at_fixed_fall == {}
    assert table.optimized_survives_fixed_fall is None
    assert all(timing == "fixed" for timing, _ in runner.batches[2:])
    assert to_json(table)["optimized_survives_fixed_fall_force"] is None


class OneSeedFalls(ScriptedRunner):
    """As ScriptedRunner, but at and above the threshold only seed 1 at phase 0.3 falls."""

    def batch(self, timing, forces):
        return [w if not w.fell or (w.seed, w.phase) == (1, 0.3)
                else WalkOutcome(w.timing, w.force_n, w.phase, w.seed, False, 11,
                                 w.rms_cop_error_m, w.rms_cop_command_error_m, w.pushed_step_s)
                for w in super().batch(timing, forces)]


def test_the_walks_that_fell_at_the_fall_level_are_named() -> None:
    config = SimTableConfig(tolerance_n=10.0, max_force_n=200.0, jobs=1, seeds=2)
    table = make_table1(config, runner=OneSeedFalls(config, {"fixed": 130.0,
                                                             "optimized": 120.0}))
    fall = table.fixed_fall_force_n
    assert table.falls_at("fixed", fall) == ((1, 0.3),)
    assert table.falls_at("optimized", fall) == ((1, 0.3),)
    assert table.falls_at("optimized", 0.0) == ()
    assert "(fixed fell on seed 1 phase 0.3; optimized fell on seed 1 phase 0.3)" in render(table)
    out = to_json(table)
    assert out["fixed_at_fixed_fall_fell_seed_phase"] == [[1, 0.3]]
    assert out["optimized_at_fixed_fall_fell_seed_phase"] == [[1, 0.3]]


def test_the_cop_command_gets_its_own_rows_and_ratios() -> None:
    table = make_table1(CONFIG, runner=ScriptedRunner(CONFIG, {"fixed": 130.0,
                                                               "optimized": 160.0}))
    assert math.isclose(table.ratio(0), 1.0)
    assert math.isclose(table.ratio(0, "command"), 2.0 / 3.0)
    assert math.isclose(table.ratio(1, "command"), 2.0 / 3.0)
    out = to_json(table)
    assert math.isclose(out["fixed_push_50n_rms_cop_command_error_m"], 0.5 * (0.05 + 50e-4))
    assert math.isclose(out["optimized_over_fixed_no_push_command"], 2.0 / 3.0)
    assert math.isclose(out["optimized_over_fixed_no_push"], 1.0)
    text = render(table)
    assert "the CoP command's modification u_t - u_0" in text
    assert text.count("opt/fixed") == 2 and "0.67" in text
    with pytest.raises(ValueError, match="'measured' or 'command'"):
        table.ratio(0, "truth")
