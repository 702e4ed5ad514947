"""Optional real-time settings for the runtime process: SCHED_FIFO, CPU affinity, mlockall.

Each setting is tried only when asked for. Without the privilege (not root, no CAP_SYS_NICE /
CAP_IPC_LOCK, a container) the runtime carries on unprivileged: :func:`configure_realtime`
never raises for a refusal and returns a report whose :attr:`~RealtimeReport.message` is the one
line to print.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from dataclasses import dataclass

_MCL_CURRENT = 1
_MCL_FUTURE = 2


@dataclass(frozen=True, slots=True)
class RealtimeConfig:
    """What to ask for. ``None`` / ``False`` leaves a setting alone.

    Attributes:
        fifo_priority: SCHED_FIFO priority 1..99 for the calling process.
        cpus: CPUs to pin the process to (e.g. ``(1,)``, a core kept free of other work).
        lock_memory: ``mlockall(MCL_CURRENT | MCL_FUTURE)``: no page faults in the loop.
    """

    fifo_priority: int | None = None
    cpus: tuple[int, ...] | None = None
    lock_memory: bool = False


@dataclass(frozen=True, slots=True)
class RealtimeReport:
    """What was applied and what was refused (with the reason)."""

    applied: tuple[str, ...]
    refused: tuple[str, ...]

    @property
    def message(self) -> str:
        """One line for the operator."""
        if not self.applied and not self.refused:
            return "real-time: no real-time settings requested"
        text = "real-time: " + (", ".join(self.applied) + " applied" if self.applied else "")
        if self.refused:
            text += ("; " if self.applied else "") + "running without " + "; ".join(self.refused)
        return text


def configure_realtime(config: RealtimeConfig) -> RealtimeReport:
    """Apply ``config`` to the calling process as far as permitted."""
    applied: list[str] = []
    refused: list[str] = []
    if config.fifo_priority is not None:
        name = f"SCHED_FIFO {config.fifo_priority}"
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(config.fifo_priority))
            applied.append(name)
        except (OSError, AttributeError, ValueError) as exc:
            refused.append(f"{name} ({_reason(exc)})")
    if config.cpus is not None:
        name = f"CPU affinity {sorted(config.cpus)}"
        try:
            os.sched_setaffinity(0, set(config.cpus))
            applied.append(name)
        except (OSError, AttributeError, ValueError) as exc:
            refused.append(f"{name} ({_reason(exc)})")
    if config.lock_memory:
        error = _mlockall()
        if error is None:
            applied.append("mlockall")
        else:
            refused.append(f"mlockall ({error})")
    return RealtimeReport(tuple(applied), tuple(refused))


def _mlockall() -> str | None:
    """``None`` on success, else the reason."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        if libc.mlockall(_MCL_CURRENT | _MCL_FUTURE) == 0:
            return None
        return os.strerror(ctypes.get_errno())
    except (OSError, AttributeError) as exc:
        return _reason(exc)


def _reason(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return str(exc) or type(exc).__name__
