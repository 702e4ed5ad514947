"""Steps, footholds and pushes of a recorded experiment, from telemetry alone (pure numpy).

A step boundary is a change of ``plan_step_index``; within each complete step, single support
is the time spent with ``plan_support_phase`` LEFT or RIGHT and double support the time spent
DOUBLE (each record standing for one period). Footholds are the successive values of the
plan's ``next_foothold_in_world_m``; pushes are the records where ``push_count`` went up.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from protocol.telemetry import SupportPhase


@dataclass(frozen=True)
class NominalGait:
    """Nominal step timing of the experiment [s] (the paper: 0.6 s single, 0.15 s double)."""

    single_support_s: float = 0.60
    double_support_s: float = 0.15

    @property
    def step_s(self) -> float:
        """Nominal step duration [s]."""
        return self.single_support_s + self.double_support_s

    @classmethod
    def from_metadata(cls, data: dict[str, str]) -> NominalGait:
        """From a ``strider.gait`` metadata record (missing keys keep the defaults)."""
        default = cls()
        return cls(
            float(data.get("single_support_s", default.single_support_s)),
            float(data.get("double_support_s", default.double_support_s)),
        )


@dataclass(frozen=True)
class StepTiming:
    """One complete step: its index, start and end [s], and its support durations [s]."""

    index: int
    start_s: float
    end_s: float
    single_support_s: float
    double_support_s: float

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s


@dataclass(frozen=True)
class PushEvent:
    """A detected push: record time [s], DCM error size [m], CoM position x y [m]."""

    time_s: float
    size_m: float
    com_x_m: float
    com_y_m: float


def period_s(time_s: np.ndarray) -> float:
    """The median record period [s] (0 with fewer than two records)."""
    return float(np.median(np.diff(time_s))) if len(time_s) > 1 else 0.0


def step_boundaries(step_index: np.ndarray) -> np.ndarray:
    """Row indices where ``step_index`` changes (the first row of each new step)."""
    return np.flatnonzero(np.diff(step_index.astype(np.int64)) != 0) + 1


def step_timings(records: np.ndarray, time_s: np.ndarray) -> list[StepTiming]:
    """The steps with both boundaries inside the recording, in order."""
    starts = step_boundaries(records["plan_step_index"])
    dt = period_s(time_s)
    double = records["plan_support_phase"] == SupportPhase.DOUBLE
    out = []
    for begin, end in itertools.pairwise(starts):
        n_double = int(np.count_nonzero(double[begin:end]))
        out.append(StepTiming(
            index=int(records["plan_step_index"][begin]),
            start_s=float(time_s[begin]),
            end_s=float(time_s[end]),
            single_support_s=float((end - begin - n_double) * dt),
            double_support_s=float(n_double * dt),
        ))  # fmt: skip
    return out


def footholds(records: np.ndarray) -> np.ndarray:
    """Successive distinct planned footholds, shape ``(n, 2)`` [m]."""
    planned = records["next_foothold_in_world_m"]
    if len(planned) == 0:
        return np.zeros((0, 2))
    changed = np.any(np.diff(planned, axis=0) != 0.0, axis=1)
    return planned[np.concatenate(([True], changed))]


def push_events(records: np.ndarray, time_s: np.ndarray) -> list[PushEvent]:
    """Pushes: where ``push_count`` went up (and the first record, if it starts above 0)."""
    counts = records["push_count"].astype(np.int64)
    rows = np.flatnonzero(np.diff(counts) > 0) + 1
    com = records["com_position_in_world_m"]
    return [
        PushEvent(float(time_s[i]), float(records["push_last_size_m"][i]),
                  float(com[i, 0]), float(com[i, 1]))
        for i in rows
    ]  # fmt: skip
