"""The layout of a Strider telemetry MCAP file: channels, encodings, metadata names.

A recording of robot ``R`` holds three channels:

- ``strider/R/telemetry`` — every record as JSON (``message_encoding`` ``json``, schema
  ``strider.Telemetry`` in ``jsonschema`` encoding): Foxglove and PlotJuggler show named fields.
- ``strider/R/telemetry/raw`` — every record's bytes exactly as published (``message_encoding``
  :data:`RAW_ENCODING`; its schema is the schema description record, encoding
  :data:`DESCRIPTION_ENCODING`), so a recording can be replayed and compared byte for byte.
- ``strider/R/telemetry/schema`` — one JSON message: the schema description record
  (``strider.TelemetrySchema``).

``log_time`` and ``publish_time`` of every telemetry message are the record's own ``time_ns``
(sim time or CLOCK_MONOTONIC of the robot, as the :data:`METADATA_RECORDING` metadata's
``time_base`` says), and ``sequence`` is the record's cycle (modulo 2^32). Metadata records:
:data:`METADATA_RECORDING` (what was recorded, from where, in which time base),
:data:`METADATA_GAIT` (nominal gait, if given) and :data:`METADATA_SUMMARY` (counts at the end).
"""

from __future__ import annotations

from protocol.telemetry import SCHEMA_VERSION

RAW_ENCODING = f"strider.telemetry.v{SCHEMA_VERSION}"
"""``message_encoding`` of the raw channel: the binary record of this schema version."""

DESCRIPTION_ENCODING = "strider.telemetry.description"
"""Schema encoding of the raw channel: the schema description record (UTF-8 JSON)."""

RAW_SCHEMA_NAME = "strider.telemetry"

METADATA_RECORDING = "strider.recording"
METADATA_GAIT = "strider.gait"
METADATA_SUMMARY = "strider.recording.summary"

PROFILE = ""
LIBRARY = "strider host recorder"


def json_topic(key: str) -> str:
    """Topic of the JSON records for telemetry key ``key``."""
    return key


def raw_topic(key: str) -> str:
    """Topic of the raw records for telemetry key ``key``."""
    return key + "/raw"


def description_topic(key: str) -> str:
    """Topic of the schema description message for telemetry key ``key``."""
    return key + "/schema"
