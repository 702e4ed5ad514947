"""Plots of a harness walk: a top view like the paper's Fig. 6, and the sagittal CoP over time.

Top: the bricks (footholds) with their CoP boxes, the CoM, the DCM and the measured CoP paths,
pushes as arrows at the CoM. Bottom: x of the measured, commanded and nominal CoP and of the DCM
against time, single-support phases shaded. World frame, SI; matplotlib's Agg canvas.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrow, Rectangle

from firmware_py.lip.footsteps import make_footstep_plan
from firmware_py.lip.params import GaitParams
from firmware_py.lipsim.config import Push
from tools.harness.record import Trajectory, WalkSummary

ARROW_M_PER_N = 0.0008  # push arrow length per newton [m/N]


def plot_dev_walk(summary: WalkSummary, record: Trajectory, gait: GaitParams,
                  pushes: tuple[Push, ...], path: str | Path) -> None:
    """Draw the walk to the PNG ``path``."""
    fig = Figure(figsize=(12.0, 7.5), dpi=110)
    FigureCanvasAgg(fig)
    top, bottom = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    plan = make_footstep_plan(gait)
    for foot in plan.sequence:
        colour = "tab:blue" if foot.is_left else "tab:red"
        (x0, x1), (y0, y1) = foot.sole_box_in_world
        top.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec=colour, lw=1.2))
        (c0, c1), (d0, d1) = foot.cop_box_in_world
        top.add_patch(Rectangle((c0, d0), c1 - c0, d1 - d0, fill=False, ec=colour, lw=0.5,
                                ls="--"))
    t, com, dcm = record["time_s"], record["com_m"], record["dcm_m"]
    cop = record["cop_measured_m"]
    top.plot(cop[:, 0], cop[:, 1], color="0.55", lw=0.5, label="CoP measured (F/T)")
    top.plot(dcm[:, 0], dcm[:, 1], color="tab:purple", lw=1.2, label="DCM")
    top.plot(com[:, 0], com[:, 1], color="black", lw=1.6, label="CoM")
    for push, onset in zip(pushes, summary.push_onsets_s, strict=True):
        if onset is None or len(t) == 0:
            continue
        k = int(min(np.searchsorted(t, onset), len(t) - 1))
        fx, fy = push.force_in_world_n
        top.add_patch(FancyArrow(com[k, 0], com[k, 1], fx * ARROW_M_PER_N, fy * ARROW_M_PER_N,
                                 width=0.004, head_width=0.02, head_length=0.02,
                                 color="tab:orange", length_includes_head=True))
    if summary.fell and len(t):
        top.plot(com[-1, 0], com[-1, 1], "x", color="crimson", ms=12, mew=2, label="fall")
    top.set_aspect("equal")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    durations = ", ".join(f"{d:.3f}" for d in summary.step_durations_s)
    top.set_title(f"whole-body walk, {summary.timing} timing, seed {summary.seed}: "
                  f"{'fell (' + summary.fall_reason + ')' if summary.fell else 'walked'}, "
                  f"{summary.steps_taken} steps; single support [s]: {durations}", fontsize=8)
    top.legend(loc="upper left", fontsize=7, ncol=4)
    top.grid(True, lw=0.3)
    _sagittal(bottom, summary, record)
    fig.tight_layout()
    fig.savefig(str(path))


def _sagittal(ax, summary: WalkSummary, record: Trajectory) -> None:
    t = record["time_s"]
    starts = [end - d for end, d in zip(summary.touchdown_times_s, summary.step_durations_s,
                                        strict=True)]
    for start, end in zip(starts, summary.touchdown_times_s, strict=True):
        ax.axvspan(start, end, color="0.92", lw=0)
    ax.plot(t, record["cop_measured_m"][:, 0], color="0.4", lw=0.6, label="CoP measured")
    ax.plot(t, record["cop_command_m"][:, 0], color="tab:green", lw=0.8, label="CoP command")
    ax.plot(t, record["cop_nominal_m"][:, 0], color="tab:olive", lw=0.8, ls="--",
            label="CoP nominal")
    ax.plot(t, record["dcm_m"][:, 0], color="tab:purple", lw=1.0, label="DCM")
    ax.set_xlabel("time [s] (single support shaded)")
    ax.set_ylabel("x [m]")
    ax.set_title(f"RMS CoP error (measured - nominal) {summary.rms_cop_error_m:.4f} m", fontsize=8)
    ax.legend(loc="upper left", fontsize=7, ncol=4)
    ax.grid(True, lw=0.3)
