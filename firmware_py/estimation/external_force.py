"""The external force on the robot from its momentum balance (a disturbance observer).

Newton on the robot above the ankle F/T sensors (all of it but the sole plates below them):

    m_above a_above = F_left + F_right + m_above g + f_ext,
    m_above a_above = m_above a_com - d/dt q,      q = sum_i m_i (v_i - c_dot),

``m_above = m - sum_i m_i`` (``m_i``, ``v_i``: the mass below sensor i and the velocity of its
CoM; ``c_dot`` the whole-body CoM's), ``F_i`` the sensor forces (foot on leg) in world axes,
``g = (0, 0, -g)``. The plates' weight (0.3 kg each on Strider, 6 N together) never passes
through the sensors; a swing plate's inertia does (most of all as the foot stops at a
touchdown), and ``q``, from the leg kinematics alone, takes it out.

The CoM acceleration is the one the CoM filter is given: the IMU's, gravity removed, carried to
the CoM with the kinematics (``a_imu + d^2/dt^2 (c - p_imu)``). Not the filter's estimate: the
IMU's acceleration and the F/T forces are turned into world axes with the same attitude
estimate, so a tilt error ``delta`` leaks the weight ``m g delta`` into both and cancels from
the residual ``m_above a_com - F - m_above g``; the filter's velocity is held to the kinematic
CoM and does not carry the leak, so a balance on it reads the whole ``m g delta`` (the
attitude drifts by degrees while walking: 8 N per degree). Walking 8 steps in the development
harness with noisy sensors, a balance on the filter's velocity read 20-50 N without a push (90th
percentile), this one 7 N (18 N at the 99th).

The observer, per cycle of ``dt``:

    r_k = m_above (a_com - g) - (q_k - q_(k-1)) / dt - F_k                       [N]
    f_hat_k = (1 - K dt) f_hat_(k-1) + K dt median(r_k, r_(k-1), r_(k-2)),

a first-order lag of time constant 1/K: the generalised-momentum observer ``f_hat = K (p -
p_hat)``, ``d/dt p_hat = F + m_above g + f_hat``, with the momentum ``p`` integrated from the
measured acceleration, written as the filter of its residual (no growing integral). The median
of three (optional) takes out single-cycle outliers: an impact between two samples puts up to
1000 N into one cycle's acceleration that the sampled F/T force does not match, and a push
lasts; it delays a step by one cycle. ``K dt`` is cut to 1 (the plain residual).

The horizontal estimate keeps a slowly varying offset: the F/T sensors' turn-on biases (2 N per
axis each) and the accelerometer's (the attitude filter takes its bias for a tilt: 2 N). It is
learned: the running mean over the first ``bias_initial_s``, then a first-order filter of time
constant ``bias_time_constant_s`` that pauses while the compensated force is above
``bias_freeze_force_n`` (a push is not learned). A steady external force (a lean against a
wall) is eventually taken for an offset too, which is what push detection wants.
Allocation-free after construction.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from firmware_py.errors import FirmwareError
from firmware_py.estimation.config import ExternalForceConfig
from firmware_py.estimation.contact import SIDES
from firmware_py.model import RobotModel
from protocol.robot import RobotDescription

LOCAL_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def mass_below_sensor(description: RobotDescription, side: str) -> tuple[float, list[str]]:
    """The mass [kg] below foot ``side``'s F/T sensor and the links that carry it (the child
    of the sensor's joint and every link hanging from it)."""
    joint_name = description.ft_sensor(description.foot(side).ft_sensor).joint
    joint = next((j for j in description.joints if j.name == joint_name), None)
    if joint is None:
        raise FirmwareError(f"F/T sensor of foot {side!r}: no joint {joint_name!r}")
    links = [joint.child]
    for link in links:  # grows while it is walked: breadth-first down the tree
        links.extend(j.child for j in description.joints if j.parent == link)
    return sum(description.link(name).mass_kg for name in links), links


def median_of_three(a: float, b: float, c: float) -> float:
    """The middle one of three numbers."""
    return max(min(a, b), min(max(a, b), c))


def median3(a: float, b: float, c: float) -> float:
    """:func:`median_of_three` with the builtins' comparisons written out (``min(x, y)`` is
    ``y if y < x else x``, ``max`` with ``>``: the first argument kept on a tie, so signed
    zeros and NaNs come out as theirs): one call instead of four."""
    low = b if b < a else a  # min(a, b)
    high = b if b > a else a  # max(a, b)
    high = c if c < high else high  # min(max(a, b), c)
    return high if high > low else low


class BelowSensorMomentum:
    """``q = sum_i m_i (v_i - c_dot)`` [kg m/s], world axes: the momentum of the parts below the
    F/T sensors relative to the CoM, from the leg kinematics alone.

    Each part is taken as rigid with its sensor frame (the sole plate; nothing actuated below
    the sensor), its CoM placed from the neutral configuration. :meth:`update` reads the frame
    velocities of the last forward kinematics on ``model.data`` (the odometry's: base origin
    held still, so the base velocity cancels from ``v_i - c_dot``).
    """

    def __init__(self, model: RobotModel, description: RobotDescription) -> None:
        self.model = model
        self.masses_kg = np.zeros(2)
        self.com_in_sensor_m = np.zeros((2, 3))
        self._ft_ids = tuple(model.ft_frame_id[side] for side in SIDES)
        model.update_kinematics(model.neutral_configuration())
        placements = model.data.oMf
        for i, side in enumerate(SIDES):
            mass, links = mass_below_sensor(description, side)
            sensor = placements[self._ft_ids[i]].inverse()
            for name in links:
                link = description.link(name)
                com = placements[model.frame_id(name)].act(np.array(link.com_in_link_m))
                self.com_in_sensor_m[i] += link.mass_kg * sensor.act(com)
            self.masses_kg[i] = mass
            if mass > 0.0:
                self.com_in_sensor_m[i] /= mass
        self.total_kg = float(self.masses_kg.sum())
        self._masses = (float(self.masses_kg[0]), float(self.masses_kg[1]))
        self.momentum_kg_m_s = np.zeros(3)
        self._offset_m = np.zeros(3)
        # Per part, made once: its frame, its rotation (a view of pinocchio's placement), its
        # CoM in the sensor frame and its mass as Python floats.
        self._parts = tuple(
            (frame, model.placement_views(frame)[1], tuple(com), mass)
            for frame, com, mass in zip(self._ft_ids, self.com_in_sensor_m.tolist(),
                                        self._masses, strict=True)
        )  # fmt: skip
        self._offset_out = memoryview(self._offset_m)
        self._momentum_out = memoryview(self.momentum_kg_m_s)

    def update(self, com_velocity_relative_m_s: np.ndarray) -> np.ndarray:
        """``q`` into ``momentum_kg_m_s`` from ``c_dot`` with the base origin held [m/s]."""
        model, data = self.model.model, self.model.data
        total = self.total_kg
        cx, cy, cz = com_velocity_relative_m_s.tolist()  # plain floats: cheaper arithmetic
        qx, qy, qz = -total * cx, -total * cy, -total * cz
        rx = ry = rz = 0.0
        for frame, rotation, (sx, sy, sz), m in self._parts:
            motion = pin.getFrameVelocity(model, data, frame, LOCAL_WORLD_ALIGNED)
            # The sensor's rotation (column-major) times the part's CoM offset: numpy's matmul
            # of such a matrix is a plain sum from 0.0 in index order (no BLAS), so these
            # Python floats are its numbers, bit for bit.
            (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rotation.tolist()
            rx = 0.0 + r00 * sx + r01 * sy + r02 * sz
            ry = 0.0 + r10 * sx + r11 * sy + r12 * sz
            rz = 0.0 + r20 * sx + r21 * sy + r22 * sz
            vx, vy, vz, wx, wy, wz = motion.vector.tolist()  # linear, angular: one array
            qx += m * (vx + wy * rz - wz * ry)
            qy += m * (vy + wz * rx - wx * rz)
            qz += m * (vz + wx * ry - wy * rx)
        offset = self._offset_out  # the last part's, kept for inspection
        offset[0], offset[1], offset[2] = rx, ry, rz
        out = self._momentum_out
        out[0], out[1], out[2] = qx, qy, qz
        return self.momentum_kg_m_s


class ExternalForceObserver:
    """The momentum observer and its horizontal offset (see the module docstring).

    After :meth:`update`: ``force_in_world_n`` (3; x and y with the learned offset removed:
    what push detection uses), ``raw_force_in_world_n`` (3, the observer's own),
    ``bias_xy_n`` (2, the learned offset), ``horizontal_n`` (|force x y| [N]) and
    ``residual_n`` (3, this cycle's ``r``).
    """

    def __init__(
        self,
        config: ExternalForceConfig,
        total_mass_kg: float,
        mass_below_sensors_kg: float,
        gravity_m_s2: float,
    ) -> None:
        self.config = config
        self.mass_above_sensors_kg = total_mass_kg - mass_below_sensors_kg
        self.gravity_m_s2 = gravity_m_s2
        self.force_in_world_n = np.zeros(3)
        self.raw_force_in_world_n = np.zeros(3)
        self.bias_xy_n = np.zeros(2)
        self.horizontal_n = 0.0
        self.residual_n = np.zeros(3)
        self.com_acceleration_m_s2 = np.zeros(3)  # measured: IMU carried to the CoM
        self._residuals = np.zeros((3, 3))  # the last three r, rows: newest first
        self._history_rows = memoryview(self._residuals.reshape(-1))
        self._raw_force_out = memoryview(self.raw_force_in_world_n)
        self._force_out = memoryview(self.force_in_world_n)
        self._bias_out = memoryview(self.bias_xy_n)
        self._previous = np.zeros(6)  # the last cycle's rate [m/s], then its q [kg m/s]
        self._previous_rate_m_s = self._previous[0:3]
        self._previous_momentum = self._previous[3:6]
        self._previous_out = memoryview(self._previous)
        self.reset()

    def reset(self) -> None:
        """The next update starts over: no force, no offset."""
        self.started = False
        self.elapsed_s = 0.0
        self._cycles = 0
        for array in (self.force_in_world_n, self.raw_force_in_world_n, self.bias_xy_n,
                      self.residual_n, self._residuals):  # fmt: skip
            array[:] = 0.0
        self.horizontal_n = 0.0

    def update(
        self,
        imu_acceleration_in_world_m_s2: np.ndarray,
        com_minus_imu_rate_m_s: np.ndarray,
        below_sensor_momentum_kg_m_s: np.ndarray,
        sensor_force_in_world_n: np.ndarray,
        dt_s: float,
    ) -> None:
        """One cycle of ``dt_s`` [s]: the IMU's acceleration in world, gravity removed [m/s^2],
        the rate of (CoM - IMU position) from the kinematics [m/s], ``q`` [kg m/s] and both
        sensors' forces added up in world axes [N]."""
        rate, q = com_minus_imu_rate_m_s, below_sensor_momentum_kg_m_s
        if not self.started:
            np.copyto(self._previous_rate_m_s, rate)
            np.copyto(self._previous_momentum, q)
            self.started = True
            return
        m = self.mass_above_sensors_kg
        # Python floats for the 3-vectors: the numpy operations they replace, in the same
        # order (bit for bit), without a numpy call per operation.
        rx, ry, rz = rate.tolist()
        px, py, pz = self._previous_rate_m_s.tolist()
        ix, iy, iz = imu_acceleration_in_world_m_s2.tolist()
        # a = a_imu + d/dt (rate of c - p_imu);  r = m_above (a - g) - dq/dt - F
        ax, ay, az = (rx - px) / dt_s + ix, (ry - py) / dt_s + iy, (rz - pz) / dt_s + iz
        qx, qy, qz = q.tolist()
        px, py, pz = self._previous_momentum.tolist()
        fx, fy, fz = sensor_force_in_world_n.tolist()
        dt = -dt_s
        residual = ((qx - px) / dt - fx + m * ax, (qy - py) / dt - fy + m * ay,
                    (qz - pz) / dt - fz + m * (az + self.gravity_m_s2))  # fmt: skip
        a, r = self.com_acceleration_m_s2, self.residual_n
        a[0], a[1], a[2] = ax, ay, az
        r[0], r[1], r[2] = residual
        previous = self._previous_out  # np.copyto's values, from the floats read above
        previous[0], previous[1], previous[2] = rx, ry, rz
        previous[3], previous[4], previous[5] = qx, qy, qz
        fx, fy, fz = self._filter(residual, dt_s)
        self.elapsed_s += dt_s
        bx, by = self._learn_bias(fx, fy, dt_s)
        out = self._force_out
        out[0], out[1], out[2] = fx - bx, fy - by, fz
        self.horizontal_n = math.hypot(fx - bx, fy - by)

    def _filter(self, residual: tuple[float, float, float],
                dt_s: float) -> tuple[float, float, float]:
        """``f_hat += K dt (median of the last three r - f_hat)``; ``residual`` this cycle's r.
        Returns the new ``f_hat`` [N] (``raw_force_in_world_n``) as Python floats."""
        one, two, _ = self._residuals.tolist()  # the last r, the one before
        rows = self._history_rows  # the rows shifted down as byte copies, the new one on top
        rows[6:9] = rows[3:6]
        rows[3:6] = rows[0:3]
        rows[0], rows[1], rows[2] = residual
        gain = self.config.gain_per_s * dt_s
        gain = 1.0 if gain > 1.0 else gain  # min(gain, 1.0)
        (ex, ey, ez), (rx, ry, rz) = self.raw_force_in_world_n.tolist(), residual
        if self.config.median_of_three:
            rx, ry, rz = (median3(rx, one[0], two[0]), median3(ry, one[1], two[1]),
                          median3(rz, one[2], two[2]))  # fmt: skip
        fx, fy, fz = ex + gain * (rx - ex), ey + gain * (ry - ey), ez + gain * (rz - ez)
        f_hat = self._raw_force_out
        f_hat[0], f_hat[1], f_hat[2] = fx, fy, fz
        return fx, fy, fz

    def _learn_bias(self, fx: float, fy: float, dt_s: float) -> tuple[float, float]:
        """Running mean over the first ``bias_initial_s``, then the slow filter (paused while
        the compensated force is large); ``(fx, fy)`` the horizontal ``f_hat`` [N]. Returns
        the offset ``bias_xy_n`` [N] as Python floats."""
        bx, by = self.bias_xy_n.tolist()
        tau = self.config.bias_time_constant_s
        if tau is None:
            return bx, by
        dx, dy = fx - bx, fy - by
        self._cycles += 1
        if self.elapsed_s <= self.config.bias_initial_s:
            weight = 1.0 / self._cycles
        elif math.hypot(dx, dy) < self.config.bias_freeze_force_n:
            weight = dt_s / tau
            weight = 1.0 if weight > 1.0 else weight  # min(weight, 1.0)
        else:
            return bx, by
        bx, by = bx + weight * dx, by + weight * dy
        bias = self._bias_out
        bias[0], bias[1] = bx, by
        return bx, by
