"""The one exception hierarchy of the ``firmware_py`` package."""

from __future__ import annotations


class FirmwareError(Exception):
    """Base of every error raised by ``firmware_py``."""


class ProblemError(FirmwareError, ValueError):
    """A planner or solver problem is malformed (names the field that is wrong)."""
