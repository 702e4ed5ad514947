"""The robot's three CAN sensor nodes on one bus, ticked together by the physics loop.

One seed fixes everything: it is split (``numpy.random.SeedSequence.spawn``) into one stream
for each node's noise and bias and one for each node's fault injector.
"""

from __future__ import annotations

import itertools
import os
from dataclasses import dataclass, field

import can
import numpy as np

from protocol.can import FT_RATE_HZ, IMU_RATE_HZ, Sensor
from sim_bus.sensors.faults import FaultConfig, FaultInjector
from sim_bus.sensors.nodes import FrameTap, FtNode, ImuNode, NodeTiming, SensorNode
from sim_bus.sensors.noise import FtNoise, ImuNoise
from sim_bus.sensors.truth import ImuTruth, WrenchSource

_channel_numbers = itertools.count()


def new_virtual_channel(prefix: str = "strider-can") -> str:
    """A python-can ``virtual`` channel name no other bus in this process uses yet."""
    return f"{prefix}-{os.getpid()}-{next(_channel_numbers)}"


@dataclass(frozen=True)
class SensorSuiteConfig:
    """Rates, error models and fault probabilities of the three nodes; one seed for all."""

    imu_timing: NodeTiming = field(default_factory=lambda: NodeTiming(IMU_RATE_HZ))
    ft_timing: NodeTiming = field(default_factory=lambda: NodeTiming(FT_RATE_HZ))
    imu_noise: ImuNoise = field(default_factory=ImuNoise)
    ft_noise: FtNoise = field(default_factory=FtNoise)
    drop_probability: float = 0.0
    corrupt_probability: float = 0.0
    seed: int = 0

    @classmethod
    def noiseless(cls, seed: int = 0) -> SensorSuiteConfig:
        """Default rates, no noise, no bias, no random faults."""
        return cls(imu_noise=ImuNoise.off(), ft_noise=FtNoise.off(), seed=seed)


class SensorSuite:
    """IMU, left and right F/T nodes sending on ``bus``; ``faults[sensor]`` are their hooks."""

    def __init__(
        self,
        imu_truth: ImuTruth,
        left_wrench: WrenchSource,
        right_wrench: WrenchSource,
        bus: can.BusABC,
        config: SensorSuiteConfig | None = None,
        tap: FrameTap | None = None,
    ) -> None:
        self.config = config if config is not None else SensorSuiteConfig()
        cfg = self.config
        noise_seeds = np.random.SeedSequence(cfg.seed).spawn(2 * len(Sensor))
        self.faults: dict[Sensor, FaultInjector] = {
            sensor: FaultInjector(
                FaultConfig(
                    cfg.drop_probability,
                    cfg.corrupt_probability,
                    int(noise_seeds[len(Sensor) + sensor].generate_state(1)[0]),
                )
            )
            for sensor in Sensor
        }
        self.imu = ImuNode(
            imu_truth,
            bus,
            timing=cfg.imu_timing,
            noise=cfg.imu_noise,
            seed=noise_seeds[Sensor.IMU],
            faults=self.faults[Sensor.IMU],
            tap=tap,
        )
        self.ft_left, self.ft_right = (
            FtNode(
                sensor,
                source,
                bus,
                timing=cfg.ft_timing,
                noise=cfg.ft_noise,
                seed=noise_seeds[sensor],
                faults=self.faults[sensor],
                tap=tap,
            )
            for sensor, source in ((Sensor.FT_LEFT, left_wrench), (Sensor.FT_RIGHT, right_wrench))
        )
        self.nodes: tuple[SensorNode, ...] = (self.imu, self.ft_left, self.ft_right)

    def tick(self, physics_tick: int) -> int:
        """Tick every node at ``physics_tick`` (1 kHz); the number of frames sent."""
        sent = 0
        for node in self.nodes:
            sent += node.tick(physics_tick)
        return sent
