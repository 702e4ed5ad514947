"""The full lockstep cycle allocates nothing that survives in steady state, and the collector
never runs inside the loop.

Bus codec, CAN drain, estimation, control, safety and the telemetry hand-off run against the
simulator in the same process; the simulator allocates (its emulated chains and PyBullet), so
the firmware's share is measured with ``tracemalloc`` (live blocks with no ``sim_bus`` frame in
their traceback), and the whole loop's ``sys.getallocatedblocks()`` is reported beside it.
"""

from __future__ import annotations

import pytest

from firmware_py.app import standing_stages
from tools.benchmarks.cycle import ZERO_GROWTH_TOLERANCE_BLOCKS, measure_allocation

N = 50


@pytest.mark.slow
def test_steady_state_growth_does_not_scale_with_the_cycles_and_gc_never_runs() -> None:
    figures = measure_allocation(N, standing_stages)
    print(figures)
    assert figures["allocation_run_state_at_first_sample"] == "STAND"
    assert figures["allocation_run_final_state"] == "OFF"
    growth_n = figures["firmware_blocks_growth_n_cycles"]
    growth_10n = figures["firmware_blocks_growth_10n_cycles"]
    # A loop allocating one surviving block per cycle would show 9 * N = 450 more over 10 N;
    # anything that allocates per cycle at all fails well below that. (Measured: 6 blocks, the
    # few Python ints counters grew into; a pin.Quaternion per cycle in the dynamics left
    # 0.06-0.26 blocks per cycle alive and failed this.)
    assert growth_10n - growth_n <= ZERO_GROWTH_TOLERANCE_BLOCKS, (growth_n, growth_10n)
    assert figures["gc_collections_in_loop"] == 0
