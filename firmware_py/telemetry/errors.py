"""Errors of the telemetry side of the runtime."""

from __future__ import annotations

from firmware_py.errors import FirmwareError


class TelemetryError(FirmwareError, ValueError):
    """Telemetry was configured wrongly: ring sizes, endpoints, schema and state disagree."""
