"""The four optimal control problems of the paper's Table 1, one definition each.

These follow the table as printed (see ``NOTES.md`` in the project's shared material), not the
authors' public code, which uses an additive force for Van der Pol, adds gravity to the target
problem and rescales the Dubins control.
"""

from __future__ import annotations

import math

from sb3_bnaf.problems.problem import ControlAffineProblem, pickle_by_reference

VAN_DER_POL = ControlAffineProblem(
    name="Van der Pol",
    horizon=11.0,
    low=[-1.0],
    high=[1.0],
    initial_state=[1.0, 0.0],
    # The control is the spring stiffness: x2' = (1 - x1^2) x2 - x1 u (u = 1: the classical oscillator).
    drift=lambda t, x, ops: ops.stack([x[1], (1 - x[0] ** 2) * x[1]]),
    control_matrix=lambda t, x, ops: ops.matrix([[0.0], [-x[0]]]),
    control_cost=0.05,
    terminal_reward=lambda x, ops: -(x[0] ** 2) - x[1] ** 2,
    state_labels=("x1 (position)", "x2 (velocity)"),
    control_labels=("u (stiffness)",),
    render_kind="phase",
)

PENDULUM = ControlAffineProblem(
    name="Pendulum",
    horizon=5.0,
    low=[-2.0],
    high=[2.0],
    initial_state=[math.pi, 0.0],
    # x1 is the angle from the upright position, so z = (pi, 0) hangs down.
    drift=lambda t, x, ops: ops.stack([x[1], 14.7 * ops.sin(x[0])]),
    control_matrix=lambda t, x, ops: ops.matrix([[0.0], [3.0]]),
    control_cost=0.01,
    terminal_reward=lambda x, ops: -ops.abs(x[0]) - 0.1 * ops.abs(x[1]),
    state_labels=("x1 (angle)", "x2 (angular velocity)"),
    control_labels=("u (torque)",),
    render_kind="pendulum",
)

DUBINS_CAR = ControlAffineProblem(
    name="Dubins car",
    horizon=2 * math.pi,
    low=[-0.5],
    high=[1.0],
    initial_state=[0.0, 0.0, 0.0],
    drift=lambda t, x, ops: ops.stack([ops.cos(x[2]), ops.sin(x[2]), 0.0]),
    control_matrix=lambda t, x, ops: ops.matrix([[0.0], [0.0], [1.0]]),
    control_cost=0.05,
    terminal_reward=lambda x, ops: -ops.abs(x[0] - 4) - ops.abs(x[1]) - ops.abs(x[2] - 0.75 * math.pi),
    state_labels=("x1", "x2", "x3 (heading)"),
    control_labels=("u (turn rate)",),
    render_kind="car",
)

TARGET_PROBLEM = ControlAffineProblem(
    name="Target problem",
    horizon=10.0,
    low=[-1.0, -1.0],
    high=[1.0, 1.0],
    initial_state=[0.0] * 6,
    # (x1, x2): the hand, controlled directly; (x3, x4): the mass on the spring; (x5, x6): its velocity.
    drift=lambda t, x, ops: ops.stack([0.0, 0.0, x[4], x[5], x[0] - x[2], x[1] - x[3]]),
    control_matrix=lambda t, x, ops: ops.matrix([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]),
    control_cost=[[0.001, 0.0], [0.0, 0.001]],
    terminal_reward=lambda x, ops: -(x[0] ** 2) - x[1] ** 2 - (x[2] - 2) ** 2 - (x[3] - 2) ** 2,
    state_labels=("x1 (hand)", "x2 (hand)", "x3 (mass)", "x4 (mass)", "x5 (mass velocity)", "x6 (mass velocity)"),
    control_labels=("u1", "u2"),
    render_kind="spring",
)

#: Registered environment id -> problem.
PAPER_PROBLEMS: dict[str, ControlAffineProblem] = {
    "sb3_bnaf/VanDerPol-v0": VAN_DER_POL,
    "sb3_bnaf/Pendulum-v0": PENDULUM,
    "sb3_bnaf/DubinsCar-v0": DUBINS_CAR,
    "sb3_bnaf/TargetProblem-v0": TARGET_PROBLEM,
}

# The problems pickle as references to their definitions here (see ControlAffineProblem.__reduce_ex__).
for _attribute in ("VAN_DER_POL", "PENDULUM", "DUBINS_CAR", "TARGET_PROBLEM"):
    pickle_by_reference(globals()[_attribute], __name__, _attribute)


def paper_problem(name: str) -> ControlAffineProblem:
    """One of the problems above by its name in this module: how models saved before 2026-12-16 unpickle them."""
    return globals()[name]
