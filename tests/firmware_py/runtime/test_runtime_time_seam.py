"""The time seam: in the runtime and its telemetry, only the WallClock reads the wall clock."""

from __future__ import annotations

import ast
from pathlib import Path

import firmware_py.runtime
import firmware_py.telemetry

ALLOWED = {"wall_clock.py"}  # the WallClock implementation
FORBIDDEN_MODULES = {"time", "datetime"}
FORBIDDEN_NAMES = {"sleep", "monotonic", "monotonic_ns", "perf_counter", "perf_counter_ns"}


def sources() -> list[Path]:
    out = []
    for package in (firmware_py.runtime, firmware_py.telemetry):
        out += sorted(Path(package.__path__[0]).glob("*.py"))
    return out


def offences(path: Path) -> list[str]:
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names if a.name.split(".")[0] in FORBIDDEN_MODULES]
        elif isinstance(node, ast.ImportFrom) and node.module in FORBIDDEN_MODULES:
            found.append(f"from {node.module}")
        elif isinstance(node, ast.Attribute) and node.attr in FORBIDDEN_NAMES:
            found.append(node.attr)
    return [f"{path.name}: {what}" for what in found]


def test_only_the_wall_clock_touches_wall_time() -> None:
    paths = sources()
    assert {p.name for p in paths} >= {"executive.py", "safety.py", "publisher.py", "ring.py"}
    bad = [o for p in paths if p.name not in ALLOWED for o in offences(p)]
    assert bad == []


def test_the_check_sees_wall_time_where_it_is() -> None:
    wall_clock = next(p for p in sources() if p.name == "wall_clock.py")
    assert offences(wall_clock)  # the scan would notice an offending module
