"""The geometry of one step-timing solution, drawn like the paper's Fig. 3-5.

In the ground plane (stance-foot or world frame, x forward, y left, metres): the CoP box
(the feasible domain), the nominal CoP ``u0`` (A), the chosen CoP ``u`` (B), the DCM after the
push ``xi`` (C), the target ``xi_T*`` (D) and its tolerance box, the fixed-timing CoP of eq. 5
(E, when the nominal time is known), the nominal DCM before the push, the fitted line ``l``
with the feet of the perpendiculars from ``u0`` and ``xi_T*``, and the DCM path
``xi -> xi_T`` under the chosen CoP. Drawn with matplotlib's Agg canvas, no global state.
"""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from firmware_py.step_timing import StepTimingProblem, StepTimingSolution, solve_fixed
from firmware_py.step_timing.analytic import fit_direction


def nominal_dcm(problem: StepTimingProblem) -> tuple[float, float] | None:
    """The DCM on the nominal trajectory now, ``u0 + (xi_T* - u0) e^{-omega tau0}`` [m], if the
    nominal remaining time ``tau0`` is known."""
    if problem.remaining_time_nominal is None:
        return None
    k = math.exp(-problem.omega * problem.remaining_time_nominal)
    u0, target = problem.cop_nominal, problem.dcm_target
    return (u0[0] + (target[0] - u0[0]) * k, u0[1] + (target[1] - u0[1]) * k)


def plot_solution_geometry(
    problem: StepTimingProblem,
    solution: StepTimingSolution,
    path: str | Path,
    *,
    method: str = "analytic",
) -> None:
    """Draw ``solution`` of ``problem`` to the PNG file ``path``."""
    fig = Figure(figsize=(8.0, 6.0), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    xi, u0, target = problem.dcm, problem.cop_nominal, problem.dcm_target
    (lo_x, hi_x), (lo_y, hi_y) = problem.cop_bounds
    ax.add_patch(
        Rectangle((lo_x, lo_y), hi_x - lo_x, hi_y - lo_y, facecolor="#cfe3f7",
                  edgecolor="#2b6cb0", label="CoP box (feasible domain)")
    )
    points = [xi, u0, target, solution.cop, solution.dcm_end, (lo_x, lo_y), (hi_x, hi_y)]
    tol_x, tol_y = problem.dcm_tolerance
    if math.isfinite(tol_x) and math.isfinite(tol_y):
        ax.add_patch(
            Rectangle((target[0] - tol_x, target[1] - tol_y), 2 * tol_x, 2 * tol_y,
                      fill=False, edgecolor="#c05621", linestyle="--",
                      label="DCM tolerance box")
        )
        points += [(target[0] - tol_x, target[1] - tol_y), (target[0] + tol_x, target[1] + tol_y)]
    _draw_line(ax, problem, points)
    ax.plot([solution.cop[0], solution.dcm_end[0]], [solution.cop[1], solution.dcm_end[1]],
            color="#2f855a", linewidth=2.0, label="u, xi, xi_T (eq. 4)")
    ax.annotate("", xy=solution.dcm_end, xytext=xi,
                arrowprops={"arrowstyle": "->", "color": "#2f855a", "linewidth": 2.0})
    marks = [
        (u0, "o", "#2b6cb0", "A: nominal CoP u0"),
        (solution.cop, "s", "#2f855a", "B: chosen CoP u"),
        (xi, "X", "#c53030", "C: DCM after push xi"),
        (target, "*", "#c05621", "D: target xi_T*"),
        (solution.dcm_end, "D", "#2f855a", "xi_T reached"),
    ]
    before = nominal_dcm(problem)
    if before is not None:
        marks.append((before, "x", "#718096", "DCM before push (nominal)"))
        ax.annotate("", xy=xi, xytext=before,
                    arrowprops={"arrowstyle": "->", "color": "#718096", "linestyle": "--"})
        fixed = solve_fixed(problem)
        marks.append((fixed.cop, "^", "#805ad5", "E: fixed-timing CoP (eq. 5)"))
        points += [before, fixed.cop]
    for (x, y), marker, color, label in marks:
        ax.plot([x], [y], marker=marker, color=color, markersize=9, linestyle="none",
                label=label)
    _frame(ax, points)
    ax.set_title(
        f"{method}: remaining time {solution.remaining_time:.3f} s, {solution.status.value}, "
        f"cost {solution.cost:.3e}"
    )
    ax.set_xlabel("x (forward) [m]")
    ax.set_ylabel("y (left) [m]")
    ax.set_aspect("equal", adjustable="box")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.tight_layout()
    fig.savefig(str(path), format="png")


def _draw_line(ax: object, problem: StepTimingProblem, points: list) -> None:
    """The fitted line ``l`` through ``xi`` and the perpendiculars from ``u0`` and ``xi_T*``."""
    xi, u0, target = problem.dcm, problem.cop_nominal, problem.dcm_target
    a = (u0[0] - xi[0], u0[1] - xi[1])
    b = (target[0] - xi[0], target[1] - xi[1])
    d_x, d_y = fit_direction(a[0], a[1], b[0], b[1], *problem.weights)
    span = 1.2 * max(math.hypot(p[0] - xi[0], p[1] - xi[1]) for p in points) + 1e-3
    ax.plot([xi[0] - span * d_x, xi[0] + span * d_x], [xi[1] - span * d_y, xi[1] + span * d_y],
            color="#4a5568", linewidth=0.8, label="line l (fit, Fig. 5)")
    for (px, py), (vx, vy) in ((u0, a), (target, b)):
        s = vx * d_x + vy * d_y
        foot = (xi[0] + s * d_x, xi[1] + s * d_y)
        ax.plot([px, foot[0]], [py, foot[1]], color="#4a5568", linestyle=":", linewidth=0.8)


def _frame(ax: object, points: list) -> None:
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    pad = 0.1 * max(max(xs) - min(xs), max(ys) - min(ys), 0.05)
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
