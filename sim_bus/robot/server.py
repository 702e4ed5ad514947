"""Entry point of ``strider sim serve --robot`` (and ``python -m sim_bus.robot.server``).

:func:`serve_robot` builds a :class:`sim_bus.robot.realtime.RobotServer` from
:class:`ServeOptions`, prints one line per endpoint on ``out``, ``NAME ADDRESS``::

    right_leg /dev/pts/5
    left_leg /dev/pts/6
    arms /dev/pts/7
    can /dev/pts/8                 (with --can-pty: python-can interface "slcan")

(``socket://127.0.0.1:PORT`` instead of the pty paths with ``--tcp BASEPORT``; chain *k*,
0-based in that order, listens on BASEPORT + k), flushes, serves until SIGINT/SIGTERM or
``--duration`` and prints a summary (simulated and wall time, skipped steps) on ``err``.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, TextIO

from sim_bus.plant.config import PlantConfig
from sim_bus.robot.config import RobotSimConfig, TerrainName
from sim_bus.robot.errors import RobotSimError
from sim_bus.robot.realtime import RobotServer
from sim_bus.robot.stdio import c_stdout_to_stderr


@dataclass(frozen=True)
class ServeOptions:
    """What ``--robot`` serving takes: endpoint kind and TCP base port (0: any free ports),
    the SLCAN pty, the pacing (simulated s per wall s), seed, terrain, a bound [s] and the
    rotors."""

    kind: Literal["pty", "tcp"] = "pty"
    tcp_base_port: int = 0
    can_pty: bool = False
    realtime_factor: float = 1.0
    seed: int = 0
    terrain: TerrainName = "flat"
    duration_s: float | None = None
    #: Cancel the lumped rotors' fake whole-body momentum (``PlantConfig.
    #: rotor_momentum_correction``): the plant then moves as the firmware's armature model
    #: (the real robot's, which ``strider run`` uses) says.
    corrected_rotors: bool = False

    def __post_init__(self) -> None:
        if not 0 <= self.tcp_base_port <= 65535 - 2:
            raise RobotSimError(f"TCP base port {self.tcp_base_port}: 0 (any) or 1..65533")
        if not self.realtime_factor > 0.0:
            raise RobotSimError(f"realtime factor {self.realtime_factor}: must be > 0")
        if self.duration_s is not None and not self.duration_s > 0.0:
            raise RobotSimError(f"duration {self.duration_s}: must be > 0 s")


def serve_robot(
    options: ServeOptions, *, out: TextIO | None = None, err: TextIO | None = None
) -> int:
    """Serve the whole robot as ``options`` say (see the module docstring); exit status 0."""
    out = out if out is not None else sys.stdout
    err = err if err is not None else sys.stderr
    quiet = c_stdout_to_stderr() if out is sys.stdout else contextlib.nullcontext()
    with quiet:
        server = RobotServer(
            RobotSimConfig(terrain=options.terrain,
                           plant=PlantConfig(rotor_momentum_correction=options.corrected_rotors)),
            seed=options.seed,
            kind=options.kind,
            tcp_port=options.tcp_base_port,
            can_pty=options.can_pty,
            realtime_factor=options.realtime_factor,
        )
    try:
        for name, address in server.addresses:
            print(f"{name} {address}", file=out)
        out.flush()
        print(
            f"strider robot: {options.terrain} terrain, seed {options.seed}, "
            f"{'corrected' if options.corrected_rotors else 'lumped'} rotors, "
            f"{options.realtime_factor:g}x real time; motors start with torque off, the pelvis "
            "held until every leg motor has torque on",
            file=err,
        )
    except BaseException:
        server.close()
        raise
    server.run(options.duration_s)
    print(
        f"strider robot: stopped after {server.sim_s:.3f} s simulated in {server.wall_s:.3f} s "
        f"wall ({server.skipped_steps} steps skipped)",
        file=err,
    )
    return 0


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``python -m sim_bus.robot.server``."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--pty", action="store_true", help="one pty per chain (the default)")
    where.add_argument(
        "--tcp", type=int, metavar="BASEPORT", help="chain k on 127.0.0.1:BASEPORT+k"
    )
    parser.add_argument("--can-pty", action="store_true", help="sensors on an SLCAN pty")
    parser.add_argument("--realtime-factor", type=float, default=1.0, metavar="X")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--terrain", choices=("flat", "bricks"), default="flat")
    parser.add_argument("--rotors", choices=("lumped", "corrected"), default="lumped",
                        help="corrected: cancel the lumped rotor inertia's fake whole-body "
                        "momentum (the plant then moves as the firmware's armature model says)")
    parser.add_argument("--duration", type=float, metavar="S", help="stop after S wall seconds")


def options_from(args: argparse.Namespace) -> ServeOptions:
    """:class:`ServeOptions` from parsed ``--tcp``/``--can-pty``/... arguments."""
    return ServeOptions(
        kind="tcp" if args.tcp is not None else "pty",
        tcp_base_port=args.tcp or 0,
        can_pty=args.can_pty,
        realtime_factor=args.realtime_factor,
        seed=args.seed,
        terrain=args.terrain,
        duration_s=args.duration,
        corrected_rotors=args.rotors == "corrected",
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sim_bus.robot.server", description=__doc__)
    configure(parser)
    args = parser.parse_args(argv)
    try:
        return serve_robot(options_from(args))
    except RobotSimError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
