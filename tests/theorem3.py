"""Theorem 3's problem (paper, §4): n = m = 1, T = 1, U = [-1, 1], f = q = 0, g = r = 1, sigma = -x^2, z = 2."""

from sb3_bnaf import ControlAffineProblem

THEOREM3 = ControlAffineProblem(
    name="Theorem 3",
    horizon=1.0,
    low=[-1.0],
    high=[1.0],
    initial_state=[2.0],
    drift=lambda t, x, ops: ops.stack([0.0]),
    control_matrix=lambda t, x, ops: ops.matrix([[1.0]]),
    control_cost=1.0,
    terminal_reward=lambda x, ops: -(x[0] ** 2),
)
