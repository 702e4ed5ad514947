"""The CAN sensor link benchmark behind ``strider bench can``.

Figures, for the sensor rates given (default 500 Hz for every frame, 1 Mbit/s):

* bus load: frames per second, bits per frame nominal and with worst-case stuffing, load [%];
* codec cost per 200 Hz controller cycle (17.5 frames at the default rates): encoding into
  preallocated buffers (what the nodes do) and checked decoding into preallocated arrays (what
  the reader does), against a baseline measured in the same run: ``struct.pack_into`` /
  ``unpack_from`` of the same 8 bytes without scaling, CRC or checks;
* the reader's drain per cycle (median, p99) on a ``virtual`` bus and on ``slcan`` across a pty
  (the :class:`SlcanPtyServer`), with the frames of one cycle waiting on the bus;
* ``sys.getallocatedblocks()`` growth over N and 10 N drained cycles (N = 1 000 by default;
  after warm-up, ``gc.collect()``, ``gc.freeze()``, collector off), and python-can's own blocks
  per Message;
* one empty ``recv(0)`` on slcan with python-can's default serial timeout and with 0.

The reader is passed in (``open_reader(spec)``), so this module never imports ``firmware_py``.
"""

from __future__ import annotations

import gc
import math
import struct
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Protocol

import can
import numpy as np

from protocol.can import LAYOUTS, Sensor, decoder_for, encode, encoder_for, sensor_bus_load
from protocol.can.busload import frame_bits
from sim_bus.sensors.slcan_server import SlcanPtyServer
from sim_bus.sensors.suite import new_virtual_channel

CONTROL_RATE_HZ = 200.0
_VALUES = (0.25, -0.5, 0.75, 0.5)


class Reader(Protocol):
    """What is timed: ``update(cycle)`` drains the bus; ``close()`` releases it."""

    def update(self, cycle: int) -> int: ...

    def close(self) -> None: ...


def _percentile_us(samples_ns: list[int], q: float) -> float:
    return float(np.percentile(np.asarray(samples_ns), q)) / 1e3


class Feeder:
    """Pre-encoded frames (16 counters per ID) sent at the sensor rates, cycle by cycle."""

    def __init__(self, send: Callable[[can.Message], None], imu_hz: float, ft_hz: float) -> None:
        self._send = send
        self._frames = [
            [
                can.Message(
                    arbitration_id=layout.arbitration_id,
                    is_extended_id=False,
                    data=bytearray(encode(layout, _VALUES[: 4 if layout.stream == 2 else 3], k)[0]),
                )
                for k in range(16)
            ]
            for layout in LAYOUTS
        ]
        self._per_cycle = [
            (imu_hz if layout.sensor is Sensor.IMU else ft_hz) / CONTROL_RATE_HZ
            for layout in LAYOUTS
        ]
        self._sent = [0] * len(LAYOUTS)

    def cycle(self, cycle: int) -> None:
        """Send the frames that fall due in control cycle ``cycle``."""
        for stream, rate in enumerate(self._per_cycle):
            due = math.floor((cycle + 1) * rate) - self._sent[stream]
            for _ in range(due):
                self._send(self._frames[stream][self._sent[stream] % 16])
                self._sent[stream] += 1


def codec_figures(frames_per_cycle: float, cycles: int) -> dict[str, float]:
    """Median encode and decode cost of one cycle's frames, and the struct-only baseline."""
    per_cycle = max(1, round(frames_per_cycle))
    buffers = [bytearray(8) for _ in LAYOUTS]
    outputs = [np.zeros(4) for _ in LAYOUTS]
    plan = [LAYOUTS[i % len(LAYOUTS)] for i in range(per_cycle)]
    encoders = [encoder_for(layout) for layout in plan]
    decoders = [decoder_for(layout) for layout in plan]
    raw = struct.Struct("<hhhBB")

    def encode_all() -> None:
        for layout, encoder in zip(plan, encoders, strict=True):
            encoder(layout, _VALUES, 3, buffers[layout.stream])

    def decode_all() -> None:
        for layout, decoder in zip(plan, decoders, strict=True):
            decoder(layout, buffers[layout.stream], outputs[layout.stream])

    def baseline() -> None:
        for layout in plan:
            raw.pack_into(buffers[layout.stream], 0, *raw.unpack_from(buffers[layout.stream]))

    encode_all()
    work = {"encode": encode_all, "decode": decode_all, "baseline": baseline}
    times = {name: _median_ns(function, cycles) for name, function in work.items()}
    return {
        "encode_us_per_cycle": times["encode"] / 1e3,
        "decode_us_per_cycle": times["decode"] / 1e3,
        "baseline_struct_us_per_cycle": times["baseline"] / 1e3,
        "encode_ratio_to_baseline": times["encode"] / times["baseline"],
        "decode_ratio_to_baseline": times["decode"] / times["baseline"],
    }


def _median_ns(work: Callable[[], None], cycles: int) -> float:
    samples = []
    with _collector_off():
        for _ in range(cycles):
            start = time.perf_counter_ns()
            work()
            samples.append(time.perf_counter_ns() - start)
    return float(np.median(samples))


@contextmanager
def _collector_off() -> Iterator[None]:
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def drain_figures(reader: Reader, feeder: Feeder, cycles: int) -> dict[str, float]:
    """Median and p99 of ``reader.update`` with one cycle's frames waiting; frames per drain."""
    samples, frames = [], 0
    with _collector_off():
        for cycle in range(cycles):
            feeder.cycle(cycle)
            start = time.perf_counter_ns()
            frames += reader.update(cycle)
            samples.append(time.perf_counter_ns() - start)
    return {
        "median_us": _percentile_us(samples, 50),
        "p99_us": _percentile_us(samples, 99),
        "frames_per_drain": frames / cycles,
    }


def allocation_growth(reader: Reader, feeder: Feeder, cycles: int = 1_000) -> tuple[int, int]:
    """Allocated-block growth over ``cycles`` and then ``10 * cycles`` fed and drained cycles."""

    def run(first: int, count: int) -> None:
        for cycle in range(first, first + count):
            feeder.cycle(cycle)
            reader.update(cycle)

    run(0, 300)
    gc.collect()
    gc.freeze()
    with _collector_off():
        run(300, 100)  # refill the interpreter's free lists that collect() emptied
        start = sys.getallocatedblocks()
        run(400, cycles)
        growth_n = sys.getallocatedblocks() - start
        start = sys.getallocatedblocks()
        run(400 + cycles, 10 * cycles)
        growth_10n = sys.getallocatedblocks() - start
    gc.unfreeze()
    return growth_n, growth_10n


def blocks_per_message(send: Callable[[can.Message], None], bus: can.BusABC) -> float:
    """Blocks python-can keeps per frame it delivers (messages held, then released)."""
    message = can.Message(arbitration_id=0x100, is_extended_id=False, data=bytearray(8))
    held: list[can.Message | None] = [None] * 500
    gc.collect()
    start = sys.getallocatedblocks()
    for index in range(len(held)):
        send(message)
        held[index] = bus.recv(1.0)
    return (sys.getallocatedblocks() - start) / len(held)


def empty_poll_us(channel: str, serial_timeout_s: float | None, polls: int = 20) -> float:
    """Mean cost of ``recv(0)`` on an idle slcan bus with the given serial timeout."""
    options = {} if serial_timeout_s is None else {"timeout": serial_timeout_s}
    bus = can.Bus(interface="slcan", channel=channel, sleep_after_open=0, **options)
    try:
        start = time.perf_counter_ns()
        for _ in range(polls):
            bus.recv(0)
        return (time.perf_counter_ns() - start) / polls / 1e3
    finally:
        bus.shutdown()


def bus_load_figures(imu_hz: float, ft_hz: float, bitrate_bps: int) -> dict[str, object]:
    load = sensor_bus_load(imu_hz, ft_hz, bitrate_bps)
    return {
        "bitrate_bps": bitrate_bps,
        "imu_rate_hz": imu_hz,
        "ft_rate_hz": ft_hz,
        "frames_per_second": load.frames_per_second,
        "frames_per_control_cycle": load.frames_per_second / CONTROL_RATE_HZ,
        "bits_per_frame_nominal": frame_bits(worst_case=False),
        "bits_per_frame_worst_case": frame_bits(worst_case=True),
        "bus_load_percent_nominal": load.percent_nominal,
        "bus_load_percent_worst_case": load.percent_worst_case,
        "bus_load_under_50_percent": load.percent_worst_case < 50.0,
    }


def bench_can(
    open_reader: Callable[[str], Reader],
    imu_hz: float,
    ft_hz: float,
    bitrate_bps: int = 1_000_000,
    cycles: int = 2000,
    slcan: bool = True,
    allocation_cycles: int = 1_000,
) -> dict[str, object]:
    """Every figure of the module docstring, as one flat dictionary (keys carry units)."""
    figures = bus_load_figures(imu_hz, ft_hz, bitrate_bps)
    figures.update(codec_figures(float(figures["frames_per_control_cycle"]), cycles))  # type: ignore[arg-type]
    channel = new_virtual_channel("bench-can")
    sim_side = can.Bus(interface="virtual", channel=channel)
    reader = open_reader(f"virtual:{channel}")
    try:
        drain = drain_figures(reader, Feeder(sim_side.send, imu_hz, ft_hz), cycles)
        feeder = Feeder(sim_side.send, imu_hz, ft_hz)
        growth_n, growth_10n = allocation_growth(reader, feeder, allocation_cycles)
        probe = can.Bus(interface="virtual", channel=channel)
        try:
            figures["python_can_blocks_per_message_virtual"] = blocks_per_message(
                sim_side.send, probe
            )
        finally:
            probe.shutdown()
    finally:
        reader.close()
        sim_side.shutdown()
    figures["drain_virtual_median_us"] = drain["median_us"]
    figures["drain_virtual_p99_us"] = drain["p99_us"]
    figures["frames_per_drain"] = drain["frames_per_drain"]
    figures["allocation_cycles"] = allocation_cycles
    figures["allocated_blocks_growth_n_cycles"] = growth_n
    figures["allocated_blocks_growth_10n_cycles"] = growth_10n
    if slcan:
        figures.update(_slcan_figures(open_reader, imu_hz, ft_hz, cycles))
    return figures


def _slcan_figures(
    open_reader: Callable[[str], Reader], imu_hz: float, ft_hz: float, cycles: int
) -> dict[str, float]:
    with SlcanPtyServer() as server:
        reader = open_reader(f"slcan:{server.tty_path}")
        try:
            server.wait_open(2.0)
            drain = drain_figures(reader, Feeder(server.send, imu_hz, ft_hz), cycles)
        finally:
            reader.close()
        return {
            "drain_slcan_median_us": drain["median_us"],
            "drain_slcan_p99_us": drain["p99_us"],
            "frames_per_drain_slcan": drain["frames_per_drain"],
            "slcan_empty_poll_us_timeout_0": empty_poll_us(server.tty_path, 0.0),
            "slcan_empty_poll_us_default_timeout": empty_poll_us(server.tty_path, None),
        }
