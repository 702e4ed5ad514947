"""JSON problems in, JSON solutions out, for ``strider solve``.

A problem file is a JSON list of objects with the keys of :class:`StepTimingProblem`::

    [{"dcm": [0.05, -0.02], "cop_nominal": [0, 0],
      "cop_bounds": [[-0.09, 0.09], [-0.045, 0.045]], "dcm_target": [0.166, -0.146],
      "dcm_tolerance": [0.08, 0.04], "omega": 3.883, "remaining_time_bounds": [0.05, 0.7],
      "weights": [1, 1], "remaining_time_nominal": 0.3}]

``weights`` (default ``[1, 1]``) and ``remaining_time_nominal`` (needed by ``--method fixed``) are
optional; a ``dcm_tolerance`` entry may be ``null`` for "no tolerance on this axis". Every error
raises :class:`~tools.errors.CliError` naming the problem index and the key.
"""

from __future__ import annotations

import json
import math
from typing import Any

from firmware_py.errors import ProblemError
from firmware_py.step_timing import StepTimingProblem, StepTimingSolution
from tools.errors import CliError

REQUIRED_KEYS = (
    "dcm",
    "cop_nominal",
    "cop_bounds",
    "dcm_target",
    "dcm_tolerance",
    "omega",
    "remaining_time_bounds",
)
OPTIONAL_KEYS = ("weights", "remaining_time_nominal")


def parse_problems(
    text: str, source: str, *, need_nominal: bool = False
) -> list[StepTimingProblem]:
    """The problems of a JSON document; ``source`` names it in errors (a path or ``<stdin>``)."""
    try:
        document = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CliError(
            f"{source}: invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}"
        ) from None
    if not isinstance(document, list):
        raise CliError(f"{source}: expected a JSON list of problems, got {_kind(document)}")
    return [_problem(i, item, need_nominal) for i, item in enumerate(document)]


def _problem(index: int, item: Any, need_nominal: bool) -> StepTimingProblem:
    where = f"problem[{index}]"
    if not isinstance(item, dict):
        raise CliError(f"{where}: expected an object, got {_kind(item)}")
    for key in item:
        if key not in REQUIRED_KEYS and key not in OPTIONAL_KEYS:
            raise CliError(f"{where}: unknown key {key!r}")
    for key in REQUIRED_KEYS:
        if key not in item:
            raise CliError(f"{where}: missing key {key!r}")
    if need_nominal and item.get("remaining_time_nominal") is None:
        raise CliError(
            f"{where}: missing key 'remaining_time_nominal' (required by --method fixed)"
        )
    nominal = item.get("remaining_time_nominal")
    problem = StepTimingProblem(
        dcm=_pair(where, "dcm", item["dcm"]),
        cop_nominal=_pair(where, "cop_nominal", item["cop_nominal"]),
        cop_bounds=(
            _pair(where, "cop_bounds[0]", _index(where, "cop_bounds", item["cop_bounds"], 0)),
            _pair(where, "cop_bounds[1]", _index(where, "cop_bounds", item["cop_bounds"], 1)),
        ),
        dcm_target=_pair(where, "dcm_target", item["dcm_target"]),
        dcm_tolerance=_pair(where, "dcm_tolerance", item["dcm_tolerance"], null_is_inf=True),
        omega=_number(where, "omega", item["omega"]),
        remaining_time_bounds=_pair(where, "remaining_time_bounds", item["remaining_time_bounds"]),
        weights=_pair(where, "weights", item.get("weights", [1.0, 1.0])),
        remaining_time_nominal=(
            None if nominal is None else _number(where, "remaining_time_nominal", nominal)
        ),
    )
    try:
        problem.validate()
    except ProblemError as exc:
        raise CliError(f"{where}: {exc}") from None
    return problem


def _kind(value: Any) -> str:
    names = {dict: "an object", list: "a list", str: "a string", bool: "a boolean"}
    if value is None:
        return "null"
    return names.get(type(value), "a number" if isinstance(value, (int, float)) else "a value")


def _index(where: str, key: str, value: Any, i: int) -> Any:
    if not isinstance(value, list) or len(value) != 2:
        raise CliError(f"{where}: key {key!r}: expected [[xmin, xmax], [ymin, ymax]]")
    return value[i]


def _number(where: str, key: str, value: Any, *, null_is_inf: bool = False) -> float:
    if value is None and null_is_inf:
        return math.inf
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CliError(f"{where}: key {key!r}: expected a number, got {_kind(value)}")
    number = float(value)
    if math.isnan(number) or (math.isinf(number) and not null_is_inf):
        raise CliError(f"{where}: key {key!r}: must be finite, got {value!r}")
    return number


def _pair(
    where: str, key: str, value: Any, *, null_is_inf: bool = False
) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise CliError(f"{where}: key {key!r}: expected a list of 2 numbers, got {value!r}")
    return (
        _number(where, key, value[0], null_is_inf=null_is_inf),
        _number(where, key, value[1], null_is_inf=null_is_inf),
    )


def solution_to_json(solution: StepTimingSolution) -> dict[str, Any]:
    """The JSON object of one solution (keys as in :class:`StepTimingSolution`)."""
    return {
        "cop": [solution.cop[0], solution.cop[1]],
        "remaining_time": solution.remaining_time,
        "dcm_end": [solution.dcm_end[0], solution.dcm_end[1]],
        "cost": solution.cost,
        "status": solution.status.value,
    }


def solutions_table(solutions: list[StepTimingSolution]) -> str:
    """A fixed-width table of solutions for people (metres, seconds)."""
    lines = [
        f"{'#':>3}  {'status':<10}  {'tau [s]':>8}  {'cop x [m]':>10}  {'cop y [m]':>10}"
        f"  {'xi_T x [m]':>10}  {'xi_T y [m]':>10}  {'cost':>11}"
    ]
    for i, s in enumerate(solutions):
        lines.append(
            f"{i:>3}  {s.status.value:<10}  {s.remaining_time:>8.4f}  {s.cop[0]:>10.5f}"
            f"  {s.cop[1]:>10.5f}  {s.dcm_end[0]:>10.5f}  {s.dcm_end[1]:>10.5f}"
            f"  {s.cost:>11.4e}"
        )
    return "\n".join(lines)
