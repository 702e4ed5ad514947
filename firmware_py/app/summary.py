"""The run's final summary: cycles, deadlines, period error, bus round trips, errors, safety.

:class:`RunSummary` is made once after the loop; :meth:`RunSummary.text` is the human report
and :meth:`RunSummary.as_json` one flat JSON object whose keys carry their unit (the CLI's
``--json``). Times are the runtime clock's: in lockstep sim time, so period errors, compute
times and round trips are 0 there by construction.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class ChainSummary:
    """One chain: Sync Read round trip p50/p99/max [us] and counts since start."""

    name: str
    round_trip_us: tuple[float, float, float]
    errors: int
    timeouts: int
    alerts: int
    read_timeout_s: float
    baud_bps: int


@dataclass(frozen=True)
class RunSummary:
    """Everything the final report says (see the module docstring)."""

    backend: str
    time_base: str
    cycles: int
    elapsed_s: float
    deadline_misses: int
    deadline_miss_percent: float
    skipped_periods: int
    period_error_us: tuple[float, float, float]
    compute_us: tuple[float, float, float]
    bus_read_us: tuple[float, float, float]
    request_ahead: bool
    chains: tuple[ChainSummary, ...]
    motor_problems: tuple[str, ...]
    sensor_problems: tuple[str, ...]
    final_state: str
    transitions: tuple[str, ...]
    fault: str
    check_failure: str
    exceptions: int
    last_exception: str
    telemetry: str
    shutdown_failures: tuple[str, ...]
    read_only: bool
    startup: tuple[str, ...] = field(default=())

    @property
    def bus_errors(self) -> int:
        return sum(c.errors for c in self.chains)

    @property
    def bus_timeouts(self) -> int:
        return sum(c.timeouts for c in self.chains)

    def text(self) -> str:
        """The human report, one fact per line."""
        p, c, b = self.period_error_us, self.compute_us, self.bus_read_us
        ahead = self.request_ahead
        lines = [
            f"strider run ({self.backend}, {self.time_base} time"
            f"{', read-only' if self.read_only else ''}): {self.cycles} cycles in "
            f"{self.elapsed_s:.2f} s, final state {self.final_state}",
            f"  deadline misses: {self.deadline_misses} ({self.deadline_miss_percent:.3f} %), "
            f"{self.skipped_periods} periods skipped",
            f"  period error: p50 {p[0]:.1f} us, p99 {p[1]:.1f} us, max {p[2]:.1f} us",
            f"  compute (wake to telemetry): p50 {c[0]:.1f} us, p99 {c[1]:.1f} us, "
            f"max {c[2]:.1f} us",
            f"  bus read stage: p50 {b[0]:.1f} us, p99 {b[1]:.1f} us, max {b[2]:.1f} us"
            + (" (requests sent ahead, at the end of the previous cycle)" if ahead else ""),
        ]
        for ch in self.chains:
            r = ch.round_trip_us
            lines.append(
                f"  chain {ch.name}: request to replies p50 {r[0]:.1f} us, p99 {r[1]:.1f} us, "
                f"max {r[2]:.1f} us; errors {ch.errors}, timeouts {ch.timeouts}, alerts "
                f"{ch.alerts} (timeout {ch.read_timeout_s * 1e3:.2f} ms at {ch.baud_bps} bit/s)"
            )
        lines += [f"  motor {m}" for m in self.motor_problems]
        lines += [f"  sensors: {s}" for s in self.sensor_problems]
        lines.append("  safety: " + (" -> ".join(self.transitions) or "no state change"))
        if self.fault:
            lines.append(f"  fault: {self.fault}")
        if self.check_failure:
            lines.append(f"  checks failed: {self.check_failure}")
        if self.exceptions:
            lines.append(f"  cycle exceptions: {self.exceptions}, last: {self.last_exception}")
        lines.append(f"  telemetry: {self.telemetry}")
        lines += [f"  shutdown: torque off not confirmed: {s}" for s in self.shutdown_failures]
        return "\n".join(lines)

    def as_json(self) -> dict[str, object]:
        """One flat object: numbers, booleans and strings, keys with their unit."""
        out: dict[str, object] = {
            "backend": self.backend,
            "time_base": self.time_base,
            "read_only": self.read_only,
            "cycles": self.cycles,
            "elapsed_s": self.elapsed_s,
            "deadline_misses": self.deadline_misses,
            "deadline_miss_percent": self.deadline_miss_percent,
            "skipped_periods": self.skipped_periods,
            "period_error_p50_us": self.period_error_us[0],
            "period_error_p99_us": self.period_error_us[1],
            "period_error_max_us": self.period_error_us[2],
            "compute_p50_us": self.compute_us[0],
            "compute_p99_us": self.compute_us[1],
            "compute_max_us": self.compute_us[2],
            "bus_read_p50_us": self.bus_read_us[0],
            "bus_read_p99_us": self.bus_read_us[1],
            "bus_read_max_us": self.bus_read_us[2],
            "request_ahead": self.request_ahead,
            "bus_errors": self.bus_errors,
            "bus_timeouts": self.bus_timeouts,
        }
        for ch in self.chains:
            out[f"round_trip_p50_us_{ch.name}"] = ch.round_trip_us[0]
            out[f"round_trip_p99_us_{ch.name}"] = ch.round_trip_us[1]
            out[f"round_trip_max_us_{ch.name}"] = ch.round_trip_us[2]
            out[f"errors_{ch.name}"] = ch.errors
            out[f"timeouts_{ch.name}"] = ch.timeouts
            out[f"alerts_{ch.name}"] = ch.alerts
        out.update(
            {
                "motor_problems": "; ".join(self.motor_problems),
                "sensor_problems": "; ".join(self.sensor_problems),
                "final_state": self.final_state,
                "safety_transitions": " -> ".join(self.transitions),
                "fault": self.fault,
                "check_failure": self.check_failure,
                "cycle_exceptions": self.exceptions,
                "telemetry": self.telemetry,
                "shutdown_failures": "; ".join(self.shutdown_failures),
            }
        )
        return out
