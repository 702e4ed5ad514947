"""Step-timing + CoP optimisation on fixed footholds (the paper's eq. 6 and 7).

``solve_analytic`` is the paper's simplified line-fit method; ``solve_exact`` the reference
optimum; ``solve_fixed`` the eq. 5 fixed-timing baseline, all over one :class:`StepTimingProblem`.
"""

from firmware_py.step_timing.problem import (
    SolutionStatus,
    StepTimingProblem,
    StepTimingSolution,
)

__all__ = ["SolutionStatus", "StepTimingProblem", "StepTimingSolution"]
