"""The reader state's ages and stale flags against numpy's reductions."""

from __future__ import annotations

import numpy as np

from firmware_py.sensors import NEVER
from firmware_py.sensors.state import SENSOR_FIRST_STREAM, CanSensorState


def test_staleness_is_numpys() -> None:
    """Python ints on memoryviews give what the five numpy calls they replace gave."""
    rng = np.random.default_rng(3)
    state = CanSensorState()
    for _ in range(500):
        cycle = int(rng.integers(0, 10**9))
        last = rng.integers(cycle - 10, cycle + 1, state.last_good_cycle.shape[0])
        last[rng.random(last.shape[0]) < 0.2] = NEVER
        state.last_good_cycle[:] = last
        limit = int(rng.integers(0, 6))
        state.update_staleness(cycle, limit)
        since = cycle - last
        sensor_last = np.minimum.reduceat(last, SENSOR_FIRST_STREAM)
        assert state.cycles_since_good.tolist() == since.tolist()
        assert state.stale.tolist() == (since > limit).tolist()
        assert state.sensor_last_good_cycle.tolist() == sensor_last.tolist()
        assert state.sensor_cycles_since_good.tolist() == (cycle - sensor_last).tolist()
        assert state.sensor_stale.tolist() == (cycle - sensor_last > limit).tolist()
