"""Errors of the assembled robot simulator; part of the :class:`sim_bus.errors.SimBusError` tree."""

from __future__ import annotations

from sim_bus.errors import SimBusError


class RobotSimError(SimBusError):
    """The robot simulator or its server was misconfigured or misused; the message names what
    (the config field, chain, joint or endpoint)."""
