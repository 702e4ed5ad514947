"""Determinism: the same seed and the same commands give byte-identical replies and CAN frames."""

from __future__ import annotations

import can
import numpy as np
from robot_bus_host import TinyHost

from protocol.dxl import build_sync_read
from sim_bus.robot import RobotSim, RobotSimConfig

JOINTS = ("right_knee", "left_hip_pitch", "left_ankle_roll", "right_elbow")


def run(seed: int, cycles: int = 60) -> tuple[dict[str, bytes], list[tuple[int, bytes]]]:
    """Reply bytes per chain and every CAN frame of a seeded command sequence."""
    commands = np.random.default_rng(99)
    frames: list[tuple[int, bytes]] = []
    with (
        RobotSim(config=RobotSimConfig(initial_joint_noise_rad=0.01), seed=seed) as sim,
        can.Bus(interface="virtual", channel=sim.can_channel) as bus,
    ):
        host = TinyHost(sim)
        for joint in JOINTS:
            host.enable(joint, mode=0)
        for _ in range(cycles):
            for joint in JOINTS:
                chain, dxl_id, _ = host.motor(joint)
                host.sync_write(chain, "goal_torque", {dxl_id: int(commands.integers(-200, 200))})
            for chain, transport in sim.transports.items():
                ids = sim.chains[chain].ids()
                transport.write(build_sync_read(611, 12, ids))
                assert [p.dxl_id for p in host.drain(chain)] == ids
            sim.advance(5_000_000)
            while (message := bus.recv(0.0)) is not None:
                frames.append((message.arbitration_id, bytes(message.data)))
        return {chain: bytes(data) for chain, data in host.replies.items()}, frames


def test_same_seed_same_bytes_and_frames() -> None:
    replies_a, frames_a = run(seed=7)
    replies_b, frames_b = run(seed=7)
    assert all(len(data) > 1000 for data in replies_a.values())
    assert len(frames_a) == 60 * 5 * 7 // 2
    assert replies_a == replies_b
    assert frames_a == frames_b


def test_another_seed_gives_other_noise() -> None:
    replies_a, frames_a = run(seed=7, cycles=4)
    replies_c, frames_c = run(seed=8, cycles=4)
    assert frames_a != frames_c
    assert replies_a != replies_c
