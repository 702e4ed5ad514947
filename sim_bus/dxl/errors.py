"""Errors of the emulated DYNAMIXEL bus; part of the :class:`sim_bus.errors.SimBusError` tree.

Device *protocol* errors (Access Error, Data Range Error...) are not exceptions here: an
emulated motor answers them in its status packet, as a real one does. These exceptions are for
the emulator's own users: a bad chain specification, an unknown motor ID, a server that cannot
open its endpoint.
"""

from __future__ import annotations

from sim_bus.errors import SimBusError


class DxlSimError(SimBusError):
    """The emulated DYNAMIXEL bus was misconfigured or misused; the message names what."""


class SpecError(DxlSimError):
    """A ``--motors`` or ``--fault`` specification is malformed; the message names the part."""


class UnknownMotorError(DxlSimError, LookupError):
    """No motor with that ID on the chain."""


class ServerError(DxlSimError):
    """An endpoint (pty or TCP socket) could not be opened, served or closed."""
