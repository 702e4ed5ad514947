"""Fault injection on an emulated chain: seeded, scriptable per motor ID.

A :class:`FaultInjector` holds rules; each rule names a motor ID, a :class:`FaultKind`, a
probability per transaction (drawn from the injector's ``numpy.random.Generator``) and
optionally a count: the rule applies to the next ``next_n`` transactions that address that ID
and then expires (one-shot faults: ``probability=1, next_n=1``). Kinds:

* ``DROP`` — the motor executes the instruction but its reply never reaches the wire (in a
  Sync/Bulk Read the motors after it stall, as on real hardware);
* ``CORRUPT`` — one byte of its reply (seeded position, non-zero XOR) is flipped;
* ``DELAY`` — its reply starts ``delay_s`` [s] later;
* ``REMOVE`` — the motor is off the bus for that transaction (hears and answers nothing);
* ``HARDWARE_ERROR`` — ``bits`` are latched in its Hardware Error Status before it executes.

The chain asks :meth:`FaultInjector.decide` once per transaction for every motor the
instruction addresses; with no rules that costs one dictionary lookup.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from sim_bus.dxl.errors import DxlSimError


class FaultKind(StrEnum):
    DROP = "drop"
    CORRUPT = "corrupt"
    DELAY = "delay"
    REMOVE = "remove"
    HARDWARE_ERROR = "hwerror"


@dataclass
class FaultRule:
    """One rule (see the module docstring); ``remaining`` is ``None`` for no expiry."""

    kind: FaultKind
    dxl_id: int
    probability: float = 1.0
    remaining: int | None = None
    delay_s: float = 0.0
    bits: int = 0


@dataclass(frozen=True, slots=True)
class FaultDecision:
    """What happens to one motor in one transaction."""

    absent: bool = False
    drop: bool = False
    corrupt: bool = False
    delay_s: float = 0.0
    hardware_bits: int = 0


NO_FAULT = FaultDecision()


class FaultInjector:
    """Rules per motor ID and the seeded generator that decides them."""

    def __init__(self, rng: np.random.Generator | int | None = None) -> None:
        self.rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        self._rules: dict[int, list[FaultRule]] = {}
        self.fired: dict[FaultKind, int] = dict.fromkeys(FaultKind, 0)

    def add(
        self,
        kind: FaultKind | str,
        dxl_id: int,
        *,
        probability: float = 1.0,
        next_n: int | None = None,
        delay_s: float = 0.0,
        bits: int = 0,
    ) -> FaultRule:
        """Add a rule; DxlSimError for a probability outside 0..1 or a count below 1."""
        if not 0.0 <= probability <= 1.0:
            raise DxlSimError(f"fault on ID {dxl_id}: probability {probability} outside 0..1")
        if next_n is not None and next_n < 1:
            raise DxlSimError(f"fault on ID {dxl_id}: next_n must be >= 1, got {next_n}")
        if delay_s < 0.0:
            raise DxlSimError(f"fault on ID {dxl_id}: negative delay {delay_s} s")
        rule = FaultRule(FaultKind(kind), dxl_id, probability, next_n, delay_s, bits)
        self._rules.setdefault(dxl_id, []).append(rule)
        return rule

    def drop_reply(
        self, dxl_id: int, *, probability: float = 1.0, next_n: int | None = None
    ) -> FaultRule:
        return self.add(FaultKind.DROP, dxl_id, probability=probability, next_n=next_n)

    def corrupt_reply(
        self, dxl_id: int, *, probability: float = 1.0, next_n: int | None = None
    ) -> FaultRule:
        return self.add(FaultKind.CORRUPT, dxl_id, probability=probability, next_n=next_n)

    def delay_reply(
        self, dxl_id: int, delay_s: float, *, probability: float = 1.0, next_n: int | None = None
    ) -> FaultRule:
        return self.add(
            FaultKind.DELAY, dxl_id, probability=probability, next_n=next_n, delay_s=delay_s
        )

    def remove_motor(
        self, dxl_id: int, *, probability: float = 1.0, next_n: int | None = None
    ) -> FaultRule:
        return self.add(FaultKind.REMOVE, dxl_id, probability=probability, next_n=next_n)

    def hardware_error(
        self, dxl_id: int, bits: int, *, probability: float = 1.0, next_n: int | None = 1
    ) -> FaultRule:
        return self.add(
            FaultKind.HARDWARE_ERROR, dxl_id, probability=probability, next_n=next_n, bits=bits
        )

    def clear(self, dxl_id: int | None = None) -> None:
        """Remove every rule (of ``dxl_id`` only, if given)."""
        if dxl_id is None:
            self._rules.clear()
        else:
            self._rules.pop(dxl_id, None)

    @property
    def idle(self) -> bool:
        """True while no motor has a rule: every :meth:`decide` is ``NO_FAULT`` (no draw)."""
        return not self._rules

    def rules(self, dxl_id: int) -> tuple[FaultRule, ...]:
        """The live rules of ``dxl_id``."""
        return tuple(self._rules.get(dxl_id, ()))

    def decide(self, dxl_id: int) -> FaultDecision:
        """Consume one transaction of every rule of ``dxl_id`` and return what fires."""
        rules = self._rules.get(dxl_id)
        if not rules:
            return NO_FAULT
        absent = drop = corrupt = False
        delay_s, bits = 0.0, 0
        for rule in rules:
            if rule.remaining is not None:
                rule.remaining -= 1
            if rule.probability < 1.0 and self.rng.random() >= rule.probability:
                continue
            self.fired[rule.kind] += 1
            kind = rule.kind
            if kind is FaultKind.DROP:
                drop = True
            elif kind is FaultKind.CORRUPT:
                corrupt = True
            elif kind is FaultKind.REMOVE:
                absent = True
            elif kind is FaultKind.DELAY:
                delay_s += rule.delay_s
            else:
                bits |= rule.bits
        rules[:] = [r for r in rules if r.remaining is None or r.remaining > 0]
        if not (absent or drop or corrupt or delay_s or bits):
            return NO_FAULT
        return FaultDecision(absent, drop, corrupt, delay_s, bits)

    def corrupt(self, data: bytes, start: int = 0, end: int | None = None) -> bytes:
        """``data`` with one byte in ``[start, end)`` XORed with a non-zero seeded value."""
        stop = len(data) if end is None else end
        if stop <= start:
            return data
        at = int(self.rng.integers(start, stop))
        out = bytearray(data)
        out[at] ^= int(self.rng.integers(1, 256))
        return bytes(out)
