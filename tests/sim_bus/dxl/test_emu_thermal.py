"""Held thermal steps (constant current) give exactly what stepping every time gives."""

from __future__ import annotations

from sim_bus.dxl import Device, DeviceConfig
from sim_bus.dxl.thermal import BIT_OVERHEATING, Thermal

QUIET = DeviceConfig(current_noise_a=0.0, voltage_noise_v=0.0)
LIMITS = (20.0, 30.0)  # input voltage limits [V]


class PlantJoint:
    """A joint the motor does not own: records the torques applied."""

    def __init__(self) -> None:
        self.torques: list[float] = []

    def apply_torque(self, torque_nm: float) -> None:
        self.torques.append(torque_nm)

    def position(self) -> float:
        return 0.1

    def velocity(self) -> float:
        return 0.0


def reference(config: DeviceConfig, currents: list[float], dt_s: float) -> tuple[float, float]:
    """Temperature and time after stepping ``currents`` one by one (the documented model)."""
    thermal = Thermal(config)
    for current in currents:
        thermal.step(current, dt_s, 80.0, LIMITS)
    return thermal._temperature_c, thermal._time_s


def test_held_steps_settle_to_the_stepped_values() -> None:
    config = DeviceConfig(thermal_time_constant_s=2.0, heating_c_per_a2=3.0)
    thermal = Thermal(config)
    currents = [3.0] * 40 + [1.5] * 25 + [0.0] * 10
    for k, current in enumerate(currents):
        if thermal.held_dt_s and current == thermal._held_current_a:
            thermal.count()
        else:
            thermal.release()
            thermal.step(current, 1e-3, 80.0, LIMITS)
            assert thermal.hold(current, 1e-3, 80.0)
        if k % 7 == 0:
            assert thermal.temperature_c > 25.0  # looking settles, holding goes on
    assert (thermal.temperature_c, thermal.time_s) == reference(config, currents, 1e-3)


def test_no_holding_when_the_limit_could_be_crossed() -> None:
    thermal = Thermal(DeviceConfig(thermal_time_constant_s=1.0))
    thermal.step(9.0, 1e-3, 60.0, LIMITS)  # steady 25 + 0.58 * 81 = 72 degC > 60
    assert not thermal.hold(9.0, 1e-3, 60.0)
    thermal.step(1.0, 1e-3, 60.0, (25.0, 30.0))  # 24 V under the 25 V limit: detected
    assert thermal.detected_errors and not thermal.hold(1.0, 1e-3, 60.0)
    assert not Thermal(DeviceConfig(thermal_time_constant_s=1e-3)).hold(0.0, 1e-3, 60.0)


def test_a_held_device_matches_the_model_step_by_step() -> None:
    config = DeviceConfig(current_noise_a=0.0, voltage_noise_v=0.0, heating_c_per_a2=2.0)
    device = Device("H54-200-S500-R", 1, config=config, joint=PlantJoint())
    mem, goal = device.memory, device.model.item("goal_torque")
    mem.set("operating_mode", 0)
    mem.set("torque_enable", 1)
    amps = []
    for value in (300, 300, -120, 40):
        device.write(goal.address, goal.encode(value))
        device.advance(0.010)  # ten 1 ms steps, held after the first
        amps += [value * 33.0 / 2048] * 10
        device.read(611, 12)  # a read settles the held steps
    assert device.motor.thermal.held_dt_s  # still holding
    temperature, time_s = reference(config, amps, 1e-3)
    assert device.motor.temperature_c == temperature and device.motor.time_s == time_s
    torques = device.joint.torques  # type: ignore[attr-defined]
    assert len(torques) == 40 and torques[:10] == [torques[0]] * 10


def test_overheating_is_detected_at_the_same_step_as_without_holding() -> None:
    config = DeviceConfig(current_noise_a=0.0, thermal_time_constant_s=0.05, heating_c_per_a2=30.0)
    device = Device("H54-200-S500-R", 1, config=config, joint=PlantJoint())
    device.memory.set("temperature_limit", 40)
    device.memory.set("operating_mode", 0)
    device.memory.set("torque_enable", 1)
    device.memory.set("goal_torque", 60)  # 0.97 A: steady 53 degC
    thermal, latched = Thermal(config), False
    for _ in range(200):
        device.advance(0.001)
        latched |= bool(thermal.step(60 * 33.0 / 2048, 1e-3, 40, device.motor.volt_range))
        assert (device.hardware_error_status == BIT_OVERHEATING) == latched
    assert latched and device.motor.time_s == thermal._time_s
