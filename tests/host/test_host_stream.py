"""Record checks (version first, then layout) and cycle-counter bookkeeping."""

from __future__ import annotations

from host_fakes import walk_records, with_version

from host.stream import RecordChecker, SequenceTracker, StreamStats, version_mismatch_message
from protocol.telemetry import SCHEMA_VERSION, TelemetryRecord, TelemetrySchema

KEY = "strider/strider/telemetry"


def test_a_good_record_comes_back_with_its_schema() -> None:
    checker = RecordChecker(KEY)
    schema, problem = checker.check(walk_records(1)[0])
    assert problem == "" and schema == TelemetrySchema()
    small = TelemetrySchema(6, 1)
    schema, problem = checker.check(bytes(TelemetryRecord(small).buffer))
    assert problem == "" and schema == small  # the layout comes from the header


def test_another_version_is_refused_naming_both_versions() -> None:
    checker = RecordChecker(KEY)
    schema, problem = checker.check(with_version(walk_records(1)[0], SCHEMA_VERSION + 1))
    assert schema is None
    assert problem == version_mismatch_message(KEY, SCHEMA_VERSION + 1)
    assert f"publishes version {SCHEMA_VERSION + 1}" in problem
    assert f"decodes version {SCHEMA_VERSION}" in problem and KEY in problem


def test_short_and_malformed_records_are_refused_with_the_reason() -> None:
    checker = RecordChecker(KEY)
    assert "shorter than" in checker.check(b"STRT")[1]
    data = bytearray(walk_records(1)[0])
    data[0:4] = b"XXXX"
    assert "bad magic" in checker.check(bytes(data))[1]
    assert "layout mismatch" in checker.check(walk_records(1)[0][:-8])[1]


def test_sequence_tracker_counts_gaps_and_restarts() -> None:
    tracker = SequenceTracker()
    for cycle in (0, 1, 2, 5, 6, 0, 1, 3):
        tracker.add(cycle)
    assert tracker.missing_cycles == 2 + 1
    assert tracker.restarts == 1
    assert tracker.last_cycle == 3
    assert StreamStats(dropped=2, missing_cycles=3).lost == 5
