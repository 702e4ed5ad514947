"""The one exception hierarchy of the ``sim_bus`` package."""

from __future__ import annotations


class SimBusError(Exception):
    """Base of every error raised by ``sim_bus``."""
