"""Figures of the walk itself: the top view (like the paper's Fig. 6/10) and DCM/CoP in time.

Each function takes a :class:`~host.recording.Recording` and returns a matplotlib ``Figure``
made without pyplot (no global state, any thread, no display needed).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from host.labels import RobotLabels
from host.recording import Recording
from host.steps import footholds, push_events, step_boundaries


def draw_footholds(ax, points: np.ndarray, labels: RobotLabels) -> None:
    """Foot outlines (length along x, width along y) centred on each foothold [m]."""
    for i, (x, y) in enumerate(points):
        ax.add_patch(Rectangle(
            (x - labels.foot_length_m / 2, y - labels.foot_width_m / 2),
            labels.foot_length_m, labels.foot_width_m,
            fill=False, edgecolor="0.45", linewidth=1.0,
            label="planned footholds" if i == 0 else None,
        ))  # fmt: skip


def top_view(recording: Recording, labels: RobotLabels) -> Figure:
    """Footholds, CoM, DCM and measured CoP seen from above; pushes marked at the CoM."""
    r = recording.records
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    ax = fig.add_subplot()
    draw_footholds(ax, footholds(r), labels)
    ax.plot(r["cop_measured_in_world_m"][:, 0], r["cop_measured_in_world_m"][:, 1],
            color="tab:green", linewidth=0.7, alpha=0.8, label="CoP measured")
    ax.plot(r["dcm_in_world_m"][:, 0], r["dcm_in_world_m"][:, 1], color="tab:red",
            linewidth=1.2, label="DCM")
    ax.plot(r["com_position_in_world_m"][:, 0], r["com_position_in_world_m"][:, 1],
            color="tab:blue", linewidth=1.5, label="CoM")  # fmt: skip
    for i, push in enumerate(push_events(r, recording.time_s)):
        ax.plot(push.com_x_m, push.com_y_m, marker="*", markersize=14, color="tab:orange",
                linestyle="none", label="push detected" if i == 0 else None)
        # Recording time (from the runtime's start), not the walk summary's (from the walk's).
        ax.annotate(f"detected at {push.time_s:.2f} s (recording)\n|DCM err| {push.size_m:.3f} m",
                    (push.com_x_m, push.com_y_m), textcoords="offset points", xytext=(8, 12),
                    fontsize=8)  # fmt: skip
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m] (world, forward)")
    ax.set_ylabel("y [m] (world, left)")
    ax.set_title(f"Top view: {len(r)} records, {recording.channel.key}")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="upper left", fontsize=8, ncols=5)
    return fig


def dcm_cop_in_time(recording: Recording) -> Figure:
    """DCM and CoP x and y (measured and desired) against time, step boundaries as lines."""
    r, t = recording.records, recording.time_s
    fig = Figure(figsize=(11, 6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    boundaries = t[step_boundaries(r["plan_step_index"])]
    pushes = push_events(r, t)
    for axis, ax in enumerate(axes):
        ax.plot(t, r["dcm_in_world_m"][:, axis], color="tab:red", label="DCM")
        ax.plot(t, r["dcm_desired_in_world_m"][:, axis], color="tab:red", linestyle="--",
                linewidth=0.9, label="DCM desired")
        ax.plot(t, r["cop_measured_in_world_m"][:, axis], color="tab:green", linewidth=0.8,
                label="CoP measured")
        ax.plot(t, r["cop_desired_in_world_m"][:, axis], color="tab:green", linestyle="--",
                linewidth=0.9, label="CoP desired")  # fmt: skip
        for i, b in enumerate(boundaries):
            ax.axvline(b, color="0.6", linewidth=0.6, linestyle=":",
                       label="step boundary" if i == 0 else None)  # fmt: skip
        for i, push in enumerate(pushes):
            ax.axvline(push.time_s, color="tab:orange", linewidth=1.5,
                       label="push detected" if i == 0 else None)  # fmt: skip
        ax.set_ylabel(f"{'xy'[axis]} [m] (world)")
        ax.grid(True, linewidth=0.3)
    axes[0].legend(loc="upper left", fontsize=8, ncols=3)
    axes[0].set_title("DCM and CoP against time")
    axes[1].set_xlabel(_time_label(recording))
    return fig


def _time_label(recording: Recording) -> str:
    base = recording.metadata.get("strider.recording", {}).get("time_base", "record")
    return f"t [s] since the first record ({base} time)"
