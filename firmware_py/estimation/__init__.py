"""State estimation and push detection for the 200 Hz cycle.

:class:`StateEstimator` (implements :class:`firmware_py.runtime.interfaces.Estimator`) runs,
each cycle: the IMU attitude filter (:mod:`.attitude`), foot contacts with hysteresis
(:mod:`.contact`), leg forward kinematics and stance-foot odometry of the floating base
(:mod:`.odometry`), the measured CoP from the ankle F/T wrenches (:mod:`.cop`), the CoM Kalman
filter and the DCM (:mod:`.com_filter`), the external force from the momentum balance
(:mod:`.external_force`), and push detection (:mod:`.push`). Every threshold and noise level is
in :mod:`.config`.
"""

from firmware_py.estimation.config import (
    AttitudeConfig,
    ComFilterConfig,
    ContactConfig,
    EstimatorConfig,
    EstimatorConfigError,
    ExternalForceConfig,
    OdometryConfig,
    PushConfig,
)
from firmware_py.estimation.estimator import StateEstimator

__all__ = [
    "AttitudeConfig",
    "ComFilterConfig",
    "ContactConfig",
    "EstimatorConfig",
    "EstimatorConfigError",
    "ExternalForceConfig",
    "OdometryConfig",
    "PushConfig",
    "StateEstimator",
]
