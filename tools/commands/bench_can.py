"""``strider bench can``: CAN sensor bus load, codec cost and the reader's drain per cycle."""

from __future__ import annotations

import argparse
import json
import sys

NAME = ("bench", "can")
HELP = (
    "CAN sensor bus: load at 1 Mbit/s (nominal, worst-case stuffing), encode/decode cost per "
    "200 Hz cycle, reader drain on virtual and slcan-over-pty, allocation growth"
)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    parser.add_argument(
        "--imu-rate-hz", type=float, default=None, help="rate of each IMU frame (default 500)"
    )
    parser.add_argument(
        "--ft-rate-hz", type=float, default=None, help="rate of each F/T frame (default 500)"
    )
    parser.add_argument(
        "--bitrate", type=int, default=1_000_000, help="CAN bit rate in bit/s (default 1000000)"
    )
    parser.add_argument(
        "--cycles", type=int, default=2000, help="timed control cycles per figure (default 2000)"
    )
    parser.add_argument(
        "--allocation-cycles",
        type=int,
        default=1000,
        metavar="N",
        help="allocation growth over N and 10 N drained cycles (default 1000)",
    )
    parser.add_argument("--no-slcan", action="store_true", help="skip the slcan-over-pty figures")


def _report(f: dict[str, object]) -> str:
    return "\n".join(
        [
            f"CAN sensor bus at {f['bitrate_bps']} bit/s: IMU frames at {f['imu_rate_hz']:g} Hz, "
            f"F/T frames at {f['ft_rate_hz']:g} Hz",
            f"  {f['frames_per_second']:g} frames/s ({f['frames_per_control_cycle']:g} per 5 ms "
            f"cycle), {f['bits_per_frame_nominal']} bits/frame nominal, "
            f"{f['bits_per_frame_worst_case']} worst-case stuffing",
            f"  bus load {f['bus_load_percent_nominal']:.2f} % nominal, "
            f"{f['bus_load_percent_worst_case']:.2f} % worst case "
            f"({'under' if f['bus_load_under_50_percent'] else 'OVER'} 50 %)",
            f"  per cycle: encode {f['encode_us_per_cycle']:.1f} us "
            f"({f['encode_ratio_to_baseline']:.1f}x struct), decode {f['decode_us_per_cycle']:.1f} "
            f"us ({f['decode_ratio_to_baseline']:.1f}x struct; baseline "
            f"{f['baseline_struct_us_per_cycle']:.1f} us)",
            f"  reader drain, virtual: median {f['drain_virtual_median_us']:.0f} us, "
            f"p99 {f['drain_virtual_p99_us']:.0f} us ({f['frames_per_drain']:g} frames)",
            *(
                [
                    f"  reader drain, slcan over a pty: median {f['drain_slcan_median_us']:.0f} "
                    f"us, p99 {f['drain_slcan_p99_us']:.0f} us "
                    f"({f['frames_per_drain_slcan']:g} frames)",
                    f"  empty slcan recv(0): {f['slcan_empty_poll_us_timeout_0']:.0f} us with "
                    f"timeout=0, {f['slcan_empty_poll_us_default_timeout']:.0f} us with "
                    "python-can's default serial timeout",
                ]
                if "drain_slcan_median_us" in f
                else []
            ),
            f"  allocated blocks growth: {f['allocated_blocks_growth_n_cycles']} over "
            f"{f['allocation_cycles']} cycles, {f['allocated_blocks_growth_10n_cycles']} over "
            f"{10 * f['allocation_cycles']}; python-can keeps "
            f"{f['python_can_blocks_per_message_virtual']:.1f} blocks per Message while held",
        ]
    )


def run(args: argparse.Namespace) -> int:
    from firmware_py.sensors import CanSensorReader, parse_bus_spec
    from protocol.can import FT_RATE_HZ, IMU_RATE_HZ
    from sim_bus.sensors.bench import bench_can
    from tools.errors import CliError

    imu_hz = IMU_RATE_HZ if args.imu_rate_hz is None else args.imu_rate_hz
    ft_hz = FT_RATE_HZ if args.ft_rate_hz is None else args.ft_rate_hz
    if imu_hz <= 0 or ft_hz <= 0 or args.bitrate <= 0:
        raise CliError("--imu-rate-hz, --ft-rate-hz and --bitrate must be > 0")
    if args.cycles < 10 or args.allocation_cycles < 10:
        raise CliError("--cycles and --allocation-cycles must be at least 10")
    figures = bench_can(
        lambda spec: CanSensorReader.open(parse_bus_spec(spec)),
        imu_hz,
        ft_hz,
        args.bitrate,
        args.cycles,
        slcan=not args.no_slcan,
        allocation_cycles=args.allocation_cycles,
    )
    if args.json:
        print(_report(figures), file=sys.stderr)
        print(json.dumps(figures))
    else:
        print(_report(figures))
    return 0
