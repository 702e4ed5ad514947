"""The monitor's dashboard: ``(decoded record, stream stats) -> rich renderable``, pure.

:func:`render_dashboard` lays out runtime state and safety, cycle timing (slack, overruns,
skipped cycles), per-chain bus statistics, walking (DCM, CoP, next foothold, remaining step
time, pushes), IMU and F/T summaries and the per-joint table. It reads no clock: every time
shown is the record's own. :func:`dashboard_text` renders it as plain text at a fixed width
(what ``strider monitor --once`` prints and what the snapshot tests compare).
"""

from __future__ import annotations

import io
from collections.abc import Mapping

from rich import box
from rich.console import Console, Group, RenderableType
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

from host.dashboard_parts import (
    ALERT,
    WARN,
    chain_table,
    counter,
    joint_table,
    number,
    rpy_deg,
    xy,
    xyz,
)
from host.labels import RobotLabels, robot_labels
from host.stream import StreamStats
from protocol.telemetry import (
    NO_BIT,
    NO_MOTOR,
    CommandMode,
    RuntimeState,
    SafetyEvent,
    SupportPhase,
    TimeBase,
)

Record = Mapping[str, object]


def _name(enum: type, value: int) -> str:
    try:
        return enum(value).name
    except ValueError:
        return f"unknown({value})"


def _seconds(record: Record, time_ns: int) -> str:
    base = "sim" if record["time_base"] == TimeBase.SIM else "monotonic"
    return f"{time_ns * 1e-9:.3f} s ({base})"


def _grid(*rows: tuple[str, RenderableType | str]) -> Table:
    grid = Table.grid(padding=(0, 1))
    grid.add_column(style="bold", no_wrap=True)
    grid.add_column()
    for label, value in rows:
        grid.add_row(label, value)
    return grid


def _runtime(record: Record) -> Panel:
    state = _name(RuntimeState, int(record["runtime_state"]))
    fault = int(record["safety_fault_event"])
    motor, bit = int(record["safety_faulty_motor_id"]), int(record["safety_faulty_bit"])
    return Panel(_grid(
        ("state", Text(state, style=ALERT if state in ("SAFE", "OFF") else "bold")),
        ("mode", _name(CommandMode, int(record["command_mode"]))),
        ("cycle", str(record["cycle"])),
        ("time", _seconds(record, int(record["time_ns"]))),
        ("last event", _name(SafetyEvent, int(record["safety_last_event"]))),
        ("fault", Text(_name(SafetyEvent, fault), style=ALERT if fault else "")),
        ("at motor", "-" if motor == NO_MOTOR else f"ID {motor}"
         + ("" if bit == NO_BIT else f", bit {bit}")),
    ), title="Runtime", box=box.ROUNDED)  # fmt: skip


def _timing(record: Record) -> Panel:
    slack_ms = record["timing_slack_ns"] * 1e-6
    return Panel(_grid(
        ("slack", Text(f"{slack_ms:+.3f} ms", style=ALERT if slack_ms < 0 else "")),
        ("lateness", f"{record['timing_lateness_ns'] * 1e-6:+.3f} ms"),
        ("period", f"{record['timing_period_ns'] * 1e-6:.3f} ms"),
        ("compute", f"{record['timing_compute_ns'] * 1e-6:.3f} ms"),
        ("overruns", counter(int(record["timing_overruns"]))),
        ("skipped cycles", counter(int(record["timing_skipped_cycles"]))),
    ), title="Cycle timing", box=box.ROUNDED)  # fmt: skip


def _walking(record: Record) -> Panel:
    dcm, dcm_desired = record["dcm_in_world_m"], record["dcm_desired_in_world_m"]
    error_m = float(((dcm[0] - dcm_desired[0]) ** 2 + (dcm[1] - dcm_desired[1]) ** 2) ** 0.5)
    pushes = int(record["push_count"])
    push_text = "none detected"
    if pushes:
        push_text = (f"{pushes}, last {record['push_last_size_m']:.3f} m "
                     f"at {_seconds(record, int(record['push_last_time_ns']))}")  # fmt: skip
    optimised = "optimised" if record["plan_step_timing_optimised"] else "nominal"
    return Panel(_grid(
        ("step", f"{record['plan_step_index']}, "
         f"{_name(SupportPhase, int(record['plan_support_phase']))} support"),
        ("remaining", f"{record['plan_remaining_step_time_s']:.3f} s ({optimised} timing)"),
        ("DCM m", f"{xy(dcm)}   error {error_m:.3f}"),
        ("  desired m", xy(dcm_desired)),
        ("CoP m", xy(record["cop_measured_in_world_m"])),
        ("  desired m", xy(record["cop_desired_in_world_m"])),
        ("next foothold m", xy(record["next_foothold_in_world_m"])),
        ("CoM m", xyz(record["com_position_in_world_m"])),
        ("  velocity m/s", xyz(record["com_velocity_in_world_m_s"])),
        ("pushes", Text(push_text, style=WARN if pushes else "")),
    ), title="Walking", box=box.ROUNDED)  # fmt: skip


def _sensors(record: Record) -> Panel:
    roll, pitch, yaw = rpy_deg(record["imu_quaternion_wxyz"])
    left, right = record["ft_left_force_n"], record["ft_right_force_n"]
    return Panel(_grid(
        ("IMU rpy deg", f"{roll:+.2f} {pitch:+.2f} {yaw:+.2f}"),
        ("gyro rad/s", xyz(record["imu_gyro_rad_s"])),
        ("accel m/s^2", xyz(record["imu_accel_m_s2"], 2)),
        ("F/T left N", xyz(left, 1)),
        ("  torque N m", xyz(record["ft_left_torque_nm"], 2)),
        ("F/T right N", xyz(right, 1)),
        ("  torque N m", xyz(record["ft_right_torque_nm"], 2)),
        ("load left", number(float(left[2] / max(left[2] + right[2], 1e-9)), 2, signed=False)),
    ), title="IMU and F/T", box=box.ROUNDED)  # fmt: skip


def _stream_line(stats: StreamStats) -> Text:
    line = Text(stats.status or "no status", style="bold")
    line.append(
        f"\nrecords {stats.accepted} accepted of {stats.received} received, "
        f"{stats.dropped} dropped, {stats.refused} refused, "
        f"{stats.missing_cycles} cycles missing, {stats.restarts} restarts, "
        f"{stats.rate_hz:.1f} Hz",
        style=ALERT if stats.lost or stats.refused else "",
    )
    return line


def render_dashboard(
    record: Record | None, stats: StreamStats, labels: RobotLabels | None = None
) -> RenderableType:
    """The dashboard of one decoded record (None: only the stream line) and the stream stats."""
    title = Text("Strider monitor", style="bold")
    if record is None:
        return Group(title, _stream_line(stats))
    if labels is None:
        labels = robot_labels(int(record["joint_count"]), int(record["chain_count"]))
    top = Table.grid(expand=True, padding=(0, 1))
    for _ in range(3):
        top.add_column(ratio=1)
    top.add_row(_runtime(record), _timing(record), _sensors(record))
    middle = Table.grid(expand=True, padding=(0, 1))
    middle.add_column(ratio=1)
    middle.add_column(ratio=1)
    middle.add_row(_walking(record), Panel(chain_table(record, labels), box=box.ROUNDED))
    return Group(title, _stream_line(stats), top, middle, joint_table(record, labels))


def dashboard_text(
    record: Record | None, stats: StreamStats, labels: RobotLabels | None = None, width: int = 120
) -> str:
    """:func:`render_dashboard` as plain text ``width`` columns wide (no colour, no escapes)."""
    console = Console(width=width, record=True, force_terminal=False, color_system=None,
                      file=io.StringIO())  # fmt: skip
    console.print(render_dashboard(record, stats, labels))
    return console.export_text()
