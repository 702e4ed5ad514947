"""The one exception hierarchy of the ``host`` package."""

from __future__ import annotations


class HostError(Exception):
    """Base of every error raised by ``host``."""


class EndpointError(HostError, ValueError):
    """A Zenoh endpoint or robot name the host was given is not acceptable (value named)."""


class SessionError(HostError):
    """A Zenoh session could not be opened on the endpoints named."""


class RecordingError(HostError):
    """An MCAP recording cannot be written or read (file, channel or record named)."""


class StreamError(HostError):
    """A telemetry stream broke a contract the host relies on (key and record named)."""
