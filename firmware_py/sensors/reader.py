"""The firmware's CAN sensor reader: drains the bus each cycle into preallocated state.

Once per control cycle :meth:`CanSensorReader.update` takes every frame that has arrived
(``bus.recv(0)``, never waiting, at most ``max_frames_per_cycle``; on the in-process virtual
bus the same messages in one go through :func:`~firmware_py.sensors.receiving.taker_for`'s
shortcut), checks it (CRC, layout, counter) and decodes the good ones into
:class:`~firmware_py.sensors.state.CanSensorState` (3-vector frames through the fused check of
:mod:`protocol.can.fast_check`: the same results as the generic one).
A frame that repeats its predecessor's counter is a frozen sensor's: counted and discarded,
so a stuck sensor goes stale. :meth:`CanSensorReader.drain` is the runtime's ``SensorReader``
stage: the same, then a copy into the ``RobotState.sensors`` it is given.

Allocation: python-can allocates one ``can.Message`` (and its ``bytearray``) per received
frame, freed by the end of the drain (the reader's list of the cycle's messages is made once
and emptied as it goes); the reader itself keeps nothing per frame or per cycle (values written
into the state's arrays in place, through memoryviews of them). Time is the cycle index passed
in.
"""

from __future__ import annotations

from typing import Protocol

import can
import numpy as np

from firmware_py.sensors.config import CanBusConfig, ReaderConfig, open_bus
from firmware_py.sensors.receiving import taker_for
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
    FrameKind,
    FrameLayout,
    Sensor,
    values_writer_for,
)
from protocol.can.fast_check import (
    Checker,
    ValuesWriter,
    fast_quaternion_check,
    fast_vector_reader,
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


def _check_and_write(layout: FrameLayout) -> tuple[Checker, ValuesWriter]:
    """The frame check and values writer of ``layout``: fused for 3-vector frames, the fast
    check and the generic writer for orientation frames (:mod:`protocol.can.fast_check`, the
    same results)."""
    if layout.kind is FrameKind.QUATERNION:
        return fast_quaternion_check(layout), values_writer_for(layout)
    return fast_vector_reader(layout)


class CanSensorReader:
    """Reads the IMU and both F/T sensors from ``bus``; ``state`` holds what it read."""

    def __init__(
        self, bus: can.BusABC, config: ReaderConfig | None = None, *, owns_bus: bool = False
    ) -> None:
        self.bus = bus
        self.config = config if config is not None else ReaderConfig()
        self.state = CanSensorState()
        self._owns_bus = owns_bus
        self._stale_after = self.config.stale_after_cycles
        # recv(0.0) until None, or its equivalent without python-can's and queue.Queue's layers
        # around it on the in-process virtual bus, into a list made once
        # (see firmware_py.sensors.receiving).
        self._take = taker_for(bus)
        self._batch: list[can.Message | None] = [None] * self.config.max_frames_per_cycle
        # Per stream, in protocol.can.LAYOUTS order: layout, checker, values writer, destination.
        self._targets = tuple(self.state.target(layout) for layout in LAYOUTS)
        # One lookup per frame: its ID -> (stream, layout, checker); per stream, in order:
        # (layout, values writer, destination as a memoryview: element writes of Python
        # floats, the same values) and the newest good frame of this drain.
        checks_and_writers = {layout.stream: _check_and_write(layout) for layout in LAYOUTS}
        self._stream_of_id = {
            aid: (layout.stream, layout, checks_and_writers[layout.stream][0])
            for aid, layout in LAYOUT_BY_ID.items()
        }
        self._writers = tuple(
            (layout, checks_and_writers[layout.stream][1], memoryview(target))
            for layout, target in zip(LAYOUTS, self._targets, strict=True)
        )
        self._latest: list[tuple[int, int, int, int] | None] = [None] * len(LAYOUTS)
        # The state's per-frame counts as memoryviews: the same memory, cheaper element access.
        st = self.state
        self._counts = tuple(
            memoryview(a)
            for a in (
                st.frames_received,
                st.crc_errors,
                st.invalid_frames,
                st.counter_repeats,
                st.counter_jumps,
                st.frames_lost,
                st.saturated_frames,
            )
        )
        self._latest_views = tuple(
            memoryview(a)
            for a in (st.last_counter, st.last_good_cycle, st.saturated, st.foreign_frames)
        )
        self._sensor_last_good = memoryview(st.sensor_last_good_cycle)
        # The runtime's sensor arrays paired with the state's by the first drain (see _bind).
        self._bound: SensorsTarget | None = None
        self._views = False
        self._copies: tuple[tuple[object, object], ...] = ()

    @classmethod
    def open(cls, bus_config: CanBusConfig, config: ReaderConfig | None = None) -> CanSensorReader:
        """A reader on a bus it opens from ``bus_config`` and shuts down in :meth:`close`."""
        return cls(open_bus(bus_config), config, owns_bus=True)

    def update(self, cycle: int) -> int:
        """Drain the frames that arrived into ``state``; update ages at ``cycle``. Frames read.

        Per frame, in arrival order: a frame with no sensor's ID (or extended, remote, an
        error frame) counts as foreign; else it is received, checked (CRC error or invalid:
        counted, dropped), judged by its counter (a repeat: counted, dropped; a jump: counted
        with the frames lost) and its values written (last good cycle, saturation).
        """
        batch = self._batch
        count = self._take(batch, len(batch))
        streams, latest = self._stream_of_id, self._latest
        received, crc_errors, invalid, repeats, jumps, lost, saturations = self._counts
        last_counter, last_good, saturated, foreign = self._latest_views
        for k in range(count):
            message = batch[k]
            batch[k] = None  # the message is not kept past this drain
            entry = streams.get(message.arbitration_id)  # type: ignore[union-attr]
            if (
                entry is None
                or message.is_extended_id  # type: ignore[union-attr]
                or message.is_remote_frame  # type: ignore[union-attr]
                or message.is_error_frame  # type: ignore[union-attr]
            ):
                foreign[0] += 1
                continue
            stream, layout, check = entry
            received[stream] += 1
            try:
                raw = check(layout, message.data)  # type: ignore[union-attr]
            except CanCrcError:
                crc_errors[stream] += 1
                continue
            except CanFrameError:
                invalid[stream] += 1
                continue
            status = raw[3]
            counter = status & COUNTER_MASK
            last = last_counter[stream]
            if last >= 0:
                if counter == last:
                    repeats[stream] += 1
                    continue
                missed = (counter - last - 1) % COUNTER_MODULO
                if missed:
                    jumps[stream] += 1
                    lost[stream] += missed
            last_counter[stream] = counter
            # Checked and not a repeat: the stream's newest good frame (its values, last good
            # cycle and saturation flag are the last such frame's: written once, below).
            latest[stream] = raw
            if status & SATURATED_BIT:
                saturations[stream] += 1
        for stream, (layout, write_values, target) in enumerate(self._writers):
            raw = latest[stream]
            if raw is not None:
                latest[stream] = None
                write_values(layout, raw, target)
                last_good[stream] = cycle
                saturated[stream] = bool(raw[3] & SATURATED_BIT)
        self.state.update_staleness(cycle, self._stale_after)
        return count

    def drain(self, robot: RobotTarget, cycle: int) -> None:
        """The runtime's sensor stage: :meth:`update`, then copy into ``robot.sensors``.

        Each sensor's ``last_update_cycle`` becomes the cycle of its oldest good frame (all of
        its values are at least that fresh), -1 while one of its frames never came.
        """
        self.update(cycle)
        sensors = robot.sensors
        if sensors is not self._bound:
            self._bind(sensors)
        if self._views:  # a byte copy per array: np.copyto's values, without its call cost
            for destination, source in self._copies:
                destination[:] = source
        else:
            for destination, source in self._copies:
                np.copyto(destination, source)
        last = self._sensor_last_good  # each sensor's oldest good frame, -1 while one never came
        imu, left, right = last[Sensor.IMU], last[Sensor.FT_LEFT], last[Sensor.FT_RIGHT]
        sensors.imu.last_update_cycle = -1 if imu == NEVER else imu
        sensors.ft_left.last_update_cycle = -1 if left == NEVER else left
        sensors.ft_right.last_update_cycle = -1 if right == NEVER else right

    def _bind(self, sensors: SensorsTarget) -> None:
        """Pair the runtime's sensor arrays with the state's (they are never rebound)."""
        state, targets = self.state, self._targets
        imu, left, right = sensors.imu, sensors.ft_left, sensors.ft_right
        pairs = (
            (imu.gyro_rad_s, state.angular_velocity_in_imu_rad_s),
            (imu.accel_m_s2, state.specific_force_in_imu_m_s2),
            (imu.quaternion_wxyz, state.orientation_imu_in_world_wxyz),
            (left.force_n, targets[FT_LEFT_FORCE.stream]),
            (left.torque_nm, targets[FT_LEFT_TORQUE.stream]),
            (right.force_n, targets[FT_RIGHT_FORCE.stream]),
            (right.torque_nm, targets[FT_RIGHT_TORQUE.stream]),
        )
        self._views = all(
            isinstance(d, np.ndarray)
            and (d.dtype, d.shape) == (s.dtype, s.shape)
            and d.flags.c_contiguous
            and s.flags.c_contiguous
            for d, s in pairs
        )
        self._copies = (
            tuple((memoryview(d), memoryview(s)) for d, s in pairs) if self._views else pairs
        )
        self._bound = sensors

    def close(self) -> None:
        """Shut the bus down if this reader opened it."""
        if self._owns_bus:
            self.bus.shutdown()

    def __enter__(self) -> CanSensorReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
