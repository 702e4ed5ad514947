"""The telemetry stage: the cycle's state copied into a record in place, then into the ring.

:class:`RingTelemetry` implements the executive's ``Telemetry`` interface. It holds one
:class:`~protocol.telemetry.codec.TelemetryRecord`, looks every field's view up once, and per
cycle only copies into those views (``np.copyto`` for arrays, ``view[0] = x`` for scalars) and
pushes the record's bytes into the :class:`~firmware_py.telemetry.ring.Ring`. It never waits:
a full ring drops by its policy. With :meth:`RingTelemetry.state_in_record` the state's arrays
are the record's own views, and no array is copied at all.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import (
    ChainStatus,
    EstimateState,
    ForceTorqueState,
    ImuState,
    JointCommand,
    JointState,
    PlanState,
    RobotState,
    SensorState,
)
from firmware_py.telemetry.errors import TelemetryError
from firmware_py.telemetry.ring import DropPolicy, Ring
from protocol.telemetry.codec import TelemetryRecord
from protocol.telemetry.codes import TimeBase
from protocol.telemetry.schema import TelemetrySchema

#: The record's scalar fields :meth:`RingTelemetry.publish` writes every cycle.
_SCALAR_FIELDS = (
    "cycle", "time_ns", "runtime_state", "command_mode", "timing_slack_ns",
    "timing_lateness_ns", "timing_period_ns", "timing_skipped_cycles", "timing_overruns",
    "timing_compute_ns", "plan_step_index", "plan_support_phase", "plan_remaining_step_time_s",
    "plan_step_timing_optimised", "push_count", "push_last_size_m", "push_last_time_ns",
    "safety_last_event", "safety_fault_event", "safety_faulty_motor_id", "safety_faulty_bit",
)  # fmt: skip


class RingTelemetry:
    """Writes one record per cycle into ``ring`` (made to fit the schema if not given)."""

    def __init__(
        self,
        schema: TelemetrySchema,
        time_base: TimeBase,
        ring: Ring | None = None,
        slot_count: int = 256,
    ) -> None:
        self.schema = schema
        self.record = TelemetryRecord(schema, time_base)
        self.ring = (
            ring if ring is not None else Ring(schema.record_size, slot_count, DropPolicy.OLDEST)
        )
        if self.ring.slot_size != schema.record_size:
            raise TelemetryError(
                f"telemetry ring slots are {self.ring.slot_size} B, records {schema.record_size} B"
            )
        self._v = self.record.views
        # The scalar fields as memoryviews of their one-element views: an element store into a
        # memoryview converts as numpy's does (ints, bools, IntEnums, floats), at a third of
        # the cost, and an attribute is found faster than a dict key.
        self._scalars = SimpleNamespace(
            **{name: memoryview(self._v[name]) for name in _SCALAR_FIELDS}
        )
        # State arrays are never rebound, so each is paired with its record view once.
        self._arrays: tuple[tuple[np.ndarray, np.ndarray], ...] = ()
        self._bound_state: RobotState | None = None
        self._bound_command: JointCommand | None = None

    def publish(
        self,
        state: RobotState,
        command: JointCommand,
        timing: CycleTiming,
        safety: Safety,
        compute_ns: int,
    ) -> None:
        if self._bound_state is not state or self._bound_command is not command:
            self.bind(state, command)
        for view, source in self._arrays:
            np.copyto(view, source)
        v = self._scalars  # the scalar fields' one-element memoryviews
        v.cycle[0] = timing.cycle
        v.time_ns[0] = timing.wake_ns
        v.runtime_state[0] = safety.state
        v.command_mode[0] = command.mode
        v.timing_slack_ns[0] = timing.slack_ns
        v.timing_lateness_ns[0] = timing.lateness_ns
        v.timing_period_ns[0] = timing.period_ns
        v.timing_skipped_cycles[0] = timing.skipped_total
        v.timing_overruns[0] = timing.overruns
        v.timing_compute_ns[0] = compute_ns
        plan = state.plan
        v.plan_step_index[0] = plan.step_index
        v.plan_support_phase[0] = plan.support_phase
        v.plan_remaining_step_time_s[0] = plan.remaining_step_time_s
        v.plan_step_timing_optimised[0] = plan.step_timing_optimised
        estimate = state.estimate
        v.push_count[0] = estimate.push_count
        v.push_last_size_m[0] = estimate.push_last_size_m
        v.push_last_time_ns[0] = estimate.push_last_time_ns
        v.safety_last_event[0] = safety.last_event
        v.safety_fault_event[0] = safety.fault_event
        v.safety_faulty_motor_id[0] = safety.faulty_motor_id
        v.safety_faulty_bit[0] = safety.faulty_bit
        self.ring.push(self.record.buffer)

    @property
    def copied_fields(self) -> tuple[str, ...]:
        """Array fields copied each cycle (none for a state made by :meth:`state_in_record`)."""
        names = {id(view): name for name, view in self._v.items()}
        return tuple(names[id(view)] for view, _ in self._arrays)

    def state_in_record(
        self, motor_ids: np.ndarray | None = None
    ) -> tuple[RobotState, JointCommand]:
        """A state and command whose arrays *are* the record's field views.

        Stages writing this state write the telemetry record as they go, and :meth:`publish`
        copies no array, only the scalars. Build the executive with both.
        """
        v = self._v
        n = self.schema.joint_count
        ids = np.arange(1, n + 1) if motor_ids is None else motor_ids
        v["imu_quaternion_wxyz"][:] = (1.0, 0.0, 0.0, 0.0)
        joints = JointState(
            motor_id=np.asarray(ids, dtype=np.uint8).copy(),
            position_rad=v["joint_position_rad"],
            velocity_rad_s=v["joint_velocity_rad_s"],
            current_a=v["joint_current_a"],
            temperature_degc=v["joint_temperature_degc"],
            error_flags=v["joint_error_flags"],
            missing=v["joint_missing"],
        )
        chains = ChainStatus(
            v["chain_round_trip_ns"], v["chain_errors"], v["chain_timeouts"], v["chain_alerts"]
        )
        sensors = SensorState(
            ImuState(v["imu_gyro_rad_s"], v["imu_accel_m_s2"], v["imu_quaternion_wxyz"]),
            ForceTorqueState(v["ft_left_force_n"], v["ft_left_torque_nm"]),
            ForceTorqueState(v["ft_right_force_n"], v["ft_right_torque_nm"]),
        )
        estimate = EstimateState(
            com_position_in_world_m=v["com_position_in_world_m"],
            com_velocity_in_world_m_s=v["com_velocity_in_world_m_s"],
            dcm_in_world_m=v["dcm_in_world_m"],
            cop_measured_in_world_m=v["cop_measured_in_world_m"],
            cop_left_in_world_m=v["cop_left_in_world_m"],
            cop_right_in_world_m=v["cop_right_in_world_m"],
        )
        plan = PlanState(
            dcm_desired_in_world_m=v["dcm_desired_in_world_m"],
            cop_desired_in_world_m=v["cop_desired_in_world_m"],
            next_foothold_in_world_m=v["next_foothold_in_world_m"],
        )
        state = RobotState(joints, chains, sensors, estimate, plan)
        command = JointCommand(v["joint_goal_current_a"])
        self.bind(state, command)
        return state, command

    def bind(self, state: RobotState, command: JointCommand) -> None:
        """Pair each array field of the record with the state array it copies (done once)."""
        v = self._v
        j = state.joints
        c = state.chains
        s = state.sensors
        e = state.estimate
        p = state.plan
        pairs = (
            ("chain_round_trip_ns", c.round_trip_ns),
            ("chain_errors", c.errors),
            ("chain_timeouts", c.timeouts),
            ("chain_alerts", c.alerts),
            ("joint_position_rad", j.position_rad),
            ("joint_velocity_rad_s", j.velocity_rad_s),
            ("joint_current_a", j.current_a),
            ("joint_goal_current_a", command.goal_current_a),
            ("joint_temperature_degc", j.temperature_degc),
            ("joint_error_flags", j.error_flags),
            ("joint_missing", j.missing),
            ("imu_gyro_rad_s", s.imu.gyro_rad_s),
            ("imu_accel_m_s2", s.imu.accel_m_s2),
            ("imu_quaternion_wxyz", s.imu.quaternion_wxyz),
            ("ft_left_force_n", s.ft_left.force_n),
            ("ft_left_torque_nm", s.ft_left.torque_nm),
            ("ft_right_force_n", s.ft_right.force_n),
            ("ft_right_torque_nm", s.ft_right.torque_nm),
            ("com_position_in_world_m", e.com_position_in_world_m),
            ("com_velocity_in_world_m_s", e.com_velocity_in_world_m_s),
            ("dcm_in_world_m", e.dcm_in_world_m),
            ("cop_measured_in_world_m", e.cop_measured_in_world_m),
            ("cop_left_in_world_m", e.cop_left_in_world_m),
            ("cop_right_in_world_m", e.cop_right_in_world_m),
            ("dcm_desired_in_world_m", p.dcm_desired_in_world_m),
            ("cop_desired_in_world_m", p.cop_desired_in_world_m),
            ("next_foothold_in_world_m", p.next_foothold_in_world_m),
        )
        for name, source in pairs:
            if v[name].shape != source.shape:
                raise TelemetryError(
                    f"telemetry field {name} has shape {v[name].shape}, state {source.shape}: "
                    f"schema built for {self.schema.joint_count} joints, "
                    f"{self.schema.chain_count} chains"
                )
        # An array that already is the record's view (see state_in_record) needs no copy.
        self._arrays = tuple((v[name], src) for name, src in pairs if src is not v[name])
        self._bound_state = state
        self._bound_command = command
