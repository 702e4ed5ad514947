"""A DYNAMIXEL model (its control table, units and constants) and a model family.

:class:`Model` is what the bus master, the emulator and the ``dxl`` tool hold per motor:
``model.item("goal_torque")``, ``model.to_si("present_position", raw)``,
``model.present_block``, ``model.goal_current_item``. Constants the sources do not give are
``None``; documented stand-ins live in ``assumed`` with the reason in ``assumption``.
Override an estimate with ``dataclasses.replace(model, torque_constant_nm_per_a=5.2)``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from protocol.errors import ConfigError, ProtocolError
from protocol.tables import convert
from protocol.tables.blocks import BlockLayout
from protocol.tables.item import ControlTable, Item, UnknownNameError, close_names
from protocol.tables.speed_torque import SpeedTorque


@dataclass(frozen=True)
class Unit:
    """A raw unit: ``si`` name ("rad", "A", "" for none), ``scale`` = SI per raw LSB (``None``
    if unknown for this model), ``raw`` (the unit as the manual prints it), ``note``."""

    name: str
    si: str
    scale: float | None
    raw: str
    note: str = ""


@dataclass(frozen=True)
class BaudRate:
    """One Baud Rate (address 8) value: ``bps`` is ``None`` where the sources give none."""

    value: int
    bps: int | None
    note: str = ""


@dataclass(frozen=True)
class Model:
    """One motor model with its own control table (family items plus model overrides).

    Constants: ``number`` (Model Number, address 0), ``resolution`` (pulses per output rev),
    ``gear_ratio``, ``velocity_unit_rpm`` (output rev/min per velocity LSB),
    ``current_unit_ma`` (mA per current LSB), ``torque_constant_nm_per_a`` (an *estimate*,
    output N m per motor A; ``None`` if not derivable). ``assumed`` holds stand-ins for unknown
    constants as ``(field, value)`` pairs, explained by ``assumption``. ``speed_torque``: the
    motor's speed-torque line (:class:`~protocol.tables.speed_torque.SpeedTorque`), ``None``
    where ROBOTIS prints no speeds.
    """

    name: str
    number: int
    family: str
    file: str
    resolution: int
    gear_ratio: float | None
    velocity_unit_rpm: float | None
    current_unit_ma: float
    torque_constant_nm_per_a: float | None
    goal_current_name: str
    present_block_name: str
    table: ControlTable = field(repr=False, compare=False)
    units: Mapping[str, Unit] = field(repr=False, compare=False)
    blocks: Mapping[str, BlockLayout] = field(repr=False, compare=False)
    baud_rates: tuple[BaudRate, ...] = field(repr=False, compare=False)
    hardware_error_bits: tuple[tuple[int, str], ...] = field(repr=False, compare=False)
    assumed: tuple[tuple[str, float], ...] = ()
    assumption: str = ""
    uncertain: tuple[str, ...] = ()
    note: str = ""
    speed_torque: SpeedTorque | None = None

    # --- items -------------------------------------------------------------------------
    def item(self, name: str) -> Item:
        """The item called ``name``; UnknownNameError naming the model and close names."""
        try:
            return self.table.item(name)
        except UnknownNameError as exc:
            raise UnknownNameError(f"model {self.name}: {exc}") from None

    def item_at(self, address: int) -> Item | None:
        """The item containing byte ``address``, or ``None`` if that byte is undefined."""
        return self.table.item_at(address)

    def _item(self, item: Item | str) -> Item:
        return self.item(item) if isinstance(item, str) else item

    @property
    def goal_current_item(self) -> Item:
        """The item a torque-mode controller writes: PRO-R goal_torque @604, P goal_current @550."""
        return self.item(self.goal_current_name)

    # --- units and conversions ---------------------------------------------------------
    def unit_of(self, item: Item | str) -> Unit:
        """The :class:`Unit` (SI name and scale) of ``item`` for this model."""
        return self.units[self._item(item).unit]

    def si_scale(self, item: Item | str) -> float:
        """SI per raw LSB of ``item`` (fetch once, multiply arrays in the loop)."""
        it = self._item(item)
        unit = self.units[it.unit]
        if unit.scale is None:
            raise ConfigError(
                f"{self.file}: model {self.name}: item {it.name}: scale of unit "
                f"{unit.name!r} is unknown for this model"
            )
        return unit.scale

    def to_si(self, item: Item | str, raw: int) -> float:
        """SI value of a raw value (rad, rad/s, A, V, degC, s...; unitless items unchanged)."""
        return raw * self.si_scale(item)

    def from_si(self, item: Item | str, value: float, *, clamp: bool = False) -> int:
        """Nearest raw value for an SI value; outside the static range: clamp or ProtocolError."""
        it = self._item(item)
        raw = round(value / self.si_scale(it))
        if clamp:
            return min(max(raw, it.min), it.max)
        if not it.min <= raw <= it.max:
            raise ProtocolError(
                f"model {self.name}: item {it.name}: {value} {self.units[it.unit].si} is raw "
                f"{raw}, outside {it.min}..{it.max}"
            )
        return raw

    def assumed_value(self, name: str) -> float | None:
        """The documented stand-in for model constant ``name``, or ``None``."""
        return dict(self.assumed).get(name)

    def torque_constant(self, torque_constant_nm_per_a: float | None = None) -> float:
        """Kt in N m/A: the argument if given, else the model's estimate, else its assumption."""
        for kt in (torque_constant_nm_per_a, self.torque_constant_nm_per_a):
            if kt is not None:
                return kt
        kt = self.assumed_value("torque_constant_nm_per_a")
        if kt is None:
            raise ConfigError(
                f"{self.file}: model {self.name}: torque_constant_nm_per_a is unknown; "
                "pass torque_constant_nm_per_a= or replace() the model"
            )
        return kt

    def current_to_torque_nm(
        self, amps: float, torque_constant_nm_per_a: float | None = None
    ) -> float:
        """Estimated output torque (N m) from motor current (A); Kt as :meth:`torque_constant`."""
        return convert.current_to_torque_nm(amps, self.torque_constant(torque_constant_nm_per_a))

    def torque_to_current_a(
        self, torque_nm: float, torque_constant_nm_per_a: float | None = None
    ) -> float:
        """Motor current (A) for an output torque (N m), with the same Kt estimate."""
        kt = self.torque_constant(torque_constant_nm_per_a)
        return convert.torque_to_current_a(torque_nm, kt)

    # --- blocks, baud rates, error bits ------------------------------------------------
    @property
    def present_block(self) -> BlockLayout:
        """The direct position/velocity/current block (PRO-R 611+12, P series 574+10)."""
        return self.block(self.present_block_name)

    def block(self, name: str) -> BlockLayout:
        """A declared block layout (PRO-R also ``present_indirect``: 634+10 via IA 1..10)."""
        try:
            return self.blocks[name]
        except KeyError:
            hint = close_names(name, list(self.blocks))
            raise UnknownNameError(f"model {self.name}: no block {name!r}{hint}") from None

    def baud_bps(self, value: int) -> int | None:
        """Bits per second of Baud Rate ``value`` (``None`` if undefined or unknown)."""
        return next((b.bps for b in self.baud_rates if b.value == value), None)

    def baud_value(self, bps: int) -> int:
        """The Baud Rate register value for ``bps``; UnknownNameError if the model has none."""
        for b in self.baud_rates:
            if b.bps == bps:
                return b.value
        known = sorted(b.bps for b in self.baud_rates if b.bps is not None)
        raise UnknownNameError(f"model {self.name}: no Baud Rate value for {bps} bps (has {known})")

    def hardware_errors(self, status: int) -> tuple[str, ...]:
        """Names of the bits set in a Hardware Error Status / Shutdown value, low bit first."""
        return tuple(name for bit, name in self.hardware_error_bits if status >> bit & 1)


@dataclass(frozen=True)
class Family:
    """One data file: a control-table layout shared by ``models``."""

    name: str
    title: str
    file: str
    sources: str
    note: str
    models: tuple[Model, ...] = field(repr=False)
