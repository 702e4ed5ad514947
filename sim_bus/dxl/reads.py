"""Group instructions on a chain: Sync/Bulk Write, Sync/Bulk Read and their Fast variants.

* Sync/Bulk Write: every listed motor that hears the bus executes its write; nobody replies.
* Sync/Bulk Read: each listed motor answers with an ordinary status, strictly in list order,
  after its own Return Delay Time. A motor that is missing, unplugged, at Status Return Level
  0 or whose reply is dropped stalls every motor after it: they wait for a status packet that
  never comes (as ROBOTIS describes real hardware, DynamixelSDK#364).
* Fast Sync/Bulk Read: one combined packet (``protocol.dxl.build_fast_reply``: ID 0xFE, one
  ``ERR ID DATA CRC`` segment per motor, running CRCs, no stuffing). Each motor appends its
  segment after the previous one, so the packet ends where the first missing, silent or
  dropped motor would have started: a truncated packet whose final CRC cannot match. A motor
  without fast reads (PRO-R) breaks the packet there too, and answers an ordinary Instruction
  Error status after it if its ``fast_read_unsupported`` is ``"instruction_error"``. A segment
  whose read failed (e.g. Access Error) carries the ERR byte and zero data of the asked length.
  Only the first contributor's Return Delay Time counts unless ``fast_delay_compounds``.
  A combined reply whose LEN would pass 1024 (the Python SDK's limit, which the codec
  enforces) is not sent at all.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from protocol.dxl import DxlArgumentError, ErrorNumber, SyncRead, build_fast_reply
from sim_bus.dxl.faults import NO_FAULT
from sim_bus.dxl.wire import FAST_REPLY_OVERHEAD, WireClock

if TYPE_CHECKING:
    from sim_bus.dxl.chain import Chain

#: The Status Return Level at which reads are answered.
READ_LEVEL = 1


def group_write(chain: Chain, items: list[tuple[int, int, bytes]]) -> None:
    """``(id, address, data)`` writes executed without replies."""
    listening = chain._hearing()
    for dxl_id, address, data in items:
        for device in listening.get(dxl_id, ()):
            if not chain.decide(device).absent:
                device.write(address, data)


def sync_write(chain: Chain, address: int, items: tuple[tuple[int, bytes], ...]) -> None:
    """A Sync Write's ``(id, data)`` items at ``address``: :func:`group_write`."""
    listening = chain._hearing()
    decide, idle = chain.decide, chain.faults.idle  # idle: every decision is NO_FAULT
    for dxl_id, data in items:
        for device in listening.get(dxl_id, ()):
            if idle or not decide(device).absent:
                device.write(address, data)


def sync_read(chain: Chain, wire: WireClock, command: SyncRead) -> None:
    """A (not fast) Sync Read: :func:`group_read` of its IDs, a motor without fault rules
    answering through :meth:`Device.read_reply` (the same reply, without the intermediates)."""
    listening = chain._hearing()
    address, length = command.address, command.length
    idle = chain.faults.idle  # then every decision is NO_FAULT
    for dxl_id in command.ids:
        devices = listening.get(dxl_id)
        if not devices:
            return  # nobody answers: the rest of the chain waits for ever
        device = devices[0]
        decision = NO_FAULT if idle else chain.decide(device)
        if decision is NO_FAULT:
            reply = device.read_reply(address, length, dxl_id)
            if reply is None:
                return  # Status Return Level 0: silent
            wire.reply(dxl_id, reply, device.return_delay_s)
            continue
        if decision.absent:
            return
        outcome = device.read(address, length)
        if not chain.send(wire, device, dxl_id, outcome, decision, READ_LEVEL):
            return


def group_read(
    chain: Chain, wire: WireClock, items: list[tuple[int, int, int]], fast: bool
) -> None:
    """Answer ``(id, address, length)`` reads in list order (see the module docstring)."""
    if fast:
        _fast_read(chain, wire, items)
        return
    listening = chain._hearing()
    for dxl_id, address, length in items:
        devices = listening.get(dxl_id)
        if not devices:
            return  # nobody answers: the rest of the chain waits for ever
        device = devices[0]
        decision = chain.decide(device)
        if decision.absent:
            return
        outcome = device.read(address, length)
        if not chain.send(wire, device, dxl_id, outcome, decision, READ_LEVEL):
            return


def _fast_read(chain: Chain, wire: WireClock, items: list[tuple[int, int, int]]) -> None:
    listening = chain._hearing()
    segments: list[tuple[int, int, bytes]] = []
    corrupt: list[int] = []
    refusals = []
    delay = pauses = 0.0
    broken = False
    for dxl_id, address, length in items:
        devices = listening.get(dxl_id)
        decision = chain.decide(devices[0]) if devices else None
        if not devices or decision is None or decision.absent:
            broken = True
            continue
        device = devices[0]
        if not device.fast_read:
            broken = True
            if device.config.fast_read_unsupported == "instruction_error":
                refusals.append((device, decision))
            continue
        if broken:
            continue
        outcome = device.read(address, length)
        if device.status_return_level < READ_LEVEL or decision.drop:
            broken = True
            continue
        data = outcome.data if len(outcome.data) == length else bytes(length)
        if decision.corrupt:
            corrupt.append(len(segments))
        if segments:
            pauses += decision.delay_s + (
                device.return_delay_s if chain.fast_delay_compounds else 0.0
            )
        else:
            delay = device.return_delay_s + decision.delay_s
        segments.append((dxl_id, outcome.error, data))
    packet = _packet(chain, segments, items, corrupt) if segments else b""
    if packet:
        wire.reply(0xFE, packet, delay, pauses)
    for device, decision in refusals:
        outcome = device.status(ErrorNumber.INSTRUCTION)
        chain.send(wire, device, device.dxl_id, outcome, decision, READ_LEVEL)


def _packet(
    chain: Chain,
    segments: list[tuple[int, int, bytes]],
    items: list[tuple[int, int, int]],
    corrupt: list[int],
) -> bytes:
    """The combined reply, cut after the last contributor if the list is not complete."""
    placeholders = [(i, 0, bytes(n)) for i, _, n in items[len(segments) :]]
    try:
        full = build_fast_reply(segments + placeholders)
    except DxlArgumentError:
        return b""  # LEN past 1024: receivers drop such packets; the emulator sends none
    starts = [FAST_REPLY_OVERHEAD]
    for _, _, data in segments:
        starts.append(starts[-1] + len(data) + 4)
    packet = full[: starts[-1]]
    for k in corrupt:
        packet = chain.faults.corrupt(packet, starts[k], starts[k + 1])
    return packet
