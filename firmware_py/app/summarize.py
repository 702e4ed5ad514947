"""From the application's parts after the loop to its :class:`RunSummary` (allocates freely)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from firmware_py.app.summary import ChainSummary, RunSummary
from protocol import tables
from protocol.can import LAYOUTS
from protocol.telemetry.codes import NO_BIT, NO_MOTOR, RuntimeState, SafetyEvent

if TYPE_CHECKING:
    from firmware_py.app.application import Application


def _fault(app: Application) -> str:
    """The first fault in words: event, motor (ID, joint) and hardware error bit (by name)."""
    safety = app.safety
    if safety is None or safety.fault_event == SafetyEvent.NONE:
        return ""
    text = SafetyEvent(safety.fault_event).name
    motor_id = safety.faulty_motor_id
    if motor_id != NO_MOTOR:
        joint = next(
            (j for j in app.description.actuated_joints if j.motor and j.motor.dxl_id == motor_id),
            None,
        )
        text += f" on ID {motor_id}"
        if joint is not None and joint.motor is not None:
            text += f" ({joint.name})"
            if safety.faulty_bit != NO_BIT:
                model = tables.model(joint.motor.model.name)
                names = dict(model.hardware_error_bits)
                bit = safety.faulty_bit
                text += f", hardware error bit {bit} {names.get(bit, 'undefined')}"
    return text


def _motor_problems(app: Application) -> tuple[str, ...]:
    if app.bus is None or not app.bus.started:
        return ()
    errors, timeouts = app.bus.motor_counts()
    out = []
    for index, joint in enumerate(app.description.actuated_joints):
        if errors[index] or timeouts[index]:
            assert joint.motor is not None
            out.append(
                f"ID {joint.motor.dxl_id} ({joint.name}): {errors[index]} errors, "
                f"{timeouts[index]} timeouts"
            )
    return tuple(out)


def _sensor_problems(app: Application) -> tuple[str, ...]:
    if app.sensors is None:
        return ()
    s = app.sensors.state
    out = []
    for stream, layout in enumerate(LAYOUTS):
        counts = {
            "received": int(s.frames_received[stream]),
            "CRC errors": int(s.crc_errors[stream]),
            "invalid": int(s.invalid_frames[stream]),
            "lost": int(s.frames_lost[stream]),
            "repeats": int(s.counter_repeats[stream]),
        }
        if any(v for k, v in counts.items() if k != "received") or not counts["received"]:
            shown = ", ".join(f"{v} {k}" for k, v in counts.items())
            out.append(f"{layout.name}: {shown}")
    return tuple(out)


def _telemetry(app: Application) -> str:
    ring = app.records.ring
    text = f"{ring.pushed} records, {ring.dropped} dropped from the ring"
    if app.publisher is None:
        return text + " (not published)"
    p = app.publisher
    return text + f", {p.published} published on {p.key}, {p.errors} put errors"


def summarize(app: Application) -> RunSummary:
    """The summary of a finished run."""
    stats, bus, seq = app.stats, app.bus, app.sequencer
    chains = []
    if bus is not None and bus.started:
        status = app.state.chains
        for k, chain in enumerate(bus.chains):
            chains.append(
                ChainSummary(
                    name=chain.layout.name,
                    round_trip_us=stats.round_trip_us(k),
                    errors=int(status.errors[k]),
                    timeouts=int(status.timeouts[k]),
                    alerts=int(status.alerts[k]),
                    read_timeout_s=chain.read_timeout_s,
                    baud_bps=chain.baud_bps,
                )
            )
    transitions: tuple[str, ...] = ()
    if seq is not None and seq.transitions:
        first = RuntimeState(int(seq.transition_codes[0, 0])).name
        changes = [f"{to.name}@{c} ({e.name})" for c, _, to, e in seq.transition_list()]
        transitions = (first, *changes)
    executive = app.executive
    return RunSummary(
        backend=app.backend.name,
        time_base=app.clock.time_base.name.lower(),
        cycles=stats.count,
        elapsed_s=stats.elapsed_s,
        deadline_misses=stats.overruns,
        deadline_miss_percent=stats.deadline_miss_percent,
        skipped_periods=stats.skipped_periods,
        period_error_us=stats.period_error_us(),
        compute_us=stats.compute_us(),
        bus_read_us=stats.bus_read_us(),
        request_ahead=bool(bus is not None and bus.request_ahead),
        chains=tuple(chains),
        motor_problems=_motor_problems(app),
        sensor_problems=_sensor_problems(app),
        final_state=app.safety.state.name if app.safety is not None else "BOOT",
        transitions=transitions,
        fault=_fault(app),
        check_failure=seq.failure if seq is not None else "",
        exceptions=executive.exceptions if executive is not None else 0,
        last_exception=executive.last_exception if executive is not None else "",
        telemetry=_telemetry(app),
        shutdown_failures=app.shutdown_failures,
        read_only=app.config.run.read_only,
        startup=app.startup_lines,
    )
