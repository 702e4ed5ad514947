"""The project-wide push specification: ``--push FORCE@WHEN[:DIR][/DURATION]``.

- ``FORCE``: newtons, a finite number >= 0.
- ``WHEN``: seconds from the start (``2.5``), or ``sK:P``, the single support of step ``K``
  (1-based) at phase ``P`` in [0, 1].
- ``DIR`` (default ``x``): ``x``, ``-x``, ``y``, ``-y`` (world frame: x forward, y left), or an
  angle in degrees counter-clockwise from +x (``45``, ``-90``).
- ``DURATION`` (default 0.1): seconds, > 0.

Examples: ``100@s3:0.5:x/0.1``, ``50@2.4``, ``80@s2:0.7:-y``, ``120@s3:0.2:135/0.05``.
Shared by ``strider lip walk`` and ``strider sim walk``; standard library only.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from tools.errors import CliError

DEFAULT_DURATION_S = 0.1
NAMED_DIRECTIONS_DEG = {"x": 0.0, "+x": 0.0, "-x": 180.0, "y": 90.0, "+y": 90.0, "-y": -90.0}


@dataclass(frozen=True, slots=True)
class TimeOnset:
    """A push starting ``time_s`` seconds after the start of the walk."""

    time_s: float


@dataclass(frozen=True, slots=True)
class StepPhaseOnset:
    """A push starting at ``phase`` in [0, 1] of the single support of ``step`` (1-based)."""

    step: int
    phase: float


@dataclass(frozen=True, slots=True)
class PushSpec:
    """One parsed ``--push``.

    Attributes:
        force_n: magnitude [N].
        onset: when it starts.
        direction_deg: direction in the world frame, counter-clockwise from +x [deg].
        duration_s: how long it is held [s].
        text: the specification as given.
    """

    force_n: float
    onset: TimeOnset | StepPhaseOnset
    direction_deg: float = 0.0
    duration_s: float = DEFAULT_DURATION_S
    text: str = ""

    @property
    def direction_rad(self) -> float:
        """Direction [rad]."""
        return math.radians(self.direction_deg)

    @property
    def impulse_ns(self) -> float:
        """``force * duration`` [N s]."""
        return self.force_n * self.duration_s


def parse_push(text: str) -> PushSpec:
    """Parse one specification; :class:`CliError` names the part that is wrong."""
    where = f"--push {text!r}"
    if text.count("@") != 1:
        raise CliError(f"{where}: expected FORCE@WHEN[:DIR][/DURATION] with exactly one '@'")
    force_text, rest = text.split("@")
    force = _number(where, "FORCE", force_text)
    if force < 0.0:
        raise CliError(f"{where}: FORCE {force_text!r} must be >= 0 N")
    duration = DEFAULT_DURATION_S
    if "/" in rest:
        rest, duration_text = rest.rsplit("/", 1)
        duration = _number(where, "DURATION", duration_text)
        if duration <= 0.0:
            raise CliError(f"{where}: DURATION {duration_text!r} must be > 0 s")
    parts = rest.split(":")
    if parts[0][:1] in ("s", "S"):
        if len(parts) < 2:
            raise CliError(f"{where}: WHEN {parts[0]!r} needs a phase, as in s3:0.5")
        onset: TimeOnset | StepPhaseOnset = _step_phase(where, parts[0], parts[1])
        direction_parts = parts[2:]
    else:
        time_s = _number(where, "WHEN", parts[0])
        if time_s < 0.0:
            raise CliError(f"{where}: WHEN {parts[0]!r} must be >= 0 s")
        onset = TimeOnset(time_s)
        direction_parts = parts[1:]
    if len(direction_parts) > 1:
        raise CliError(f"{where}: too many ':' parts after WHEN: {':'.join(direction_parts)!r}")
    direction = _direction(where, direction_parts[0]) if direction_parts else 0.0
    return PushSpec(force, onset, direction, duration, text)


def parse_pushes(texts: Iterable[str] | None) -> tuple[PushSpec, ...]:
    """Parse every ``--push`` given (None or empty: no push)."""
    return tuple(parse_push(t) for t in (texts or ()))


def format_push(spec: PushSpec) -> str:
    """The canonical text of a push (``FORCE@WHEN:DIR/DURATION``)."""
    if isinstance(spec.onset, StepPhaseOnset):
        when = f"s{spec.onset.step}:{spec.onset.phase:g}"
    else:
        when = f"{spec.onset.time_s:g}"
    return f"{spec.force_n:g}@{when}:{spec.direction_deg:g}/{spec.duration_s:g}"


def _step_phase(where: str, step_text: str, phase_text: str) -> StepPhaseOnset:
    digits = step_text[1:]
    if not digits.isdigit():
        raise CliError(f"{where}: WHEN step {step_text!r} must be s followed by a step number")
    step = int(digits)
    if step < 1:
        raise CliError(f"{where}: WHEN step {step_text!r} must be >= 1 (steps are 1-based)")
    phase = _number(where, "phase", phase_text)
    if not 0.0 <= phase <= 1.0:
        raise CliError(f"{where}: phase {phase_text!r} must be in [0, 1]")
    return StepPhaseOnset(step, phase)


def _direction(where: str, text: str) -> float:
    named = NAMED_DIRECTIONS_DEG.get(text.strip().lower())
    if named is not None:
        return named
    try:
        return _number(where, "DIR", text)
    except CliError:
        raise CliError(
            f"{where}: DIR {text!r} must be x, -x, y, -y or an angle in degrees"
        ) from None


def _number(where: str, part: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CliError(f"{where}: {part} {text!r} is not a number") from None
    if not math.isfinite(value):
        raise CliError(f"{where}: {part} {text!r} must be finite")
    return value
