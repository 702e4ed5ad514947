"""Step-timing + CoP optimisation on fixed footholds (the paper's eq. 6 and 7).

``solve_analytic`` is the paper's simplified line-fit method with an O(1) constraint repair;
``solve_exact`` the reference optimum; ``solve_fixed`` the eq. 5 fixed-timing baseline, all over
one :class:`StepTimingProblem`. The solvers assume a valid problem (see
:meth:`StepTimingProblem.validate`) and never return NaN or inf for one.
"""

from firmware_py.step_timing.analytic import solve_analytic
from firmware_py.step_timing.exact import solve_exact
from firmware_py.step_timing.fixed import solve_fixed
from firmware_py.step_timing.problem import (
    SolutionStatus,
    StepTimingProblem,
    StepTimingSolution,
)

__all__ = [
    "SolutionStatus",
    "StepTimingProblem",
    "StepTimingSolution",
    "solve_analytic",
    "solve_exact",
    "solve_fixed",
]
