"""One module per ``strider`` subcommand, discovered by :mod:`tools.cli`.

Each module defines::

    NAME: tuple[str, ...]          # the words of the subcommand, e.g. ("bench", "protocol")
    HELP: str                      # one line for ``--help``
    def configure(parser: argparse.ArgumentParser) -> None: ...
    def run(args: argparse.Namespace) -> int: ...   # the exit status

Modules must import only the standard library at module level (heavy imports go inside
``run``), so that ``strider --help`` stays fast.
"""
