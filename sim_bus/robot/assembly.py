"""Building the robot's emulated hardware from its description: motor chains and CAN sensors.

* One :class:`sim_bus.dxl.Chain` per chain of the description (``right_leg``, ``left_leg``,
  ``arms``), its motors in description order, each a :class:`sim_bus.dxl.Device` of the
  joint's model and ID driving the plant joint through a :class:`MotorJoint` (direction, zero
  offset, encoder). Seeds as :func:`sim_bus.dxl.build_chains`: motor noise from
  ``(seed, chain index, ID)``, the chain's fault injector from ``(seed, chain index, 1000)``.
* The :class:`sim_bus.sensors.SensorSuite` (IMU, left and right F/T) sampling the plant,
  seeded with ``seed``, sending on the bus given.
"""

from __future__ import annotations

import dataclasses

import can
import numpy as np

from protocol import tables
from protocol.robot import RobotDescription
from sim_bus.dxl import Chain, Device, DeviceConfig, FaultInjector
from sim_bus.dxl.errors import DxlSimError
from sim_bus.dxl.spec import FAULT_STREAM
from sim_bus.plant import Plant
from sim_bus.robot.adapters import MotorJoint, PlantImu, PlantWrench
from sim_bus.robot.config import RobotSimConfig
from sim_bus.robot.errors import RobotSimError
from sim_bus.sensors import NodeTiming, SensorSuite, SensorSuiteConfig


def device_config(config: RobotSimConfig) -> DeviceConfig:
    """Every motor's :class:`DeviceConfig`: the base one with this config's noise/efficiency."""
    noise = config.noise
    return dataclasses.replace(
        config.device,
        gear_efficiency=config.gear_efficiency,
        current_noise_a=config.current_noise_std_a if noise else 0.0,
        voltage_noise_v=config.device.voltage_noise_v if noise else 0.0,
    )


def build_motor_chains(
    description: RobotDescription, plant: Plant, config: RobotSimConfig, seed: int
) -> tuple[dict[str, Chain], dict[str, MotorJoint]]:
    """The chains by name, and the motor's view of each actuated joint by joint name."""
    base = device_config(config)
    chains: dict[str, Chain] = {}
    motor_joints: dict[str, MotorJoint] = {}
    for index, name in enumerate(description.chains):
        injector = FaultInjector(np.random.default_rng([seed, index, FAULT_STREAM]))
        chains[name] = Chain(baud_bps=config.baud_for(name), faults=injector, name=name)
    for joint in description.actuated_joints:
        motor = joint.motor
        assert motor is not None  # the loader gives every revolute joint a motor
        model = tables.model(motor.model.name)
        adapter = MotorJoint(
            plant.joint(joint.name),
            direction=motor.direction,
            zero_offset_ticks=motor.zero_offset_ticks,
            resolution=model.resolution,
            quantize=config.encoder_quantization,
        )
        index = description.chains.index(motor.chain)
        try:
            device = Device(
                model,
                motor.dxl_id,
                config=base,
                joint=adapter,
                rng=np.random.default_rng([seed, index, motor.dxl_id]),
                baud_bps=config.baud_for(motor.chain),
                return_delay_raw=config.return_delay_raw,
            )
            chains[motor.chain].add(device)
        except DxlSimError as exc:
            raise RobotSimError(f"joint {joint.name} (chain {motor.chain}): {exc}") from None
        motor_joints[joint.name] = adapter
    return chains, motor_joints


def sensor_suite_config(config: RobotSimConfig, seed: int) -> SensorSuiteConfig:
    """The suite's rates from ``config``, its error models on or off, one seed."""
    base = SensorSuiteConfig() if config.noise else SensorSuiteConfig.noiseless()
    return dataclasses.replace(
        base,
        imu_timing=NodeTiming(config.imu_rate_hz),
        ft_timing=NodeTiming(config.ft_rate_hz),
        seed=seed,
    )


def build_sensor_suite(
    description: RobotDescription,
    plant: Plant,
    bus: can.BusABC,
    config: RobotSimConfig,
    seed: int,
) -> SensorSuite:
    """IMU and both ankle F/T nodes reading ``plant``, sending on ``bus``."""
    sides = {foot.side for foot in description.feet}
    if sides != {"left", "right"}:
        raise RobotSimError(f"{description.name}: needs a left and a right foot, has {sides}")
    return SensorSuite(
        PlantImu(plant),
        PlantWrench(plant, "left"),
        PlantWrench(plant, "right"),
        bus,
        sensor_suite_config(config, seed),
    )


def leg_devices(description: RobotDescription, chains: dict[str, Chain]) -> list[Device]:
    """The motors of the leg joints (what must have torque before the harness lets go)."""
    devices = []
    for leg in description.legs:
        for name in leg.joints:
            motor = description.joint(name).motor
            assert motor is not None
            devices.append(chains[motor.chain].device(motor.dxl_id))
    return devices
