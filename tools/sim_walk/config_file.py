"""TOML overrides of a walk's configuration: ``--config FILE`` of ``strider sim walk``,
``sim table1``, ``sim sweep`` and ``bench walk``.

The file's tables and keys are :class:`~tools.sim_walk.config.SimWalkConfig`'s fields, nested
as the dataclasses are, each with its field's type::

    # re-time at every 100 ms update, as the paper does (the gate off)
    [walking]
    retime_cop_fraction = 0.0
    weights = [1.0, 100.0]

    [walking.swing]
    press_speed_m_s = 0.05

    [sim.plant]
    solver_iterations = 100

What the command line sets is not the file's to set: the timing mode, the pushes, the seed, the
step count and the rotor model (an error names the flag). An unknown table or key, a value of
the wrong type or one the configuration refuses is a :class:`~tools.errors.CliError` naming the
file and the key (the checks are :func:`firmware_py.app.config_file.override`'s).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from firmware_py.app.config_file import override
from firmware_py.errors import FirmwareError
from tools.errors import CliError
from tools.sim_walk.config import SimWalkConfig

#: Keys the command line owns, and the flag (or the experiment) that sets each.
COMMAND_LINE_KEYS: dict[tuple[str, ...], str] = {
    ("seed",): "--seed",
    ("pushes",): "--push",
    ("walking", "timing"): "--timing",
    ("walking", "gait", "step_count"): "--steps",
    ("sim", "plant", "rotor_momentum_correction"): "--rotors",
}


def read_walk_overrides(path: str | Path) -> dict[str, Any]:
    """The tables of the TOML file ``path``, checked against :data:`COMMAND_LINE_KEYS`."""
    file_path = Path(path)
    try:
        text = file_path.read_text(encoding="utf-8")
    except OSError as exc:
        raise CliError(f"--config {file_path}: cannot read: {exc.strerror}") from exc
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CliError(f"--config {file_path}: not valid TOML: {exc}") from exc
    for keys, flag in COMMAND_LINE_KEYS.items():
        node: Any = table
        for key in keys:
            node = node.get(key) if isinstance(node, dict) else None
        if node is not None:
            raise CliError(f"--config {file_path}: {'.'.join(keys)}: the command line sets it "
                           f"({flag}), not the file")
    return table


def with_walk_overrides(config: SimWalkConfig, table: dict[str, Any],
                        source: str) -> SimWalkConfig:
    """``config`` with the keys of ``table`` replaced; errors name ``source`` and the key."""
    try:
        return override(config, table, "")
    except FirmwareError as exc:
        raise CliError(f"--config {source}: {exc}") from exc


def with_config_file(config: SimWalkConfig, path: str | Path | None) -> SimWalkConfig:
    """``config`` with the overrides of the TOML file ``path`` (None: unchanged)."""
    if path is None:
        return config
    return with_walk_overrides(config, read_walk_overrides(path), str(path))
