"""The one exception hierarchy of the ``protocol`` package.

Every error raised by ``protocol`` derives from :class:`ProtocolError`. Errors about bytes carry
the bytes (``data``) and, where known, the device ID (``dxl_id``) and the byte offset, so that a
message names exactly what was wrong.
"""

from __future__ import annotations


class ProtocolError(Exception):
    """Base of every error raised by the ``protocol`` package."""

    def __init__(
        self,
        message: str,
        *,
        dxl_id: int | None = None,
        data: bytes | None = None,
        offset: int | None = None,
    ) -> None:
        super().__init__(message)
        self.dxl_id = dxl_id
        self.data = bytes(data) if data is not None else None
        self.offset = offset


class ConfigError(ProtocolError):
    """A data file (control table, robot description, schema) is malformed.

    The message names the file and the key that is wrong.
    """
