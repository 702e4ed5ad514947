"""Text specifications of chains of motors and of faults, and building chains from them.

Motors (``strider sim serve --motors``)::

    SPEC  := CHAIN (";" CHAIN)*            one RS-485 chain each, in endpoint order
    CHAIN := GROUP ("+" GROUP)*            motors of several models on one chain
    GROUP := MODEL ":" IDS                 MODEL: a protocol.tables name (any case) or number
    IDS   := ID ("," ID)* with ID := N | N "-" M   (inclusive range, 0..252)

    H54-200-S500-R:1,2,3;PH54-200-S500-R:4
    H54-200-S500-R:1-6;H54-200-S500-R:7-12;H54-200-S500-R:13-18+H42-20-S300-R:19,20

An ID may appear once per chain (the same ID on two chains is fine: separate buses).

Faults (``--fault``, repeatable)::

    KIND ":" ID ("," KEY "=" VALUE)*
    KIND: drop | corrupt | delay | remove | hwerror
    KEY:  p (probability per transaction, default 1), next (only the next N transactions),
          ms (delay in ms, for delay), bits (Hardware Error Status bits, for hwerror),
          chain (1-based chain number; default: the only chain holding ID)

    drop:3,p=0.1    corrupt:5,next=2    delay:4,ms=2    remove:7    hwerror:2,bits=0x20
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from protocol import tables
from protocol.errors import ProtocolError
from sim_bus.dxl.chain import Chain
from sim_bus.dxl.config import DeviceConfig
from sim_bus.dxl.device import Device
from sim_bus.dxl.errors import DxlSimError, SpecError
from sim_bus.dxl.faults import FaultInjector, FaultKind

#: Seed-sequence word that separates a chain's fault generator from its motors' (IDs <= 252).
FAULT_STREAM = 1000


@dataclass(frozen=True)
class ChainSpec:
    """One chain: ``(model name, ID)`` per motor, in the order given."""

    motors: tuple[tuple[str, int], ...]

    @property
    def ids(self) -> tuple[int, ...]:
        return tuple(i for _, i in self.motors)


@dataclass(frozen=True)
class FaultSpec:
    kind: FaultKind
    dxl_id: int
    chain: int | None = None
    probability: float = 1.0
    next_n: int | None = None
    delay_s: float = 0.0
    bits: int = 0


def _ids(text: str, where: str) -> list[int]:
    out = []
    for part in text.split(","):
        bounds = part.strip().split("-")
        try:
            low, high = int(bounds[0]), int(bounds[-1])
        except ValueError:
            raise SpecError(f"{where}: {part.strip()!r} is not an ID or ID range") from None
        if len(bounds) > 2 or not 0 <= low <= high <= 252:
            raise SpecError(f"{where}: {part.strip()!r} is not an ID or range within 0..252")
        out += range(low, high + 1)
    return out


def _model_name(text: str, where: str) -> str:
    try:
        return tables.model(int(text) if text.isdigit() else text).name
    except ProtocolError as exc:
        raise SpecError(f"{where}: {exc}") from None


def parse_motors(text: str) -> tuple[ChainSpec, ...]:
    """The chains of a ``--motors`` specification; SpecError naming the bad part."""
    chains = []
    for number, chain_text in enumerate(text.split(";"), start=1):
        motors: list[tuple[str, int]] = []
        for group in chain_text.split("+"):
            where = f"chain {number}, group {group.strip()!r}"
            model_text, sep, ids_text = group.strip().rpartition(":")
            if not sep or not model_text or not ids_text:
                raise SpecError(f"{where}: expected MODEL:IDS, e.g. H54-200-S500-R:1-6")
            name = _model_name(model_text.strip(), where)
            for dxl_id in _ids(ids_text, where):
                if any(dxl_id == other for _, other in motors):
                    raise SpecError(f"{where}: ID {dxl_id} is already on chain {number}")
                motors.append((name, dxl_id))
        chains.append(ChainSpec(tuple(motors)))
    return tuple(chains)


def parse_fault(text: str) -> FaultSpec:
    """One ``--fault`` specification; SpecError naming the bad part."""
    head, *options = text.split(",")
    kind_text, sep, id_text = head.partition(":")
    where = f"fault {text!r}"
    try:
        kind = FaultKind(kind_text.strip().lower())
    except ValueError:
        kinds = ", ".join(k.value for k in FaultKind)
        raise SpecError(f"{where}: kind {kind_text!r} is not one of {kinds}") from None
    if not sep or not id_text.strip().isdigit() or int(id_text) > 252:
        raise SpecError(f"{where}: expected KIND:ID with ID 0..252")
    values: dict[str, float | int] = {}
    parsers = {"p": float, "next": int, "ms": float, "bits": lambda s: int(s, 0), "chain": int}
    for option in options:
        key, sep, value = option.partition("=")
        parse = parsers.get(key.strip())
        if not sep or parse is None:
            raise SpecError(
                f"{where}: option {option!r} is not KEY=VALUE with KEY in {list(parsers)}"
            )
        try:
            values[key.strip()] = parse(value.strip())
        except ValueError:
            raise SpecError(f"{where}: {key.strip()}={value.strip()!r} is not a number") from None
    return FaultSpec(
        kind,
        int(id_text),
        chain=int(values["chain"]) if "chain" in values else None,
        probability=float(values.get("p", 1.0)),
        next_n=int(values["next"]) if "next" in values else None,
        delay_s=float(values.get("ms", 0.0)) * 1e-3,
        bits=int(values.get("bits", 0)),
    )


def build_chains(
    specs: Sequence[ChainSpec],
    *,
    baud_bps: int = 1_000_000,
    seed: int = 0,
    return_delay_raw: int | None = None,
    config: DeviceConfig | None = None,
    faults: Sequence[FaultSpec] = (),
) -> list[Chain]:
    """One :class:`Chain` per spec; motors seeded from ``(seed, chain index, ID)``."""
    chains = []
    for index, spec in enumerate(specs):
        injector = FaultInjector(np.random.default_rng([seed, index, FAULT_STREAM]))
        chain = Chain(baud_bps=baud_bps, faults=injector, name=f"chain {index + 1}")
        for name, dxl_id in spec.motors:
            rng = np.random.default_rng([seed, index, dxl_id])
            try:
                device = Device(
                    name,
                    dxl_id,
                    config=config,
                    rng=rng,
                    baud_bps=baud_bps,
                    return_delay_raw=return_delay_raw,
                )
            except DxlSimError as exc:
                raise SpecError(f"chain {index + 1}, ID {dxl_id}: {exc}") from None
            chain.add(device)
        chains.append(chain)
    for fault in faults:
        _add_fault(chains, specs, fault)
    return chains


def _add_fault(chains: list[Chain], specs: Sequence[ChainSpec], fault: FaultSpec) -> None:
    holding = [k for k, spec in enumerate(specs) if fault.dxl_id in spec.ids]
    if fault.chain is not None:
        if not 1 <= fault.chain <= len(chains) or fault.chain - 1 not in holding:
            raise SpecError(f"fault on ID {fault.dxl_id}: chain {fault.chain} has no such motor")
        holding = [fault.chain - 1]
    if len(holding) != 1:
        what = "no chain" if not holding else f"chains {[k + 1 for k in holding]}"
        raise SpecError(f"fault on ID {fault.dxl_id}: {what} hold that ID; add chain=N")
    chains[holding[0]].faults.add(
        fault.kind,
        fault.dxl_id,
        probability=fault.probability,
        next_n=fault.next_n,
        delay_s=fault.delay_s,
        bits=fault.bits,
    )
