"""``strider sim serve``: emulated DYNAMIXEL chains on ptys or loopback TCP sockets."""

from __future__ import annotations

import argparse
import sys

NAME = ("sim", "serve")
HELP = (
    "serve emulated DYNAMIXEL motor chains (or, with --robot, the whole simulated robot) on "
    "ptys or 127.0.0.1 TCP ports until stopped"
)

EPILOG = """\
motor specification (--motors):
  SPEC  := CHAIN (';' CHAIN)*      one RS-485 chain each: one pty / TCP port each
  CHAIN := GROUP ('+' GROUP)*      several models may share a chain
  GROUP := MODEL ':' IDS           MODEL: a control-table model name (any case) or number
  IDS   := ID (',' ID)*            ID: N or N-M (inclusive), 0..252, once per chain
  examples:
    'H54-200-S500-R:1,2,3;PH54-200-S500-R:4'
    'H54-200-S500-R:1-6;H54-200-S500-R:7-12;H54-200-S500-R:13-18+H42-20-S300-R:19,20'

fault specification (--fault, repeatable):
  KIND:ID[,KEY=VALUE...]   KIND: drop | corrupt | delay | remove | hwerror
  KEY: p (probability per transaction, default 1), next (only the next N transactions),
       ms (delay, for delay), bits (Hardware Error Status bits, for hwerror),
       chain (1-based chain number, needed when the ID is on several chains)
  examples: drop:3,p=0.1   corrupt:5,next=2   delay:4,ms=2   remove:7   hwerror:2,bits=0x20

whole robot (--robot): the PyBullet plant behind the robot description's three chains
(right_leg, left_leg, arms; 4 Mbps, torque off, Return Delay 250) and, with --can-pty, the
IMU and ankle F/T nodes on an SLCAN pty (python-can interface "slcan"); physics paced at
--realtime-factor times the wall clock; stdout: one "NAME ADDRESS" line per chain, then
"can PTY". --motors, --baud, --return-delay, --fault and the other chain options do not apply.

output: one line per chain on stdout, where to connect (a pty path such as /dev/pts/5 for
pyserial or ROBOTIS's PortHandler, or socket://127.0.0.1:PORT for pyserial); a description
on stderr. Runs until SIGINT/SIGTERM (or --duration). The motors' Baud Rate registers are set
to --baud (a pty ignores the rate; wire time is modelled at it).
"""


def configure(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EPILOG
    parser.add_argument("--motors", metavar="SPEC", help="chains and motors (unless --robot)")
    parser.add_argument("--robot", action="store_true", help="serve the whole simulated robot")
    parser.add_argument("--can-pty", action="store_true", help="--robot: sensors on an SLCAN pty")
    parser.add_argument(
        "--realtime-factor", type=float, default=1.0, metavar="X", help="--robot: pace (1)"
    )
    parser.add_argument(
        "--terrain", choices=("flat", "bricks"), default="flat", help="--robot: terrain"
    )
    parser.add_argument(
        "--rotors", choices=("lumped", "corrected"), default="lumped",
        help="--robot: corrected cancels the lumped rotor inertia's fake whole-body momentum "
        "(the plant then moves as the firmware's armature model, which strider run uses, says)",
    )
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--pty", action="store_true", help="one pty per chain (the default)")
    where.add_argument(
        "--tcp", type=int, metavar="PORT", help="chain k listens on 127.0.0.1:PORT+k-1"
    )
    parser.add_argument(
        "--baud", type=int, default=1_000_000, metavar="BPS", help="bit rate (default 1000000)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of noise and faults (0)")
    parser.add_argument(
        "--return-delay",
        type=int,
        metavar="RAW",
        help="Return Delay Time of every motor, 2 us per unit (default: the table's 250)",
    )
    parser.add_argument("--fault", action="append", default=[], metavar="SPEC", help="a fault")
    parser.add_argument(
        "--wire-delay",
        action="store_true",
        help="hold each reply until the simulated wire would have delivered it",
    )
    parser.add_argument(
        "--undefined-read",
        choices=("zeros", "access-error"),
        default="zeros",
        help="a Read touching undefined bytes (PRO-R 619-620): zeros or Access Error",
    )
    parser.add_argument(
        "--fast-read-unsupported",
        choices=("silence", "instruction-error"),
        default="silence",
        help="how PRO-R motors answer Fast Sync/Bulk Read",
    )
    parser.add_argument(
        "--duration", type=float, metavar="S", help="stop after S seconds (default: run on)"
    )


def run(args: argparse.Namespace) -> int:
    from sim_bus.dxl import BusServer, DeviceConfig, build_chains, parse_fault, parse_motors
    from tools.errors import CliError

    if args.tcp is not None and not 1 <= args.tcp <= 65535:
        raise CliError(f"--tcp {args.tcp}: not a TCP port (1..65535)")
    if args.duration is not None and args.duration <= 0:
        raise CliError(f"--duration {args.duration}: must be > 0 s")
    if args.robot:
        from sim_bus.robot.server import options_from, serve_robot

        return serve_robot(options_from(args))
    if not args.motors:
        raise CliError("--motors SPEC is required (or --robot)")
    specs = parse_motors(args.motors)
    config = DeviceConfig(
        undefined_read=args.undefined_read.replace("-", "_"),
        fast_read_unsupported=args.fast_read_unsupported.replace("-", "_"),
    )
    chains = build_chains(
        specs,
        baud_bps=args.baud,
        seed=args.seed,
        return_delay_raw=args.return_delay,
        config=config,
        faults=[parse_fault(text) for text in args.fault],
    )
    kind = "tcp" if args.tcp is not None else "pty"
    server = BusServer(chains, kind=kind, tcp_port=args.tcp or 0, wire_delay=args.wire_delay)
    for chain, spec, address in zip(chains, specs, server.addresses, strict=True):
        models = sorted({name for name, _ in spec.motors})
        print(
            f"{chain.name}: {address}  {', '.join(models)} IDs {list(spec.ids)} at {args.baud} bps",
            file=sys.stderr,
        )
        print(address)
    sys.stdout.flush()
    server.run(args.duration)
    print("strider sim serve: stopped", file=sys.stderr)
    return 0
