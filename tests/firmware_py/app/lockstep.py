"""Lockstep runs of the whole stack for the application tests, with in-process capture.

:class:`Capture` is the ``on_cycle`` hook of :class:`tools.run_sim.LockstepRun`: after every
advance (before the cycle's bus read) it samples the plant's ground truth and drains the
telemetry ring, so record *k* (cycle *k*) is paired with the truth sampled just before cycle
*k* ran: the state its sensor frames and bus replies came from.
"""

from __future__ import annotations

import numpy as np

from firmware_py.app import AppConfig, RunConfig, TelemetryConfig
from firmware_py.runtime.fault_monitor import SafetyConfig
from sim_bus.plant.frames import rotation_from_quaternion
from sim_bus.robot import RobotSim
from tools.run_sim import LockstepRun

GRAVITY = 9.81


def config(duration_s: float, **run: object) -> AppConfig:
    """Lockstep configuration: no Zenoh, a ring large enough to never drop."""
    return AppConfig(
        run=RunConfig(duration_s=duration_s, **run),
        telemetry=TelemetryConfig(enabled=False, ring_slots=64),
        safety=SafetyConfig(),
    )


class Capture:
    """Truth and telemetry records, cycle by cycle (see the module docstring)."""

    def __init__(self) -> None:
        self.run: LockstepRun | None = None
        self.records: list[bytes] = []
        self.height_m: list[float] = []
        self.contact_cop_m: list[np.ndarray | None] = []
        self.sensor_poses: list[dict[str, tuple[np.ndarray, np.ndarray, float]]] = []
        self.actions: dict[int, object] = {}
        self.cycle = 0
        self._buffer: bytearray | None = None

    def attach(self, run: LockstepRun) -> LockstepRun:
        self.run = run
        run.on_cycle = self
        self._buffer = bytearray(run.app.schema.record_size)
        return run

    def drain(self) -> None:
        """Take the records the ring holds (also after the run, for the last cycle's)."""
        assert self.run is not None and self._buffer is not None
        ring = self.run.app.records.ring
        while ring.pop_into(self._buffer):
            self.records.append(bytes(self._buffer))

    def __call__(self, sim: RobotSim) -> None:
        self.drain()
        plant = sim.plant
        self.height_m.append(float(plant.base_pose()[0][2]))
        cop = plant.contact_cop_in_world()
        self.contact_cop_m.append(None if cop is None else np.asarray(cop))
        poses = {}
        for foot in sim.description.feet:
            sole, _ = plant.link_pose_in_world(foot.sole_frame)
            position, quaternion = plant.link_pose_in_world(foot.link)
            rotation = rotation_from_quaternion(quaternion)
            height = float(rotation[:, 2] @ (np.asarray(position) - np.asarray(sole)))
            poses[foot.side] = (np.asarray(position), rotation, height)
        self.sensor_poses.append(poses)
        action = self.actions.get(self.cycle)
        if callable(action):
            action(sim)
        self.cycle += 1

    def decoded(self) -> np.ndarray:
        """All records as a structured array (the schema's dtype)."""
        assert self.run is not None
        self.drain()
        schema = self.run.app.schema
        return np.frombuffer(b"".join(self.records), dtype=schema.dtype)


def ft_cop_in_world(record: np.void, poses: dict) -> np.ndarray:
    """Both feet's CoP [m] from a record's F/T readings at the plant's sensor poses."""
    weighted, total = np.zeros(3), 0.0
    for side in ("left", "right"):
        force = record[f"ft_{side}_force_n"]
        torque = record[f"ft_{side}_torque_nm"]
        position, rotation, height = poses[side]
        cop = np.array(
            [
                (-torque[1] - force[0] * height) / force[2],
                (torque[0] - force[1] * height) / force[2],
                -height,
            ]
        )
        weighted += force[2] * (position + rotation @ cop)
        total += force[2]
    return weighted / total
