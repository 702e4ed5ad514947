"""Heat maps of the push sweep: direction x onset phase, per method and as ratios.

Panels: the largest survivable impulse [N s] for fixed timing, optimized timing and the
oracle (one colour scale), then the summary ratios, optimized / fixed and optimized / oracle.
Values are written in the cells. matplotlib's Agg canvas, no global state.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from firmware_py.lipsim.sweep import SweepResult, ratio_grid, summarize


def plot_lip_sweep(result: SweepResult, path: str | Path) -> None:
    """Draw ``result`` to the PNG ``path``."""
    grids = {m: result.impulse_grid_ns(m) for m in ("fixed", "optimized", "oracle")}
    panels = [
        ("fixed timing [N s]", grids["fixed"], "viridis", "{:.1f}"),
        ("optimized timing [N s]", grids["optimized"], "viridis", "{:.1f}"),
        ("oracle (physical limit) [N s]", grids["oracle"], "viridis", "{:.1f}"),
        ("optimized / fixed", ratio_grid(grids["optimized"], grids["fixed"]), "magma", "{:.2f}"),
        ("optimized / oracle", ratio_grid(grids["optimized"], grids["oracle"]), "cividis",
         "{:.2f}"),
    ]
    top = float(np.nanmax(grids["oracle"])) if np.isfinite(grids["oracle"]).any() else 1.0
    fig = Figure(figsize=(15.0, 9.5), dpi=110)
    FigureCanvasAgg(fig)
    phases, directions = result.phases, result.directions_deg
    for k, (title, grid, cmap, fmt) in enumerate(panels):
        ax = fig.add_subplot(2, 3, k + 1 if k < 3 else k + 2)
        limits = (0.0, top) if k < 3 else (None, None)
        image = ax.imshow(grid, origin="lower", aspect="auto", cmap=cmap, vmin=limits[0],
                          vmax=limits[1])
        fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04)
        for i in range(grid.shape[0]):
            for j in range(grid.shape[1]):
                if np.isfinite(grid[i, j]):
                    # These colour maps are dark at the low end: white text there.
                    dark = float(image.norm(grid[i, j])) < 0.6
                    ax.text(j, i, fmt.format(grid[i, j]), ha="center", va="center",
                            fontsize=7, color="white" if dark else "black")
        ax.set_xticks(range(len(phases)), [f"{p:.2f}" for p in phases], fontsize=7,
                      rotation=90)
        ax.set_yticks(range(len(directions)), [f"{d:g}" for d in directions], fontsize=7)
        ax.set_xlabel(f"onset phase of step {result.config.step}'s single support")
        ax.set_ylabel("push direction [deg] (0 = +x forward, 90 = +y left)")
        ax.set_title(title, fontsize=9)
    summary = summarize(result)
    notes = fig.add_subplot(2, 3, 4)
    notes.axis("off")
    notes.text(0.0, 0.95, "\n".join([
        f"pushed step: {result.config.step}, held {result.config.duration_s:g} s",
        f"bisection tolerance: {result.config.tolerance_n:g} N",
        "",
        "optimized / fixed, sagittal cells:",
        f"  mean {summary.optimized_over_fixed_sagittal_mean:.2f}, "
        f"min {summary.optimized_over_fixed_sagittal_min:.2f}",
        f"optimized / fixed, all cells: {summary.optimized_over_fixed_mean:.2f}",
        f"optimized / oracle, all cells: {summary.optimized_over_oracle_mean:.2f}",
        f"optimized / oracle, sagittal: {summary.optimized_over_oracle_sagittal_mean:.2f}",
        f"fixed / oracle, all cells: {summary.fixed_over_oracle_mean:.2f}",
    ]), va="top", family="monospace", fontsize=9, transform=notes.transAxes)
    fig.suptitle(f"largest survivable push, {result.config.duration_s:g} s, "
                 f"{result.config.walk.solver} solver", fontsize=10)
    fig.tight_layout()
    fig.savefig(str(path))
