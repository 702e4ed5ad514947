"""The real-time server: TCP endpoint, wire-delay release times, idle flush, clean shutdown."""

from __future__ import annotations

import time

import pytest
import serial

from protocol import dxl
from sim_bus.dxl import BusServer, ServerError, build_chains, parse_motors
from sim_bus.dxl.server import release_offsets

DEADLINE_S = 2.0


def read_packets(port: serial.Serial, count: int) -> list[dxl.Packet]:
    parser = dxl.StreamParser()
    out: list = []
    end = time.monotonic() + DEADLINE_S
    while len(out) < count and time.monotonic() < end:
        out += [p for p in parser.feed(port.read(4096)) if isinstance(p, dxl.Packet)]
    return out


def test_tcp_endpoint_serves_pyserial_socket_clients() -> None:
    chains = build_chains(parse_motors("H54-200-S500-R:1,2;PH54-200-S500-R:3"))
    with BusServer(chains, kind="tcp") as server:
        first, second = server.addresses
        assert first.startswith("socket://127.0.0.1:") and second != first
        port = serial.serial_for_url(second, timeout=0.05)
        port.write(dxl.build_ping(3))
        (reply,) = read_packets(port, 1)
        assert (reply.dxl_id, reply.params[:2]) == (3, (2020).to_bytes(2, "little"))
        intruder = serial.serial_for_url(second, timeout=DEADLINE_S)  # one master per bus
        with pytest.raises(serial.SerialException):
            intruder.read(1)
        port.write(dxl.build_ping(3))
        assert len(read_packets(port, 1)) == 1
        intruder.close()
        port.close()


def test_tcp_disconnect_drops_a_half_sent_packet() -> None:
    (chain,) = build_chains(parse_motors("H54-200-S500-R:1"))
    with BusServer([chain], kind="tcp") as server:
        port = serial.serial_for_url(server.addresses[0], timeout=0.05)
        port.write(dxl.build_ping(1)[:4])
        port.close()
        end = time.monotonic() + DEADLINE_S
        while time.monotonic() < end:
            with server.lock:
                if chain.discards:
                    break
            time.sleep(0.005)
        with server.lock:
            assert [d.reason for d in chain.discards] == [dxl.DiscardReason.TRUNCATED]
        again = serial.serial_for_url(server.addresses[0], timeout=0.05)
        again.write(dxl.build_ping(1))
        assert len(read_packets(again, 1)) == 1
        again.close()


def test_release_offsets_follow_the_simulated_wire() -> None:
    (chain,) = build_chains(parse_motors("H54-200-S500-R:1-3"))  # 500 us return delay each
    transactions = chain.process(dxl.build_sync_read(611, 12, [1, 2, 3]))
    immediate = release_offsets(transactions, chain.baud_bps, wire_delay=False)
    assert [t for t, _ in immediate] == [0.0, 0.0, 0.0]
    timed = release_offsets(transactions, chain.baud_bps, wire_delay=True)
    assert [t for t, _ in timed] == pytest.approx([730e-6, 1460e-6, 2190e-6])
    assert b"".join(d for _, d in timed) == b"".join(r.data for r in transactions[0].replies)


def test_partial_packet_is_dropped_after_the_inter_byte_timeout() -> None:
    (chain,) = build_chains(parse_motors("H54-200-S500-R:1"))
    with BusServer([chain], poll_s=0.001) as server:
        port = serial.Serial(server.addresses[0], timeout=0.05)
        port.write(dxl.build_ping(1)[:6])
        end = time.monotonic() + DEADLINE_S
        while time.monotonic() < end:
            with server.lock:
                if chain.discards:
                    break
            time.sleep(0.005)
        with server.lock:
            assert [d.reason for d in chain.discards] == [dxl.DiscardReason.TRUNCATED]
        port.write(dxl.build_ping(1))
        assert len(read_packets(port, 1)) == 1
        port.close()


def test_models_advance_in_real_time_and_stop_cleanly() -> None:
    (chain,) = build_chains(parse_motors("H54-200-S500-R:1"))
    server = BusServer([chain], poll_s=0.002).start()
    time.sleep(0.05)
    assert server.running
    server.stop()
    assert not server.running
    assert server.model_steps + server.skipped_steps >= 40
    assert chain.devices[0].motor.time_s == pytest.approx(server.model_steps * 1e-3)
    server.stop()  # idempotent


def test_bad_server_arguments() -> None:
    with pytest.raises(ServerError, match="no chains"):
        BusServer([])
    chains = build_chains(parse_motors("H54-200-S500-R:1"))
    with BusServer(chains, kind="tcp") as server:
        port = int(server.addresses[0].rsplit(":", 1)[1])
        with pytest.raises(ServerError, match=str(port)):
            BusServer(chains, kind="tcp", tcp_port=port)
