"""Emulated CAN sensor nodes: the pelvis IMU and the two ankle force/torque sensors.

A node is ticked at every physics step (1 kHz) and, every ``decimation`` ticks, samples its
truth source, adds its seeded noise and bias, encodes its frames (:mod:`protocol.can`) and sends
them through a python-can bus: a ``virtual`` bus in-process, or the
:class:`~sim_bus.sensors.slcan_server.SlcanPtyServer` for a controller in another process.
Each frame ID has its own rolling counter. Buffers and ``can.Message`` objects are made once and
reused: the bus must not keep the message after ``send`` (virtual copies it, SLCAN formats it).
On a python-can ``virtual`` bus the copies are made without ``deepcopy``
(:mod:`sim_bus.sensors.sending`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass

import can
import numpy as np

from protocol.can import (
    COUNTER_MODULO,
    FT_FRAMES,
    FT_RATE_HZ,
    IMU_ANGULAR_VELOCITY,
    IMU_ORIENTATION,
    IMU_RATE_HZ,
    IMU_SPECIFIC_FORCE,
    FrameLayout,
    Sensor,
    value_count,
)
from sim_bus.sensors.encoding import fast_encoder_for
from sim_bus.sensors.errors import SensorSimError
from sim_bus.sensors.faults import FaultInjector
from sim_bus.sensors.noise import FtNoise, ImuNoise, OrientationNoise, VectorNoise
from sim_bus.sensors.sending import sender_for
from sim_bus.sensors.truth import ImuTruth, WrenchSource

PHYSICS_RATE_HZ = 1000.0
"""Rate of the physics tick that drives the nodes [Hz]."""

FrameTap = Callable[[int, bytes], None]
"""Called with (arbitration ID, payload) of every frame a node puts on the bus."""
Seed = int | np.random.SeedSequence


@dataclass(frozen=True)
class NodeTiming:
    """When a node sends: at ``rate_hz`` [Hz], on physics ticks ``phase_ticks + k * decimation``."""

    rate_hz: float
    phase_ticks: int = 0
    physics_rate_hz: float = PHYSICS_RATE_HZ

    def decimation(self) -> int:
        """Physics ticks per sample; the rate must divide the physics rate."""
        ratio = self.physics_rate_hz / self.rate_hz if self.rate_hz > 0 else 0.0
        ticks = round(ratio)
        if ticks < 1 or abs(ratio - ticks) > 1e-9:
            raise SensorSimError(
                f"sensor rate {self.rate_hz} Hz does not divide the {self.physics_rate_hz} Hz "
                "physics tick"
            )
        return ticks


class _Stream:
    """One frame ID of a node: its layout, encoder, reused message and rolling counter;
    ``last`` holds the SI values of the last sample (``values`` shows them on request)."""

    __slots__ = ("aid", "counter", "data", "encode", "last", "layout", "message", "values")

    def __init__(self, layout: FrameLayout) -> None:
        self.layout = layout
        self.aid = layout.arbitration_id
        self.encode = fast_encoder_for(layout)
        self.values = np.zeros(value_count(layout))
        self.last: tuple[float, ...] = tuple(self.values.tolist())
        self.message = can.Message(
            arbitration_id=layout.arbitration_id, is_extended_id=False, data=bytearray(8)
        )
        self.data = self.message.data
        self.counter = 0


class SensorNode(ABC):
    """What the IMU and F/T nodes share: timing, encoding, faults, sending, counting."""

    def __init__(
        self,
        name: str,
        layouts: tuple[FrameLayout, ...],
        bus: can.BusABC,
        timing: NodeTiming,
        faults: FaultInjector | None,
        tap: FrameTap | None,
    ) -> None:
        self.name = name
        self.faults = faults
        self._streams = tuple(_Stream(layout) for layout in layouts)
        self._bus = bus
        self._send = sender_for(bus)
        self._decimation = timing.decimation()
        self._phase = timing.phase_ticks
        self._tap = tap
        self.frames_sent = 0
        self.saturated_frames = 0

    def values(self, arbitration_id: int) -> np.ndarray:
        """The SI values (noise included) last encoded under ``arbitration_id``."""
        for stream in self._streams:
            if stream.layout.arbitration_id == arbitration_id:
                stream.values[:] = stream.last
                return stream.values
        raise SensorSimError(f"{self.name} sends no frame 0x{arbitration_id:03X}")

    @abstractmethod
    def _sample(self) -> None:
        """Put this sample's SI values, noise included, into every stream's ``last``."""

    def _normals(self, count: int, rng: np.random.Generator, out: np.ndarray) -> list[float]:
        """The ``count`` standard normals of one sample, drawn in one call (none: no draw)."""
        if not count:
            return []
        rng.standard_normal(out=out)
        return out.tolist()

    def tick(self, physics_tick: int) -> int:
        """Advance to ``physics_tick``; sample and send if it is a send tick. Frames sent."""
        if (physics_tick - self._phase) % self._decimation:
            return 0
        self._sample()
        sent = 0
        faults, send, tap = self.faults, self._send, self._tap
        for stream in self._streams:
            aid, data = stream.aid, stream.data
            if stream.encode(stream.layout, stream.last, stream.counter, data):
                self.saturated_frames += 1
            if faults is None or faults.apply(aid, data):
                try:
                    send(stream.message)
                except can.CanError as exc:
                    raise SensorSimError(
                        f"{self.name}: cannot send frame 0x{aid:03X}: {exc}"
                    ) from exc
                sent += 1
                if tap is not None:
                    tap(aid, bytes(data))
            if faults is None or not faults.counter_frozen(aid):
                stream.counter = (stream.counter + 1) % COUNTER_MODULO
        self.frames_sent += sent
        return sent


class ImuNode(SensorNode):
    """The pelvis IMU: angular velocity, specific force and orientation frames."""

    def __init__(
        self,
        truth: ImuTruth,
        bus: can.BusABC,
        *,
        timing: NodeTiming | None = None,
        noise: ImuNoise | None = None,
        seed: Seed = 0,
        faults: FaultInjector | None = None,
        tap: FrameTap | None = None,
    ) -> None:
        layouts = (IMU_ANGULAR_VELOCITY, IMU_SPECIFIC_FORCE, IMU_ORIENTATION)
        super().__init__("imu", layouts, bus, timing or NodeTiming(IMU_RATE_HZ), faults, tap)
        noise = noise if noise is not None else ImuNoise()
        rng = np.random.default_rng(seed)
        self._truth = truth
        self._gyro_noise = VectorNoise(
            noise.angular_velocity_std_rad_s, noise.angular_velocity_bias_std_rad_s, rng
        )
        self._accel_noise = VectorNoise(
            noise.specific_force_std_m_s2, noise.specific_force_bias_std_m_s2, rng
        )
        self._orientation_noise = OrientationNoise(
            noise.orientation_std_rad, noise.orientation_bias_std_rad, rng
        )
        self._rng = rng
        accel_at = self._gyro_noise.draws
        self._at = (accel_at, accel_at + self._accel_noise.draws)
        self._draws = np.zeros(self._at[1] + self._orientation_noise.draws)

    @property
    def angular_velocity_bias_rad_s(self) -> np.ndarray:
        """The gyro's constant bias drawn from the seed [rad/s], (3,)."""
        return self._gyro_noise.bias

    @property
    def specific_force_bias_m_s2(self) -> np.ndarray:
        """The accelerometer's constant bias drawn from the seed [m/s^2], (3,)."""
        return self._accel_noise.bias

    def _sample(self) -> None:
        truth = self._truth
        gx, gy, gz = truth.angular_velocity_in_imu_rad_s()
        ax, ay, az = truth.specific_force_in_imu_m_s2()
        w, x, y, z = truth.orientation_imu_in_world_wxyz()
        normals = self._normals(len(self._draws), self._rng, self._draws)
        accel_at, orientation_at = self._at
        gyro, accel, orientation = self._streams
        gyro.last = self._gyro_noise.add(float(gx), float(gy), float(gz), normals, 0)
        accel.last = self._accel_noise.add(float(ax), float(ay), float(az), normals, accel_at)
        orientation.last = self._orientation_noise.perturb(
            (float(w), float(x), float(y), float(z)), normals, orientation_at
        )


class FtNode(SensorNode):
    """One ankle six-axis force/torque sensor: a force frame and a torque frame."""

    def __init__(
        self,
        sensor: Sensor,
        source: WrenchSource,
        bus: can.BusABC,
        *,
        timing: NodeTiming | None = None,
        noise: FtNoise | None = None,
        seed: Seed = 0,
        faults: FaultInjector | None = None,
        tap: FrameTap | None = None,
    ) -> None:
        if sensor not in FT_FRAMES:
            raise SensorSimError(f"{sensor!r} is not a force/torque sensor")
        name = sensor.name.lower()
        timing = timing or NodeTiming(FT_RATE_HZ)
        super().__init__(name, FT_FRAMES[sensor], bus, timing, faults, tap)
        noise = noise if noise is not None else FtNoise()
        rng = np.random.default_rng(seed)
        self._source = source
        self._force_noise = VectorNoise(noise.force_std_n, noise.force_bias_std_n, rng)
        self._torque_noise = VectorNoise(noise.torque_std_nm, noise.torque_bias_std_nm, rng)
        self._rng = rng
        self._draws = np.zeros(self._force_noise.draws + self._torque_noise.draws)

    @property
    def force_bias_n(self) -> np.ndarray:
        """The constant force bias drawn from the seed [N], (3,)."""
        return self._force_noise.bias

    @property
    def torque_bias_nm(self) -> np.ndarray:
        """The constant torque bias drawn from the seed [N m], (3,)."""
        return self._torque_noise.bias

    def _sample(self) -> None:
        fx, fy, fz = self._source.force_in_sensor_n()
        tx, ty, tz = self._source.torque_in_sensor_nm()
        normals = self._normals(len(self._draws), self._rng, self._draws)
        force, torque = self._streams
        force.last = self._force_noise.add(float(fx), float(fy), float(fz), normals, 0)
        torque.last = self._torque_noise.add(
            float(tx), float(ty), float(tz), normals, self._force_noise.draws
        )
