"""One entry point per direction for every sensor frame, whatever its kind.

``encoder_for``/``decoder_for`` pick the allocation-light function of a layout once (for hot
loops); ``encode``/``decode`` are the convenient, allocating forms for tools and tests.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from protocol.can.codec import (
    FloatOut,
    Indexable,
    Payload,
    decode_quaternion_into,
    decode_vector_into,
    encode_quaternion_into,
    encode_vector_into,
)
from protocol.can.errors import CanFrameError
from protocol.can.layout import (
    COUNTER_MASK,
    DATA_BYTES,
    LAYOUT_BY_ID,
    SATURATED_BIT,
    FrameKind,
    FrameLayout,
)

Encoder = Callable[[FrameLayout, Indexable, int, bytearray], bool]
Decoder = Callable[[FrameLayout, Payload, FloatOut], int]


def encoder_for(layout: FrameLayout) -> Encoder:
    """The ``encode_*_into`` function of ``layout``'s kind."""
    if layout.kind is FrameKind.QUATERNION:
        return encode_quaternion_into
    return encode_vector_into


def decoder_for(layout: FrameLayout) -> Decoder:
    """The ``decode_*_into`` function of ``layout``'s kind."""
    if layout.kind is FrameKind.QUATERNION:
        return decode_quaternion_into
    return decode_vector_into


def value_count(layout: FrameLayout) -> int:
    """Number of SI values a frame decodes to: 3, or 4 for a quaternion (w, x, y, z)."""
    return 4 if layout.kind is FrameKind.QUATERNION else 3


@dataclass(frozen=True)
class DecodedFrame:
    """A checked frame: its layout, SI values (w, x, y, z for a quaternion), counter, flag."""

    layout: FrameLayout
    values: tuple[float, ...]
    counter: int
    saturated: bool


def layout_of(arbitration_id: int) -> FrameLayout:
    """The layout sent under ``arbitration_id``; CanFrameError for an ID that is no sensor's."""
    layout = LAYOUT_BY_ID.get(arbitration_id)
    if layout is None:
        raise CanFrameError("is not a sensor frame ID", arbitration_id=arbitration_id)
    return layout


def encode(layout: FrameLayout, values: Sequence[float], counter: int) -> tuple[bytes, bool]:
    """The 8 payload bytes of a frame and whether a value saturated."""
    out = bytearray(DATA_BYTES)
    saturated = encoder_for(layout)(layout, values, counter, out)
    return bytes(out), saturated


def decode(arbitration_id: int, data: Payload) -> DecodedFrame:
    """Check and decode one received frame (raises a CanFrameError naming ID and offset)."""
    layout = layout_of(arbitration_id)
    values = [0.0] * value_count(layout)
    status = decoder_for(layout)(layout, data, values)
    return DecodedFrame(
        layout=layout,
        values=tuple(values),
        counter=status & COUNTER_MASK,
        saturated=bool(status & SATURATED_BIT),
    )
