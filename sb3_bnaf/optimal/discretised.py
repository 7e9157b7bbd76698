"""The discretised problem: J_k as a function of the k x m controls of an environment.

:class:`Discretised` evaluates a control sequence with exactly the environment's arithmetic
(:meth:`~Discretised.simulate`), its exact gradient by autograd and the adjoint recursion
(:meth:`~Discretised.gradient`), and many sequences at once in batched numpy
(:meth:`~Discretised.batch_returns`) for ranking starts and building DP tables.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Sequence

import gymnasium as gym
import numpy as np
import torch as th

from sb3_bnaf.problems.problem import ControlAffineProblem

__all__ = ["Discretised"]


@contextlib.contextmanager
def _float64_default() -> Iterator[None]:
    """Make torch build float64 tensors by default while the problem is differentiated.

    A problem function may build a tensor from Python constants only (e.g. a constant control
    matrix g); the torch backend then uses the default dtype, which must match the float64 states.
    """
    previous = th.get_default_dtype()
    th.set_default_dtype(th.float64)
    try:
        yield
    finally:
        th.set_default_dtype(previous)


class Discretised:
    """The environment's discrete-time problem: J_k as a function of the k x m controls.

    Parameters
    ----------
    problem:
        The optimal control problem.
    dt:
        The environment's step ``dt_k``.
    num_steps:
        k.
    integrator, substeps:
        The environment's integration scheme.
    initial_state:
        z.
    """

    def __init__(
        self,
        problem: ControlAffineProblem,
        dt: float,
        num_steps: int,
        integrator: str,
        substeps: int,
        initial_state: np.ndarray,
    ) -> None:
        self.problem = problem
        self.dt = float(dt)
        self.k = int(num_steps)
        self.integrator = integrator
        self.substeps = int(substeps)
        self.initial_state = np.asarray(initial_state, dtype=np.float64).reshape(-1)
        self.n, self.m = problem.n, problem.m
        self.low = np.asarray(problem.low, dtype=np.float64)
        self.high = np.asarray(problem.high, dtype=np.float64)
        # t_i = i * dt_k, computed the way the environment computes it (not by accumulation).
        self.times = np.array([i * self.dt for i in range(self.k + 1)], dtype=np.float64)
        self.evaluations = 0

    # ------------------------------------------------------------------ exact (env) arithmetic

    @classmethod
    def from_env(cls, env: gym.Env, initial_state: Sequence[float] | np.ndarray | None = None) -> Discretised:
        """The discretised problem an environment runs (its step, integrator, sub-steps), from ``initial_state`` (z)."""
        base = env.unwrapped
        for attribute in ("problem", "dt_k", "num_steps", "integrator", "substeps", "initial_state"):
            if not hasattr(base, attribute):
                raise TypeError(
                    f"needs a ControlProblemEnv (its unwrapped env lacks {attribute!r}), got {type(base).__name__}"
                )
        z = base.initial_state if initial_state is None else np.asarray(initial_state, dtype=np.float64)
        return cls(base.problem, base.dt_k, base.num_steps, base.integrator, base.substeps, z)

    def clip(self, controls: np.ndarray) -> np.ndarray:
        """Controls of shape ``(k, m)``, clipped to the box as the environment clips actions."""
        controls = np.asarray(controls, dtype=np.float64).reshape(self.k, self.m)
        return np.clip(controls, self.low, self.high)

    def simulate(self, controls: np.ndarray) -> tuple[float, np.ndarray]:
        """The return and the states ``(k + 1, n)`` of ``controls``, with the env's arithmetic.

        This is :meth:`ControlProblemEnv.step` without the environment: the same scalar
        functions, the same order of operations and the same summation of the rewards, so the
        value equals a replay's return exactly.
        """
        problem, dt, k = self.problem, self.dt, self.k
        controls = self.clip(controls).tolist()
        x = tuple(float(v) for v in self.initial_state)
        states = [x]
        total = 0.0
        for i in range(k):
            t = i * dt
            u = tuple(controls[i])
            reward = -problem.running_cost_scalar(t, x, u) * dt
            x = problem.integrate_scalar(t, x, u, dt, self.integrator, self.substeps)
            if i == k - 1:
                reward += float(problem.sigma(x))
            total += float(reward)
            states.append(x)
        self.evaluations += 1
        value = total if all(math.isfinite(v) for v in states[-1]) else -math.inf
        return value, np.asarray(states, dtype=np.float64)

    def gradient(self, controls: np.ndarray, states: np.ndarray) -> np.ndarray:
        """dJ/du, shape ``(k, m)``, at ``controls`` whose trajectory is ``states``.

        The one-step Jacobians d x_{i+1}/d(x_i, u_i) of all k steps come from one batched torch
        graph through ``problem.integrate`` (copy j of the batch carries output component j, so a
        single backward pass gives every row); the adjoint recursion then chains them backward.
        """
        problem, dt, k, n, m = self.problem, self.dt, self.k, self.n, self.m
        controls = self.clip(controls)
        with _float64_default():
            x = th.as_tensor(states[:-1], dtype=th.float64).expand(n + 1, k, n).clone().requires_grad_(True)
            u = th.as_tensor(controls, dtype=th.float64).expand(n + 1, k, m).clone().requires_grad_(True)
            t = th.as_tensor(self.times[:-1], dtype=th.float64)
            nxt = problem.integrate(t, x, u, dt, self.integrator, self.substeps)
            cost = problem.running_cost(t, x[n], u[n])
            select = th.zeros(n + 1, 1, n, dtype=th.float64)
            select[th.arange(n), 0, th.arange(n)] = 1.0
            gx, gu = th.autograd.grad((nxt * select).sum() + cost.sum(), (x, u))
            x_final = th.as_tensor(states[-1], dtype=th.float64).clone().requires_grad_(True)
            (g_sigma,) = th.autograd.grad(problem.sigma(x_final), x_final)
        gx, gu = gx.numpy(), gu.numpy()
        jac_x = np.ascontiguousarray(gx[:n].transpose(1, 0, 2))  # (k, n_out, n_in)
        jac_u = np.ascontiguousarray(gu[:n].transpose(1, 0, 2))  # (k, n_out, m)
        cost_x, cost_u = -dt * gx[n], -dt * gu[n]
        lam = g_sigma.numpy().astype(np.float64)  # dJ/dx_k
        grad = np.empty((k, m), dtype=np.float64)
        for i in range(k - 1, -1, -1):
            grad[i] = cost_u[i] + lam @ jac_u[i]
            lam = cost_x[i] + lam @ jac_x[i]
        return grad

    def value_and_grad(self, controls: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        """The exact return, its gradient ``(k, m)`` and the states of ``controls``."""
        value, states = self.simulate(controls)
        if not math.isfinite(value):
            return value, np.zeros((self.k, self.m)), states
        return value, self.gradient(controls, states), states

    # ------------------------------------------------------------------- batched (numpy) rollouts
    def step_batch(self, t: float, x: np.ndarray, u: np.ndarray, substeps: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Next states ``(B, n)`` and running costs ``(B,)`` of a batch of states and controls.

        Batched work runs on the numpy backend: single-threaded, so it behaves predictably on a
        shared machine, and as fast as torch's float64 for these sizes.
        """
        substeps = self.substeps if substeps is None else substeps
        x = np.asarray(x, dtype=np.float64)
        u = np.asarray(u, dtype=np.float64)
        with np.errstate(all="ignore"):
            cost = self.problem.running_cost(t, x, u)
            nxt = self.problem.integrate(t, x, u, self.dt, self.integrator, substeps)
        return np.asarray(nxt), np.broadcast_to(cost, x.shape[:-1])

    def sigma_batch(self, x: np.ndarray) -> np.ndarray:
        """Terminal rewards ``(B,)`` of a batch of states."""
        x = np.asarray(x, dtype=np.float64)
        with np.errstate(all="ignore"):
            return np.broadcast_to(self.problem.sigma(x), x.shape[:-1])

    def batch_returns(self, controls: np.ndarray, keep_states: bool = False) -> tuple[np.ndarray, np.ndarray | None]:
        """Returns of many control sequences ``(B, k, m)`` at once (for ranking starts).

        The arithmetic is vectorised, so values agree with :meth:`simulate` only to rounding;
        non-finite returns (a diverging state) become -inf. With ``keep_states`` the states
        ``(B, k + 1, n)`` are returned too.
        """
        controls = np.clip(np.asarray(controls, dtype=np.float64), self.low, self.high)
        batch = controls.shape[0]
        x = np.broadcast_to(self.initial_state, (batch, self.n)).copy()
        total = np.zeros(batch)
        states = np.empty((batch, self.k + 1, self.n)) if keep_states else None
        if states is not None:
            states[:, 0] = x
        with np.errstate(all="ignore"):
            for i in range(self.k):
                x, cost = self.step_batch(self.times[i], x, controls[:, i])
                total -= self.dt * cost
                if states is not None:
                    states[:, i + 1] = x
            total = total + self.sigma_batch(x)
        total = np.where(np.isfinite(total), total, -np.inf)
        return total, states
