"""``strider urdf``: write the URDF generated from the robot description, or check it.

``strider urdf`` rewrites ``protocol/robot/data/strider.urdf``; ``--out FILE`` writes elsewhere
(``-`` for stdout); ``--check`` writes nothing and exits 1 if the file differs from what the
description generates.
"""

from __future__ import annotations

import argparse
import sys

NAME = ("urdf",)
HELP = "generate the URDF from the robot description (or --check the checked-in copy)"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--description",
        metavar="FILE",
        default=None,
        help="robot description TOML (default: Strider's own strider.toml)",
    )
    parser.add_argument(
        "--out",
        metavar="FILE",
        default=None,
        help="where to write (default: protocol/robot/data/strider.urdf; - = stdout)",
    )
    parser.add_argument(
        "--check",
        action="store_true",
        help="do not write; exit 1 if the file is not what the description gives",
    )


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from protocol.robot import DEFAULT_URDF_PATH, load_robot_description, urdf_from_description
    from tools.errors import CliError

    description = load_robot_description(args.description)
    text = urdf_from_description(description)
    if args.out == "-":
        if args.check:
            raise CliError("--check needs a file, not stdout")
        sys.stdout.write(text)
        return 0
    path = Path(args.out) if args.out is not None else DEFAULT_URDF_PATH
    if args.check:
        try:
            current = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise CliError(f"{path}: cannot read: {exc.strerror}") from exc
        if current != text:
            print(
                f"{path}: out of date with {description.source}; run `strider urdf`",
                file=sys.stderr,
            )
            return 1
        print(f"{path}: up to date", file=sys.stderr)
        return 0
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise CliError(f"{path}: cannot write: {exc.strerror}") from exc
    print(f"wrote {path} ({len(text)} bytes)", file=sys.stderr)
    return 0
