"""Telemetry from the runtime: the record writer, the SPSC ring and the Zenoh publisher.

The loop's telemetry stage (:class:`~firmware_py.telemetry.writer.RingTelemetry`) copies each
cycle into a preallocated record and pushes it into a :class:`~firmware_py.telemetry.ring.Ring`;
a :class:`~firmware_py.telemetry.publisher.TelemetryPublisher` thread publishes from the ring.
The loop never waits on either.
"""
