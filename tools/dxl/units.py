"""Values with units on the command line: ``0.5rad``, ``30deg``, ``1.2A``, ``500raw``, ``500``.

A bare number (or one with ``raw``) is a raw register value; a number with a unit is converted
to the item's SI unit (``deg`` -> rad, ``rpm`` -> rad/s, ``mA`` -> A, ``ms`` -> s) and then to
raw by the control table. Values are printed in SI with as many decimals as one raw step needs
(at most 4): ``0.5000 rad``, ``1.21 A``, ``24.0 V``, ``25 degC``.
"""

from __future__ import annotations

import math
import re

from tools.errors import CliError

#: Unit suffix -> (SI unit it converts to, SI per unit).
SUFFIXES: dict[str, tuple[str, float]] = {
    "rad": ("rad", 1.0),
    "deg": ("rad", math.pi / 180.0),
    "rad/s": ("rad/s", 1.0),
    "deg/s": ("rad/s", math.pi / 180.0),
    "rpm": ("rad/s", 2.0 * math.pi / 60.0),
    "rad/s^2": ("rad/s^2", 1.0),
    "A": ("A", 1.0),
    "mA": ("A", 1e-3),
    "V": ("V", 1.0),
    "degC": ("degC", 1.0),
    "s": ("s", 1.0),
    "ms": ("s", 1e-3),
    "us": ("s", 1e-6),
}

_VALUE = re.compile(
    r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z][A-Za-z/^0-9]*)?\s*$"
)


def parse_value(text: str) -> tuple[float, str | None]:
    """``(number, unit)`` of a value; ``unit`` is ``None`` for a raw value (bare or ``raw``).

    Hex raw values (``0x1F``) are accepted too.
    """
    match = None if text.strip().lower().startswith(("0x", "-0x")) else _VALUE.match(text)
    if match is None:
        try:
            return float(int(text.strip(), 0)), None
        except ValueError:
            raise CliError(
                f"{text!r} is not a value: give a number with an optional unit "
                f"({', '.join(SUFFIXES)} or raw), e.g. 0.5rad or 500"
            ) from None
    number, unit = float(match.group(1)), match.group(2)
    if unit in (None, "raw"):
        return number, None
    if unit not in SUFFIXES:
        raise CliError(f"{text!r}: unknown unit {unit!r} (known: {', '.join(SUFFIXES)}, raw)")
    return number, unit


def units_for(si: str) -> list[str]:
    """The suffixes that convert to SI unit ``si`` (``rad`` -> ``rad``, ``deg``)."""
    return [suffix for suffix, (unit, _) in SUFFIXES.items() if unit == si]


def to_si(item_name: str, text: str, item_si: str) -> float | None:
    """The SI value of ``text`` for an item in ``item_si``; ``None`` if ``text`` is raw."""
    number, unit = parse_value(text)
    if unit is None:
        return None
    si, factor = SUFFIXES[unit]
    if not item_si:
        raise CliError(f"{item_name} has no unit: give a raw value, not {text!r}")
    if si != item_si:
        options = ", ".join(units_for(item_si))
        raise CliError(f"{item_name} is in {item_si} (give {options} or raw), not {unit}")
    return number * factor


def raw_of(item_name: str, text: str) -> int:
    """The raw integer of a raw value ``text`` (``500``, ``500raw``, ``0x1F``)."""
    number, _ = parse_value(text)
    if number != int(number):
        raise CliError(f"{item_name}: raw values are whole numbers, not {text!r}")
    return int(number)


def decimals(si_per_raw: float | None) -> int:
    """Decimals that show one raw step, 0..4."""
    if not si_per_raw:
        return 0
    return min(4, max(0, math.ceil(-math.log10(si_per_raw) - 1e-9)))


def format_si(value: float, si: str, si_per_raw: float | None) -> str:
    """``0.5000 rad``: ``value`` [SI] with :func:`decimals` places and the unit."""
    return f"{value:.{decimals(si_per_raw)}f} {si}".rstrip()


def format_value(raw: int, si: str, si_per_raw: float | None, *, raw_only: bool = False) -> str:
    """``0.5000 rad (39945 raw)`` for items with a unit, else the raw number."""
    if raw_only or not si or si_per_raw is None:
        return str(raw)
    return f"{format_si(raw * si_per_raw, si, si_per_raw)} ({raw} raw)"
