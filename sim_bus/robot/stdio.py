"""Keeping stdout machine-readable while PyBullet is in use.

PyBullet's C code prints ``argv[0]=`` to file descriptor 1 on every connect, past
``sys.stdout``. Commands whose stdout is data (endpoint lines, one ``--json`` object) build
their plants inside :func:`c_stdout_to_stderr`.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator


@contextlib.contextmanager
def c_stdout_to_stderr() -> Iterator[None]:
    """Point file descriptor 1 at 2 meanwhile (Python's ``sys.stdout`` is flushed first)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
