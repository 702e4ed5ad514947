"""The one exception hierarchy of the ``host`` package."""

from __future__ import annotations


class HostError(Exception):
    """Base of every error raised by ``host``."""
