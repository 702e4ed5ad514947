"""Push detection: a step jump of the estimated state away from what the plan explains.

Three criteria, each against its own threshold:

- the DCM error ``|xi - xi_desired|`` [m]: the measured DCM has left the planned one;
- the unexplained DCM rate ``|xi_dot - omega (xi - p)|`` [m/s], ``p`` the measured CoP. The
  LIP with an external force F gives ``xi_dot = omega (xi - p) + F / (m omega)``, so this is the
  push itself, seen within a cycle or two of its onset and long before the DCM error has grown;
  it needs no derivative of the plan (whose DCM moves in steps at every 10 Hz replan);
- the horizontal external force [N] from the momentum balance
  (:mod:`~firmware_py.estimation.external_force`), optional (``external_force_enabled``): the
  one that works on the walking robot, whose own motion keeps the DCM off the LIP's
  prediction by more than a push moves it.

A push is detected (the DCM criteria only with ``dcm_criteria``) when the error exceeds its
threshold, or the rate has exceeded its own for
``rate_confirm_cycles`` cycles in a row (a foot slapping down makes the measured CoP and the
IMU spike for a single cycle; a push lasts), or the force its own for
``external_force_confirm_cycles`` in a row (counted only ``external_force_contact_holdoff_s``
after a foot touched down or lifted off: a bouncing landing puts impacts between the samples,
and the sampled F/T forces and IMU acceleration then disagree by up to 200 N for a few
cycles), the detector is armed, the warm-up is over and the
refractory time since the last detection has passed.
A detection disarms it until every ratio falls below ``rearm_fraction``: one count per
excursion, however long the DCM stays away. The force criterion is re-armed on its own as well,
as soon as the force has fallen below that fraction of its threshold: a new push is a new
force excursion even while the DCM has not come back (walking, the DCM criteria may stay away
from their quiet levels for long, and they would hold the one working criterion back).

``push_last_size_m`` is a DCM displacement [m] (the telemetry field's meaning): the DCM error
at the detection, or, if larger, the DCM the force excursion in progress has moved,
``Delta xi = integral |f| dt / (m omega)`` (the LIP's ``xi_dot = omega (xi - p) + f / (m
omega)`` without the divergence), summed from the cycle the force rose above
``rearm_fraction`` of its threshold; it keeps growing with the excursion after the detection
until the force falls below that level again, so once the push is over it holds the whole
push's size (``F T / (m omega)``: 34 mm for 60 N during 0.1 s on Strider).
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.estimation.config import PushConfig
from firmware_py.runtime.state import EstimateState


def dcm_error_m(dcm_in_world_m: np.ndarray, dcm_desired_in_world_m: np.ndarray) -> float:
    """Horizontal distance [m] between the measured and the desired DCM."""
    x, y = dcm_in_world_m[0:2].tolist()  # Python floats: float(x[i])'s values
    desired_x, desired_y = dcm_desired_in_world_m[0:2].tolist()
    return dcm_error_xy_m(x, y, desired_x, desired_y)


def dcm_error_xy_m(x: float, y: float, desired_x: float, desired_y: float) -> float:
    """:func:`dcm_error_m` of the DCMs' x and y [m] as Python floats."""
    return math.hypot(x - desired_x, y - desired_y)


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
    ax, ay = com_acceleration_xy_m_s2[0:2].tolist()  # Python floats: float(x[i])'s values
    cx, cy = com_xy_m[0:2].tolist()
    px, py = cop_xy_m[0:2].tolist()
    return unexplained_dcm_rate_xy_m_s(cx, cy, ax, ay, px, py, omega_per_s)


def unexplained_dcm_rate_xy_m_s(cx: float, cy: float, ax: float, ay: float, px: float,
                                py: float, omega_per_s: float) -> float:
    """:func:`unexplained_dcm_rate_m_s` of Python floats: the CoM [m], its acceleration
    [m/s^2] and the CoP [m], x and y, and omega [1/s]."""
    w = omega_per_s
    return math.hypot(ax / w - w * (cx - px), ay / w - w * (cy - py))


class PushDetector:
    """Thresholds, arming and refractory time; writes the push fields of the estimate.

    ``armed`` (every criterion) and ``force_armed`` (the force's alone) are the arming states;
    ``dcm_error_m``, ``dcm_rate_m_s`` and ``external_force_n`` keep the last criteria (for
    telemetry and tests), ``rate_streak`` and ``force_streak`` the cycles in a row the rate and
    the force have been above their thresholds (the force's outside the contact hold-off),
    ``since_contact_event_s`` the time since a foot touched down or lifted off,
    ``excursion_impulse_n_s`` the force's impulse
    [N s] since it rose above the re-arm level. ``dcm_per_impulse_m_per_n_s`` is
    ``1 / (m omega)`` [m / (N s)]; 0 (the default) sizes every push by its DCM error alone.
    """

    def __init__(self, config: PushConfig, dcm_per_impulse_m_per_n_s: float = 0.0) -> None:
        self.config = config
        self.dcm_per_impulse_m_per_n_s = dcm_per_impulse_m_per_n_s
        self.reset()

    def reset(self) -> None:
        """Armed, no warm-up done, no detection yet."""
        self.armed = True
        self.force_armed = True
        self.elapsed_s = 0.0
        self.since_last_s = math.inf
        self.dcm_error_m = 0.0
        self.dcm_rate_m_s = 0.0
        self.external_force_n = 0.0
        self.rate_streak = 0
        self.force_streak = 0
        self.since_contact_event_s = math.inf
        self.excursion_impulse_n_s = 0.0
        self._sizing = False  # the last detection's force excursion is still going on

    def update(
        self,
        error_m: float,
        rate_m_s: float,
        time_ns: int,
        dt_s: float,
        estimate: EstimateState,
        external_force_n: float = 0.0,
        contact_event: bool = False,
    ) -> bool:
        """One cycle of ``dt_s`` [s] with this cycle's criteria (``external_force_n``: the
        horizontal external force [N], ignored unless enabled; ``contact_event``: a foot touched
        down or lifted off this cycle); True on a detected push.

        On a detection: ``estimate.replan_requested = True``, ``push_count`` + 1,
        ``push_last_size_m`` = the push's DCM size [m] (module docstring),
        ``push_last_time_ns`` = ``time_ns``.
        """
        c = self.config
        self.elapsed_s += dt_s
        self.since_last_s += dt_s
        self.dcm_error_m = error_m
        self.dcm_rate_m_s = rate_m_s
        self.external_force_n = external_force_n
        error_ratio = error_m / c.dcm_error_threshold_m if c.dcm_criteria else 0.0
        rate_ratio = rate_m_s / c.dcm_rate_threshold_m_s if c.dcm_criteria else 0.0
        force_ratio = (
            external_force_n / c.external_force_threshold_n if c.external_force_enabled else 0.0
        )
        # Comparisons written so that a NaN criterion never detects and never re-arms.
        self.rate_streak = self.rate_streak + 1 if rate_ratio > 1.0 else 0
        self.since_contact_event_s = 0.0 if contact_event else self.since_contact_event_s + dt_s
        settled = self.since_contact_event_s >= c.external_force_contact_holdoff_s
        self.force_streak = self.force_streak + 1 if force_ratio > 1.0 and settled else 0
        self._follow_excursion(force_ratio, external_force_n, dt_s, estimate)
        if (
            not self.armed
            and error_ratio < c.rearm_fraction
            and rate_ratio < c.rearm_fraction
            and force_ratio < c.rearm_fraction
        ):
            self.armed = True
        if not self.force_armed and force_ratio < c.rearm_fraction:
            self.force_armed = True
        by_dcm = self.armed and (error_ratio > 1.0 or self.rate_streak >= c.rate_confirm_cycles)
        by_force = (self.armed or self.force_armed) and (
            self.force_streak >= c.external_force_confirm_cycles
        )
        if (
            not (by_dcm or by_force)
            or self.elapsed_s < c.warmup_s
            or self.since_last_s < c.refractory_s
        ):
            return False
        self.armed = self.force_armed = False
        self.since_last_s = 0.0
        estimate.replan_requested = True
        estimate.push_count += 1
        estimate.push_last_size_m = max(error_m, self._excursion_size_m())
        estimate.push_last_time_ns = time_ns
        self._sizing = self.excursion_impulse_n_s > 0.0
        return True

    def _excursion_size_m(self) -> float:
        return self.excursion_impulse_n_s * self.dcm_per_impulse_m_per_n_s

    def _follow_excursion(
        self, force_ratio: float, force_n: float, dt_s: float, estimate: EstimateState
    ) -> None:
        """The force excursion's impulse; the last push's size grows with it while it lasts."""
        if force_ratio >= self.config.rearm_fraction:
            self.excursion_impulse_n_s += force_n * dt_s
            if self._sizing:
                estimate.push_last_size_m = max(estimate.push_last_size_m, self._excursion_size_m())
        else:
            self.excursion_impulse_n_s = 0.0
            self._sizing = False
