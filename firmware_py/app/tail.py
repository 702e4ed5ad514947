"""The cycle's last stage: the telemetry record, the summary's figures, the run sequence.

:class:`CycleTail` is the executive's ``Telemetry`` stage. In order, every cycle: the record
goes into the ring (:class:`~firmware_py.telemetry.writer.RingTelemetry`, which never waits),
the cycle's timing and round trips into :class:`~firmware_py.app.stats.CycleStats`, and the
:class:`~firmware_py.app.sequencer.Sequencer` posts what the run sequence needs next.
"""

from __future__ import annotations

from firmware_py.app.sequencer import Sequencer
from firmware_py.app.stats import CycleStats
from firmware_py.busmaster import DxlBusMaster
from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.telemetry.writer import RingTelemetry


class CycleTail:
    """Records, figures, sequence (see the module docstring)."""

    def __init__(
        self,
        records: RingTelemetry,
        stats: CycleStats,
        sequencer: Sequencer,
        bus: DxlBusMaster | None = None,
    ) -> None:
        self.records = records
        self.stats = stats
        self.sequencer = sequencer
        self.bus = bus

    def publish(
        self,
        state: RobotState,
        command: JointCommand,
        timing: CycleTiming,
        safety: Safety,
        compute_ns: int,
    ) -> None:
        self.records.publish(state, command, timing, safety, compute_ns)
        bus = self.bus
        self.stats.record(timing, state.chains, compute_ns, bus.read_ns if bus is not None else 0)
        self.sequencer.step(state, timing)
