"""DYNAMIXEL control tables as declarative data (PRO "-R" and P series / PRO(A)).

The tables live in ``protocol/tables/data/*.toml`` (one file per family); this package loads
and validates them once and answers questions about them. No I/O beyond reading those files.

Quick tour::

    from protocol import tables

    m = tables.model("H54-200-S500-R")        # or tables.model(54024), case-insensitive names
    m.item("goal_torque")                     # Item(address=604, size=2, signed=True, ...)
    m.item_at(619)                            # None: undefined gap byte on PRO-R
    m.item("goal_torque").encode(-100)        # b'\\x9c\\xff'
    m.to_si("present_position", 250961)       # ~3.1416 rad
    m.from_si("goal_torque", 1.5)             # 93 LSB of 16.11328125 mA
    m.current_to_torque_nm(2.0)               # 9.62 N m with the *estimated* Kt 4.81 N m/A
    m.present_block.struct.unpack_from(buf)   # (position, velocity, current) raw
    m.block("present_indirect").indirect_setup()  # (49, 20 bytes) write once, read 634 x 10
    m.hardware_errors(0b100100)               # ('overheating', 'overload')

Facts and assumptions: ``None`` means the sources give no value; ``assumed_initial`` /
``Model.assumed`` are documented stand-ins (see their ``assumption`` text) for the emulator.
"""

from protocol.tables.blocks import BlockField, BlockLayout
from protocol.tables.convert import (
    a_to_current_raw,
    current_raw_to_a,
    current_to_torque_nm,
    rad_per_tick,
    rad_s_to_velocity_raw,
    rad_to_ticks,
    return_delay_raw_to_s,
    s_to_return_delay_raw,
    temperature_raw_to_degc,
    ticks_to_rad,
    torque_to_current_a,
    v_to_voltage_raw,
    velocity_raw_to_rad_s,
    voltage_raw_to_v,
)
from protocol.tables.item import ControlTable, Item, UnknownNameError
from protocol.tables.loader import load_family
from protocol.tables.model import BaudRate, Family, Model, Unit
from protocol.tables.registry import check_families, families, family, model, models

__all__ = [
    "BaudRate",
    "BlockField",
    "BlockLayout",
    "ControlTable",
    "Family",
    "Item",
    "Model",
    "Unit",
    "UnknownNameError",
    "a_to_current_raw",
    "check_families",
    "current_raw_to_a",
    "current_to_torque_nm",
    "families",
    "family",
    "load_family",
    "model",
    "models",
    "rad_per_tick",
    "rad_s_to_velocity_raw",
    "rad_to_ticks",
    "return_delay_raw_to_s",
    "s_to_return_delay_raw",
    "temperature_raw_to_degc",
    "ticks_to_rad",
    "torque_to_current_a",
    "v_to_voltage_raw",
    "velocity_raw_to_rad_s",
    "voltage_raw_to_v",
]
