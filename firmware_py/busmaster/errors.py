"""Errors of the bus master: configuration that cannot work, and a refused start-up.

:class:`StartupError` carries every problem found (one :class:`MotorProblem` per motor and
thing wrong), so the operator fixes them all at once instead of one per restart.
"""

from __future__ import annotations

from dataclasses import dataclass

from firmware_py.errors import FirmwareError


class BusMasterError(FirmwareError):
    """Base of the bus master's errors."""


class BusMasterConfigError(BusMasterError, ValueError):
    """The bus master cannot be built as configured (names the chain, motor or field)."""


@dataclass(frozen=True)
class MotorProblem:
    """One thing wrong at start-up: ``dxl_id`` (None for the whole chain), joint, what."""

    chain: str
    dxl_id: int | None
    joint: str
    what: str

    def __str__(self) -> str:
        if self.dxl_id is None:
            return f"chain {self.chain}: {self.what}"
        return f"chain {self.chain}: ID {self.dxl_id} ({self.joint}): {self.what}"


class StartupError(BusMasterError):
    """Start-up refused: torque was not enabled. ``problems`` lists every mismatch found."""

    def __init__(self, problems: tuple[MotorProblem, ...]) -> None:
        self.problems = problems
        ids = sorted({p.dxl_id for p in problems if p.dxl_id is not None})
        lines = "\n".join(f"  - {p}" for p in problems)
        super().__init__(
            f"start-up refused, torque not enabled: {len(problems)} problem(s)"
            f"{' on ID ' + ', '.join(str(i) for i in ids) if ids else ''}:\n{lines}"
        )

    @property
    def ids(self) -> tuple[int, ...]:
        """The motor IDs with at least one problem, ascending."""
        return tuple(sorted({p.dxl_id for p in self.problems if p.dxl_id is not None}))
