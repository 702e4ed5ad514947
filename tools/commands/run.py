"""``strider run``: the runtime on the simulated robot (lockstep) or on serial ports."""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from collections.abc import Iterator
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from firmware_py.app import AppConfig

NAME = ("run",)
HELP = (
    "run the 200 Hz runtime: start-up, stand, stop (lockstep simulation by default, or real "
    "time on serial ports); prints a summary"
)

EPILOG = """\
backends:
  --sim (default)            the simulated robot in this process, in lockstep (sim time)
  --port P[,P...] --can SPEC one serial port per chain, in the description's chain order
                             (right_leg,left_leg,arms), CAN sensors e.g. slcan:/dev/ttyACM0;
                             real time on the wall clock
sequence: BOOT -> CHECK (ping, models, settings) -> READY -> STAND; --duration, SIGINT or
SIGTERM stop it: SAFE (damping) -> OFF (torque off). --read-only reads the buses and never
writes a motor (it stays in READY). A start-up problem is reported for every motor and the
run refuses to enable torque (exit 2). Exit 1 if the run ended on a fault.

configuration: frozen defaults, then --config FILE (TOML: [bus] [safety] [executive]
[sensors] [telemetry] [run] [realtime]; unknown keys are errors), then these flags.
"""


def configure(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EPILOG
    backend = parser.add_mutually_exclusive_group()
    backend.add_argument("--sim", action="store_true", help="lockstep simulation (default)")
    backend.add_argument("--port", metavar="P[,P...]", help="serial ports, one per chain")
    parser.add_argument("--can", metavar="SPEC", help="CAN sensor bus with --port")
    parser.add_argument("--read-only", action="store_true", help="never write a motor")
    parser.add_argument("--duration", type=float, metavar="S", help="stop after S seconds")
    parser.add_argument("--seed", type=int, default=0, help="simulator seed (--sim; default 0)")
    parser.add_argument("--config", metavar="FILE", help="TOML overrides of the configuration")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--zenoh-listen", action="append", metavar="EP", help="listen endpoint")
    parser.add_argument("--zenoh-connect", action="append", metavar="EP", help="connect endpoint")
    parser.add_argument("--no-telemetry", action="store_true", help="do not publish telemetry")


def _config(args: argparse.Namespace) -> AppConfig:
    from firmware_py.app import AppConfig, load_config, with_overrides
    from tools.errors import CliError

    config = load_config(args.config) if args.config else AppConfig()
    run: dict[str, object] = {}
    if args.duration is not None:
        if not args.duration > 0:
            raise CliError(f"--duration {args.duration}: must be > 0 s")
        run["duration_s"] = float(args.duration)
    if args.read_only:
        run["read_only"] = True
    telemetry: dict[str, object] = {}
    if args.no_telemetry:
        telemetry["enabled"] = False
    if args.zenoh_listen or args.zenoh_connect:
        telemetry["listen"] = list(args.zenoh_listen or [])
        telemetry["connect"] = list(args.zenoh_connect or [])
    return with_overrides(config, run=run, telemetry=telemetry)


@contextlib.contextmanager
def c_stdout_to_stderr() -> Iterator[None]:
    """What C code writes to file descriptor 1 goes to 2 meanwhile (PyBullet prints its build
    time and ``argv[0]=`` there), so that stdout carries only the summary."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def run(args: argparse.Namespace) -> int:
    from firmware_py.app import Application, PortsBackend
    from protocol.telemetry.codes import RuntimeState
    from tools.errors import CliError

    config = _config(args)
    err = sys.stderr

    def log(line: str) -> None:
        print(line, file=err)

    if args.port:
        if not args.can:
            raise CliError("--port needs --can SPEC (e.g. slcan:/dev/ttyACM0)")
        ports = [p.strip() for p in args.port.split(",") if p.strip()]
        backend = PortsBackend(ports, args.can)
        from protocol.robot import load_robot_description

        chains = load_robot_description().chains
        if len(ports) != len(chains):
            raise CliError(
                f"--port: {len(ports)} port(s) for {len(chains)} chains ({', '.join(chains)})"
            )
        summary = Application(config, backend, log=log).run()
    else:
        if args.can:
            raise CliError("--can is for --port; the simulation has its own CAN channel")
        with c_stdout_to_stderr():
            from tools.run_sim import run_sim

            summary = run_sim(config, seed=args.seed, log=log)
    if args.json:
        print(summary.text(), file=err)
        print(json.dumps(summary.as_json()))
    else:
        print(summary.text())
    clean = not summary.fault and not summary.exceptions and not summary.check_failure
    return 0 if clean and summary.final_state == RuntimeState.OFF.name else 1
