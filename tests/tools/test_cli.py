"""The ``strider`` entry point: version, help, and discovery of subcommands."""

from __future__ import annotations

import pytest

import tools
from tools import cli


def test_version_prints_package_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"strider {tools.__version__}"


def test_help_lists_commands(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "usage: strider" in out
    for module in cli._command_modules():
        assert module.NAME[0] in out


def test_every_command_module_has_the_interface() -> None:
    for module in cli._command_modules():
        assert isinstance(module.NAME, tuple) and 1 <= len(module.NAME) <= 2
        assert isinstance(module.HELP, str) and module.HELP
        assert callable(module.configure) and callable(module.run)


def test_unknown_command_is_a_usage_error() -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["no-such-command"])
    assert exc.value.code == 2
