"""Figures of the experiment's statistics: step durations, joint currents, cycle timing.

Each function takes a :class:`~host.recording.Recording` and returns a matplotlib ``Figure``
made without pyplot.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from host.labels import RobotLabels
from host.recording import Recording
from host.steps import NominalGait, step_timings


def step_durations(recording: Recording, gait: NominalGait) -> Figure:
    """Single and double support of every complete step against the nominal timing [s]."""
    steps = step_timings(recording.records, recording.time_s)
    fig = Figure(figsize=(10, 4.5), layout="constrained")
    ax = fig.add_subplot()
    index = np.array([s.index for s in steps])
    ax.bar(index - 0.2, [s.single_support_s for s in steps], width=0.4, color="tab:blue",
           label="single support")
    ax.bar(index + 0.2, [s.double_support_s for s in steps], width=0.4, color="tab:gray",
           label="double support")
    ax.plot(index, [s.duration_s for s in steps], marker="o", color="k", linewidth=1.0,
            label="step (boundary to boundary)")
    ax.axhline(gait.single_support_s, color="tab:blue", linestyle="--", linewidth=1.0,
               label=f"nominal single support {gait.single_support_s:g} s")
    ax.axhline(gait.double_support_s, color="tab:gray", linestyle="--", linewidth=1.0,
               label=f"nominal double support {gait.double_support_s:g} s")
    ax.axhline(gait.step_s, color="k", linestyle=":", linewidth=1.0,
               label=f"nominal step {gait.step_s:g} s")  # fmt: skip
    ax.set_xlabel("step index")
    ax.set_ylabel("duration [s]")
    ax.set_title(f"Step durations against nominal ({len(steps)} complete steps)")
    ax.grid(True, axis="y", linewidth=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def joint_currents(recording: Recording, labels: RobotLabels) -> Figure:
    """Measured motor current of every joint against time [A], one panel per chain."""
    r, t = recording.records, recording.time_s
    chains = [c for c in labels.chains if any(j.chain == c for j in labels.joints)]
    groups = [[i for i, j in enumerate(labels.joints) if j.chain == c] for c in chains]
    if not groups:
        chains, groups = ["all joints"], [list(range(len(labels.joints)))]
    fig = Figure(figsize=(11, 2.6 * len(groups) + 0.6), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(groups), 1, sharex=True))
    for ax, chain, members in zip(axes, chains, groups, strict=True):
        for i in members:
            ax.plot(t, r["joint_current_a"][:, i], linewidth=0.8, label=labels.joints[i].name)
        ax.set_ylabel(f"{chain}\ncurrent [A]")
        ax.grid(True, linewidth=0.3)
        ax.legend(fontsize=6, loc="upper right", ncols=3)
    axes[0].set_title("Joint currents (measured)")
    axes[-1].set_xlabel("t [s] since the first record")
    return fig


def cycle_timing(recording: Recording) -> Figure:
    """Histograms of the measured period, slack and compute time [ms]; overruns in the title."""
    r = recording.records
    fig = Figure(figsize=(11, 3.8), layout="constrained")
    axes = fig.subplots(1, 3)
    series = (
        ("period", r["timing_period_ns"], "tab:blue"),
        ("slack", r["timing_slack_ns"], "tab:green"),
        ("compute", r["timing_compute_ns"], "tab:purple"),
    )
    for ax, (name, values_ns, color) in zip(axes, series, strict=True):
        values_ms = values_ns * 1e-6
        ax.hist(values_ms, bins=50, color=color)
        ax.set_xlabel(f"{name} [ms]")
        ax.set_yscale("log")
        p50, p99 = np.percentile(values_ms, [50, 99]) if len(values_ms) else (0.0, 0.0)
        ax.set_title(f"{name}: p50 {p50:.3f} ms, p99 {p99:.3f} ms", fontsize=9)
        ax.grid(True, linewidth=0.3)
    axes[0].set_ylabel("cycles")
    overruns = int(r["timing_overruns"][-1]) if len(r) else 0
    skipped = int(r["timing_skipped_cycles"][-1]) if len(r) else 0
    fig.suptitle(f"Cycle timing of {len(r)} cycles: {overruns} overruns, "
                 f"{skipped} skipped cycles (runtime counters at the last record)")  # fmt: skip
    return fig
