"""``dxl torque``, ``set-id``, ``set-baud``, ``reboot`` and ``factory-reset``.

ID and baud rate are EEPROM items: the motor refuses them (Access Error) while torque is on.
``set-id`` checks the new ID is free and pings it afterwards; ``set-baud`` maps the bit rate to
the model's Baud Rate value and pings at the new rate afterwards. ``factory-reset`` asks for
confirmation on the terminal unless ``--yes``, and refuses without a terminal and ``--yes``.
"""

from __future__ import annotations

import argparse
import sys

from firmware_py.bus import NoReplyError
from protocol.dxl import FactoryResetOption
from tools.dxl.session import (
    check_model,
    motor_id,
    one_baud,
    open_session,
    parse_bauds,
    report_alerts,
    warn,
)
from tools.errors import CliError

#: What each factory-reset option keeps, in words.
RESET_WORDS = {
    FactoryResetOption.ALL: "every setting, ID and baud rate included (then ID 1, factory baud)",
    FactoryResetOption.ALL_EXCEPT_ID: "every setting except the ID",
    FactoryResetOption.ALL_EXCEPT_ID_AND_BAUD: "every setting except the ID and baud rate",
}


def run_torque(args: argparse.Namespace) -> int:
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        session.client.torque(args.id, args.state == "on")
        print(f"ID {args.id}: torque {args.state}")
        report_alerts(session)
    return 0


def run_set_id(args: argparse.Namespace) -> int:
    if args.new == args.id:
        raise CliError(f"ID {args.id} already has that ID")
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        client = session.client
        try:
            taken = client.ping(args.new)
        except NoReplyError:
            taken = None
        if taken is not None:
            raise CliError(f"ID {args.new} is already taken by a {taken.model_name}")
        client.change_id(args.id, args.new)
        reply = client.ping(args.new)
        print(f"ID {args.id} -> ID {args.new}: done ({reply.model_name} answers as ID {args.new})")
    return 0


def run_set_baud(args: argparse.Namespace) -> int:
    bauds = parse_bauds(args.bps)
    if len(bauds) != 1:
        raise CliError(f"set-baud takes one bit rate, not {args.bps!r}")
    new_bps = bauds[0]
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        client = session.client
        model = client.model_of(args.id)
        try:
            value = model.baud_value(new_bps)
        except LookupError as exc:
            raise CliError(str(exc)) from None
        client.write_item_raw(args.id, "baud_rate", value)
        print(f"ID {args.id}: baud rate set to {new_bps} bps (baud_rate = {value})")
        session.set_baud(new_bps)
        try:
            client.ping(args.id)
        except NoReplyError:
            warn(
                f"warning: ID {args.id} does not answer at {new_bps} bps: can the adapter do "
                "that rate? (an emulator on a pty keeps its own rate: restart it with --baud)"
            )
            return 1
        print(f"ID {args.id} answers at {new_bps} bps: use --baud {new_bps} from now on")
    return 0


def run_reboot(args: argparse.Namespace) -> int:
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        session.client.reboot(args.id)
        print(f"ID {args.id}: rebooted")
    return 0


def confirm(question: str) -> bool:
    """Ask on the terminal; True only for ``yes``."""
    print(f"{question} Type yes to go on: ", end="", file=sys.stderr, flush=True)
    return sys.stdin.readline().strip().lower() == "yes"


def run_factory_reset(args: argparse.Namespace) -> int:
    option = FactoryResetOption.ALL
    if args.keep_id:
        option = FactoryResetOption.ALL_EXCEPT_ID
    if args.keep_id_baud:
        option = FactoryResetOption.ALL_EXCEPT_ID_AND_BAUD
    if not args.yes and not sys.stdin.isatty():
        raise CliError("factory-reset needs a confirmation: run it on a terminal, or pass --yes")
    with open_session(args, one_baud(args)) as session:
        check_model(args, session, args.id)
        reply = session.client.ping(args.id)
        question = f"Factory-reset ID {args.id} ({reply.model_name}): {RESET_WORDS[option]}?"
        if not args.yes and not confirm(question):
            warn("factory reset aborted")
            return 1
        session.client.factory_reset(args.id, option)
        print(f"ID {args.id}: factory reset: {RESET_WORDS[option]}")
    return 0


def register(commands: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add ``torque``, ``set-id``, ``set-baud``, ``reboot`` and ``factory-reset``."""
    torque = commands.add_parser("torque", parents=[common], help="switch torque on or off")
    torque.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    torque.add_argument("state", choices=("on", "off"))
    torque.set_defaults(_run=run_torque)
    set_id = commands.add_parser("set-id", parents=[common], help="give a motor a new ID")
    set_id.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    set_id.add_argument("new", type=motor_id, metavar="NEW", help="the new ID 0..252")
    set_id.set_defaults(_run=run_set_id)
    set_baud = commands.add_parser("set-baud", parents=[common], help="change a motor's baud rate")
    set_baud.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    set_baud.add_argument("bps", metavar="BPS", help="the new rate, e.g. 57600, 1000000 or 3M")
    set_baud.set_defaults(_run=run_set_baud)
    reboot = commands.add_parser("reboot", parents=[common], help="reboot a motor")
    reboot.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    reboot.set_defaults(_run=run_reboot)
    reset = commands.add_parser(
        "factory-reset", parents=[common], help="reset a motor to its factory settings"
    )
    reset.add_argument("--id", type=motor_id, required=True, help="motor ID 0..252")
    keep = reset.add_mutually_exclusive_group()
    keep.add_argument("--keep-id", action="store_true", help="keep the ID")
    keep.add_argument("--keep-id-baud", action="store_true", help="keep the ID and baud rate")
    reset.add_argument("--yes", action="store_true", help="do not ask for confirmation")
    reset.set_defaults(_run=run_factory_reset)
