"""``strider monitor --plot``: live matplotlib plots of the walk.

Two panels against time (DCM and CoP x, then y, measured and desired, over the last
``window_s`` seconds) and a top view (CoM, DCM and CoP traces with the planned footholds as
foot outlines, like the paper's Fig. 6/10). :meth:`LivePlot.add` takes records as they come
(bounded buffers: the oldest fall out), :meth:`LivePlot.draw` updates the artists; the
monitor calls it a few times a second. The figure is given (any backend) or made by pyplot.
"""

from __future__ import annotations

import collections
from collections.abc import Iterable

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from host.labels import RobotLabels, robot_labels
from protocol.telemetry import TelemetrySchema

TRACES = ("dcm_in_world_m", "dcm_desired_in_world_m", "cop_measured_in_world_m",
          "cop_desired_in_world_m", "com_position_in_world_m")  # fmt: skip
STYLE = {
    "dcm_in_world_m": ("DCM", "tab:red", "-"),
    "dcm_desired_in_world_m": ("DCM desired", "tab:red", "--"),
    "cop_measured_in_world_m": ("CoP measured", "tab:green", "-"),
    "cop_desired_in_world_m": ("CoP desired", "tab:green", "--"),
    "com_position_in_world_m": ("CoM", "tab:blue", "-"),
}


class LivePlot:
    """Rolling plots of the last ``window_s`` seconds at ``rate_hz`` records per second."""

    def __init__(self, figure: Figure | None = None, window_s: float = 10.0,
                 rate_hz: float = 200.0, max_footholds: int = 64) -> None:  # fmt: skip
        if figure is None:
            import matplotlib.pyplot as plt

            figure = plt.figure(figsize=(12, 6), layout="constrained")
        self.figure = figure
        size = max(2, int(window_s * rate_hz))
        self._t: collections.deque[float] = collections.deque(maxlen=size)
        self._xy = {name: collections.deque(maxlen=size) for name in TRACES}
        self._footholds: collections.deque[tuple[float, float]] = collections.deque(
            maxlen=max_footholds
        )
        self._t0_ns: int | None = None
        self._labels: RobotLabels | None = None
        grid = figure.add_gridspec(2, 2, width_ratios=(1.2, 1.0))
        self.ax_x = figure.add_subplot(grid[0, 0])
        self.ax_y = figure.add_subplot(grid[1, 0], sharex=self.ax_x)
        self.ax_top = figure.add_subplot(grid[:, 1])
        self.lines: dict[tuple[str, str], object] = {}
        for name in TRACES:
            label, color, style = STYLE[name]
            if name != "com_position_in_world_m":
                for axis, ax in (("x", self.ax_x), ("y", self.ax_y)):
                    (self.lines[(name, axis)],) = ax.plot([], [], color=color, linestyle=style,
                                                          label=label)  # fmt: skip
            if name in ("dcm_in_world_m", "cop_measured_in_world_m", "com_position_in_world_m"):
                (self.lines[(name, "top")],) = self.ax_top.plot([], [], color=color, label=label)
        self.ax_x.set_ylabel("x [m]")
        self.ax_y.set_ylabel("y [m]")
        self.ax_y.set_xlabel("t [s] since the first record")
        self.ax_x.legend(loc="upper left", fontsize=7, ncols=2)
        self.ax_top.set_title("top view")
        self.ax_top.set_xlabel("x [m]")
        self.ax_top.set_ylabel("y [m]")
        self.ax_top.set_aspect("equal", adjustable="datalim")
        self.ax_top.legend(loc="upper left", fontsize=7)
        self._drawn_footholds: list[Rectangle] = []

    def add(self, records: Iterable[tuple[TelemetrySchema, bytes]]) -> int:
        """Append checked records (schema, bytes); returns how many were taken."""
        count = 0
        for schema, data in records:
            row = np.frombuffer(data, dtype=schema.dtype, count=1)[0]
            if self._labels is None:
                self._labels = robot_labels(schema.joint_count, schema.chain_count)
            if self._t0_ns is None:
                self._t0_ns = int(row["time_ns"])
            self._t.append((int(row["time_ns"]) - self._t0_ns) * 1e-9)
            for name in TRACES:
                self._xy[name].append((float(row[name][0]), float(row[name][1])))
            foothold = (float(row["next_foothold_in_world_m"][0]),
                        float(row["next_foothold_in_world_m"][1]))  # fmt: skip
            if not self._footholds or self._footholds[-1] != foothold:
                self._footholds.append(foothold)
            count += 1
        return count

    def point_count(self) -> int:
        """Records currently shown."""
        return len(self._t)

    def draw(self) -> None:
        """Update every artist from the buffers and ask the canvas to redraw when idle."""
        t = np.fromiter(self._t, dtype=float, count=len(self._t))
        for name in TRACES:
            xy = np.array(self._xy[name], dtype=float).reshape(-1, 2)
            for axis, column in (("x", 0), ("y", 1)):
                line = self.lines.get((name, axis))
                if line is not None:
                    line.set_data(t, xy[:, column])
            top = self.lines.get((name, "top"))
            if top is not None:
                top.set_data(xy[:, 0], xy[:, 1])
        self._draw_footholds()
        for ax in (self.ax_x, self.ax_y, self.ax_top):
            ax.relim()
            ax.autoscale_view()
        self.figure.canvas.draw_idle()

    def _draw_footholds(self) -> None:
        for patch in self._drawn_footholds:
            patch.remove()
        labels = self._labels or RobotLabels((), ())
        length, width = labels.foot_length_m, labels.foot_width_m
        self._drawn_footholds = [
            self.ax_top.add_patch(Rectangle((x - length / 2, y - width / 2), length, width,
                                            fill=False, edgecolor="0.45"))
            for x, y in self._footholds
        ]  # fmt: skip
