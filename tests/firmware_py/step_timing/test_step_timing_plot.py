"""The solution-geometry figure: a real PNG with the paper's elements drawn."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from firmware_py.step_timing import solve_analytic, solve_exact
from firmware_py.step_timing.cases import PushCaseConfig, push_problem
from tools.plots.solution_geometry import nominal_dcm, plot_solution_geometry


@pytest.mark.parametrize("tolerance", [None, (math.inf, math.inf)])
def test_plot_writes_a_nontrivial_png(tmp_path: Path, tolerance: object) -> None:
    p = push_problem(PushCaseConfig(), True, 0.3, 120.0, 0.4)
    if tolerance is not None:
        from dataclasses import replace

        p = replace(p, dcm_tolerance=tolerance, remaining_time_nominal=None)
    path = tmp_path / "geometry.png"
    plot_solution_geometry(p, solve_analytic(p), path)
    assert path.stat().st_size > 20_000
    image = imread(str(path))
    assert image.shape[0] > 400 and image.shape[1] > 600
    # Not blank: many distinct colours are drawn.
    colours = np.unique((image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 50


def test_plot_of_exact_solution_and_nominal_dcm(tmp_path: Path) -> None:
    p = push_problem(PushCaseConfig(), False, 0.1, 150.0, math.pi)
    plot_solution_geometry(p, solve_exact(p), tmp_path / "exact.png", method="exact")
    assert (tmp_path / "exact.png").stat().st_size > 20_000
    before = nominal_dcm(p)
    assert before is not None
    jump = 150.0 * 0.1 / (45.0 * PushCaseConfig().omega)
    assert math.hypot(p.dcm[0] - before[0], p.dcm[1] - before[1]) == pytest.approx(jump)
