"""Top view of a LIP walk, like the paper's Fig. 6.

Footholds as rectangles (left blue, right red, with the CoP box dashed inside), the CoM path,
the DCM path, the commanded CoP path, the planned DCM turning points, the pushes as arrows at
the CoM where they began, and the fall point if any. World frame, metres; matplotlib's Agg
canvas, no global state.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrow, Rectangle

from firmware_py.lipsim.walker import WalkResult

ARROW_M_PER_N = 0.0008  # push arrow length per newton [m/N]


def plot_lip_walk(result: WalkResult, path: str | Path, title: str | None = None) -> None:
    """Draw ``result`` to the PNG ``path``."""
    fig = Figure(figsize=(12.0, 4.2), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    for foot in result.plan.sequence:
        colour = "tab:blue" if foot.is_left else "tab:red"
        (x0, x1), (y0, y1) = foot.sole_box_in_world
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec=colour, lw=1.4))
        (c0, c1), (d0, d1) = foot.cop_box_in_world
        ax.add_patch(Rectangle((c0, d0), c1 - c0, d1 - d0, fill=False, ec=colour, lw=0.6,
                               ls="--"))
    com, dcm, cop = result.com_in_world, result.dcm_in_world, result.cop_in_world
    ax.plot(cop[:, 0], cop[:, 1], color="0.25", lw=0.8, label="CoP command")
    ax.plot(dcm[:, 0], dcm[:, 1], color="tab:purple", lw=1.4, label="DCM")
    ax.plot(com[:, 0], com[:, 1], color="black", lw=1.8, label="CoM")
    targets = np.array([p.dcm_end for p in result.reference.phases])
    ax.plot(targets[:, 0], targets[:, 1], ".", color="tab:green", ms=4,
            label="reference DCM at phase ends")
    for applied in result.pushes:
        if applied.start_time_s is None:
            continue
        k = min(round(applied.start_time_s / result.config.control_period_s), len(com) - 1)
        fx, fy = applied.push.force_in_world_n
        ax.add_patch(FancyArrow(com[k, 0], com[k, 1], fx * ARROW_M_PER_N, fy * ARROW_M_PER_N,
                                width=0.004, head_width=0.02, head_length=0.02,
                                color="tab:orange", length_includes_head=True))
        ax.annotate(f"{applied.push.force_n:g} N / {applied.push.duration_s:g} s",
                    (com[k, 0] + fx * ARROW_M_PER_N, com[k, 1] + fy * ARROW_M_PER_N),
                    fontsize=8, color="tab:orange")
    if result.fell:
        ax.plot(dcm[-1, 0], dcm[-1, 1], "x", color="crimson", ms=12, mew=2, label="fall")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (forward)")
    ax.set_ylabel("y [m] (left)")
    durations = ", ".join(f"{d:.3f}" for d in result.step_durations_s)
    status = "fell" if result.fell else "walked"
    ax.set_title(title or f"LIP walk, {result.config.timing} timing: {status}, "
                 f"{result.steps_taken} steps; single support [s]: {durations}", fontsize=9)
    ax.legend(loc="upper left", fontsize=8, ncol=5)
    xs = np.concatenate([dcm[:, 0], [f.center_in_world[0] for f in result.plan.sequence]])
    ys = np.concatenate([dcm[:, 1], [f.center_in_world[1] for f in result.plan.sequence]])
    ax.set_xlim(float(xs.min()) - 0.15, float(xs.max()) + 0.15)
    y_span = max(float(ys.max() - ys.min()), 0.2)
    mid = 0.5 * float(ys.max() + ys.min())
    ax.set_ylim(mid - 0.5 * y_span - 0.12, mid + 0.5 * y_span + 0.2)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(str(path))
