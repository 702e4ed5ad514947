"""The application: Strider's runtime built from a configuration and run to a summary.

* :class:`Application` (:mod:`~firmware_py.app.application`) — BOOT -> CHECK (start-up) ->
  READY -> STAND, operator stop -> SAFE -> OFF, the final :class:`RunSummary`;
* :class:`AppConfig` and its sections (:mod:`~firmware_py.app.config`), TOML overrides
  (:mod:`~firmware_py.app.config_file`);
* backends (:mod:`~firmware_py.app.backends`): :class:`SimBackend` (lockstep, the caller's
  transports and ``advance``) and :class:`PortsBackend` (serial ports, real time);
* the stages (:mod:`~firmware_py.app.stages`), the standing plan, the cycle's tail stage, the
  sequencer and the per-cycle figures.
"""

from firmware_py.app.application import Application
from firmware_py.app.backends import PortsBackend, SimBackend
from firmware_py.app.config import AppConfig, AppConfigError, RunConfig, TelemetryConfig
from firmware_py.app.config_file import load_config, parse_config, with_overrides
from firmware_py.app.stages import StageFactory, Stages, standing_stages
from firmware_py.app.summary import ChainSummary, RunSummary

__all__ = [
    "AppConfig",
    "AppConfigError",
    "Application",
    "ChainSummary",
    "PortsBackend",
    "RunConfig",
    "RunSummary",
    "SimBackend",
    "StageFactory",
    "Stages",
    "TelemetryConfig",
    "load_config",
    "parse_config",
    "standing_stages",
    "with_overrides",
]
