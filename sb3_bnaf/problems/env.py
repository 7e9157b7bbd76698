"""The one gymnasium environment that turns any :class:`ControlAffineProblem` into the MDP (14)-(17)."""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sb3_bnaf.problems.problem import INTEGRATORS, ControlAffineProblem


class ControlProblemEnv(gym.Env):
    r"""The discretised optimal control problem as an episodic MDP, paper (14)-(17).

    An episode has k = round(T / dt) steps of :math:`\Delta t_k = T / k`, so the horizon is
    exactly T. The observation is ``[t, x_1, ..., x_n]`` (time is part of the state). At step
    i the reward is :math:`-(q(t_i, x_i) + u_i^T r(t_i, x_i) u_i)\,\Delta t_k`; the last step also
    adds :math:`\sigma(x_k)` and terminates the episode (``terminated=True``, never truncated),
    so the return of an episode is exactly :math:`J_k` of (12). Between steps the dynamics are
    integrated with the control held constant.

    Parameters
    ----------
    problem:
        The optimal control problem.
    dt:
        The requested step; the step used is ``dt_k = T / round(T / dt)``. Must be in (0, T].
    integrator:
        ``"rk4"`` (classical Runge-Kutta, default) or ``"euler"`` (with ``substeps=1`` exactly (13)).
    substeps:
        Integrator sub-steps per environment step (>= 1).
    initial_state:
        The state x(0); defaults to the problem's z.
    render_mode:
        ``None`` or ``"rgb_array"``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        problem: ControlAffineProblem,
        dt: float = 0.1,
        integrator: str = "rk4",
        substeps: int = 10,
        initial_state: Any = None,
        render_mode: str | None = None,
    ) -> None:
        if not isinstance(problem, ControlAffineProblem):
            raise TypeError(f"problem must be a ControlAffineProblem, got {type(problem).__name__}")
        if not (isinstance(dt, (int, float)) and math.isfinite(dt) and 0 < dt <= problem.horizon):
            raise ValueError(f"dt must be a number in (0, T] = (0, {problem.horizon:g}], got {dt!r}")
        if integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
        if not (isinstance(substeps, (int, np.integer)) and substeps >= 1):
            raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        x0 = problem.initial_state if initial_state is None else np.asarray(initial_state, dtype=np.float64).reshape(-1)
        if x0.shape != (problem.n,) or not np.all(np.isfinite(x0)):
            raise ValueError(
                f"initial_state must be a finite vector of length n = {problem.n} for {problem.name}, got {initial_state!r}"
            )
        self.problem = problem
        self.integrator = integrator
        self.substeps = int(substeps)
        self.num_steps = max(1, round(problem.horizon / dt))
        self.dt_k = problem.horizon / self.num_steps
        self.initial_state = x0
        self.render_mode = render_mode
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(problem.n + 1,), dtype=np.float32)
        self.action_space = spaces.Box(problem.low.astype(np.float32), problem.high.astype(np.float32), dtype=np.float32)
        self._low = tuple(float(v) for v in problem.low)
        self._high = tuple(float(v) for v in problem.high)
        self._step_index = 0
        self._state: tuple[float, ...] = tuple(float(v) for v in x0)
        self._needs_reset = True

    # ------------------------------------------------------------------ state
    @property
    def time(self) -> float:
        """The current time t_i = i * dt_k."""
        return self._step_index * self.dt_k

    @property
    def state(self) -> np.ndarray:
        """The current state x_i (float64)."""
        return np.array(self._state, dtype=np.float64)

    def _observation(self) -> np.ndarray:
        return np.array((self.time, *self._state), dtype=np.float32)

    # ------------------------------------------------------------------- API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self._step_index = 0
        self._state = tuple(float(v) for v in self.initial_state)
        self._needs_reset = False
        return self._observation(), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._needs_reset:
            raise RuntimeError("the episode is over (or was never started): call reset() before step()")
        u = np.asarray(action, dtype=np.float64)
        if u.shape not in ((self.problem.m,), ()) or (u.shape == () and self.problem.m != 1):
            raise ValueError(f"action must have shape ({self.problem.m},) for {self.problem.name}, got {u.shape}")
        u = u.reshape(-1).tolist()
        if not all(math.isfinite(v) for v in u):
            raise ValueError(f"action must be finite, got {u}")
        # Actions outside U are clipped to U, as for any Box action space.
        u = tuple(min(max(v, lo), hi) for v, lo, hi in zip(u, self._low, self._high))
        t = self.time
        running_cost = self.problem.running_cost_scalar(t, self._state, u)
        self._state = self.problem.integrate_scalar(t, self._state, u, self.dt_k, self.integrator, self.substeps)
        self._step_index += 1
        reward = -running_cost * self.dt_k
        info: dict[str, Any] = {"running_cost": running_cost * self.dt_k}
        terminated = self._step_index >= self.num_steps
        if terminated:
            terminal_reward = float(self.problem.sigma(self._state))
            reward += terminal_reward
            info["terminal_reward"] = terminal_reward
            self._needs_reset = True
        if not all(math.isfinite(v) for v in self._state):
            raise FloatingPointError(f"{self.problem.name}: the state diverged to {self._state} at t = {self.time:g}")
        return self._observation(), float(reward), terminated, False, info

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        from sb3_bnaf.problems.render import render_state

        return render_state(self.problem, self.time, self.state)
