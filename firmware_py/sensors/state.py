"""The sensor reader's preallocated state: the latest good values and the health of each frame.

Arrays are made once and only ever written in place. Per-frame arrays are indexed by the
frame's stream index (its position in :data:`protocol.can.LAYOUTS`: 0 gyro, 1 accelerometer,
2 orientation, 3/4 left force/torque, 5/6 right force/torque); per-sensor arrays by
:class:`protocol.can.Sensor` (0 IMU, 1 left F/T, 2 right F/T). Cycles are the controller's
cycle indices, passed in; nothing here knows the time.
"""

from __future__ import annotations

import numpy as np

from protocol.can import LAYOUTS, FrameLayout, Sensor
from protocol.can.layout import streams_of

NEVER = -(2**62)
"""``last_good_cycle`` of a frame never received: any cycle minus it is huge, hence stale."""
SENSOR_FIRST_STREAM = np.array([streams_of(sensor)[0] for sensor in Sensor], dtype=np.intp)
"""First stream index of each sensor (for ``numpy.ufunc.reduceat`` over per-frame arrays)."""


def _counts() -> np.ndarray:
    return np.zeros(len(LAYOUTS), dtype=np.int64)


class CanSensorState:
    """Latest good sensor values (SI, sensor frames) and per-frame / per-sensor health.

    Values, kept from the last good frame of each kind:
        angular_velocity_in_imu_rad_s (3,) [rad/s], specific_force_in_imu_m_s2 (3,) [m/s^2],
        orientation_imu_in_world_wxyz (4,) unit quaternion, force_in_sensor_n (2, 3) [N] and
        torque_in_sensor_nm (2, 3) [N m], row 0 the left ankle, row 1 the right.
    Per frame (int64 counts since start unless said):
        frames_received (every frame with the ID, good or bad), crc_errors, invalid_frames
        (good CRC but malformed), counter_jumps (events) and frames_lost (frames missing in
        them), counter_repeats (same counter twice: a frozen sensor; the frame is discarded),
        saturated_frames, saturated (bool: the last good frame was clipped), last_counter
        (-1 before the first), last_good_cycle (NEVER before the first), cycles_since_good,
        stale (bool: cycles_since_good > stale_after_cycles).
    Per sensor: sensor_last_good_cycle (its oldest frame's), sensor_cycles_since_good,
        sensor_stale (any of its frames stale).
    foreign_frames: frames that are no sensor's (other IDs, extended, remote, error frames).
    """

    def __init__(self) -> None:
        self.angular_velocity_in_imu_rad_s = np.zeros(3)
        self.specific_force_in_imu_m_s2 = np.zeros(3)
        self.orientation_imu_in_world_wxyz = np.array([1.0, 0.0, 0.0, 0.0])
        self.force_in_sensor_n = np.zeros((2, 3))
        self.torque_in_sensor_nm = np.zeros((2, 3))
        self.frames_received = _counts()
        self.crc_errors = _counts()
        self.invalid_frames = _counts()
        self.counter_jumps = _counts()
        self.frames_lost = _counts()
        self.counter_repeats = _counts()
        self.saturated_frames = _counts()
        self.saturated = np.zeros(len(LAYOUTS), dtype=bool)
        self.last_counter = np.full(len(LAYOUTS), -1, dtype=np.int64)
        self.last_good_cycle = np.full(len(LAYOUTS), NEVER, dtype=np.int64)
        self.cycles_since_good = np.full(len(LAYOUTS), -NEVER, dtype=np.int64)
        self.stale = np.ones(len(LAYOUTS), dtype=bool)
        self.sensor_last_good_cycle = np.full(len(Sensor), NEVER, dtype=np.int64)
        self.sensor_cycles_since_good = np.full(len(Sensor), -NEVER, dtype=np.int64)
        self.sensor_stale = np.ones(len(Sensor), dtype=bool)
        self.foreign_frames = np.zeros(1, dtype=np.int64)
        self._frame_views = tuple(
            memoryview(a) for a in (self.last_good_cycle, self.cycles_since_good, self.stale)
        )
        self._sensor_views = tuple(
            memoryview(a)
            for a in (self.sensor_last_good_cycle, self.sensor_cycles_since_good, self.sensor_stale)
        )
        self._sensor_streams = tuple(streams_of(sensor) for sensor in Sensor)

    def target(self, layout: FrameLayout) -> np.ndarray:
        """The value array (a view) a frame of ``layout`` is decoded into."""
        stream = layout.stream
        if stream == 0:
            return self.angular_velocity_in_imu_rad_s
        if stream == 1:
            return self.specific_force_in_imu_m_s2
        if stream == 2:
            return self.orientation_imu_in_world_wxyz
        side = 0 if layout.sensor is Sensor.FT_LEFT else 1
        first = streams_of(layout.sensor)[0]
        return self.force_in_sensor_n[side] if stream == first else self.torque_in_sensor_nm[side]

    def update_staleness(self, cycle: int, stale_after_cycles: int) -> None:
        """Ages and stale flags at ``cycle``, per frame and per sensor, in place.

        Python ints on memoryviews of the arrays (ten entries: cheaper than five numpy calls;
        the ages fit int64, so the values are numpy's).
        """
        last_good, since, stale = self._frame_views
        for stream in range(len(since)):
            age = cycle - last_good[stream]
            since[stream] = age
            stale[stream] = age > stale_after_cycles
        sensor_last, sensor_since, sensor_stale = self._sensor_views
        for sensor, (first, stop) in enumerate(self._sensor_streams):
            oldest = last_good[first]
            for stream in range(first + 1, stop):
                oldest = min(oldest, last_good[stream])
            age = cycle - oldest
            sensor_last[sensor] = oldest
            sensor_since[sensor] = age
            sensor_stale[sensor] = age > stale_after_cycles

    @staticmethod
    def by_sensor(per_frame: np.ndarray) -> np.ndarray:
        """Sum of a per-frame count over each sensor's frames (allocates: for tools and tests)."""
        return np.add.reduceat(per_frame, SENSOR_FIRST_STREAM)
