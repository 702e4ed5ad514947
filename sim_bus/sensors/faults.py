"""Seeded fault injection for one emulated sensor node: drop frames, corrupt bytes, freeze.

Every frame a node puts on the bus passes :meth:`FaultInjector.apply` after it was encoded:

- drop: the frame never reaches the bus, but the node's counter still advances (a frame lost
  on the wire or in an adapter's FIFO), so the receiver sees a counter jump;
- corrupt: one byte (offset 0..7, uniform) is XORed with a non-zero mask (1..255, uniform)
  after the CRC was computed, so the receiver sees a CRC error (CRC-8 catches any one byte);
- freeze: the node keeps sending the same counter value (a stuck sensor repeating old data).

Faults come either at random, with the configured probabilities per frame, or on request
(``drop_next``, ``corrupt_next``, ``freeze_counter``), optionally for one frame ID only. The
generator is drawn from only when a probability is non-zero or a byte is corrupted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim_bus.sensors.errors import SensorSimError

ANY_ID = -1
"""Key of requests that apply to every frame ID."""


@dataclass(frozen=True)
class FaultConfig:
    """Random faults per frame: probabilities in [0, 1] and the seed of their generator."""

    drop_probability: float = 0.0
    corrupt_probability: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("drop_probability", "corrupt_probability"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise SensorSimError(f"fault {name} is {value}, not in [0, 1]")


class FaultInjector:
    """The fault hooks of one node; counts what it did in ``dropped`` and ``corrupted``."""

    def __init__(self, config: FaultConfig | None = None) -> None:
        self.config = config if config is not None else FaultConfig()
        self._rng = np.random.default_rng(self.config.seed)
        self._drops: dict[int, int] = {}
        self._corruptions: dict[int, int] = {}
        self._frozen: set[int] = set()
        self.dropped = 0
        self.corrupted = 0

    def drop_next(self, count: int = 1, arbitration_id: int = ANY_ID) -> None:
        """Drop the next ``count`` frames (of ``arbitration_id`` only, if given)."""
        self._drops[arbitration_id] = self._drops.get(arbitration_id, 0) + count

    def corrupt_next(self, count: int = 1, arbitration_id: int = ANY_ID) -> None:
        """Corrupt one byte of each of the next ``count`` frames (of ``arbitration_id``)."""
        self._corruptions[arbitration_id] = self._corruptions.get(arbitration_id, 0) + count

    def freeze_counter(self, frozen: bool = True, arbitration_id: int = ANY_ID) -> None:
        """Freeze (or release) the rolling counter of every frame, or of one frame ID."""
        if frozen:
            self._frozen.add(arbitration_id)
        else:
            self._frozen.discard(arbitration_id)

    def counter_frozen(self, arbitration_id: int) -> bool:
        """Whether the node must not advance this frame's counter."""
        return bool(self._frozen) and (ANY_ID in self._frozen or arbitration_id in self._frozen)

    @staticmethod
    def _take(requests: dict[int, int], arbitration_id: int) -> bool:
        for key in (arbitration_id, ANY_ID):
            if requests.get(key, 0) > 0:
                requests[key] -= 1
                return True
        return False

    def _chance(self, probability: float) -> bool:
        return probability > 0.0 and float(self._rng.random()) < probability

    def apply(self, arbitration_id: int, data: bytearray) -> bool:
        """Apply this frame's faults to ``data`` in place; False if it must not be sent."""
        config = self.config
        if not (
            self._drops
            or self._corruptions
            or config.drop_probability > 0.0
            or config.corrupt_probability > 0.0
        ):
            return True  # nothing requested, nothing random: what the checks below conclude
        if self._take(self._drops, arbitration_id) or self._chance(self.config.drop_probability):
            self.dropped += 1
            return False
        corrupt = self._take(self._corruptions, arbitration_id)
        if corrupt or self._chance(self.config.corrupt_probability):
            offset = int(self._rng.integers(0, len(data)))
            data[offset] ^= int(self._rng.integers(1, 256))
            self.corrupted += 1
        return True
