"""Theorems 1 and 3 of the paper, checked numerically with the package's quadratic head.

Both use Theorem 3's problem: n = m = 1, T = 1, U = [-1, 1], f = q = 0, g = r = 1, sigma = -x^2.
Where the bound is inactive (|x| <= 1 + T - t) its value function is V*(t, x) = -x^2 / (1 + T - t)
(the unconstrained LQ solution: u* = -x / (1 + T - t), constant along the optimal trajectory).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import torch as th
from scipy.optimize import minimize

from sb3_bnaf.common.quadratic import (
    ControlCostPrecision,
    ControlTerms,
    GradientCentre,
    QuadraticHead,
    QuadraticParts,
)

HORIZON = 1.0


def optimal_value(obs: th.Tensor) -> th.Tensor:
    t, x = obs[:, 0], obs[:, 1]
    return -(x**2) / (1 + HORIZON - t)


def theorem1_q(obs: th.Tensor, actions: th.Tensor, dt: float) -> th.Tensor:
    """The Q of (21) built from the RB / GB parts: V = V*, P = r dt, mu~ = 1/2 r^-1 g^T grad_x V*."""
    terms = ControlTerms(dt, control_cost=1.0, control_matrix=[[1.0]])
    head = QuadraticHead(np.array([-1.0]), np.array([1.0]), free_centre=True, squash="clip")
    obs = obs.detach().requires_grad_(True)
    value = optimal_value(obs)
    centre, greedy = head.centre_and_greedy(GradientCentre(terms)(None, obs, value))
    parts = QuadraticParts(value, centre, greedy, ControlCostPrecision(terms)(None, obs))
    return head.q_values(actions, parts).detach(), head.q_values(greedy, parts).detach()


def bellman_residual(k: int) -> float:
    """sup over a grid of (t_i, x, u) of |Q(t_i,x,u) + u^2 dt - max_u' Q(t_{i+1}, x', u')| (22)."""
    dt = HORIZON / k
    xs = th.linspace(-0.5, 0.5, 41, dtype=th.float64)
    us = th.linspace(-1.0, 1.0, 41, dtype=th.float64)
    worst = 0.0
    for i in range(k):
        x, u = th.meshgrid(xs, us, indexing="ij")
        x, u = x.reshape(-1), u.reshape(-1)
        obs = th.stack([th.full_like(x, i * dt), x], dim=-1)
        q, _ = theorem1_q(obs, u.unsqueeze(-1), dt)
        x_next = x + u * dt
        if i == k - 1:
            next_max = -(x_next**2)  # Q(t_k, x', .) = sigma(x')
        else:
            next_obs = th.stack([th.full_like(x, (i + 1) * dt), x_next], dim=-1)
            _, next_max = theorem1_q(next_obs, th.zeros_like(x).unsqueeze(-1), dt)
        worst = max(worst, float((q + u**2 * dt - next_max).abs().max()))
    return worst


def test_theorem1_residual_is_small_multiple_of_dt_and_shrinks():
    ratios = [bellman_residual(k) * k / HORIZON for k in (10, 20, 40, 80)]
    # Residual <= eps * dt_k with an eps that goes to 0 as dt_k does (here eps = O(dt_k)).
    assert ratios[0] < 0.5
    assert all(later < 0.6 * earlier for earlier, later in itertools.pairwise(ratios))


def test_theorem1_q_is_maximised_at_the_lq_control():
    """max_u Q(t, x, u) over a fine grid of U is V*(t, x), reached at u* = -x / (1 + T - t)."""
    grid = th.linspace(-1, 1, 2001, dtype=th.float64).unsqueeze(-1)
    for t, x in ((0.3, 0.4), (0.9, -0.2), (0.0, 1.5)):
        obs = th.tensor([[t, x]], dtype=th.float64).expand(len(grid), 2)
        q, _ = theorem1_q(obs, grid, 0.1)
        assert abs(q.max().item() - optimal_value(obs[:1]).item()) < 1e-6 * 0.1
        assert abs(grid[q.argmax(), 0].item() - (-x / (1 + HORIZON - t))) <= 1e-3


def best_fit_residual(free_centre: bool, k: int) -> float:
    """The smallest sup_u |Q(t_{k-1}, 2, u) + u^2 dt + (2 + u dt)^2| found over one family.

    NAF (24): Q = V - P (u - mu)^2 with mu = tanh(nu) in U. The paper's family (19): Q = V -
    P (u - mu~)^2 + P (mu - mu~)^2 with mu = clip(mu~). Parameters (V, nu or mu~, log P) are fitted by
    Nelder-Mead from many starts, evaluating Q with the package's head.
    """
    dt = 1.0 / k
    head = QuadraticHead(np.array([-1.0]), np.array([1.0]), free_centre=free_centre, squash="clip" if free_centre else "tanh")
    u = th.linspace(-1, 1, 201, dtype=th.float64).unsqueeze(-1)
    target = -(u[:, 0] ** 2) * dt - (2 + u[:, 0] * dt) ** 2

    def sup_residual(params: np.ndarray) -> float:
        value, raw_centre, log_p = (th.tensor(float(p), dtype=th.float64) for p in params)
        centre, greedy = head.centre_and_greedy(raw_centre.reshape(1, 1))
        parts = QuadraticParts(value.reshape(1), centre, greedy, th.exp(log_p).reshape(1, 1, 1))
        return float((head.q_values(u, parts) - target).abs().max())

    best = np.inf
    for value0 in (-4.0, -3.5):
        for centre0 in (-3.0, -1.5, -0.5, 0.5):
            for log_p0 in (np.log(dt), 0.0):
                result = minimize(
                    sup_residual,
                    [value0, centre0, log_p0],
                    method="Nelder-Mead",
                    options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 4000},
                )
                best = min(best, result.fun)
    return best


@pytest.mark.parametrize("k", [10])
def test_theorem3_naf_family_cannot_fit_but_bounded_family_can(k):
    dt = 1.0 / k
    naf = best_fit_residual(free_centre=False, k=k)
    bnaf = best_fit_residual(free_centre=True, k=k)
    assert naf > dt / 8  # Theorem 3: no NAF-family function does better
    assert bnaf < dt / 8 / 10  # the paper's family fits the target (it is itself quadratic in u)
