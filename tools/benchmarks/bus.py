"""The emulated bus benchmark behind ``strider bench bus``.

Two kinds of figures:

* Simulated wire time of one 200 Hz bus cycle, computed by the emulator itself (the chains'
  transaction records through :class:`sim_bus.dxl.InProcessTransport`): per chain one Sync
  Write of the 2-byte goal current and one read of the present block, for the 20-motor robot
  on three chains (6 + 6 + 8; chains on separate adapters run in parallel, so the cycle takes
  the slowest chain; ``sequential`` is the sum) and for 20 motors on one chain (the reference
  table of dynamixel.md 4.2), at 1, 3 and 4.5 Mbps, Return Delay Time 0 and 250 (500 us).
  Variants: PRO-R Sync Read 611 x 12 (``pro_r_sr12``), PRO-R Sync Read of Indirect Data
  634 x 10 (``pro_r_sr10_indirect``), P-series Sync Read 574 x 10 (``p_sr10``) and Fast Sync
  Read 574 x 10 (``p_fsr10``). Joints at rest at 0 rad and no current noise, so no reply needs
  byte stuffing (as in the reference table).
* Emulator speed in-process: transactions per second and the cost of one robot bus cycle
  (3 Sync Writes + 3 Sync Reads), against a baseline measured in the same run (the protocol
  stream parser alone reading the same bytes, which any host pays anyway); and the motor /
  joint model: 1 kHz steps per second and the real-time factor for 20 motors in position mode.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from protocol import dxl, tables
from sim_bus.dxl import Chain, DeviceConfig, InProcessTransport, build_chains, parse_motors

BAUDS = (1_000_000, 3_000_000, 4_500_000)
RETURN_DELAYS = (0, 250)
LAYOUTS = {"3chains": (6, 6, 8), "1chain": (20,)}
CYCLE_S = 0.005


@dataclass(frozen=True)
class Variant:
    """One way of running the cycle: model, goal item address, read block, fast or not."""

    model: str
    goal_address: int
    read_address: int
    read_length: int
    fast: bool = False
    indirect: bool = False


VARIANTS = {
    "pro_r_sr12": Variant("H54-200-S500-R", 604, 611, 12),
    "pro_r_sr10_indirect": Variant("H54-200-S500-R", 604, 634, 10, indirect=True),
    "p_sr10": Variant("PH54-200-S500-R", 550, 574, 10),
    "p_fsr10": Variant("PH54-200-S500-R", 550, 574, 10, fast=True),
}


def baud_label(baud_bps: int) -> str:
    """``1mbps``, ``3mbps``, ``4p5mbps``."""
    return f"{baud_bps / 1e6:g}mbps".replace(".", "p")


def robot(
    variant: Variant, sizes: tuple[int, ...], *, baud_bps: int, return_delay_raw: int
) -> list[Chain]:
    """Chains of ``sizes`` motors (IDs 1..20 in order), noise off, joints at rest."""
    first = np.cumsum((1, *sizes))
    text = ";".join(f"{variant.model}:{a}-{a + n - 1}" for a, n in zip(first, sizes, strict=False))
    config = DeviceConfig(current_noise_a=0.0)
    return build_chains(
        parse_motors(text), baud_bps=baud_bps, return_delay_raw=return_delay_raw, config=config
    )


class CycleRunner:
    """Prebuilt packets of one bus cycle on one chain, sent through an in-process wire."""

    def __init__(self, chain: Chain, variant: Variant) -> None:
        self.wire = InProcessTransport(chain)
        ids = chain.ids()
        if variant.indirect:
            address, data = tables.model(variant.model).block("present_indirect").indirect_setup()
            self.wire.write(dxl.build_bulk_write([(i, address, data) for i in ids]))
        self.sync_write = dxl.build_sync_write(variant.goal_address, 2, [(i, b"\0\0") for i in ids])
        self.read = dxl.build_sync_read(
            variant.read_address, variant.read_length, ids, fast=variant.fast
        )
        self.buffer = bytearray(2048)
        self.sizes = (len(self.sync_write), len(self.read))

    def cycle(self) -> tuple[float, int]:
        """One cycle: ``(simulated wire time [s], reply bytes)``."""
        self.wire.flush_input()
        self.wire.write(self.sync_write)
        wire_s = self.wire.last_wire_time_s
        self.wire.write(self.read)
        wire_s += self.wire.last_wire_time_s
        received = self.wire.read_into(self.buffer, len(self.buffer), 1.0)
        return wire_s, received


def wire_figures() -> dict[str, float | int | bool]:
    """Every wire-time figure (keys name variant, layout, baud, return delay and unit)."""
    out: dict[str, float | int | bool] = {}
    for name, variant in VARIANTS.items():
        for layout, sizes in LAYOUTS.items():
            for baud in BAUDS:
                for rdt in RETURN_DELAYS:
                    chains = robot(variant, sizes, baud_bps=baud, return_delay_raw=rdt)
                    runners = [CycleRunner(chain, variant) for chain in chains]
                    results = [r.cycle() for r in runners]
                    times = [wire_s for wire_s, _ in results]
                    key = f"{name}_{layout}_{baud_label(baud)}_rdt{rdt}"
                    out[f"{key}_wire_time_per_cycle_ms"] = max(times) * 1e3
                    out[f"{key}_fits_5ms"] = max(times) < CYCLE_S
                    if len(times) > 1:
                        out[f"{key}_sequential_wire_time_per_cycle_ms"] = sum(times) * 1e3
                    if layout == "1chain" and baud == BAUDS[0] and rdt == 0:
                        sw, request = runners[-1].sizes
                        out[f"{name}_{layout}_sync_write_bytes"] = sw
                        out[f"{name}_{layout}_read_request_bytes"] = request
                        out[f"{name}_{layout}_read_reply_bytes"] = results[-1][1]
    return out


def _median_us(samples: list[int]) -> float:
    return float(np.median(samples)) / 1e3


def speed_figures(cycles: int) -> dict[str, float | int | bool]:
    """Emulator transactions per second, cycle cost vs the parser baseline, model speed."""
    variant = VARIANTS["pro_r_sr12"]
    chains = robot(variant, LAYOUTS["3chains"], baud_bps=BAUDS[0], return_delay_raw=0)
    runners = [CycleRunner(chain, variant) for chain in chains]
    replies = [bytes(r.buffer[: r.cycle()[1]]) for r in runners]
    requests = [r.sync_write + r.read for r in runners]
    emulated, parsed = [], []
    for _ in range(cycles):
        t0 = time.perf_counter_ns()
        for runner in runners:
            runner.cycle()
        t1 = time.perf_counter_ns()
        for request, reply in zip(requests, replies, strict=True):
            dxl.StreamParser().feed(request)
            dxl.StreamParser().feed(reply)
        t2 = time.perf_counter_ns()
        emulated.append(t1 - t0)
        parsed.append(t2 - t1)
    total_s = sum(emulated) * 1e-9
    model_chains = robot(variant, LAYOUTS["3chains"], baud_bps=BAUDS[0], return_delay_raw=0)
    for chain in model_chains:
        for device in chain.devices:
            device.memory.set("torque_enable", 1)
            device.memory.set("goal_position", 10000)
    model_cycles = max(10, cycles // 10)
    t0 = time.perf_counter_ns()
    for _ in range(model_cycles):
        for chain in model_chains:
            chain.advance(CYCLE_S)
    model_s = (time.perf_counter_ns() - t0) * 1e-9
    motors = sum(LAYOUTS["3chains"])
    cycle_us = _median_us(emulated)
    baseline_us = _median_us(parsed)
    return {
        "cycles": cycles,
        "transactions_per_second": 2 * len(runners) * cycles / total_s,
        "emulator_cycle_median_us": cycle_us,
        "parser_baseline_cycle_median_us": baseline_us,
        "emulator_over_parser_ratio": cycle_us / baseline_us,
        "bus_cycles_per_second": cycles / total_s,
        "bus_realtime_factor": cycles / total_s * CYCLE_S,
        "model_steps_per_second": motors * model_cycles * CYCLE_S * 1000.0 / model_s,
        "model_realtime_factor": model_cycles * CYCLE_S / model_s,
    }


def run_benchmark(cycles: int = 2000) -> dict[str, float | int | bool]:
    """All figures, wire time first."""
    return {**wire_figures(), **speed_figures(cycles)}


def format_report(figures: dict[str, float | int | bool]) -> str:
    """Human-readable tables of the figures."""
    lines = ["simulated wire time per 200 Hz cycle (SW goal current + read present), ms"]
    lines.append(
        f"{'variant':22s}{'baud':>9s}{'rdt':>5s}{'3 chains':>10s}{'sum':>8s}{'1 chain':>9s}"
    )
    for name in VARIANTS:
        for baud in BAUDS:
            for rdt in RETURN_DELAYS:
                label = f"{baud_label(baud)}_rdt{rdt}"
                three = figures[f"{name}_3chains_{label}_wire_time_per_cycle_ms"]
                total = figures[f"{name}_3chains_{label}_sequential_wire_time_per_cycle_ms"]
                one = figures[f"{name}_1chain_{label}_wire_time_per_cycle_ms"]
                lines.append(
                    f"{name:22s}{baud / 1e6:>8g}M{rdt:>5d}{three:>10.3f}{total:>8.3f}{one:>9.3f}"
                )
    f = figures
    lines += [
        f"emulator in-process ({f['cycles']} robot cycles of 3 SW + 3 SR, 20 PRO-R motors): "
        f"{f['transactions_per_second']:.0f} transactions/s, cycle median "
        f"{f['emulator_cycle_median_us']:.0f} us = {f['emulator_over_parser_ratio']:.1f}x the "
        f"parser-only baseline ({f['parser_baseline_cycle_median_us']:.0f} us), "
        f"bus real-time factor {f['bus_realtime_factor']:.1f}",
        f"motor/joint model: {f['model_steps_per_second']:.0f} 1-kHz steps/s, real-time factor "
        f"{f['model_realtime_factor']:.1f} for 20 motors in position mode",
    ]
    return "\n".join(lines)
