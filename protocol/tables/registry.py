"""The bundled model families and lookups by model name or model number.

Every ``*.toml`` in ``protocol/tables/data/`` is loaded (in file-name order) through
:func:`protocol.tables.loader.load_family` the first time any lookup runs, validated, and kept.
Model names are unique case-insensitively and model numbers are unique across all files.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from importlib import resources

from protocol.errors import ConfigError
from protocol.tables.item import UnknownNameError, close_names
from protocol.tables.loader import load_family
from protocol.tables.model import Family, Model

DATA_PACKAGE = "protocol.tables.data"


@functools.cache
def families() -> tuple[Family, ...]:
    """All bundled families (``pro_r``, ``p_series``), validated."""
    root = resources.files(DATA_PACKAGE)
    files = sorted((f for f in root.iterdir() if f.name.endswith(".toml")), key=lambda f: f.name)
    loaded = tuple(load_family(f) for f in files)
    check_families(loaded)
    return loaded


def check_families(loaded: Iterable[Family]) -> None:
    """ConfigError if two families share a model name (any case) or a model number."""
    names: dict[str, Model] = {}
    numbers: dict[int, Model] = {}
    for fam in loaded:
        for m in fam.models:
            other = names.get(m.name.lower())
            if other is not None:
                raise ConfigError(f"{m.file}: model {m.name}: name already used in {other.file}")
            other = numbers.get(m.number)
            if other is not None:
                raise ConfigError(
                    f"{m.file}: model {m.name}: number {m.number} already used by model "
                    f"{other.name} in {other.file}"
                )
            names[m.name.lower()] = m
            numbers[m.number] = m


@functools.cache
def _index() -> tuple[dict[str, Model], dict[int, Model]]:
    all_models = [m for fam in families() for m in fam.models]
    return {m.name.lower(): m for m in all_models}, {m.number: m for m in all_models}


def family(name: str) -> Family:
    """The family called ``name`` (``"pro_r"`` or ``"p_series"``)."""
    for fam in families():
        if fam.name == name:
            return fam
    hint = close_names(name, [f.name for f in families()])
    raise UnknownNameError(f"no model family {name!r}{hint}")


def models() -> tuple[Model, ...]:
    """Every bundled model, family by family, in file order."""
    return tuple(m for fam in families() for m in fam.models)


def model(key: str | int) -> Model:
    """A model by name (case-insensitive, e.g. ``"h54-200-s500-r"``) or by model number.

    >>> model(54024).name
    'H54-200-S500-R'
    """
    by_name, by_number = _index()
    if isinstance(key, int) and not isinstance(key, bool):
        try:
            return by_number[key]
        except KeyError:
            raise UnknownNameError(f"no model with model number {key}") from None
    try:
        return by_name[str(key).strip().lower()]
    except KeyError:
        names = [m.name for m in by_name.values()]
        hint = close_names(str(key).upper(), names)
        raise UnknownNameError(f"no model named {key!r}{hint}") from None
