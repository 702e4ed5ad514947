"""Broken table files: the loader names the file, the model and the key that is wrong."""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import pytest

from protocol.errors import ConfigError
from protocol.tables import check_families, load_family

PRO_R = resources.files("protocol.tables.data").joinpath("pro_r.toml").read_text("utf-8")
P_SERIES = resources.files("protocol.tables.data").joinpath("p_series.toml").read_text("utf-8")
INDIRECT_FIELDS = 'fields = ["present_position", "present_velocity", "present_current"]\n'
GOAL_TORQUE = '[items.goal_torque]\naddress = 604\nsize = 2\naccess = "RW"\n'


def _broken(
    tmp_path: Path, old: str, new: str, text: str = PRO_R, name: str = "pro_r.toml"
) -> Path:
    """Write ``text`` with the one occurrence of ``old`` replaced by ``new``."""
    assert text.count(old) == 1, f"test edit {old!r} is ambiguous or missing"
    path = tmp_path / name
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _load_error(path: Path) -> str:
    with pytest.raises(ConfigError) as err:
        load_family(path)
    return str(err.value)


def test_unmodified_copies_load_through_a_path(tmp_path: Path) -> None:
    path = _write(tmp_path, "pro_r.toml", PRO_R)
    assert len(load_family(path).models) == 11
    assert len(load_family(str(path)).models) == 11
    assert len(load_family(_write(tmp_path, "p_series.toml", P_SERIES)).models) == 12


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            GOAL_TORQUE,
            GOAL_TORQUE.replace("size = 2", "size = 3"),
            "pro_r.toml: model H54-200-S500-R: item goal_torque: size must be 1, 2 or 4, got 3",
        ),
        (
            "[items.present_current]\naddress = 621",
            "[items.present_current]\naddress = 617",
            "pro_r.toml: model H54-200-S500-R: item present_current (address 617, size 2) "
            "overlaps item present_velocity (addresses 615..618)",
        ),
        (
            "[items.hardware_error_status]\naddress = 892",
            "[items.hardware_error_status]\naddress = 893",
            "pro_r.toml: model H54-200-S500-R: item hardware_error_status: address 893 + size 1 "
            "is outside the table (addresses 0..892)",
        ),
        (
            GOAL_TORQUE,
            GOAL_TORQUE + "sise = 2\n",
            "pro_r.toml: items.goal_torque: unknown key 'sise' (allowed: ",
        ),
        (
            GOAL_TORQUE,
            GOAL_TORQUE.replace("size = 2\n", ""),
            "pro_r.toml: items.goal_torque: missing key 'size'",
        ),
        (
            "torque_limit = { initial = 620, max = 1860 }",
            "torque_limit = { initial = 2000, max = 1860 }",
            "pro_r.toml: model H54-200-S500-R: item torque_limit: initial 2000 outside range "
            "0..1860",
        ),
        (
            "[models.H54-100-S500-R]\nnumber = 53768",
            "[models.H54-100-S500-R]\nnumber = 54024",
            "pro_r.toml: model H54-100-S500-R: number 54024 is already used by model "
            "H54-200-S500-R",
        ),
        (
            "initial = 3\nmin = 0\nmax = 4\nvalues = [0, 1, 3, 4]",
            "initial = 2\nmin = 0\nmax = 4\nvalues = [0, 1, 3, 4]",
            "pro_r.toml: model H54-200-S500-R: item operating_mode: initial 2 outside range "
            "[0, 1, 3, 4]",
        ),
        (
            "torque_limit = { initial = 620, max = 1860 }",
            "torque_limt = { initial = 620, max = 1860 }",
            "pro_r.toml: model H54-200-S500-R: items: 'torque_limt' is not an item of the family "
            "table; did you mean torque_limit",
        ),
        (
            "torque_limit = { initial = 620, max = 1860 }",
            "torque_limit = { initial = 620, address = 31 }",
            "pro_r.toml: model H54-200-S500-R: item torque_limit: unknown key 'address'",
        ),
        (
            "[models.H54-200-S500-R]\nnumber = 54024",
            "[models.H54-200-S500-R]\nnumbr = 54024",
            "pro_r.toml: model H54-200-S500-R: missing key 'number'",
        ),
        (
            'unit = "current"\nlimit_min = "-torque_limit"',
            'unit = "curent"\nlimit_min = "-torque_limit"',
            "pro_r.toml: model H54-200-S500-R: item goal_torque: unit 'curent' is not declared",
        ),
        (
            'limit_min = "-torque_limit"',
            'limit_min = "-torque_limmit"',
            "pro_r.toml: model H54-200-S500-R: item goal_torque: limit_min names unknown item "
            "'torque_limmit'",
        ),
        (
            'initial = "unknown"\nmin = 0\nmax = 65535\nsigned = false\nunit = "none"\n'
            'uncertain = ["max"]\nassumed_initial = 14\nassumption = ',
            'initial = "unknown"\nmin = 0\nmax = 65535\nsigned = false\nunit = "none"\n'
            'uncertain = ["max"]\nassumed_initial = 14\nnote_ = ',
            "pro_r.toml: items.velocity_i_gain: unknown key 'note_'",
        ),
        (
            "max_position_limit = { initial = 250961 }\nmin_position_limit = { initial = -250961 }"
            "\n\n[models.H54-100-S500-R]",
            "max_position_limit = { initial = 250961, assumed_initial = 1 }\n"
            "min_position_limit = { initial = -250961 }\n\n[models.H54-100-S500-R]",
            "pro_r.toml: model H54-200-S500-R: item max_position_limit: assumed_initial given "
            "although initial is known",
        ),
        (
            "gear_ratio = 303.75",
            "gear_ratio = 300.0",
            "pro_r.toml: model H42-20-S300-R: gear_ratio 300.0 * velocity_unit_rpm 0.00329218 "
            "must be 1",
        ),
        (
            'torque_constant_nm_per_a = "unknown"\nuncertain = ["resolution"]',
            'torque_constant_nm_per_a = "unknown"\nuncertain = ["resolution"]\n'
            "assumed = { torque_constant_nm_per_a = 3.0 }",
            "pro_r.toml: model L42-10-S300-R: assumed values need an 'assumption'",
        ),
        (
            "indirect_first = 1",
            "indirect_first = 300",
            "pro_r.toml: blocks.present_indirect: indirect_first 300: there is no item "
            "indirect_address_300",
        ),
        (
            "address = 634  # Indirect Data 1\nlength = 10\n"
            + INDIRECT_FIELDS
            + "indirect_first = 1",
            "address = 883\nlength = 10\n" + INDIRECT_FIELDS + "indirect_first = 250",
            "pro_r.toml: blocks.present_indirect: needs items indirect_address_257 and "
            "indirect_data_257",
        ),
        (
            "indirect_first = 1",
            "indirect_first = 2",
            "pro_r.toml: blocks.present_indirect: indirect_address_2/indirect_data_2 are not "
            "contiguous from address 634",
        ),
        (
            'fields = ["present_position", "present_velocity", "present_current"]\n'
            'note = "bytes 8-9',
            'fields = ["present_position", "present_velocity", "present_curent"]\n'
            'note = "bytes 8-9',
            "pro_r.toml: blocks.present: fields: 'present_curent' is not an item; did you mean "
            "present_current",
        ),
        (
            "address = 611\nlength = 12",
            "address = 611\nlength = 11",
            "pro_r.toml: blocks.present: field present_current (offset 10, size 2) is outside "
            "the block (11 bytes from 611)",
        ),
        (
            "[[baud_rates]]\nvalue = 9\n",
            "[[baud_rates]]\nvalue = 8\n",
            "pro_r.toml: baud_rates[9]: value 8 is listed twice",
        ),
        (
            'goal_current_item = "goal_torque"',
            'goal_current_item = "present_current"',
            "pro_r.toml: model H54-200-S500-R: goal_current_item 'present_current' must be an RW "
            "current item",
        ),
        (
            "table_size = 893",
            "table_size = 893\ntable_end = 893",
            "pro_r.toml: family: unknown key 'table_end'",
        ),
        (
            "[hardware_error_bits]\n0 =",
            '[hardware_error_bits]\n8 = "x"\n0 =',
            "pro_r.toml: hardware_error_bits: unknown key '8'",
        ),
        (
            "count = 256\naddress = 49",
            "count = 256\naddress = 48",
            "pro_r.toml: model H54-200-S500-R: item indirect_address_1 (address 48, size 2) "
            "overlaps item shutdown (addresses 48..48)",
        ),
        (
            '[items.shutdown]\naddress = 48\nsize = 1\naccess = "RW"\narea = "EEPROM"\n'
            "initial = 58\nmin = 0\nmax = 255\nsigned = false",
            '[items.shutdown]\naddress = 48\nsize = 1\naccess = "RW"\narea = "EEPROM"\n'
            "initial = 58\nmin = 0\nmax = 256\nsigned = false",
            "pro_r.toml: model H54-200-S500-R: item shutdown: max 256 does not fit an unsigned "
            "1-byte item (0..255)",
        ),
        (
            GOAL_TORQUE,
            GOAL_TORQUE.replace("address = 604", 'address = "604"'),
            "pro_r.toml: items.goal_torque: address must be an integer, got '604'",
        ),
        (
            GOAL_TORQUE,
            GOAL_TORQUE.replace("size = 2", "size = true"),
            "pro_r.toml: items.goal_torque: size must be an integer, got True",
        ),
        (
            "initial = 80\nmin = 0\nmax = 100",
            "initial = 80\nmin = 200\nmax = 100",
            "pro_r.toml: model H54-200-S500-R: item temperature_limit: min 200 is greater than "
            "max 100",
        ),
        (
            'torque_limit = { assumed_initial = 341, assumption = "continuous current 5.5 A / '
            '16.11328 mA (dynamixel.md 3.5)" }',
            "torque_limit = { assumed_initial = 341 }",
            "pro_r.toml: model H54-100-S500-R: item torque_limit: assumed_initial needs an "
            "'assumption'",
        ),
        (
            "[models.H54-200-S500-R]\nnumber = 54024",
            "[models.H54-200-S500-R]\nassumed = { gear_ratio = 500.0 }\nassumption = 'x'\n"
            "number = 54024",
            "pro_r.toml: model H54-200-S500-R: assumed: gear_ratio is known (501.923); drop the "
            "assumption",
        ),
        (
            "[models.H54-200-S500-R]\nnumber = 54024",
            "[models.H54-200-S500-R]\nnumber = 70000",
            "pro_r.toml: model H54-200-S500-R: number must fit 2 bytes (0..65535), got 70000",
        ),
        (
            "count = 4\naddress = 44",
            "count = 0\naddress = 44",
            "pro_r.toml: ranges.external_port_mode: count must be at least 1, got 0",
        ),
        (
            'scale = "position"',
            'scale = "angle"',
            "pro_r.toml: units.position: scale must be one of position, velocity, current, "
            "acceleration, got 'angle'",
        ),
        (
            'present_block = "present"',
            'present_block = "presnt"',
            "pro_r.toml: model H54-200-S500-R: present_block 'presnt' is not declared in [blocks]",
        ),
        (
            "\n[family]\n",
            "\n[familie]\n",
            "pro_r.toml: missing key 'family'",
        ),
        (
            'uncertain = ["size"]',
            'uncertain = ["sizes"]',
            "pro_r.toml: items.hardware_error_status: uncertain: 'sizes' is not one of ",
        ),
        (
            "table_size = 893",
            "table_size = 0",
            "pro_r.toml: family: table_size must be 1..65536, got 0",
        ),
    ],
)
def test_broken_file_names_file_model_and_key(
    tmp_path: Path, old: str, new: str, message: str
) -> None:
    error = _load_error(_broken(tmp_path, old, new))
    assert error.startswith(message), error


def test_not_toml_at_all(tmp_path: Path) -> None:
    error = _load_error(_broken(tmp_path, "[family]", "[family"))
    assert re.match(r"pro_r\.toml: cannot be read as TOML: ", error), error
    error = _load_error(tmp_path / "missing.toml")
    assert error.startswith("missing.toml: cannot be read as TOML"), error


def test_duplicate_item_key_is_rejected_by_toml(tmp_path: Path) -> None:
    error = _load_error(_broken(tmp_path, GOAL_TORQUE, GOAL_TORQUE + "address = 605\n"))
    assert error.startswith("pro_r.toml: cannot be read as TOML"), error


def test_duplicate_model_numbers_across_files(tmp_path: Path) -> None:
    pro = load_family(_write(tmp_path, "pro_r.toml", PRO_R))
    p = load_family(
        _broken(
            tmp_path,
            "[models.H54-200-S500-RA]\nnumber = 54025",
            "[models.H54-200-S500-RA]\nnumber = 54024",
            P_SERIES,
            "p_series.toml",
        )
    )
    with pytest.raises(ConfigError) as err:
        check_families([pro, p])
    assert str(err.value) == (
        "p_series.toml: model H54-200-S500-RA: number 54024 already used by model "
        "H54-200-S500-R in pro_r.toml"
    )
    with pytest.raises(ConfigError, match=re.escape("name already used in pro_r.toml")):
        check_families([pro, pro])
