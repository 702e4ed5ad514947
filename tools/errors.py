"""Errors of the command-line layer."""

from __future__ import annotations


class CliError(Exception):
    """A command was used wrongly (bad flag value, unreadable file); printed without traceback."""
