"""The in-process Transport: lockstep, replies readable at their simulated arrival time."""

from __future__ import annotations

import pytest

from protocol import dxl
from sim_bus.dxl import DxlSimError, InProcessTransport, build_chains, parse_motors


def link_of(spec: str = "H54-200-S500-R:1-3", **kwargs: object) -> InProcessTransport:
    (chain,) = build_chains(parse_motors(spec), **kwargs)  # type: ignore[arg-type]
    return InProcessTransport(chain)


def test_reply_is_readable_at_once_in_virtual_time() -> None:
    link = link_of(return_delay_raw=0)
    link.write(dxl.build_ping(1))
    buf = bytearray(64)
    assert link.read_into(buf, 14, timeout_s=0.01) == 14
    assert link.now_s == pytest.approx(24 * 10e-6)
    assert dxl.decode_packet(buf[:14]).dxl_id == 1


def test_replies_arrive_one_after_another() -> None:
    link = link_of()  # Return Delay Time 500 us each
    link.write(dxl.build_sync_read(611, 4, [1, 2, 3]))
    buf = bytearray(256)
    assert link.read_into(buf, 1, timeout_s=0.1) == 15  # only the first has arrived
    assert link.read_into(buf, 30, timeout_s=0.1) == 30
    assert link.in_waiting == 0


def test_short_timeout_misses_a_slow_reply_which_stays_queued_until_flushed() -> None:
    link = link_of(return_delay_raw=0)
    link.chain.faults.delay_reply(1, 0.050, next_n=1)
    link.write(dxl.build_ping(1))
    buf = bytearray(64)
    assert link.read_into(buf, 14, timeout_s=0.010) == 0  # timeout
    assert link.now_s == pytest.approx(0.010)
    assert link.read_into(buf, 14, timeout_s=0.100) == 14  # the late reply, stale by now
    link.write(dxl.build_ping(1))
    link.flush_input()
    assert link.read_into(buf, 1, timeout_s=0.1) == 0


def test_small_buffer_reads_part_of_a_reply() -> None:
    link = link_of(return_delay_raw=0)
    link.write(dxl.build_read(1, 611, 12))
    part = bytearray(5)
    assert link.read_into(part, 5, 0.01) == 5
    rest = bytearray(64)
    assert link.read_into(rest, 18, 0.01) == 18
    assert dxl.decode_packet(bytes(part) + bytes(rest[:18])).params[:4] == b"\0\0\0\0"


def test_untimed_transport_and_memoryview_buffers() -> None:
    link = link_of()
    untimed = InProcessTransport(link.chain, timing=False)
    untimed.write(dxl.build_sync_read(611, 4, [1, 2, 3]))
    view = memoryview(bytearray(64))
    assert untimed.read_into(view, 45, 0.0) == 45


def test_closed_transport_refuses_io() -> None:
    link = link_of()
    link.close()
    with pytest.raises(DxlSimError, match="closed"):
        link.write(dxl.build_ping(1))
    with pytest.raises(DxlSimError, match="closed"):
        link.read_into(bytearray(4), 1, 0.0)
