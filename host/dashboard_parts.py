"""Pieces of the monitor's dashboard: formatted values and the per-joint and per-chain tables.

Pure functions of a decoded record (``protocol.telemetry.decode``) and labels; no clock, no
I/O. A value beyond its display limit is styled ``bold red`` and marked with a trailing ``!``
so that it shows in plain text too; a motor that gave no status this cycle is ``MISSING``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from rich import box
from rich.table import Table
from rich.text import Text

from host.labels import RobotLabels

ALERT = "bold red"
WARN = "yellow"
STALE = "dim"


def number(value: float, digits: int = 3, limit: float = math.inf, signed: bool = True) -> Text:
    """``value`` with ``digits`` decimals; ``!`` and red when ``|value| > limit`` or not finite."""
    if not math.isfinite(value):
        return Text(f"{value}!", style=ALERT)
    text = f"{value:+.{digits}f}" if signed else f"{value:.{digits}f}"
    if abs(value) > limit:
        return Text(text + "!", style=ALERT)
    return Text(text + " ")


def in_range(value: float, lower: float, upper: float, digits: int = 3) -> Text:
    """``value`` flagged when outside ``[lower, upper]`` (or not finite)."""
    if not math.isfinite(value) or not lower <= value <= upper:
        return Text(f"{value:+.{digits}f}!", style=ALERT)
    return Text(f"{value:+.{digits}f} ")


def counter(value: int, warn_above: int = 0) -> Text:
    """A counter, yellow once above ``warn_above``."""
    return Text(str(value), style=WARN if value > warn_above else "")


def xy(values: Sequence[float], digits: int = 3) -> str:
    """``x +0.123  y -0.045`` of a 2-vector [m]."""
    return f"x {values[0]:+.{digits}f}  y {values[1]:+.{digits}f}"


def xyz(values: Sequence[float], digits: int = 3) -> str:
    """``+0.1 +0.2 +9.8`` of a 3-vector."""
    return " ".join(f"{v:+.{digits}f}" for v in values)


def _table(title: str) -> Table:
    return Table(title=title, box=box.SIMPLE_HEAD, title_justify="left", show_edge=False,
                 collapse_padding=True, expand=True)  # fmt: skip


def chain_table(record: Mapping[str, object], labels: RobotLabels) -> Table:
    """Per RS-485 chain: Sync Read round trip [ms], errors, timeouts and alerts since start."""
    table = _table("Bus chains (round trip; counts since start)")
    for name in ("chain", "rt ms", "errors", "timeouts", "alerts"):
        table.add_column(name, justify="left" if name == "chain" else "right", no_wrap=True)
    round_trip = record["chain_round_trip_ns"]
    for i, chain in enumerate(labels.chains):
        table.add_row(
            chain,
            f"{round_trip[i] * 1e-6:.3f}",
            counter(int(record["chain_errors"][i])),
            counter(int(record["chain_timeouts"][i])),
            counter(int(record["chain_alerts"][i])),
        )
    return table


def joint_table(record: Mapping[str, object], labels: RobotLabels) -> Table:
    """Per joint: position, velocity, current, goal, temperature, error flags and status."""
    table = _table("Joints")
    columns = ("#", "joint", "id", "chain", "pos rad", "vel rad/s", "current A", "goal A",
               "temp degC", "errors", "status")  # fmt: skip
    for name in columns:
        table.add_column(name, justify="left" if name in ("joint", "chain", "errors") else "right",
                         no_wrap=True)  # fmt: skip
    for i, label in enumerate(labels.joints):
        missing = bool(record["joint_missing"][i])
        flags = int(record["joint_error_flags"][i])
        cells = [
            in_range(float(record["joint_position_rad"][i]), label.lower_rad, label.upper_rad),
            number(float(record["joint_velocity_rad_s"][i]), 3, label.velocity_limit_rad_s),
            number(float(record["joint_current_a"][i]), 2, label.current_limit_a),
            number(float(record["joint_goal_current_a"][i]), 2, label.current_limit_a),
            number(float(record["joint_temperature_degc"][i]), 1, label.temperature_limit_degc,
                   signed=False),
        ]  # fmt: skip
        if missing:  # the values are the last ones received, not this cycle's
            cells = [Text(c.plain, style=STALE) for c in cells]
        status = (Text("MISSING", style=ALERT) if missing
                  else Text("ERROR", style=ALERT) if flags else Text("ok"))  # fmt: skip
        table.add_row(
            str(i),
            label.name,
            "-" if label.motor_id is None else str(label.motor_id),
            label.chain or "-",
            *cells,
            Text(label.error_text(flags), style=ALERT if flags else ""),
            status,
        )
    return table


def rpy_deg(quaternion_wxyz: Sequence[float]) -> tuple[float, float, float]:
    """Roll, pitch, yaw [deg] (ZYX) of a unit quaternion ``w x y z``."""
    w, x, y, z = (float(v) for v in quaternion_wxyz)
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return math.degrees(roll), math.degrees(pitch), math.degrees(yaw)
