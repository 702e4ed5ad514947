"""``strider solve``: JSON round trip, the table, and errors that name the problem and key."""

from __future__ import annotations

import copy
import io
import json
import math
from pathlib import Path
from typing import Any

import pytest

from firmware_py.step_timing import StepTimingSolution, solve_analytic, solve_exact, solve_fixed
from tools import cli
from tools.solve_io import parse_problems

GOOD: dict[str, Any] = {
    "dcm": [0.12, -0.045],
    "cop_nominal": [0.0, 0.0],
    "cop_bounds": [[-0.09, 0.09], [-0.045, 0.045]],
    "dcm_target": [0.166, -0.146],
    "dcm_tolerance": [0.08, None],
    "omega": 3.8829,
    "remaining_time_bounds": [0.05, 0.7],
    "weights": [1.0, 2.0],
    "remaining_time_nominal": 0.3,
}


def run(
    args: list[str], capsys: pytest.CaptureFixture[str], stdin: str | None = None,
    monkeypatch: pytest.MonkeyPatch | None = None,
) -> tuple[int, str, str]:
    if stdin is not None:
        assert monkeypatch is not None
        monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
    code = cli.main(args)
    out, err = capsys.readouterr()
    return code, out, err


def write(tmp_path: Path, document: object) -> str:
    path = tmp_path / "problems.json"
    path.write_text(json.dumps(document) if not isinstance(document, str) else document)
    return str(path)


def as_solution(item: dict[str, Any]) -> tuple:
    return (tuple(item["cop"]), item["remaining_time"], tuple(item["dcm_end"]), item["cost"],
            item["status"])


def expected(solution: StepTimingSolution) -> tuple:
    return (solution.cop, solution.remaining_time, solution.dcm_end, solution.cost,
            solution.status.value)


@pytest.mark.parametrize(
    ("method", "solve"),
    [("analytic", solve_analytic), ("exact", solve_exact), ("fixed", solve_fixed)],
)
def test_json_round_trip(
    method: str, solve: Any, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    second = dict(GOOD, dcm=[0.02, 0.01])
    del second["weights"]
    path = write(tmp_path, [GOOD, second])
    code, out, _err = run(["solve", "--method", method, "--json", path], capsys)
    assert code == 0
    items = json.loads(out)
    problems = parse_problems(Path(path).read_text(), path)
    assert problems[0].dcm_tolerance == (0.08, math.inf)
    assert problems[1].weights == (1.0, 1.0)
    assert [as_solution(i) for i in items] == [expected(solve(p)) for p in problems]
    assert set(items[0]) == {"cop", "remaining_time", "dcm_end", "cost", "status"}


def test_stdin_and_table(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    code, out, _err = run(["solve", "-"], capsys, json.dumps([GOOD]), monkeypatch)
    assert code == 0
    lines = out.strip().splitlines()
    assert "status" in lines[0] and "tau [s]" in lines[0]
    solution = solve_analytic(parse_problems(json.dumps([GOOD]), "-")[0])
    assert lines[1].split()[1] == solution.status.value
    assert float(lines[1].split()[2]) == pytest.approx(solution.remaining_time, abs=1e-4)


def mutated(key: str, value: object) -> list[dict[str, Any]]:
    item = copy.deepcopy(GOOD)
    if value is KeyError:
        del item[key]
    else:
        item[key] = value
    return [copy.deepcopy(GOOD), item]


@pytest.mark.parametrize(
    ("document", "needles"),
    [
        (mutated("omega", KeyError), ["problem[1]", "missing key 'omega'"]),
        (mutated("push", 3), ["problem[1]", "unknown key 'push'"]),
        (mutated("dcm", [0.1]), ["problem[1]", "'dcm'", "2 numbers"]),
        (mutated("dcm", [0.1, "a"]), ["problem[1]", "'dcm'", "number"]),
        (mutated("dcm", [0.1, True]), ["problem[1]", "'dcm'", "number"]),
        (mutated("cop_bounds", [[-1, 1]]), ["problem[1]", "'cop_bounds'"]),
        (mutated("cop_bounds", [[1, -1], [0, 1]]), ["problem[1]", "cop_bounds[x]", "min"]),
        (mutated("remaining_time_bounds", [0.5, 0.2]),
         ["problem[1]", "remaining_time_bounds", "t_min 0.5 > t_max 0.2"]),
        (mutated("omega", -1.0), ["problem[1]", "omega"]),
        (mutated("weights", [-1, 1]), ["problem[1]", "weights"]),
        (mutated("dcm_tolerance", [-0.1, 0.1]), ["problem[1]", "dcm_tolerance"]),
        (mutated("dcm_target", [0.1, float("nan")]), ["problem[1]", "'dcm_target'", "finite"]),
        (mutated("omega", float("inf")), ["problem[1]", "'omega'", "finite"]),
        ([GOOD, 3], ["problem[1]", "expected an object"]),
        ({"dcm": [0, 0]}, ["expected a JSON list"]),
        ('[{"dcm": [0, 0],\n  "omega": }]', ["invalid JSON", "line 2", "column"]),
    ],
)
def test_bad_input_names_problem_and_key(
    document: object, needles: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(["solve", write(tmp_path, document)], capsys)
    assert code == 2
    assert out == ""
    assert "Traceback" not in err
    for needle in needles:
        assert needle in err


def test_fixed_needs_the_nominal_time(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, mutated("remaining_time_nominal", KeyError))
    code, _out, err = run(["solve", "--method", "fixed", path], capsys)
    assert code == 2
    assert "problem[1]" in err and "remaining_time_nominal" in err
    assert run(["solve", "--method", "exact", path], capsys)[0] == 0


def test_missing_file_is_an_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _out, err = run(["solve", str(tmp_path / "nope.json")], capsys)
    assert code == 2
    assert "nope.json" in err and "cannot read" in err


def test_plot_option_writes_a_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "geometry.png"
    code, out, err = run(["solve", "--json", "--plot", str(png), write(tmp_path, [GOOD])], capsys)
    assert code == 0
    assert len(json.loads(out)) == 1
    assert "wrote" in err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
