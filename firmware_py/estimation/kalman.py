"""The CoM's Kalman filter: position, velocity, acceleration per axis, and its float forms.

:class:`ComKalmanFilter` is the filter (:class:`~firmware_py.estimation.com_filter.ComStateFilter`
feeds it the cycle's measurements); :func:`correct_rows` its correction on Python-float rows.

Constant-acceleration model driven by white jerk of power spectral density ``q`` [m^2/s^5]:

    x = [p, v, a],  F = [[1, dt, dt^2/2], [0, 1, dt], [0, 0, 1]],
    Q = q [[dt^5/20, dt^4/8, dt^3/6], [dt^4/8, dt^3/3, dt^2/2], [dt^3/6, dt^2/2, dt]].

The axes share this model and every measurement they receive has the same noise, so they
share one covariance: the state is a 3 x n array (one column per axis: x and y for the
horizontal filter) and one 3 x 3 covariance serves all columns. Each measurement observes one
state component directly (the kinematic CoM observes p; the IMU or the LIP acceleration
observes a), so an update is a scalar Kalman update per column with the same gain.

Everything works in preallocated arrays (``out=``); nothing survives a call.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

POSITION = 0
VELOCITY = 1
ACCELERATION = 2


def constant_acceleration_model(
    dt_s: float, jerk_psd_m2_s5: float, transition_out: np.ndarray, noise_out: np.ndarray
) -> None:
    """Discrete transition F and process noise Q of the white-jerk model over ``dt_s`` [s]."""
    dt = dt_s
    transition_out[:] = 0.0
    transition_out[0, 0] = transition_out[1, 1] = transition_out[2, 2] = 1.0
    transition_out[0, 1] = transition_out[1, 2] = dt
    transition_out[0, 2] = 0.5 * dt * dt
    q = jerk_psd_m2_s5
    dt2 = dt * dt
    dt3 = dt2 * dt
    noise_out[0, 0] = q * dt3 * dt2 / 20.0
    noise_out[0, 1] = noise_out[1, 0] = q * dt2 * dt2 / 8.0
    noise_out[0, 2] = noise_out[2, 0] = q * dt3 / 6.0
    noise_out[1, 1] = q * dt3 / 3.0
    noise_out[1, 2] = noise_out[2, 1] = q * dt2 / 2.0
    noise_out[2, 2] = q * dt


class ComKalmanFilter:
    """Constant-acceleration Kalman filter for ``columns`` axes sharing one covariance.

    ``state[POSITION]``, ``state[VELOCITY]``, ``state[ACCELERATION]`` are rows of ``columns``
    entries [m, m/s, m/s^2]; ``covariance`` is 3 x 3 (per axis).
    """

    def __init__(
        self,
        columns: int,
        jerk_psd_m2_s5: float,
        initial_std: tuple[float, float, float],
    ) -> None:
        self.columns = columns
        self.jerk_psd_m2_s5 = jerk_psd_m2_s5
        self.initial_variance = np.square(np.asarray(initial_std, dtype=float))
        self.state = np.zeros((3, columns))
        self.covariance = np.zeros((3, 3))
        self._transition = np.zeros((3, 3))
        self._noise = np.zeros((3, 3))
        self._model_dt_s = -1.0
        self._state_scratch = np.zeros((3, columns))
        self._covariance_scratch = np.zeros((3, 3))
        self._product = np.zeros((3, 3))
        # Flat views of state and covariance, and memoryviews of them: one-index element writes
        # of Python floats into a memoryview are the cheapest (the same values).
        self._state_flat = self.state.reshape(-1)
        self._covariance_flat = self.covariance.reshape(-1)
        self._state_bytes = memoryview(self._state_flat)
        self._covariance_bytes = memoryview(self._covariance_flat)
        self._scratch_bytes = memoryview(self._state_scratch.reshape(-1))

    def reset(self, position: np.ndarray) -> None:
        """Start at ``position`` (one entry per column) at rest, initial covariance."""
        self.state[:] = 0.0
        self.state[POSITION] = position
        self.covariance[:] = 0.0
        np.fill_diagonal(self.covariance, self.initial_variance)

    def _model(self, dt_s: float) -> np.ndarray:
        """The transition F for ``dt_s`` [s] (the model recomputed when the period changes)."""
        if dt_s != self._model_dt_s:
            constant_acceleration_model(dt_s, self.jerk_psd_m2_s5, self._transition, self._noise)
            self._model_dt_s = dt_s
        return self._transition

    def predict(self, dt_s: float, covariance: bool = True) -> None:
        """Propagate state and (unless ``covariance`` is False: a filter whose covariance is
        another's) covariance by ``dt_s`` [s]."""
        f = self._model(dt_s)
        # ndarray.dot makes the BLAS calls np.matmul makes for these row-major operands (the
        # same numbers), without matmul's gufunc overhead (two thirds of its cost here).
        f.dot(self.state, out=self._state_scratch)
        self._state_bytes[:] = self._scratch_bytes  # np.copyto's bytes, without its call
        if covariance:
            f.dot(self.covariance, out=self._product)
            self._product.dot(f.T, out=self._covariance_scratch)
            np.add(self._covariance_scratch, self._noise, out=self.covariance)

    def predicted_rows(self, dt_s: float) -> list[list[float]]:
        """The state :meth:`predict` would leave after ``dt_s`` [s], as Python-float rows
        ``[p, v, a]`` (one entry per column); the state itself is not changed (corrected
        with :func:`correct_rows` and written back with :meth:`set_rows`: one conversion
        each way per cycle instead of one per measurement)."""
        self._model(dt_s).dot(self.state, out=self._state_scratch)  # predict's BLAS call
        return self._state_scratch.tolist()

    def set_rows(self, rows: list[list[float]]) -> None:
        """The state from Python-float rows ``[p, v, a]`` (as :meth:`predicted_rows`)."""
        flat, columns = self._state_bytes, self.columns
        p, v, a = rows
        for j in range(columns):
            flat[j] = p[j]
            flat[columns + j] = v[j]
            flat[2 * columns + j] = a[j]

    def update(self, component: int, measurement: Sequence[float], variance: float,
               gate_sigma: float | None = None) -> tuple[tuple[float, float, float], float]:
        """Fuse a direct measurement of row ``component`` (one value per column) with noise
        ``variance`` (in that row's unit squared); with ``gate_sigma`` the innovation is
        clipped to that many of its standard deviations (robust to outliers).

        Returns the gain and the innovation's bound (inf without a gate): what
        :meth:`correct` needs to apply the same update to a filter with the same covariance.
        """
        # Python floats on the 3 x 3 and 3 x n numbers: the same IEEE operations, in the same
        # order, as the numpy expressions they replace (``K = P_c / s``, ``x += K e``,
        # ``P -= K P_c``), without a numpy call per operation.
        rows = self.covariance.tolist()
        measured = rows[component]  # P_c, read before P changes (P stays symmetric)
        innovation_variance = measured[component] + variance
        gain = (rows[0][component] / innovation_variance,
                rows[1][component] / innovation_variance,
                rows[2][component] / innovation_variance)  # fmt: skip
        bound = math.inf if gate_sigma is None else gate_sigma * innovation_variance**0.5
        self.correct(component, measurement, gain, bound)
        p = self._covariance_bytes
        for k in (0, 1, 2):
            row, g = rows[k], gain[k]
            p[3 * k] = row[0] - g * measured[0]
            p[3 * k + 1] = row[1] - g * measured[1]
            p[3 * k + 2] = row[2] - g * measured[2]
        return gain, bound

    def correct(self, component: int, measurement: Sequence[float],
                gain: tuple[float, float, float], bound: float) -> None:
        """The state's part of :meth:`update` with a given ``gain`` and innovation ``bound``
        (inf: none); the covariance is left as it is."""
        rows = self.state.tolist()
        correct_rows(rows, component, measurement, gain, bound)
        self.set_rows(rows)


def correct_rows(rows: list[list[float]], component: int, measurement: Sequence[float],
                 gain: tuple[float, float, float], bound: float) -> None:
    """``x += K e`` on Python-float state rows ``[p, v, a]`` (one entry per column [m, m/s,
    m/s^2]), in place: ``e`` the measurement of row ``component`` less its value, clipped to
    ``[-bound, bound]`` unless ``bound`` is inf. numpy's ``x + K e`` element by element: the
    same IEEE operations in the same order."""
    p, v, a = rows
    current = rows[component]
    gp, gv, ga = gain
    gated = bound != math.inf
    for j in range(len(p)):
        innovation = float(measurement[j]) - current[j]  # read before row j is written
        if gated:
            innovation = clip_like_numpy(innovation, -bound, bound)
        p[j] = p[j] + gp * innovation
        v[j] = v[j] + gv * innovation
        a[j] = a[j] + ga * innovation


def clip_like_numpy(value: float, low: float, high: float) -> float:
    """``np.clip(value, low, high)`` of Python floats: numpy's ``min(max(value, low), high)``
    with its comparisons and its NaN propagation (a NaN operand on the left is kept)."""
    value = value if value != value or value > low else low
    return value if value != value or value < high else high


def clip3(e0: float, e1: float, e2: float, bound: float) -> tuple[float, float, float]:
    """:func:`clip_like_numpy` of three innovations to ``[-bound, bound]`` in one call (the
    steady path's gate on x, y and z), the same comparisons."""
    low = -bound
    e0 = e0 if e0 != e0 or e0 > low else low
    e1 = e1 if e1 != e1 or e1 > low else low
    e2 = e2 if e2 != e2 or e2 > low else low
    return (e0 if e0 != e0 or e0 < bound else bound, e1 if e1 != e1 or e1 < bound else bound,
            e2 if e2 != e2 or e2 < bound else bound)  # fmt: skip
