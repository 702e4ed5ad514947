"""PyBullet's C-level prints to file descriptor 1, kept off the program's stdout.

PyBullet's C code prints ``argv[0]=`` to file descriptor 1 on every connect, past
``sys.stdout`` (and so past any Python-level redirection). The plant connects inside
:func:`c_stdout_silenced`, so a table or a sweep with dozens of plants prints no such line;
commands whose stdout is data also keep any other C output off it
(:func:`sim_bus.robot.stdio.c_stdout_to_stderr`).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator

_LIBC = ctypes.CDLL(None)  # the process's C library (its stdio buffers are PyBullet's too)


@contextlib.contextmanager
def c_stdout_redirected(fd: int) -> Iterator[None]:
    """Point file descriptor 1 at ``fd`` meanwhile. Python's ``sys.stdout`` is flushed before,
    the C library's buffers before and after: with fd 1 a pipe or a file, C's ``stdout`` is
    fully buffered, and a line printed inside would otherwise reach fd 1 after it is back."""
    sys.stdout.flush()
    _LIBC.fflush(None)
    saved = os.dup(1)
    try:
        os.dup2(fd, 1)
        yield
    finally:
        _LIBC.fflush(None)
        os.dup2(saved, 1)
        os.close(saved)


@contextlib.contextmanager
def c_stdout_silenced() -> Iterator[None]:
    """File descriptor 1 to ``os.devnull`` meanwhile."""
    with open(os.devnull, "wb") as null, c_stdout_redirected(null.fileno()):
        yield
