r"""The residual of the Hamilton-Jacobi-Bellman equation of a control-affine problem (an option beyond the paper).

For problem (6)-(8), the optimal value V(t, x) solves

.. math::
    \partial_t V + \max_{u \in U} \big[\nabla_x V \cdot (f + g u) - q - u^T r u\big] = 0,
    \qquad V(T, x) = \sigma(x).

For a diagonal r and a box U the maximiser is exact and coordinatewise,
:math:`u = \mathrm{clip}_U(\tfrac12 r^{-1} g^T \nabla_x V)`: the greedy action of GB-BNAF (§5.3) with
``squash="clip"``. A
term :math:`\lambda\, \mathrm{mean}\,(\Delta t_k\, R)^2` beside the Bellman loss asks the learned V to
satisfy the equation at the replayed states, so that its gradient, and with it GB-BNAF's centre,
is the optimal one (the Bellman loss alone fits V's values, not its slope). ``Δt_k R`` is in the
units of one step's reward, the same as the Bellman residual.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th
from torch import nn


class HJBResidual(nn.Module):
    """R(t, x) = ∂V/∂t + max_u [∇ₓV·(f + g u) − q − uᵀ r u] of a value function, at observations [t, x].

    Parameters
    ----------
    problem:
        A :class:`~sb3_bnaf.problems.ControlAffineProblem` (its f, g, q, r and box U are used).
    dt_k:
        The environment step Δt_k (the residual is returned times Δt_k).
    """

    def __init__(self, problem: Any, dt_k: float) -> None:
        super().__init__()
        for name in ("f", "g", "q", "r", "low", "high"):
            if not hasattr(problem, name):
                raise ValueError(
                    f"the HJB residual needs the problem's f, g, q, r and box U; {type(problem).__name__} has no {name!r}"
                )
        if isinstance(dt_k, bool) or not (isinstance(dt_k, numbers.Real) and np.isfinite(dt_k) and dt_k > 0):
            raise ValueError(f"dt_k (the environment step) must be a finite number > 0, got {dt_k!r}")
        self.problem = problem
        self.dt_k = float(dt_k)
        r = np.asarray(problem.r(0.0, problem.initial_state[None, :]), dtype=np.float64)[0]
        if not np.allclose(r, np.diag(np.diagonal(r))):
            # The coordinatewise clip is the maximiser over the box only for a diagonal r.
            raise ValueError(f"the HJB residual needs a diagonal control cost r, got r(0, z) = {r.tolist()}")
        self.register_buffer("low", th.tensor(np.asarray(problem.low), dtype=th.float32))
        self.register_buffer("high", th.tensor(np.asarray(problem.high), dtype=th.float32))

    def forward(self, value_fn: Callable[[th.Tensor], th.Tensor], obs: th.Tensor) -> th.Tensor:
        """Δt_k · R at a batch of observations ``[t, x]``, shape (B,), differentiable in V's parameters."""
        obs = obs.detach().requires_grad_(True)
        (grad,) = th.autograd.grad(value_fn(obs).sum(), obs, create_graph=True)
        v_t, v_x = grad[:, 0], grad[:, 1:]
        t, x = obs[:, 0].detach(), obs[:, 1:].detach()
        problem = self.problem
        g = problem.g(t, x).to(v_x)  # (B, n, m)
        r_diagonal = th.diagonal(problem.r(t, x).to(v_x), dim1=-2, dim2=-1)  # (B, m)
        slope = (g.transpose(-1, -2) @ v_x.unsqueeze(-1)).squeeze(-1)  # g^T grad_x V, (B, m)
        control = th.minimum(th.maximum(0.5 * slope / r_diagonal, self.low.to(v_x)), self.high.to(v_x))
        drift = (v_x * problem.f(t, x).to(v_x)).sum(-1)
        hamiltonian = drift - problem.q(t, x).to(v_x) + (slope * control).sum(-1) - (r_diagonal * control**2).sum(-1)
        return self.dt_k * (v_t + hamiltonian)
