"""The application's configuration: SI defaults, TOML overrides naming file and key, flags."""

from __future__ import annotations

from pathlib import Path

import pytest

from firmware_py.app import AppConfig, AppConfigError, load_config, parse_config, with_overrides
from firmware_py.app.config import DEFAULT_ZENOH_LISTEN


def test_defaults_are_strider_at_200_hz_on_loopback() -> None:
    config = AppConfig()
    assert config.run.period_ns == 5_000_000
    assert config.bus.return_delay_s == 0.0 and config.bus.read_block == "direct"
    assert config.telemetry.enabled and config.telemetry.listen == (DEFAULT_ZENOH_LISTEN,)
    assert DEFAULT_ZENOH_LISTEN.startswith("tcp/127.0.0.1:")
    assert config.run.duration_s is None and not config.run.read_only


def test_a_file_overrides_fields_of_every_section(tmp_path: Path) -> None:
    path = tmp_path / "robot.toml"
    path.write_text(
        """
[bus]
read_block = "indirect"
reply_margin_s = 0.004
baud_bps = 3000000

[safety]
motor_silent_cycles = 3
tilt_limit_rad = 0.5

[telemetry]
listen = ["tcp/127.0.0.1:7450"]
ring_slots = 1024

[run]
duration_s = 2
read_only = true

[realtime]
cpus = [1]
lock_memory = true
"""
    )
    config = load_config(path)
    assert config.bus.read_block == "indirect" and config.bus.reply_margin_s == 0.004
    assert config.bus.baud_bps == 3_000_000
    assert config.safety.motor_silent_cycles == 3 and config.safety.tilt_limit_rad == 0.5
    assert (
        config.telemetry.listen == ("tcp/127.0.0.1:7450",) and config.telemetry.ring_slots == 1024
    )
    assert config.run.duration_s == 2.0 and config.run.read_only
    assert config.realtime.cpus == (1,) and config.realtime.lock_memory
    assert config.executive == AppConfig().executive  # untouched sections keep their defaults


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[bus]\nreply_margin = 0.1\n", "robot.toml: bus.reply_margin: unknown key"),
        ("[buss]\nread_block = 'direct'\n", "robot.toml: buss: unknown key"),
        ("[bus]\nread_block = 'fast'\n", "robot.toml: bus.read_block: 'fast' is not one of"),
        (
            "[safety]\ndamping_cycles = 2.5\n",
            "robot.toml: safety.damping_cycles: expected an integer",
        ),
        ("[run]\nread_only = 1\n", "robot.toml: run.read_only: expected true or false"),
        (
            "[telemetry]\nlisten = 'tcp/127.0.0.1:1'\n",
            "robot.toml: telemetry.listen: expected a list",
        ),
        ("[run]\nduration_s = -1\n", "robot.toml: run.duration_s: -1.0 is not > 0"),
        ("[safety]\ndamping_cycles = 0\n", "robot.toml: [safety] SafetyConfig.damping_cycles"),
        ("bus = 3\n", "robot.toml: bus: expected a table"),
        ("[bus\n", "robot.toml: not valid TOML"),
    ],
)
def test_file_errors_name_the_file_and_the_key(text: str, message: str) -> None:
    with pytest.raises(AppConfigError) as caught:
        parse_config(text, "robot.toml")
    assert str(caught.value).startswith(message), str(caught.value)


def test_a_missing_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(AppConfigError, match=r"nope\.toml: cannot read"):
        load_config(tmp_path / "nope.toml")


def test_flags_override_the_file() -> None:
    config = parse_config("[run]\nduration_s = 5\n[telemetry]\nenabled = true\n", "a.toml")
    changed = with_overrides(config, run={"duration_s": 1.5}, telemetry={"enabled": False})
    assert changed.run.duration_s == 1.5 and not changed.telemetry.enabled
    assert with_overrides(config) is config
