r"""Bellman targets of actions the agent did not play, made with the problem's own model (an option beyond the paper).

The Bellman loss fits Q(s, u) only at the actions in the replay buffer. Late in training the
exploration noise of the authors' settings is 0.003 of its start, so at the states of the greedy
trajectory the buffer's actions differ by a few thousandths: the targets there say nothing about
the shape of Q in u, and the centre μ̃ is not corrected (docs/benchmark/OPTIONS.md).

With ``model_actions = K``, each replayed state s = [t, x] also gets K actions u_k drawn uniformly
from U, their transitions by the problem's model (the environment's own integrator, step Δt_k,
running reward −(q + uᵀru)Δt_k and the terminal reward σ at the last step), and the same Bellman
loss on them: (Q(s, u_k) − r_k − (1 − done_k) γ V_target(s'_k))². This uses the whole model (f, g,
q, r, σ), more than RB-BNAF (r) and GB-BNAF (r, g) read: it is a model-based option, to be compared
with model-free peers as such.

With ``model_states = M`` as well, each batch also gets M observations that were never visited:
the step index drawn uniformly from the episode's steps, the state uniformly from the bounding box
of the batch's states, each with its K model transitions (exploring starts for the model). The
Bellman loss then fits V off the trajectories the policy plays too: a greedy policy pinned at a
bound visits one trajectory, and its critic otherwise learns nothing about the others.
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
import torch as th
from torch import nn

__all__ = ["ModelTransitions"]


class ModelTransitions(nn.Module):
    """K random actions per observation [t, x] and their transitions by the problem's model.

    Parameters
    ----------
    problem:
        A :class:`~sb3_bnaf.problems.ControlAffineProblem` (its box U, ``integrate``,
        ``running_cost`` and ``sigma``).
    dt_k:
        The environment step Δt_k.
    num_actions:
        K, the actions drawn per observation (>= 1).
    integrator, substeps:
        The environment's integrator, so that a model transition is the environment's step.
    num_states:
        M, the observations per batch drawn off the replayed ones (>= 0; 0: none): the time on the
        episode's grid, the state in the bounding box of the batch's states.
    """

    def __init__(
        self,
        problem: Any,
        dt_k: float,
        num_actions: int,
        integrator: str = "rk4",
        substeps: int = 10,
        num_states: int = 0,
    ) -> None:
        super().__init__()
        if isinstance(num_actions, bool) or not (isinstance(num_actions, (int, np.integer)) and num_actions >= 1):
            raise ValueError(f"num_actions (model_actions) must be an integer >= 1, got {num_actions!r}")
        if isinstance(num_states, bool) or not (isinstance(num_states, (int, np.integer)) and num_states >= 0):
            raise ValueError(f"num_states (model_states) must be an integer >= 0 (0: none), got {num_states!r}")
        if isinstance(dt_k, bool) or not (isinstance(dt_k, numbers.Real) and np.isfinite(dt_k) and dt_k > 0):
            raise ValueError(f"dt_k (the environment step) must be a finite number > 0, got {dt_k!r}")
        self.problem = problem
        self.dt_k = float(dt_k)
        self.num_actions = int(num_actions)
        self.integrator = integrator
        self.substeps = int(substeps)
        self.num_states = int(num_states)
        #: The episode's number of steps: the transition from step num_steps - 1 is the terminal one.
        self.num_steps = max(1, round(problem.horizon / self.dt_k))
        self.register_buffer("low", th.tensor(np.asarray(problem.low), dtype=th.float32))
        self.register_buffer("high", th.tensor(np.asarray(problem.high), dtype=th.float32))

    def forward(self, obs: th.Tensor) -> tuple[th.Tensor, th.Tensor, th.Tensor, th.Tensor, th.Tensor]:
        """Observations, actions (the environment's units), rewards, next observations and dones, (B + M)·K of each.

        Each observation is repeated K times in a row (``repeat_interleave``), with its own actions;
        the M drawn observations (``num_states``) follow the B replayed ones.
        """
        obs = obs.detach()
        if self.num_states:
            obs = th.cat([obs, self.drawn_observations(obs)])
        obs_k = obs.repeat_interleave(self.num_actions, dim=0)
        t, x = obs_k[:, 0], obs_k[:, 1:]
        low, high = self.low.to(obs.dtype), self.high.to(obs.dtype)
        actions = low + (high - low) * th.rand(obs_k.shape[0], low.shape[0], dtype=obs.dtype, device=obs.device)
        problem = self.problem
        next_x = problem.integrate(t, x, actions, self.dt_k, self.integrator, self.substeps)
        rewards = -problem.running_cost(t, x, actions) * self.dt_k
        # The step index i of t = i Δt_k; the step from i = num_steps - 1 ends the episode.
        dones = (th.round(t / self.dt_k) + 1 >= self.num_steps).to(obs.dtype)
        rewards = rewards + dones * problem.sigma(next_x)
        next_obs = th.cat([(t + self.dt_k).unsqueeze(-1), next_x], dim=-1)
        return obs_k, actions, rewards, next_obs, dones

    def drawn_observations(self, obs: th.Tensor) -> th.Tensor:
        """``num_states`` observations [t, x]: t = iΔt_k, i uniform in the episode's steps; x uniform in the batch's box."""
        x = obs[:, 1:]
        low, high = x.amin(dim=0), x.amax(dim=0)
        steps = th.randint(0, self.num_steps, (self.num_states, 1), device=obs.device).to(obs.dtype)
        states = low + (high - low) * th.rand(self.num_states, x.shape[1], dtype=obs.dtype, device=obs.device)
        return th.cat([steps * self.dt_k, states], dim=-1)
