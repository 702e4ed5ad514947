"""Faults seen by the bus master through the emulator's fault injection: silent motors (and
the ones after them in a Sync Read), corrupted replies, hardware alerts with named bits."""

from __future__ import annotations

from busmaster_fakes import EmulatedRobot

from firmware_py.bus import ReplyTiming
from firmware_py.busmaster import (
    ALERT_UNREAD,
    BusMasterConfig,
    ChainMaster,
    DxlBusMaster,
    chain_layouts,
)
from firmware_py.busmaster.frame import JointFrame
from firmware_py.runtime.state import JointCommand, RobotState
from protocol import tables
from protocol.dxl import build_read, build_status
from protocol.robot import load_robot_description


def run(robot: EmulatedRobot, cycles: int, dxl_id: int) -> tuple[DxlBusMaster, RobotState]:
    """Start up, then corrupt half of ``dxl_id``'s replies for ``cycles`` cycles."""
    bus = DxlBusMaster(robot.description, robot.transports, lambda: 0)
    bus.start()
    robot.chain_of(dxl_id).faults.corrupt_reply(dxl_id, probability=0.5)
    state, command = RobotState.create(20, 3), JointCommand.create(20)
    for cycle in range(cycles):
        bus.read(state.joints, state.chains, cycle)
        bus.write(command, cycle)
        robot.advance()
    return bus, state


def test_a_silent_motor_and_those_after_it_are_missing_and_counted_as_timeouts() -> None:
    robot = EmulatedRobot(held=True)
    bus = DxlBusMaster(robot.description, robot.transports, lambda: 0)
    bus.start()
    robot.chain_of(3).remove_motor(3)
    state = RobotState.create(20, 3)
    for cycle in range(5):
        bus.read(state.joints, state.chains, cycle)
    # IDs 1..6 on right_leg: 3 is gone, so 4, 5, 6 never get their turn (DynamixelSDK#364)
    assert state.joints.missing.tolist()[:6] == [0, 0, 1, 1, 1, 1]
    assert not state.joints.missing[6:].any()
    assert state.chains.timeouts.tolist() == [20, 0, 0]
    _, timeouts = bus.motor_counts()
    assert timeouts.tolist()[:6] == [0, 0, 5, 5, 5, 5]


def test_corrupted_replies_are_counted_and_the_rest_still_decoded() -> None:
    robot = EmulatedRobot(held=True)
    bus, state = run(robot, 200, 8)
    errors, timeouts = bus.motor_counts()
    bad = errors[7] + timeouts[7]
    assert 60 < bad < 140  # about half of 200 cycles (a corrupted LEN or ID reads as silence)
    assert state.chains.errors[1] == errors.sum() and errors[7] > 0
    assert errors.sum() == errors[7]  # the other motors of the chain were read every time
    assert timeouts.sum() == timeouts[7]


def test_a_hardware_alert_is_read_once_and_named() -> None:
    robot = EmulatedRobot(held=True)
    bus = DxlBusMaster(robot.description, robot.transports, lambda: 0)
    bus.start()
    state = RobotState.create(20, 3)
    bus.read(state.joints, state.chains, 0)
    overload = 1 << 5
    robot.chain_of(5).faults.hardware_error(5, overload)
    reads = robot.chain_of(5).transaction_count
    for cycle in range(1, 4):
        bus.read(state.joints, state.chains, cycle)
    # three Sync Reads and one Read of Hardware Error Status
    assert robot.chain_of(5).transaction_count - reads == 4
    assert state.joints.error_flags[4] == overload
    assert state.chains.alerts[0] == 3
    model = tables.model("H54-200-S500-R")
    assert model.hardware_errors(int(state.joints.error_flags[4])) == ("overload",)
    assert not state.joints.missing.any()  # data stay valid with the alert bit alone
    assert state.joints.error_flags.sum() == overload


class ScriptedTransport:
    """Answers each written packet with the next scripted bytes (b"": silence)."""

    def __init__(self, answers: list[bytes]) -> None:
        self.answers = answers
        self.pending = b""
        self.written: list[bytes] = []

    def write(self, data: bytes | bytearray | memoryview) -> None:
        self.written.append(bytes(data))
        self.pending = self.answers.pop(0) if self.answers else b""

    def read_into(self, buffer: bytearray | memoryview, min_size: int, timeout_s: float) -> int:
        n = min(len(buffer), len(self.pending))
        buffer[:n] = self.pending[:n]
        self.pending = self.pending[n:]
        return n

    def flush_input(self) -> None:
        self.pending = b""

    def close(self) -> None:
        pass


def test_an_alert_whose_status_cannot_be_read_is_flagged_and_read_again() -> None:
    description = load_robot_description()
    layout = chain_layouts(description, BusMasterConfig())[0]  # right_leg, IDs 1..6
    block = bytes(12)
    replies = b"".join(build_status(i, 0x80 if i == 2 else 0, block) for i in layout.ids)
    transport = ScriptedTransport([replies, b"", replies, build_status(2, 0x80, b"\x04")])
    frame = JointFrame([layout])
    chain = ChainMaster(
        layout, transport, ReplyTiming(return_delay_s=0.0), 4_000_000, lambda: 0, frame
    )
    chain.send_request()
    chain.receive()
    assert chain.alerts == 1 and chain.timeouts == 0
    frame.convert(RobotState.create(6, 1).joints)
    assert frame.alerts_to_read().tolist() == [False, True, False, False, False, False]
    assert chain.read_hardware_error(1) == ALERT_UNREAD  # the Read gets no answer
    frame.set_hardware_error(1, ALERT_UNREAD, False)
    chain.send_request()
    chain.receive()
    frame.convert(RobotState.create(6, 1).joints)
    assert frame.alerts_to_read()[1]  # still unknown: read again
    assert chain.read_hardware_error(1) == 1 << 2  # overheating
    assert transport.written[1] == build_read(2, 892, 1) == transport.written[3]
