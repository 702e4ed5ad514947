"""Keeping stdout machine-readable while PyBullet is in use.

PyBullet's C code prints to file descriptor 1, past ``sys.stdout`` (the plant silences its
connect's ``argv[0]=``, :mod:`sim_bus.plant.stdio`). Commands whose stdout is data (endpoint
lines, one ``--json`` object) build their plants inside :func:`c_stdout_to_stderr`.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

from sim_bus.plant.stdio import c_stdout_redirected


@contextlib.contextmanager
def c_stdout_to_stderr() -> Iterator[None]:
    """Point file descriptor 1 at 2 meanwhile (Python's ``sys.stdout`` is flushed first)."""
    with c_stdout_redirected(2):
        yield
