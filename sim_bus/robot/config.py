"""Configuration of the whole simulated robot (frozen, SI defaults) and the choices behind it.

* Baud rate: 4 Mbit/s on every chain (``baud_bps``; per chain in ``chain_baud_bps``). The
  5 ms cycle needs more than 1 Mbit/s (a 20-motor Sync Write + Sync Read is 5.3-5.7 ms of wire
  time there, dynamixel.md 4.3); 4.5 Mbit/s is refused by ROBOTIS's Python SDK and cannot be
  set by its C SDK on Linux, 10.5 Mbit/s exceeds the U2D2's 6 Mbit/s. 4 Mbit/s is a PRO-R Baud
  Rate value (6), an exact divisor of an FT232H-class adapter's clock (12 MHz / 3), accepted by
  both SDKs, and keeps a leg chain's Sync Write + Sync Read (6 motors, 12-byte block) at about
  0.3 ms of wire time with Return Delay 0. (3 Mbit/s also fits; it is the fallback for
  FT232R-class adapters.)
* Return Delay Time: the motors start at the table default (250 = 0.5 ms, ``return_delay_raw
  = None``) as from the factory; the bus master's start-up sets 0.
* Motors start like real ones: torque off, operating mode at the table default (3, position).
  With torque off a joint gets no torque and the robot would fall, so ``hold_base`` pins the
  pelvis to the world with a fixed constraint (a harness): ``"until_torque"`` (default) until
  every leg motor has Torque Enable = 1 at the start of an :meth:`RobotSim.advance`, then it
  is released for good; ``"always"``; ``"never"``.
* Actuator model: torque = Kt * ``gear_efficiency`` * current, clamped by Torque Limit, in the
  emulated device (:mod:`sim_bus.dxl.motor`); Kt is the table's estimate (continuous torque /
  continuous current, gear losses already inside, hence ``gear_efficiency = 1.0``). Reflected
  rotor inertia and joint friction are the plant's (robot description). Present Current
  carries Gaussian noise of ``current_noise_std_a`` [A]; with ``encoder_quantization`` the
  device's own loops and Present Position see the motor angle rounded to the model's
  resolution (off: the loops see the exact angle; the register is an integer either way).
  The motors keep to their speed-torque line (``device``: :data:`ROBOT_MOTORS`, the supply
  voltage against the back-EMF, :mod:`protocol.tables.speed_torque`): an H54 gives no torque
  toward the motion past its 3.47 rad/s no-load speed, as on the robot.
* ``noise`` switches every random error off at once: current and voltage noise of the motors,
  noise and bias of the IMU and F/T nodes (``SensorSuiteConfig.noiseless``).
* Terrain and initial posture: ``"flat"`` ground, or the paper's ``"bricks"``
  (:func:`sim_bus.plant.brick_terrain` on :func:`sim_bus.plant.paper_footholds`); the robot
  starts in the description's standing posture on the start support (the ground, or the first
  two bricks), plus ``initial_joint_noise_rad`` of seeded noise.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from protocol.can import FT_RATE_HZ, IMU_RATE_HZ
from sim_bus.dxl import DeviceConfig
from sim_bus.plant import PlantConfig
from sim_bus.robot.errors import RobotSimError

TerrainName = Literal["flat", "bricks"]
BaseHold = Literal["until_torque", "always", "never"]

#: The lockstep sub-step: the plant's physics step and the motors' control period [ns].
STEP_NS = 1_000_000
DEFAULT_BAUD_BPS = 4_000_000
DEFAULT_CURRENT_NOISE_A = 0.016
#: Every motor's base DeviceConfig: the emulator's defaults with the speed-torque line on.
ROBOT_MOTORS = DeviceConfig(speed_torque_limit=True)


@dataclass(frozen=True)
class RobotSimConfig:
    """How the simulated robot is built (SI units; the module docstring explains the choices).

    ``baud_bps`` [bit/s] every chain; ``chain_baud_bps`` ``((chain, bit/s), ...)`` overrides;
    ``return_delay_raw`` Return Delay Time at start (2 us per LSB; ``None``: table default);
    ``imu_rate_hz`` / ``ft_rate_hz`` [Hz] sensor frame rates (divisors of 1 kHz);
    ``current_noise_std_a`` [A, 1 sigma]; ``gear_efficiency`` [-]; ``initial_joint_noise_rad``
    [rad, 1 sigma]. ``device`` is the base :class:`sim_bus.dxl.DeviceConfig` of every motor
    (its noise and efficiency fields are replaced by the ones here); ``plant`` the physics
    settings (its seed is replaced by the simulator's).
    """

    baud_bps: int = DEFAULT_BAUD_BPS
    chain_baud_bps: tuple[tuple[str, int], ...] = ()
    return_delay_raw: int | None = None
    imu_rate_hz: float = IMU_RATE_HZ
    ft_rate_hz: float = FT_RATE_HZ
    noise: bool = True
    current_noise_std_a: float = DEFAULT_CURRENT_NOISE_A
    encoder_quantization: bool = True
    terrain: TerrainName = "flat"
    initial_joint_noise_rad: float = 0.0
    gear_efficiency: float = 1.0
    hold_base: BaseHold = "until_torque"
    device: DeviceConfig = ROBOT_MOTORS
    plant: PlantConfig = field(default_factory=PlantConfig)

    def __post_init__(self) -> None:
        if self.baud_bps <= 0 or any(bps <= 0 for _, bps in self.chain_baud_bps):
            raise RobotSimError(f"RobotSimConfig: baud rates must be > 0 ({self.baud_bps})")
        if self.terrain not in ("flat", "bricks"):
            raise RobotSimError(f"RobotSimConfig.terrain {self.terrain!r}: 'flat' or 'bricks'")
        if self.hold_base not in ("until_torque", "always", "never"):
            raise RobotSimError(
                f"RobotSimConfig.hold_base {self.hold_base!r}: 'until_torque', 'always', 'never'"
            )
        if not 0.0 < self.gear_efficiency <= 1.0:
            raise RobotSimError(f"RobotSimConfig.gear_efficiency {self.gear_efficiency}: (0, 1]")
        if self.current_noise_std_a < 0.0 or self.initial_joint_noise_rad < 0.0:
            raise RobotSimError("RobotSimConfig: noise standard deviations must be >= 0")
        if round(self.plant.time_step_s * 1e9) != STEP_NS:
            raise RobotSimError(
                f"RobotSimConfig.plant.time_step_s {self.plant.time_step_s}: the lockstep runs "
                "the plant and the motors together at 1 ms"
            )
        if self.device.control_rate_hz != 1e9 / STEP_NS:
            raise RobotSimError(
                f"RobotSimConfig.device.control_rate_hz {self.device.control_rate_hz}: the "
                "motors' loops run at the 1 kHz physics step"
            )

    def baud_for(self, chain: str) -> int:
        """The bit rate of ``chain`` [bit/s]."""
        return dict(self.chain_baud_bps).get(chain, self.baud_bps)

    @classmethod
    def noiseless(cls, **changes: object) -> RobotSimConfig:
        """No random errors anywhere (see the module docstring), other fields as given."""
        return cls(noise=False, **changes)  # type: ignore[arg-type]
