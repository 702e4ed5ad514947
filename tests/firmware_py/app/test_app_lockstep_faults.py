"""The whole stack in lockstep under faults injected in the emulator (``sim.chains[...]``):
a motor that stops answering, 1 % corrupted replies, a hardware alert, a wrong model at
start-up; and the determinism of the telemetry for one seed."""

from __future__ import annotations

import dataclasses
import os
import signal

import numpy as np
import pytest
from lockstep import Capture, config

from firmware_py.busmaster import StartupError
from firmware_py.runtime.fault_monitor import SafetyConfig
from protocol.robot import load_robot_description
from protocol.telemetry.codes import CommandMode, RuntimeState
from sim_bus.robot import RobotSim
from tools.run_sim import LockstepRun

FAULT_CYCLE = 120  # 0.6 s: standing since cycle ~11


def run_with(actions: dict, duration_s: float = 1.0, seed: int = 0, **safety: object):
    capture = Capture()
    capture.actions = actions
    cfg = config(duration_s)
    if safety:
        cfg = dataclasses.replace(cfg, safety=SafetyConfig(**safety))
    run = LockstepRun(cfg, seed=seed)
    capture.attach(run)
    summary = run.run()
    return run, summary, capture.decoded()


def index_of(dxl_id: int) -> int:
    joints = load_robot_description().actuated_joints
    return next(k for k, j in enumerate(joints) if j.motor.dxl_id == dxl_id)


def test_a_silent_motor_sends_the_robot_safe_then_every_other_motor_is_damped_then_off() -> None:
    silent = 10  # left knee; IDs 11 and 12 after it on the chain stall with it
    actions = {FAULT_CYCLE: lambda sim: sim.chains["left_leg"].remove_motor(silent)}
    run, summary, records = run_with(actions, motor_silent_cycles=4)
    try:
        k = index_of(silent)
        first_missing = int(np.argmax(records["joint_missing"][:, k]))
        assert first_missing == FAULT_CYCLE
        safe = int(np.argmax(records["runtime_state"] == RuntimeState.SAFE))
        assert records["runtime_state"][safe - 1] == RuntimeState.STAND
        assert safe - first_missing <= 4  # within the configured number of cycles
        modes = records["command_mode"][safe:]
        assert np.all(modes[:20] == CommandMode.DAMP) and modes[20] == CommandMode.TORQUE_OFF
        assert summary.fault == "MOTOR_SILENT on ID 10 (left_knee)"
        enabled = {d.dxl_id: d.torque_on for d in run.sim.devices.values()}
        assert enabled.pop(silent) is True  # it hears nothing any more
        assert not any(enabled.values())
        assert len(summary.shutdown_failures) == 1 and "ID 10" in summary.shutdown_failures[0]
    finally:
        run.close()


def test_one_percent_corrupted_replies_are_counted_and_the_robot_keeps_standing() -> None:
    def corrupt(sim: RobotSim) -> None:
        for chain in sim.chains.values():
            for dxl_id in chain.ids():
                chain.faults.corrupt_reply(dxl_id, probability=0.01)

    run, summary, records = run_with({12: corrupt}, duration_s=3.0)
    try:
        assert summary.final_state == "OFF" and not summary.fault, summary.fault
        bad = summary.bus_errors + summary.bus_timeouts
        assert 0.003 * 20 * 580 < bad < 0.03 * 20 * 600, bad  # about 1 % of ~600 x 20 replies
        assert summary.bus_errors > 0
        stand = records["runtime_state"] == RuntimeState.STAND
        assert stand.sum() >= 580
        pelvis = run.sim.plant.base_pose()[0][2]
        assert pelvis > 0.7  # still standing at the end
    finally:
        run.close()


def test_a_hardware_alert_sends_the_robot_safe_and_names_motor_and_bit() -> None:
    overload = 1 << 5
    actions = {FAULT_CYCLE: lambda sim: sim.chains["right_leg"].faults.hardware_error(5, overload)}
    run, summary, records = run_with(actions)
    try:
        k = index_of(5)
        flagged = int(np.argmax(records["joint_error_flags"][:, k] != 0))
        assert records["joint_error_flags"][flagged, k] == overload
        safe = int(np.argmax(records["runtime_state"] == RuntimeState.SAFE))
        assert safe == flagged == FAULT_CYCLE  # read, named and acted on in the same cycle
        assert records["safety_faulty_motor_id"][safe] == 5
        assert records["safety_faulty_bit"][safe] == 5
        assert (
            summary.fault
            == "HARDWARE_ALERT on ID 5 (right_ankle_pitch), hardware error bit 5 overload"
        )
        assert summary.final_state == "OFF"
    finally:
        run.close()


def test_a_wrong_motor_model_refuses_to_start_and_names_the_id() -> None:
    expected = load_robot_description()
    knee = expected.joint("right_knee")
    wrong = next(m for m in expected.motor_models if m.name != knee.motor.model.name)
    joints = tuple(
        dataclasses.replace(j, motor=dataclasses.replace(j.motor, model=wrong))
        if j.name == "right_knee"
        else j
        for j in expected.joints
    )
    sim = RobotSim(dataclasses.replace(expected, joints=joints), seed=0)
    run = LockstepRun(config(1.0), sim=sim, description=expected)
    try:
        with pytest.raises(StartupError) as caught:
            run.run()
        assert caught.value.ids == (4,)
        assert "ID 4 (right_knee): wrong model: the motor is H54-100-S500-R" in str(caught.value)
        assert not any(d.torque_on for d in sim.devices.values())
        assert run.app.safety is not None and run.app.safety.state is RuntimeState.OFF
    finally:
        run.close()


def test_two_runs_with_one_seed_give_byte_identical_telemetry() -> None:
    def records(seed: int) -> list[bytes]:
        capture = Capture()
        with LockstepRun(config(1.0), seed=seed) as run:
            capture.attach(run)
            run.run()
            capture.drain()
        return capture.records

    first, second, other = records(7), records(7), records(8)
    assert len(first) == len(second) > 200
    assert b"".join(first) == b"".join(second)
    assert b"".join(first) != b"".join(other)  # the seed matters: noise, faults, plant


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_sigint_and_sigterm_are_an_operator_stop_damping_then_torque_off(signum: int) -> None:
    actions = {FAULT_CYCLE: lambda sim: os.kill(os.getpid(), signum)}
    run, summary, records = run_with(actions, duration_s=5.0)
    try:
        safe = int(np.argmax(records["runtime_state"] == RuntimeState.SAFE))
        assert FAULT_CYCLE <= safe <= FAULT_CYCLE + 1
        assert "SAFE@" in " ".join(summary.transitions)
        assert any("(OPERATOR_STOP)" in t for t in summary.transitions)
        assert summary.final_state == "OFF" and not summary.fault
        assert records.shape[0] == safe + 21  # 20 damping cycles, then the torque-off cycle
        assert not any(d.torque_on for d in run.sim.devices.values())
        assert signal.getsignal(signum) is signal.default_int_handler or signum != signal.SIGINT
    finally:
        run.close()
