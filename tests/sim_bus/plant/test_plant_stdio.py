"""PyBullet's C-level prints kept off file descriptor 1."""

from __future__ import annotations

import os

import pytest

from sim_bus.plant import Plant
from sim_bus.plant.stdio import c_stdout_redirected, c_stdout_silenced


def test_a_plant_prints_nothing_on_stdout(capfd: pytest.CaptureFixture[str]) -> None:
    """PyBullet's connect writes ``argv[0]=`` to fd 1 from C; the plant silences it."""
    capfd.readouterr()
    with Plant():
        pass
    assert "argv[0]" not in capfd.readouterr().out


def test_writes_to_fd_1_go_where_they_are_sent_and_fd_1_comes_back(
        capfd: pytest.CaptureFixture[str]) -> None:
    with c_stdout_silenced():
        os.write(1, b"lost\n")
    with c_stdout_redirected(2):
        os.write(1, b"to stderr\n")
    os.write(1, b"back\n")
    out, err = capfd.readouterr()
    assert out == "back\n" and err == "to stderr\n"
