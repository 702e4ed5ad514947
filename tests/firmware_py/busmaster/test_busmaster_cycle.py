"""The bus master's cycle against emulated chains: SI decoding, goal currents, command modes,
read-only, several chains, stuffed replies, the indirect block."""

from __future__ import annotations

import math

import numpy as np
import pytest
from busmaster_fakes import EmulatedRobot

from firmware_py.busmaster import BusMasterConfig, DxlBusMaster
from firmware_py.runtime.state import JointCommand, RobotState
from protocol import tables
from protocol.telemetry.codes import CommandMode


def started(robot: EmulatedRobot, **config: object) -> DxlBusMaster:
    bus = DxlBusMaster(robot.description, robot.transports, lambda: 0, BusMasterConfig(**config))
    bus.start()
    return bus


def cycle(
    bus: DxlBusMaster, robot: EmulatedRobot, state: RobotState, command: JointCommand
) -> None:
    bus.read(state.joints, state.chains, state.cycle)
    bus.write(command, state.cycle)
    robot.advance()
    state.cycle += 1


@pytest.mark.parametrize("read_block", ["direct", "indirect"])
def test_positions_velocities_currents_in_si_with_direction_and_zero_offset(
    read_block: str,
) -> None:
    robot = EmulatedRobot(held=True, seed=1)
    rng = np.random.default_rng(5)
    for joint in robot.joints.values():
        joint.angle_rad = float(rng.uniform(-1.0, 1.0))
        joint.rate_rad_s = float(rng.uniform(-0.5, 0.5))
    bus = started(robot, read_block=read_block)
    state = RobotState.create(20, 3)
    bus.read(state.joints, state.chains, 0)
    assert not state.joints.missing.any()
    for index, joint in enumerate(robot.description.actuated_joints):
        motor = joint.motor
        model = tables.model(motor.model.name)
        device = robot.device(motor.dxl_id)
        ticks = device.memory.get("present_position")
        expected_q = (
            motor.direction * (ticks - motor.zero_offset_ticks) * 2 * math.pi / model.resolution
        )
        assert state.joints.position_rad[index] == pytest.approx(expected_q, abs=1e-12)
        velocity = device.memory.get("present_velocity") * model.si_scale("present_velocity")
        assert state.joints.velocity_rad_s[index] == pytest.approx(motor.direction * velocity)
        current = device.memory.get("present_current") * model.si_scale("present_current")
        assert state.joints.current_a[index] == pytest.approx(motor.direction * current)
        # and the joint angle is the held motor angle seen through the mounting
        held = robot.joints[motor.dxl_id].angle_rad
        angle = motor.direction * (held - motor.zero_offset_ticks * 2 * math.pi / model.resolution)
        assert state.joints.position_rad[index] == pytest.approx(
            angle, abs=2 * math.pi / model.resolution
        )
    assert robot.device(1).memory.get("return_delay_time") == 0
    if read_block == "indirect":
        assert robot.device(1).memory.get("indirect_address_1") == 611


def test_goal_currents_in_raw_units_clamped_to_the_torque_limit_and_torque_enabled_once() -> None:
    robot = EmulatedRobot(held=True)
    bus = started(robot)
    state, command = RobotState.create(20, 3), JointCommand.create(20)
    command.mode = CommandMode.CURRENT
    command.goal_current_a[:] = np.linspace(-1.0, 1.0, 20)
    command.goal_current_a[3] = 50.0  # right knee: far beyond its 9.28 A limit
    command.goal_current_a[4] = math.nan  # never sent as such
    cycle(bus, robot, state, command)
    assert all(robot.torque_enabled().values())
    for index, joint in enumerate(robot.description.actuated_joints):
        motor = joint.motor
        model = tables.model(motor.model.name)
        limit = robot.device(motor.dxl_id).memory.get("torque_limit")
        goal = command.goal_current_a[index]
        want = (
            0 if math.isnan(goal) else round(motor.direction * goal / model.si_scale("goal_torque"))
        )
        want = max(-limit, min(limit, want))
        assert robot.device(motor.dxl_id).memory.get("goal_torque") == want, joint.name
    assert robot.device(4).memory.get("goal_torque") == bus.layouts[0].motor(4).current_limit_raw
    # DAMP keeps torque as it is; TORQUE_OFF switches it off with zero goals
    command.mode = CommandMode.DAMP
    cycle(bus, robot, state, command)
    assert all(robot.torque_enabled().values())
    command.mode = CommandMode.TORQUE_OFF
    cycle(bus, robot, state, command)
    assert not any(robot.torque_enabled().values())
    assert all(robot.device(i).memory.get("goal_torque") == 0 for i in range(1, 21))
    assert not bus.torque_on


def test_damping_with_torque_off_does_not_enable_torque() -> None:
    robot = EmulatedRobot(held=True)
    bus = started(robot)
    state, command = RobotState.create(20, 3), JointCommand.create(20)
    command.mode = CommandMode.DAMP
    command.goal_current_a[:] = 0.2
    cycle(bus, robot, state, command)
    assert not any(robot.torque_enabled().values())


def test_read_only_reads_and_never_writes_a_motor() -> None:
    robot = EmulatedRobot(held=True)
    before = [bytes(robot.device(i).memory.data) for i in range(1, 21)]
    bus = DxlBusMaster(robot.description, robot.transports, lambda: 0, read_only=True)
    report = bus.start()
    assert report.return_delay_s == (500e-6, 500e-6, 500e-6)  # the factory value, read back
    state, command = RobotState.create(20, 3), JointCommand.create(20)
    command.mode = CommandMode.CURRENT
    command.goal_current_a[:] = 1.0
    for _ in range(3):
        cycle(bus, robot, state, command)
    assert not state.joints.missing.any()
    after = [bytes(robot.device(i).memory.data) for i in range(1, 21)]
    for i in range(20):  # only the present values (RAM 610..) moved
        assert before[i][:562] == after[i][:562]
        assert robot.device(i + 1).memory.get("goal_torque") == 0
    assert not any(robot.torque_enabled().values())
    assert bus.shutdown() == ()


def test_stuffed_replies_are_read_to_their_end() -> None:
    """Present Position 0xFFFDFFFF (-131073) and a velocity starting FD: the replies carry
    FF FF FD, get stuffed and are longer than nominal; every motor is still fresh."""
    robot = EmulatedRobot(held=True)
    bus = started(robot)
    model = tables.model("H54-200-S500-R")
    tick = 2 * math.pi / model.resolution
    for dxl_id in (3, 4, 5, 9, 10):  # H54-200 motors on both legs
        robot.joints[dxl_id].angle_rad = -131073 * tick
        robot.joints[dxl_id].rate_rad_s = -3 * model.si_scale("present_velocity")
    state = RobotState.create(20, 3)
    bus.read(state.joints, state.chains, 0)
    assert robot.device(3).memory.get("present_position") == -131073
    assert not state.joints.missing.any()
    assert state.chains.timeouts.sum() == 0 and state.chains.errors.sum() == 0
    q = 1 * (-131073 - (-2210)) * tick  # right hip pitch: direction +1, zero offset -2210
    assert state.joints.position_rad[2] == pytest.approx(q)


def test_every_chain_is_read_each_cycle_on_its_own_transport() -> None:
    robot = EmulatedRobot(held=True)
    bus = started(robot)
    state, command = RobotState.create(20, 3), JointCommand.create(20)
    counts = [c.transaction_count for c in robot.chains.values()]
    cycle(bus, robot, state, command)
    cycle(bus, robot, state, command)
    # per chain and cycle one Sync Read; torque-off (goal 0 + torque enable 0) once
    assert [
        c.transaction_count - n for c, n in zip(robot.chains.values(), counts, strict=True)
    ] == [4, 4, 4]


def test_read_timeout_is_the_wire_time_model() -> None:
    """bytes * 10 / baud + per motor (return delay + turnaround) + margin."""
    robot = EmulatedRobot(held=True, baud_bps=3_000_000)
    bus = started(robot, return_delay_s=20e-6, turnaround_s=30e-6, reply_margin_s=1e-3)
    for chain in bus.chains:
        n = len(chain.layout.ids)
        request = 14 + n  # Sync Read instruction: header..LEN, INST, address, length, IDs, CRC
        replies = n * (11 + 12)
        expected = (request + replies) * 10 / 3_000_000 + n * (20e-6 + 30e-6) + 1e-3
        assert chain.baud_bps == 3_000_000  # read from the motors' Baud Rate register
        assert chain.read_timeout_s == pytest.approx(expected)


class RecordingTransport:
    """Passes everything on; keeps the timeout of every read."""

    def __init__(self, inner) -> None:
        self.inner = inner
        self.timeouts: list[float] = []

    def write(self, data) -> None:
        self.inner.write(data)

    def read_into(self, buffer, min_size: int, timeout_s: float) -> int:
        self.timeouts.append(timeout_s)
        return self.inner.read_into(buffer, min_size, timeout_s)

    def flush_input(self) -> None:
        self.inner.flush_input()

    def close(self) -> None:
        self.inner.close()


def test_the_chains_share_one_read_deadline() -> None:
    """A chain read before the shared deadline (the longest timeout from the start of the
    collection) waits up to its own timeout; a chain read after it takes what has arrived."""
    robot = EmulatedRobot(held=True)
    wires = [RecordingTransport(t) for t in robot.transports]
    clock = {"ns": 0, "step": 0}

    def now_ns() -> int:
        clock["ns"] += clock["step"]
        return clock["ns"]

    bus = DxlBusMaster(robot.description, wires, now_ns)
    bus.start()
    state = RobotState.create(20, 3)
    own = tuple(chain.read_timeout_s for chain in bus.chains)
    # Per look at the clock: standing still (lockstep), 0.25 ms (the later chains are read
    # with less than their own timeout left, but before the deadline), 1.5 ms (past it).
    for step_ns, expected in ((0, own), (250_000, own), (1_500_000, (own[0], 0.0, 0.0))):
        clock["step"] = step_ns
        for wire in wires:
            wire.timeouts.clear()
        bus.read(state.joints, state.chains, 0)
        assert tuple(wire.timeouts[0] for wire in wires) == expected, step_ns


def test_the_nominal_short_paths_read_what_the_general_ones_read() -> None:
    """Two identical robots, one bus master with its decoders' nominal pass switched off (and
    so its frame's general conversion): the same joint states, cycle by cycle, through
    corrupted replies, a silent motor and its return."""
    robots = [EmulatedRobot(held=True, seed=4) for _ in range(2)]
    buses = [started(robot) for robot in robots]
    for chain in buses[1].chains:
        chain.decoder._nominal = None
    states = [RobotState.create(20, 3) for _ in range(2)]
    command = JointCommand.create(20)
    rng = np.random.default_rng(9)
    for k in range(60):
        angles = rng.uniform(-1.0, 1.0, 20)
        for robot in robots:
            for joint, angle in zip(robot.joints.values(), angles, strict=True):
                joint.angle_rad = float(angle)
            if k == 20:
                for chain in robot.chains.values():
                    for dxl_id in chain.ids():
                        chain.faults.corrupt_reply(dxl_id, probability=0.2)
            if k == 40:
                for chain in robot.chains.values():
                    for dxl_id in chain.ids():
                        chain.faults.corrupt_reply(dxl_id, probability=0.0)
        for bus, robot, state in zip(buses, robots, states, strict=True):
            cycle(bus, robot, state, command)
        a, b = (s.joints for s in states)
        for name in ("position_rad", "velocity_rad_s", "current_a", "missing", "error_flags"):
            assert getattr(a, name).tobytes() == getattr(b, name).tobytes(), (k, name)
        assert states[0].chains.errors.tolist() == states[1].chains.errors.tolist()
    assert states[0].chains.errors.sum() > 0  # the corrupted replies were met
