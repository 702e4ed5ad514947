"""The project-wide --push FORCE@WHEN[:DIR][/DURATION] parser."""

from __future__ import annotations

import dataclasses
import math

import pytest

from tools.errors import CliError
from tools.push_spec import (
    PushSpec,
    StepPhaseOnset,
    TimeOnset,
    format_push,
    parse_push,
    parse_pushes,
)


@pytest.mark.parametrize(
    ("text", "force", "onset", "direction", "duration"),
    [
        ("100@s3:0.5:x/0.1", 100.0, StepPhaseOnset(3, 0.5), 0.0, 0.1),
        ("100@s3:0.5", 100.0, StepPhaseOnset(3, 0.5), 0.0, 0.1),
        ("50@2.4", 50.0, TimeOnset(2.4), 0.0, 0.1),
        ("80@s2:0.7:-y", 80.0, StepPhaseOnset(2, 0.7), -90.0, 0.1),
        ("80@s2:1:y/0.2", 80.0, StepPhaseOnset(2, 1.0), 90.0, 0.2),
        ("120@s3:0.2:135/0.05", 120.0, StepPhaseOnset(3, 0.2), 135.0, 0.05),
        ("70@1.5:-x/0.3", 70.0, TimeOnset(1.5), 180.0, 0.3),
        ("0@0", 0.0, TimeOnset(0.0), 0.0, 0.1),
        ("10@S4:0:-45", 10.0, StepPhaseOnset(4, 0.0), -45.0, 0.1),
    ],
)
def test_valid_specifications(text: str, force: float, onset: object, direction: float,
                              duration: float) -> None:
    spec = parse_push(text)
    assert spec == PushSpec(force, onset, direction, duration, text)  # type: ignore[arg-type]
    assert spec.impulse_ns == pytest.approx(force * duration)
    assert spec.direction_rad == pytest.approx(math.radians(direction))


@pytest.mark.parametrize(
    ("text", "part"),
    [
        ("100", "exactly one '@'"),
        ("100@@1", "exactly one '@'"),
        ("abc@1", "FORCE 'abc'"),
        ("-5@1", "FORCE '-5'"),
        ("inf@1", "FORCE 'inf'"),
        ("100@x", "WHEN 'x'"),
        ("100@-1", "WHEN '-1'"),
        ("100@s3", "needs a phase"),
        ("100@sx:0.5", "WHEN step 'sx'"),
        ("100@s0:0.5", "WHEN step 's0'"),
        ("100@s3:1.5", "phase '1.5'"),
        ("100@s3:half", "phase 'half'"),
        ("100@s3:0.5:z", "DIR 'z'"),
        ("100@2:", "DIR ''"),
        ("100@s3:0.5:x:y", "too many ':'"),
        ("100@s3:0.5/0", "DURATION '0'"),
        ("100@s3:0.5/soon", "DURATION 'soon'"),
    ],
)
def test_errors_name_the_bad_part(text: str, part: str) -> None:
    with pytest.raises(CliError) as exc:
        parse_push(text)
    assert part in str(exc.value)
    assert repr(text) in str(exc.value)


def test_several_pushes_and_frozen_results() -> None:
    specs = parse_pushes(["100@s3:0.5:x/0.1", "40@1.0:y"])
    assert len(specs) == 2 and parse_pushes(None) == ()
    with pytest.raises(dataclasses.FrozenInstanceError):
        specs[0].force_n = 1.0  # type: ignore[misc]


def test_format_round_trips() -> None:
    for text in ("100@s3:0.5:x/0.1", "40@1.25:-y/0.2", "12.5@s1:0:33"):
        spec = parse_push(text)
        again = parse_push(format_push(spec))
        assert dataclasses.replace(again, text="") == dataclasses.replace(spec, text="")
