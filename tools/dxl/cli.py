"""The ``dxl`` command: a DYNAMIXEL bus tool for any port (real adapter, pty, socket, loop).

``dxl --port /dev/ttyUSB0 scan``; global options may also follow the subcommand
(``dxl scan --port ...``). Errors (missing or busy port, no reply, CRC error, wrong model,
unknown item, value out of range, the device's own error in words) are printed on one line
without a traceback and exit with status 2; ``scan`` exits 1 when no motor answered.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from tools.dxl import monitor, rw, scan, settings

PROG = "dxl"


def _global_options(parser: argparse.ArgumentParser, *, defaults: bool) -> None:
    """``--port``, ``--baud``, ``--timeout``, ``--model``; sub-parsers keep the main defaults."""

    def default(value: object) -> object:
        return value if defaults else argparse.SUPPRESS

    parser.add_argument(
        "--port",
        default=default(None),
        help="/dev/ttyUSB0, /dev/serial/by-id/..., a pty, socket://HOST:PORT or loop:// (required)",
    )
    parser.add_argument(
        "--baud",
        default=default("1000000"),
        help="bit rate [bit/s], e.g. 1000000 or 1M; scan takes a list: 57600,1000000",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=default(None),
        metavar="S",
        help="reply slack beyond the wire time [s] (default: 2 x the adapter's latency timer "
        "+ 2 ms, at least 20 ms; 10 ms per ping in scan)",
    )
    parser.add_argument(
        "--model",
        default=default(None),
        help="expected model (e.g. H54-200-S500-R): fail unless the motor is one",
    )


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``dxl`` and its subcommands."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="DYNAMIXEL Protocol 2.0 bus tool: scan, read, write, dump, monitor, configure.",
    )
    _global_options(parser, defaults=True)
    common = argparse.ArgumentParser(add_help=False)
    _global_options(common, defaults=False)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in (scan, rw, settings, monitor):
        module.register(commands, common)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``dxl``; returns the exit status (0 ok, 1 nothing found / declined, 2 error)."""
    from firmware_py.errors import FirmwareError
    from protocol.errors import ProtocolError
    from tools.errors import CliError

    parser = build_parser()
    args = parser.parse_args(argv)
    run = getattr(args, "_run", None)
    if run is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(run(args))
    except (CliError, FirmwareError, ProtocolError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader went away (``dxl dump | head``): stop quietly, as other tools do.
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - Python flushes it at exit
        return 0


if __name__ == "__main__":
    sys.exit(main())
