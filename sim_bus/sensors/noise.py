"""Seeded sensor errors: white Gaussian noise per sample plus a constant bias per sensor.

The bias is drawn once from the node's generator when the node is built (a turn-on bias), the
noise at every sample, always in the same order, so a seed fixes every value the node sends.
A standard deviation of zero draws nothing. Default magnitudes are those of a MEMS IMU (BMI088
class) at a 500 Hz sample rate and a strain-gauge six-axis F/T sensor (ATI Mini45 class).

``apply`` works in place on arrays. The nodes use ``add`` / ``perturb``: the same operations on
plain floats, with the sample's normals drawn by the node in one call from the same generator
(a generator fills an array with exactly the numbers successive draws give).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_bus.sensors.errors import SensorSimError


@dataclass(frozen=True)
class ImuNoise:
    """IMU error model: white noise std and turn-on bias std of each channel (per axis)."""

    angular_velocity_std_rad_s: float = 0.004
    angular_velocity_bias_std_rad_s: float = 0.005
    specific_force_std_m_s2: float = 0.03
    specific_force_bias_std_m_s2: float = 0.05
    orientation_std_rad: float = 0.002
    orientation_bias_std_rad: float = 0.005

    @classmethod
    def off(cls) -> ImuNoise:
        """No noise and no bias: the frames carry the truth, quantised."""
        return cls(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class FtNoise:
    """Force/torque error model: white noise std and bias std per axis."""

    force_std_n: float = 0.2
    force_bias_std_n: float = 2.0
    torque_std_nm: float = 0.01
    torque_bias_std_nm: float = 0.1

    @classmethod
    def off(cls) -> FtNoise:
        """No noise and no bias."""
        return cls(0.0, 0.0, 0.0, 0.0)


class VectorNoise:
    """Adds ``bias + std * N(0, 1)`` to a 3-vector in place."""

    def __init__(self, std: float, bias_std: float, rng: np.random.Generator) -> None:
        if std < 0.0 or bias_std < 0.0:
            raise SensorSimError(f"noise std {std} and bias std {bias_std} must be >= 0")
        self.std = std
        self.bias = rng.normal(0.0, bias_std, 3) if bias_std > 0.0 else np.zeros(3)
        self._rng = rng
        self._draw = np.zeros(3)
        #: Normals one sample draws (3, or none with ``std`` 0).
        self.draws = 3 if std > 0.0 else 0

    def apply(self, values: np.ndarray) -> None:
        """``values += bias + noise`` (same unit as ``std``)."""
        values += self.bias
        if self.std > 0.0:
            self._rng.standard_normal(out=self._draw)
            self._draw *= self.std
            values += self._draw

    def add(
        self, x: float, y: float, z: float, normals: list[float], at: int
    ) -> tuple[float, float, float]:
        """:meth:`apply` on ``(x, y, z)``, the noise being ``normals[at:at + 3]``."""
        b0, b1, b2 = self.bias.tolist()
        x, y, z = x + b0, y + b1, z + b2
        if self.draws:
            std = self.std
            x, y, z = x + normals[at] * std, y + normals[at + 1] * std, z + normals[at + 2] * std
        return x, y, z


def quaternion_multiply(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """Hamilton product ``out = a * b`` of quaternions ``(w, x, y, z)``."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    out[0] = aw * bw - ax * bx - ay * by - az * bz
    out[1] = aw * bx + ax * bw + ay * bz - az * by
    out[2] = aw * by - ax * bz + ay * bw + az * bx
    out[3] = aw * bz + ax * by - ay * bx + az * bw


def rotation_vector_to_quaternion(rotation_rad: np.ndarray, out: np.ndarray) -> None:
    """The unit quaternion of a rotation by ``|r|`` [rad] about ``r / |r|``."""
    angle = math.sqrt(float(rotation_rad @ rotation_rad))
    out[0] = math.cos(0.5 * angle)
    scale = math.sin(0.5 * angle) / angle if angle > 1e-12 else 0.5
    out[1:] = rotation_rad * scale


class OrientationNoise:
    """Perturbs an orientation by a small rotation in the IMU frame: ``q * exp((b + n) / 2)``.

    ``b`` is a constant misalignment (bias, per axis std ``bias_std`` [rad]), ``n`` white
    noise (per axis std ``std`` [rad]); the result is normalised.
    """

    def __init__(self, std: float, bias_std: float, rng: np.random.Generator) -> None:
        self._error = VectorNoise(std, bias_std, rng)
        self._rotation = np.zeros(3)
        self._delta = np.zeros(4)
        self._true = np.zeros(4)
        self.active = std > 0.0 or bias_std > 0.0

    @property
    def draws(self) -> int:
        """Normals one sample draws."""
        return self._error.draws if self.active else 0

    def perturb(
        self, q: tuple[float, float, float, float], normals: list[float], at: int
    ) -> tuple[float, float, float, float]:
        """:meth:`apply` on ``q = (w, x, y, z)``, the noise being ``normals[at:at + 3]``."""
        if not self.active:
            return q
        rx, ry, rz = self._error.add(0.0, 0.0, 0.0, normals, at)
        rotation = self._rotation
        rotation[0], rotation[1], rotation[2] = rx, ry, rz
        angle = math.sqrt(float(rotation @ rotation))
        bw = math.cos(0.5 * angle)
        scale = math.sin(0.5 * angle) / angle if angle > 1e-12 else 0.5
        bx, by, bz = rx * scale, ry * scale, rz * scale
        aw, ax, ay, az = q
        product = self._true  # the perturbed quaternion, before normalising
        product[0] = aw * bw - ax * bx - ay * by - az * bz
        product[1] = aw * bx + ax * bw + ay * bz - az * by
        product[2] = aw * by - ax * bz + ay * bw + az * bx
        product[3] = aw * bz + ax * by - ay * bx + az * bw
        norm = math.sqrt(float(product @ product))
        w, x, y, z = product.tolist()
        return w / norm, x / norm, y / norm, z / norm

    def apply(self, wxyz: np.ndarray) -> None:
        """Perturb ``wxyz`` in place."""
        if not self.active:
            return
        self._rotation.fill(0.0)
        self._error.apply(self._rotation)
        rotation_vector_to_quaternion(self._rotation, self._delta)
        np.copyto(self._true, wxyz)
        quaternion_multiply(self._true, self._delta, wxyz)
        wxyz /= math.sqrt(float(wxyz @ wxyz))
