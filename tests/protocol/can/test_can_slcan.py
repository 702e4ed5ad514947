"""SLCAN lines: frame formatting and parsing round trip, malformed lines, the line splitter."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.can.errors import SlcanError
from protocol.can.slcan import LineSplitter, SlcanFrame, format_frame, parse_frame

# Seeded: the same examples every run (DEVELOPING.md: deterministic tests).
SETTINGS = settings(derandomize=True, deadline=None)


@st.composite
def frames(draw: st.DrawFn) -> SlcanFrame:
    extended = draw(st.booleans())
    remote = draw(st.booleans())
    arbitration_id = draw(st.integers(0, 0x1FFFFFFF if extended else 0x7FF))
    data = draw(st.binary(max_size=8))
    return SlcanFrame(arbitration_id, bytes(len(data)) if remote else data, extended, remote)


@SETTINGS
@given(frames())
def test_format_then_parse_is_the_same_frame(frame: SlcanFrame) -> None:
    line = format_frame(frame)
    assert line.endswith(b"\r")
    assert parse_frame(line[:-1].decode()) == frame


def test_standard_frame_line_is_what_python_can_expects() -> None:
    frame = SlcanFrame(0x100, bytes.fromhex("E80330F8FF7F1FA6"))
    assert format_frame(frame) == b"t1008E80330F8FF7F1FA6\r"
    assert format_frame(frame, timestamp_ms=60001) == b"t1008E80330F8FF7F1FA60001\r"


def test_a_trailing_timestamp_is_tolerated() -> None:
    assert parse_frame("t12320102FFFF") == SlcanFrame(0x123, b"\x01\x02")


@pytest.mark.parametrize(
    ("line", "offset"),
    [
        ("t1G08", 2),  # not hex
        ("t80000", 1),  # ID beyond 11 bits
        ("t1009", 4),  # length > 8
        ("t1002AB", 7),  # ends early
        ("t1001ABC", 8),  # stray characters
        ("x100", 0),  # not a frame
    ],
)
def test_malformed_lines_name_the_offset(line: str, offset: int) -> None:
    with pytest.raises(SlcanError) as exc:
        parse_frame(line)
    assert exc.value.offset == offset


def test_splitter_joins_lines_across_chunks() -> None:
    splitter = LineSplitter()
    assert splitter.feed(b"S8\rO") == ["S8"]
    assert splitter.feed(b"\r\rt10") == ["O", ""]
    assert splitter.feed(b"00\r") == ["t1000"]


def test_splitter_drops_a_whole_overlong_line() -> None:
    splitter = LineSplitter(max_line_bytes=8)
    assert splitter.feed(b"0123456789abcdef\rV\r") == ["V"]
    assert splitter.overlong_lines == 1
