"""Optimal reference solutions J* of the discretised problems, and the stored reference values.

The best return any control sequence gets on an environment, J*, is the physical limit every
learning curve is compared with. The landscape ``u -> J_k(u)`` of these problems has many local
optima (L-BFGS-B from a few random starts stops anywhere between -0.06 and -1.0 on the pendulum,
whose optimum is -0.040), so the solver has two stages:

1. a **global stage** that lands in the right basin:

   * for n <= 2, dynamic programming (value iteration backward in time on a state grid with
     multilinear interpolation, controls from a finite set), whose greedy rollout from z is the
     start; the grid box is found by exploring rollouts and grown until the rollout stays inside;
   * for n >= 3, very many structured open-loop starts (constant, bang-bang with one or two
     switches, random piecewise-constant and smooth sequences) evaluated in one batched numpy
     computation;

2. a **local stage**: bounded quasi-Newton (L-BFGS-B) on the k*m controls, with exact gradients
   (torch autograd through :meth:`~sb3_bnaf.problems.problem.ControlAffineProblem.integrate` for
   the one-step Jacobians, chained backward by the adjoint recursion).

The value is always computed with exactly the environment's arithmetic (the scalar path of
:class:`~sb3_bnaf.problems.env.ControlProblemEnv`), so replaying ``solution.controls`` through
the environment returns ``solution.value`` to rounding.

Usage::

    from sb3_bnaf.optimal import reference_value, solve

    solution = solve("sb3_bnaf/Pendulum-v0")          # default env settings
    solution = solve("sb3_bnaf/Pendulum-v0", dt=0.05)  # any env kwargs
    reference_value("sb3_bnaf/Pendulum-v0")           # the stored J* (default settings)

or from the command line: ``python -m sb3_bnaf.optimal --env sb3_bnaf/Pendulum-v0 --plot out.png``.

The package has one module per stage: :mod:`~sb3_bnaf.optimal.discretised` (the discretised
problem: exact simulation, gradient, batched returns), :mod:`~sb3_bnaf.optimal.dynamic_programming`
and :mod:`~sb3_bnaf.optimal.multistart` (the global stage), :mod:`~sb3_bnaf.optimal.local`
(L-BFGS-B), :mod:`~sb3_bnaf.optimal.solver` (:func:`solve`, its settings and
:class:`OptimalSolution`), :mod:`~sb3_bnaf.optimal.reference` (the stored values),
:mod:`~sb3_bnaf.optimal.plot` and :mod:`~sb3_bnaf.optimal.cli` (the command line).
"""

from __future__ import annotations

from sb3_bnaf.optimal.cli import main
from sb3_bnaf.optimal.discretised import Discretised
from sb3_bnaf.optimal.dynamic_programming import is_autonomous
from sb3_bnaf.optimal.local import refine
from sb3_bnaf.optimal.plot import plot_solution
from sb3_bnaf.optimal.reference import NOTES_VALUES, known_env_ids, load_reference_values, reference_entry, reference_value
from sb3_bnaf.optimal.solver import OptimalSolution, solve

__all__ = [
    "NOTES_VALUES",
    "Discretised",
    "OptimalSolution",
    "is_autonomous",
    "known_env_ids",
    "load_reference_values",
    "main",
    "plot_solution",
    "reference_entry",
    "reference_value",
    "refine",
    "solve",
]
