"""Where a cycle's compute time goes: each stage of the tick sequence timed on its own.

:class:`StageTimer` wraps the methods the executive calls in its fixed order (bus read,
sensors, estimate, plan, control, safety, bus write, telemetry hand-off) on the stage objects
of one running :class:`~firmware_py.runtime.executive.Executive` (instance attributes: the
classes are untouched) and adds each call's wall time, less the time spent inside the chains'
in-process transports during it (the emulator executing the requests, as in
:mod:`tools.benchmarks.cycle`), to that cycle's slot. The wrapper costs about 0.3 us a call;
the stages' sum therefore reads a few microseconds above an unwrapped cycle.

Used by ``strider bench cycle`` on the same run as the compute figure: the split of one
median-sized cycle, so that a team sees which stage to work on.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Protocol

import numpy as np

#: (figure name, executive attribute, method) in the tick sequence's order.
STAGES = (
    ("bus_read", "bus", "read"),
    ("sensors", "sensors", "drain"),
    ("estimate", "estimator", "update"),
    ("plan", "planner", "plan"),
    ("control", "controller", "compute"),
    ("safety", "safety", "step"),
    ("bus_write", "bus", "write"),
    ("telemetry", "telemetry", "publish"),
)


class Spent(Protocol):
    """What the timed transports expose: wall time spent inside them [ns]."""

    spent_ns: int


class StageTimer:
    """Per-cycle time [ns] of each stage (rows in :data:`STAGES` order, one column a cycle)."""

    def __init__(self, capacity: int, transports: Sequence[Spent]) -> None:
        self.ns = np.zeros((len(STAGES), capacity), dtype=np.int64)
        self.cycle = 0
        self._transports = tuple(transports)
        self.installed = False

    def install(self, executive: object) -> None:
        """Wrap the executive's stage methods (once; a missing stage, e.g. no telemetry,
        stays unwrapped and reads 0)."""
        for row, (_, attribute, method) in enumerate(STAGES):
            target = getattr(executive, attribute, None)
            if target is not None:
                setattr(target, method, self._wrap(row, getattr(target, method)))
        self.installed = True

    def _wrap(self, row: int, call: Callable[..., object]) -> Callable[..., object]:
        clock, transports, ns = time.perf_counter_ns, self._transports, self.ns

        def timed(*args: object, **kwargs: object) -> object:
            spent = sum(t.spent_ns for t in transports)
            start = clock()
            try:
                return call(*args, **kwargs)
            finally:
                elapsed = clock() - start - (sum(t.spent_ns for t in transports) - spent)
                if self.cycle < ns.shape[1]:
                    ns[row, self.cycle] += elapsed

        return timed

    def split_us(self, first: int, last: int) -> dict[str, dict[str, float]]:
        """Per stage over cycles ``first`` .. ``last - 1``: median and mean [us], and how many
        of those cycles ran it (the planner runs in its 10 Hz slot)."""
        window = self.ns[:, first:last]
        out = {}
        for row, (name, _, _) in enumerate(STAGES):
            values = window[row]
            ran = values[values > 0]
            out[name] = {
                "median_us": float(np.median(ran)) / 1e3 if ran.size else 0.0,
                "mean_us": float(values.mean()) / 1e3 if values.size else 0.0,
                "cycles_run": int(ran.size),
            }
        return out


def format_split(split: dict[str, dict[str, float]]) -> str:
    """One line: each stage's median [us] (and its mean where it does not run every cycle)."""
    parts = []
    for name, figures in split.items():
        text = f"{name} {figures['median_us']:.0f}"
        if figures["mean_us"] and abs(figures["mean_us"] - figures["median_us"]) > 0.5 * max(
            figures["median_us"], 1.0
        ):
            text += f" (mean {figures['mean_us']:.1f})"
        parts.append(text)
    return "  per stage, median us: " + ", ".join(parts)
