"""The ``strider`` command: one entry point, subcommands discovered in :mod:`tools.commands`."""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence
from types import ModuleType

import tools
import tools.commands
from tools.errors import CliError

# Help for the command groups (a group is the first word of a multi-word subcommand).
GROUP_HELP = {
    "bench": "benchmarks that print figures (and JSON with --json)",
    "dev": "development harnesses: the walking controller on the plant without the buses",
    "lip": "the linear inverted pendulum walking model: walks and push sweeps",
    "sim": "the emulated robot: serve it, walk it, run the paper's experiments",
}


def _command_modules() -> list[ModuleType]:
    """Import every subcommand module, sorted by its words."""
    modules = []
    for info in pkgutil.iter_modules(tools.commands.__path__):
        module = importlib.import_module(f"tools.commands.{info.name}")
        if hasattr(module, "NAME"):
            modules.append(module)
    return sorted(modules, key=lambda m: m.NAME)


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, with one sub-parser per discovered subcommand."""
    parser = argparse.ArgumentParser(
        prog="strider",
        description="Strider walking-control stack: controller, emulated robot, tools.",
    )
    parser.add_argument("--version", action="version", version=f"strider {tools.__version__}")
    top = parser.add_subparsers(dest="command", metavar="COMMAND")
    groups: dict[str, argparse._SubParsersAction] = {}
    for module in _command_modules():
        words = module.NAME
        if len(words) == 1:
            sub = top.add_parser(words[0], help=module.HELP, description=module.HELP)
        else:
            group = groups.get(words[0])
            if group is None:
                help_text = GROUP_HELP.get(words[0], f"{words[0]} commands")
                group_parser = top.add_parser(words[0], help=help_text, description=help_text)
                group = group_parser.add_subparsers(dest="subcommand", metavar="SUBCOMMAND")
                groups[words[0]] = group
            sub = group.add_parser(words[1], help=module.HELP, description=module.HELP)
        module.configure(sub)
        sub.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and run the chosen subcommand; errors are printed, never a traceback."""
    # Imported here so that a broken optional package never breaks ``--help``.
    from firmware_py.errors import FirmwareError
    from host.errors import HostError
    from protocol.errors import ProtocolError
    from sim_bus.errors import SimBusError

    parser = build_parser()
    args = parser.parse_args(argv)
    run = getattr(args, "_run", None)
    if run is None:
        parser.print_help()
        return 0 if argv is None or len(argv) == 0 else 2
    try:
        return int(run(args))
    except (CliError, ProtocolError, FirmwareError, SimBusError, HostError) as exc:
        print(f"strider: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("strider: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
