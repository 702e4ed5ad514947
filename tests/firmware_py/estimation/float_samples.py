"""Inputs and the comparison shared by the estimator's float-form tests (bit-for-bit checks)."""

from __future__ import annotations

import numpy as np


def same(a: object, b: object) -> bool:
    """The same float64 bytes (so -0.0 differs from 0.0, and NaN equals NaN)."""
    return np.asarray(a, dtype=float).tobytes() == np.asarray(b, dtype=float).tobytes()


def draw(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Normal numbers over 16 decades, with exact zeros and negative zeros mixed in."""
    x = rng.normal(size=shape) * 10.0 ** rng.integers(-8, 8, size=shape)
    pick = rng.random(shape)
    x[pick < 0.08] = 0.0
    x[(pick >= 0.08) & (pick < 0.16)] = -0.0
    return x
