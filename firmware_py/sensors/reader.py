"""The firmware's CAN sensor reader: drains the bus each cycle into preallocated state.

Once per control cycle :meth:`CanSensorReader.update` takes every frame that has arrived
(``bus.recv(0)``, never waiting, at most ``max_frames_per_cycle``; on the in-process virtual
bus the same messages through :func:`~firmware_py.sensors.receiving.poller_for`'s shortcut),
checks it (CRC, layout, counter) and decodes the good ones into
:class:`~firmware_py.sensors.state.CanSensorState`.
A frame that repeats its predecessor's counter is a frozen sensor's: counted and discarded,
so a stuck sensor goes stale. :meth:`CanSensorReader.drain` is the runtime's ``SensorReader``
stage: the same, then a copy into the ``RobotState.sensors`` it is given.

Allocation: python-can allocates one ``can.Message`` (and its ``bytearray``) per received
frame, freed when the next frame replaces it; the reader itself keeps nothing per frame or per
cycle (values written into the state's arrays in place, ``np.copyto``). Time is the cycle
index passed in.
"""

from __future__ import annotations

from typing import Protocol

import can
import numpy as np

from firmware_py.sensors.config import CanBusConfig, ReaderConfig, open_bus
from firmware_py.sensors.receiving import poller_for
from firmware_py.sensors.state import NEVER, CanSensorState
from protocol.can import (
    COUNTER_MASK,
    COUNTER_MODULO,
    FT_LEFT_FORCE,
    FT_LEFT_TORQUE,
    FT_RIGHT_FORCE,
    FT_RIGHT_TORQUE,
    LAYOUT_BY_ID,
    LAYOUTS,
    SATURATED_BIT,
    CanCrcError,
    CanFrameError,
    Sensor,
    checker_for,
    values_writer_for,
)


class ImuTarget(Protocol):
    """The runtime's IMU state (``firmware_py.runtime.state.ImuState``)."""

    gyro_rad_s: np.ndarray
    accel_m_s2: np.ndarray
    quaternion_wxyz: np.ndarray
    last_update_cycle: int


class ForceTorqueTarget(Protocol):
    """The runtime's state of one ankle F/T sensor."""

    force_n: np.ndarray
    torque_nm: np.ndarray
    last_update_cycle: int


class SensorsTarget(Protocol):
    imu: ImuTarget
    ft_left: ForceTorqueTarget
    ft_right: ForceTorqueTarget


class RobotTarget(Protocol):
    """What :meth:`CanSensorReader.drain` writes: ``robot.sensors`` of a ``RobotState``."""

    sensors: SensorsTarget


class CanSensorReader:
    """Reads the IMU and both F/T sensors from ``bus``; ``state`` holds what it read."""

    def __init__(
        self, bus: can.BusABC, config: ReaderConfig | None = None, *, owns_bus: bool = False
    ) -> None:
        self.bus = bus
        self.config = config if config is not None else ReaderConfig()
        self.state = CanSensorState()
        self._owns_bus = owns_bus
        self._budget = range(self.config.max_frames_per_cycle)
        self._stale_after = self.config.stale_after_cycles
        # recv(0.0), or its equivalent without python-can's and queue.Queue's layers around it
        # on the in-process virtual bus (see firmware_py.sensors.receiving).
        self._poll = poller_for(bus)
        # Per stream, in protocol.can.LAYOUTS order: layout, checker, values writer, destination.
        self._targets = tuple(self.state.target(layout) for layout in LAYOUTS)
        # One lookup per frame: its ID -> (stream, layout, checker, values writer, destination).
        self._stream_of_id = {
            aid: (
                layout.stream,
                layout,
                checker_for(layout),
                values_writer_for(layout),
                self._targets[layout.stream],
            )
            for aid, layout in LAYOUT_BY_ID.items()
        }

    @classmethod
    def open(cls, bus_config: CanBusConfig, config: ReaderConfig | None = None) -> CanSensorReader:
        """A reader on a bus it opens from ``bus_config`` and shuts down in :meth:`close`."""
        return cls(open_bus(bus_config), config, owns_bus=True)

    def update(self, cycle: int) -> int:
        """Drain the frames that arrived into ``state``; update ages at ``cycle``. Frames read."""
        count = 0
        poll, accept = self._poll, self._accept
        for _ in self._budget:
            message = poll()
            if message is None:
                break
            accept(message, cycle)
            count += 1
        self.state.update_staleness(cycle, self._stale_after)
        return count

    def _accept(self, message: can.Message, cycle: int) -> None:
        state = self.state
        entry = self._stream_of_id.get(message.arbitration_id)
        if (
            entry is None
            or message.is_extended_id
            or message.is_remote_frame
            or message.is_error_frame
        ):
            state.foreign_frames[0] += 1
            return
        stream, layout, check, write_values, target = entry
        state.frames_received[stream] += 1
        try:
            raw = check(layout, message.data)
        except CanCrcError:
            state.crc_errors[stream] += 1
            return
        except CanFrameError:
            state.invalid_frames[stream] += 1
            return
        status = raw[3]
        counter = status & COUNTER_MASK
        last = state.last_counter.item(stream)
        if last >= 0:
            if counter == last:
                state.counter_repeats[stream] += 1
                return
            lost = (counter - last - 1) % COUNTER_MODULO
            if lost:
                state.counter_jumps[stream] += 1
                state.frames_lost[stream] += lost
        state.last_counter[stream] = counter
        # Checked and not a repeat: its values go straight to the state (no scratch copy).
        write_values(layout, raw, target)
        state.last_good_cycle[stream] = cycle
        saturated = bool(status & SATURATED_BIT)
        state.saturated[stream] = saturated
        if saturated:
            state.saturated_frames[stream] += 1

    def drain(self, robot: RobotTarget, cycle: int) -> None:
        """The runtime's sensor stage: :meth:`update`, then copy into ``robot.sensors``.

        Each sensor's ``last_update_cycle`` becomes the cycle of its oldest good frame (all of
        its values are at least that fresh), -1 while one of its frames never came.
        """
        self.update(cycle)
        state = self.state
        sensors = robot.sensors
        imu = sensors.imu
        np.copyto(imu.gyro_rad_s, state.angular_velocity_in_imu_rad_s)
        np.copyto(imu.accel_m_s2, state.specific_force_in_imu_m_s2)
        np.copyto(imu.quaternion_wxyz, state.orientation_imu_in_world_wxyz)
        imu.last_update_cycle = self._last_update(Sensor.IMU)
        left, right = sensors.ft_left, sensors.ft_right
        np.copyto(left.force_n, self._targets[FT_LEFT_FORCE.stream])
        np.copyto(left.torque_nm, self._targets[FT_LEFT_TORQUE.stream])
        left.last_update_cycle = self._last_update(Sensor.FT_LEFT)
        np.copyto(right.force_n, self._targets[FT_RIGHT_FORCE.stream])
        np.copyto(right.torque_nm, self._targets[FT_RIGHT_TORQUE.stream])
        right.last_update_cycle = self._last_update(Sensor.FT_RIGHT)

    def _last_update(self, sensor: int) -> int:
        last = int(self.state.sensor_last_good_cycle[sensor])
        return -1 if last == NEVER else last

    def close(self) -> None:
        """Shut the bus down if this reader opened it."""
        if self._owns_bus:
            self.bus.shutdown()

    def __enter__(self) -> CanSensorReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
