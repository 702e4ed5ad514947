"""The URDF generator and the checked-in strider.urdf."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from protocol.robot import DEFAULT_URDF_PATH, load_robot_description, urdf_from_description
from tools import cli


def test_checked_in_urdf_is_current() -> None:
    text = urdf_from_description(load_robot_description())
    assert DEFAULT_URDF_PATH.read_text(encoding="utf-8") == text, "run `strider urdf`"


def test_generation_is_deterministic_and_stable() -> None:
    first = urdf_from_description(load_robot_description())
    second = urdf_from_description(load_robot_description())
    assert first == second
    assert "-0 " not in first and 'e-0"' not in first


def test_urdf_structure() -> None:
    robot = load_robot_description()
    root = ET.fromstring(urdf_from_description(robot))
    links = {link.get("name"): link for link in root.findall("link")}
    joints = root.findall("joint")
    assert len(links) == len(robot.links) + len(robot.frames)
    revolute = [j for j in joints if j.get("type") == "revolute"]
    assert [j.get("name") for j in revolute] == list(robot.joint_names)
    masses = [float(link.find("inertial/mass").get("value")) for link in links.values()]
    assert sum(masses) == pytest.approx(45.0)
    # Massless frames carry an explicit zero inertial (PyBullet would give them 1 kg).
    for frame in robot.frames:
        assert float(links[frame.name].find("inertial/mass").get("value")) == 0.0
    knee = next(j for j in revolute if j.get("name") == "right_knee")
    assert knee.find("limit").attrib == {
        "lower": "0",
        "upper": "2.4",
        "effort": "44.7",
        "velocity": "3.54",
    }
    assert root.find("joint/dynamics") is None


def test_cli_check_and_write(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["urdf", "--check"]) == 0
    out = tmp_path / "strider.urdf"
    assert cli.main(["urdf", "--out", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == DEFAULT_URDF_PATH.read_text(encoding="utf-8")
    out.write_text(out.read_text(encoding="utf-8").replace("44.7", "45"), encoding="utf-8")
    assert cli.main(["urdf", "--check", "--out", str(out)]) == 1
    assert "out of date" in capsys.readouterr().err
    assert cli.main(["urdf", "--check", "--out", str(tmp_path / "none.urdf")]) == 2
