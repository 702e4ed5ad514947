"""A preallocated single-producer / single-consumer ring of fixed-size byte slots.

The control loop is the only producer and the publisher thread the only consumer. Neither ever
blocks or takes a lock: the producer owns ``_written`` (records pushed, ever), the consumer owns
``_read`` (records consumed or skipped, ever); each reads the other's counter. This relies on the
GIL making an ``int`` attribute store atomic and ordered (CPython with the GIL). The producer
also announces the record it is about to write (``_claimed``) before copying, so the consumer
knows which slot may be half written.

When the ring is full, the policy decides (``DropPolicy``):

- ``NEWEST`` (drop-newest): ``push`` refuses the new record; the consumer later sees every
  record that was accepted, in order, with no gap but at the end.
- ``OLDEST`` (drop-oldest, the default for telemetry: fresh data matters most): ``push`` always
  writes, over the oldest unread slot, so the ring holds the newest ``slot_count`` records. The
  consumer skips records overwritten before it got to them, and re-reads when the producer
  reached its slot during the copy (a sequence check after the copy, as a seqlock does).

``dropped`` counts records lost either way.
"""

from __future__ import annotations

import enum

from firmware_py.telemetry.errors import TelemetryError


class RingError(TelemetryError):
    """A ring was built or used wrongly (sizes named)."""


class DropPolicy(enum.Enum):
    """Which record is lost when the ring is full."""

    OLDEST = "oldest"
    NEWEST = "newest"


class Ring:
    """``slot_count`` slots of ``slot_size`` bytes each, all allocated here."""

    def __init__(
        self, slot_size: int, slot_count: int, policy: DropPolicy = DropPolicy.OLDEST
    ) -> None:
        if slot_size < 1 or slot_count < 2:
            raise RingError(
                f"ring: slot_size {slot_size} must be >= 1, slot_count {slot_count} >= 2"
            )
        self.slot_size = slot_size
        self.slot_count = slot_count
        self.policy = policy
        self._storage = bytearray(slot_size * slot_count)
        view = memoryview(self._storage)
        self._slots = tuple(view[i * slot_size : (i + 1) * slot_size] for i in range(slot_count))
        self._written = 0  # producer-owned: records complete, ever
        self._claimed = 0  # producer-owned: records started, ever (_written or _written + 1)
        self._refused = 0  # producer-owned: drop-newest losses
        self._read = 0  # consumer-owned
        self._skipped = 0  # consumer-owned: drop-oldest losses it has seen

    def push(self, record: bytes | bytearray | memoryview) -> bool:
        """Copy ``record`` (exactly ``slot_size`` bytes) into the ring; never blocks.

        Returns False if the record was dropped (drop-newest and full).
        """
        if len(record) != self.slot_size:
            raise RingError(f"ring: record of {len(record)} B for slots of {self.slot_size} B")
        written = self._written
        if self.policy is DropPolicy.NEWEST and written - self._read >= self.slot_count:
            self._refused += 1
            return False
        self._claimed = written + 1  # announce the slot before touching it
        self._slots[written % self.slot_count][:] = record
        self._written = written + 1  # publish only after the bytes are in place
        return True

    def pop_into(self, out: bytearray | memoryview) -> bool:
        """Copy the oldest unread record into ``out``; False if there is none."""
        n = self.slot_count
        while True:
            read = self._read
            if self._written == read:
                return False
            # Records older than _claimed - n have been (or are being) overwritten.
            oldest_intact = self._claimed - n
            if read < oldest_intact:
                self._skip_to(oldest_intact)
                continue
            out[: self.slot_size] = self._slots[read % n]
            if read < self._claimed - n:  # the producer reached our slot while we copied
                continue
            self._read = read + 1
            return True

    def _skip_to(self, sequence: int) -> None:
        self._skipped += sequence - self._read
        self._read = sequence

    def __len__(self) -> int:
        """Unread records (at most ``slot_count``)."""
        return min(self._written - self._read, self.slot_count)

    @property
    def pushed(self) -> int:
        """Records the producer wrote, ever."""
        return self._written

    @property
    def dropped(self) -> int:
        """Records lost: refused (drop-newest) or overwritten unread (drop-oldest)."""
        pending_overwritten = max(0, self._claimed - self.slot_count - self._read)
        return self._refused + self._skipped + pending_overwritten
