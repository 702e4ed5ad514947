"""Push detection: a step jump of the estimated state away from what the plan explains.

Two criteria, each against its own threshold:

- the DCM error ``|xi - xi_desired|`` [m]: the measured DCM has left the planned one;
- the unexplained DCM rate ``|xi_dot - omega (xi - p)|`` [m/s], ``p`` the measured CoP. The
  LIP with an external force F gives ``xi_dot = omega (xi - p) + F / (m omega)``, so this is the
  push itself, seen within a cycle or two of its onset and long before the DCM error has grown;
  it needs no derivative of the plan (whose DCM moves in steps at every 10 Hz replan).

A push is detected when the error exceeds its threshold or the rate has exceeded its own for
``rate_confirm_cycles`` cycles in a row (a foot slapping down makes the measured CoP and the
IMU spike for a single cycle; a push lasts), the detector is armed, the warm-up is over and
the refractory time since the last detection has passed.
A detection disarms it until both ratios fall below ``rearm_fraction``: one count per
excursion, however long the DCM stays away.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.estimation.config import PushConfig
from firmware_py.runtime.state import EstimateState


def dcm_error_m(dcm_in_world_m: np.ndarray, dcm_desired_in_world_m: np.ndarray) -> float:
    """Horizontal distance [m] between the measured and the desired DCM."""
    dx = float(dcm_in_world_m[0]) - float(dcm_desired_in_world_m[0])
    dy = float(dcm_in_world_m[1]) - float(dcm_desired_in_world_m[1])
    return math.hypot(dx, dy)


def unexplained_dcm_rate_m_s(
    com_xy_m: np.ndarray,
    com_acceleration_xy_m_s2: np.ndarray,
    cop_xy_m: np.ndarray,
    omega_per_s: float,
) -> float:
    """``|xi_dot - omega (xi - p)|`` [m/s] = ``|a / omega - omega (c - p)|``.

    With ``xi = c + v / omega``: ``xi_dot = v + a / omega`` and ``omega (xi - p) = omega (c - p)
    + v``; the velocity cancels, leaving the acceleration the CoP does not explain, / omega.
    """
    w = omega_per_s
    rx = float(com_acceleration_xy_m_s2[0]) / w - w * (float(com_xy_m[0]) - float(cop_xy_m[0]))
    ry = float(com_acceleration_xy_m_s2[1]) / w - w * (float(com_xy_m[1]) - float(cop_xy_m[1]))
    return math.hypot(rx, ry)


class PushDetector:
    """Thresholds, arming and refractory time; writes the push fields of the estimate.

    ``dcm_error_m`` and ``dcm_rate_m_s`` keep the last criteria (for telemetry and tests),
    ``rate_streak`` the cycles in a row the rate has been above its threshold.
    """

    def __init__(self, config: PushConfig) -> None:
        self.config = config
        self.reset()

    def reset(self) -> None:
        """Armed, no warm-up done, no detection yet."""
        self.armed = True
        self.elapsed_s = 0.0
        self.since_last_s = math.inf
        self.dcm_error_m = 0.0
        self.dcm_rate_m_s = 0.0
        self.rate_streak = 0

    def update(
        self,
        error_m: float,
        rate_m_s: float,
        time_ns: int,
        dt_s: float,
        estimate: EstimateState,
    ) -> bool:
        """One cycle of ``dt_s`` [s] with this cycle's criteria; True on a detected push.

        On a detection: ``estimate.replan_requested = True``, ``push_count`` + 1,
        ``push_last_size_m`` = the DCM error [m], ``push_last_time_ns`` = ``time_ns``.
        """
        c = self.config
        self.elapsed_s += dt_s
        self.since_last_s += dt_s
        self.dcm_error_m = error_m
        self.dcm_rate_m_s = rate_m_s
        error_ratio = error_m / c.dcm_error_threshold_m
        rate_ratio = rate_m_s / c.dcm_rate_threshold_m_s
        # Comparisons written so that a NaN criterion never detects and never re-arms.
        self.rate_streak = self.rate_streak + 1 if rate_ratio > 1.0 else 0
        if not self.armed and error_ratio < c.rearm_fraction and rate_ratio < c.rearm_fraction:
            self.armed = True
        triggered = error_ratio > 1.0 or self.rate_streak >= c.rate_confirm_cycles
        if (
            not triggered
            or not self.armed
            or self.elapsed_s < c.warmup_s
            or self.since_last_s < c.refractory_s
        ):
            return False
        self.armed = False
        self.since_last_s = 0.0
        estimate.replan_requested = True
        estimate.push_count += 1
        estimate.push_last_size_m = error_m
        estimate.push_last_time_ns = time_ns
        return True
