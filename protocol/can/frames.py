"""One entry point per direction for every sensor frame, whatever its kind.

``encoder_for``/``decoder_for`` pick the allocation-light function of a layout once (for hot
loops; ``checker_for``/``values_writer_for`` the decoder's two halves); ``encode``/``decode``
are the convenient, allocating forms for tools and tests.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from protocol.can.codec import (
    FloatOut,
    Indexable,
    Payload,
    check_quaternion_frame,
    check_vector_frame,
    decode_quaternion_into,
    decode_vector_into,
    encode_quaternion_into,
    encode_vector_into,
    quaternion_values_into,
    vector_values_into,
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
RawFrame = tuple[int, int, int, int]
"""A checked frame's three raw ``int16`` fields and its status byte."""
Checker = Callable[[FrameLayout, Payload], RawFrame]
ValuesWriter = Callable[[FrameLayout, RawFrame, FloatOut], None]


def encoder_for(layout: FrameLayout) -> Encoder:
    """The ``encode_*_into`` function of ``layout``'s kind."""
    return _CODEC_OF_KIND[_kind(layout)][0]


def decoder_for(layout: FrameLayout) -> Decoder:
    """The ``decode_*_into`` function of ``layout``'s kind."""
    return _CODEC_OF_KIND[_kind(layout)][1]


def checker_for(layout: FrameLayout) -> Checker:
    """The ``check_*_frame`` function of ``layout``'s kind (the decoder's checks alone)."""
    return _CODEC_OF_KIND[_kind(layout)][2]


def values_writer_for(layout: FrameLayout) -> ValuesWriter:
    """The ``*_values_into`` function of ``layout``'s kind (the decoder's writes alone)."""
    return _CODEC_OF_KIND[_kind(layout)][3]


def _kind(layout: FrameLayout) -> bool:
    """The key of ``_CODEC_OF_KIND``: is ``layout`` an orientation (quaternion) frame?"""
    return layout.kind is FrameKind.QUATERNION


#: Per kind (quaternion or not): encoder, decoder, checker, values writer.
_CODEC_OF_KIND: dict[bool, tuple[Encoder, Decoder, Checker, ValuesWriter]] = {
    True: (encode_quaternion_into, decode_quaternion_into, check_quaternion_frame,
           quaternion_values_into),
    False: (encode_vector_into, decode_vector_into, check_vector_frame, vector_values_into),
}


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
