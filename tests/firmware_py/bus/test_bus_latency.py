"""FTDI latency timer detection against a fake sysfs tree (the sysfs root is a parameter)."""

from __future__ import annotations

from pathlib import Path

import pytest

from firmware_py.bus import BusError, latency_warning, read_latency_timer, reply_margin_s
from firmware_py.bus.latency import latency_report


def fake_adapter(root: Path, name: str = "ttyUSB0", latency: str = "16\n") -> tuple[Path, Path]:
    """A device node, a by-id link to it and its sysfs entry; returns (by-id link, sysfs)."""
    dev = root / "dev"
    (dev / "serial" / "by-id").mkdir(parents=True)
    node = dev / name
    node.touch()
    link = dev / "serial" / "by-id" / "usb-FTDI_USB__-__Serial_Converter_FT0ABC-if00-port0"
    link.symlink_to(node)
    sysfs = root / "sys"
    entry = sysfs / "bus" / "usb-serial" / "devices" / name
    entry.mkdir(parents=True)
    (entry / "latency_timer").write_text(latency, encoding="ascii")
    return link, sysfs


def test_by_id_link_resolves_to_the_adapter_timer(tmp_path: Path) -> None:
    link, sysfs = fake_adapter(tmp_path)
    timer = read_latency_timer(str(link), sysfs_root=sysfs)
    assert timer is not None
    assert (timer.device, timer.latency_ms) == ("ttyUSB0", 16)
    assert timer.path == sysfs / "bus" / "usb-serial" / "devices" / "ttyUSB0" / "latency_timer"
    assert "16 ms" in latency_report(timer)


def test_high_timer_warns_with_the_fix(tmp_path: Path) -> None:
    link, sysfs = fake_adapter(tmp_path)
    timer = read_latency_timer(str(link), sysfs_root=sysfs)
    warning = latency_warning(timer)
    assert warning is not None
    assert "16 ms" in warning
    assert f"echo 1 > {timer.path}" in warning
    assert 'ATTR{latency_timer}="1"' in warning


def test_one_ms_needs_no_warning(tmp_path: Path) -> None:
    link, sysfs = fake_adapter(tmp_path, latency="1\n")
    timer = read_latency_timer(str(link), sysfs_root=sysfs)
    assert timer is not None and timer.latency_ms == 1
    assert latency_warning(timer) is None


def test_ptys_sockets_and_non_ftdi_devices_have_none(tmp_path: Path) -> None:
    _, sysfs = fake_adapter(tmp_path)
    (tmp_path / "dev" / "ttyACM0").touch()
    for port in ("socket://127.0.0.1:9000", "loop://", "/dev/pts/3", str(tmp_path / "dev/ttyACM0")):
        assert read_latency_timer(port, sysfs_root=sysfs) is None
    assert latency_warning(None) is None


def test_garbage_in_the_file_names_the_file(tmp_path: Path) -> None:
    link, sysfs = fake_adapter(tmp_path, latency="fast\n")
    with pytest.raises(BusError, match=r"latency_timer.*'fast'"):
        read_latency_timer(str(link), sysfs_root=sysfs)


def test_reply_margin_allows_twice_the_timer(tmp_path: Path) -> None:
    link, sysfs = fake_adapter(tmp_path)
    timer = read_latency_timer(str(link), sysfs_root=sysfs)
    assert reply_margin_s(timer, 0.005) == pytest.approx(0.034)  # the SDK's 2 * 16 + 2 ms
    assert reply_margin_s(None, 0.005) == 0.005
