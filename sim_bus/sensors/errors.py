"""Errors of the emulated CAN sensors; part of the :class:`sim_bus.errors.SimBusError` tree."""

from __future__ import annotations

from sim_bus.errors import SimBusError


class SensorSimError(SimBusError):
    """An emulated sensor node or the SLCAN pty server was misconfigured or failed.

    The message names the node (``imu``, ``ft_left``, ``ft_right``), the frame ID or the pty.
    """
