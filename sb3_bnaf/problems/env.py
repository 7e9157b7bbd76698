"""The one gymnasium environment that turns any :class:`ControlAffineProblem` into the MDP (14)-(17)."""

from __future__ import annotations

import math
import numbers
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sb3_bnaf.problems.problem import INTEGRATORS, ControlAffineProblem

ON_DIVERGENCE = ("terminate", "raise")
#: The largest float32: a state beyond it is infinite in the observation.
FLOAT32_MAX = float(np.finfo(np.float32).max)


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
    on_divergence:
        What a step does when the state leaves the finite range (an overflow in the integrator, or
        a state or reward that is not finite in float32, the observation's and SB3's buffer's type). ``"terminate"`` (default):
        an exploring agent's diverging episode is data, so the step ends the episode
        (``terminated=True``) with the reward ``-divergence_penalty``, the observation of the last
        finite state, and ``info["diverged"] = True``. ``"raise"``: a :class:`FloatingPointError`.
    divergence_penalty:
        The (positive) cost of a diverging step under ``on_divergence="terminate"``; the default
        1000 is far below every return of the paper's problems (the worst seen is about -150), so a
        diverging episode is never better than a finished one. Its reward replaces the running and
        terminal rewards of that step, which are not finite or not meaningful there.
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
        on_divergence: str = "terminate",
        divergence_penalty: float = 1000.0,
    ) -> None:
        if not isinstance(problem, ControlAffineProblem):
            raise TypeError(f"problem must be a ControlAffineProblem, got {type(problem).__name__}")
        is_number = isinstance(dt, numbers.Real) and not isinstance(dt, bool)
        if not (is_number and math.isfinite(dt) and 0 < dt <= problem.horizon):
            raise ValueError(f"dt must be a number in (0, T] = (0, {problem.horizon:g}], got {dt!r}")
        if not isinstance(integrator, str) or integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
        if isinstance(substeps, bool) or not (isinstance(substeps, (int, np.integer)) and substeps >= 1):
            raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        if on_divergence not in ON_DIVERGENCE:
            raise ValueError(f"on_divergence must be one of {ON_DIVERGENCE}, got {on_divergence!r}")
        if isinstance(divergence_penalty, bool) or not (
            isinstance(divergence_penalty, numbers.Real) and math.isfinite(divergence_penalty) and divergence_penalty >= 0
        ):
            raise ValueError(f"divergence_penalty must be a finite number >= 0, got {divergence_penalty!r}")
        try:
            x0 = problem.initial_state if initial_state is None else np.asarray(initial_state, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"initial_state must be a vector of {problem.n} numbers, got {initial_state!r}") from exc
        if x0.shape != (problem.n,) or not np.all(np.isfinite(x0)):
            raise ValueError(
                f"initial_state must be a finite vector of length n = {problem.n} for {problem.name}, got {initial_state!r}"
            )
        self.problem = problem
        self.integrator = integrator
        self.substeps = int(substeps)
        self.num_steps = max(1, round(problem.horizon / float(dt)))
        self.dt_k = problem.horizon / self.num_steps
        self.initial_state = x0.copy()  # the problem's z stays untouched whatever is done to this
        self.render_mode = render_mode
        self.on_divergence = on_divergence
        self.divergence_penalty = float(divergence_penalty)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(problem.n + 1,), dtype=np.float32)
        self.action_space = spaces.Box(problem.low.astype(np.float32), problem.high.astype(np.float32), dtype=np.float32)
        self._low = tuple(float(v) for v in problem.low)
        self._high = tuple(float(v) for v in problem.high)
        self._bounds = tuple(zip(self._low, self._high))
        self._action_shape = (problem.m,)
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
        """Start an episode at t = 0 from the initial state.

        Parameters
        ----------
        seed:
            Seeds ``self.np_random`` (the MDP itself is deterministic).
        options:
            Unused.

        Returns
        -------
        The observation ``[0, z_1, ..., z_n]`` (float32) and an empty info dict.
        """
        super().reset(seed=seed)
        self._step_index = 0
        self._state = tuple(float(v) for v in self.initial_state)
        self._needs_reset = False
        return self._observation(), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply the control ``action`` for one step of length ``dt_k``.

        Parameters
        ----------
        action:
            The control u_i, shape ``(m,)`` (a number is accepted when m = 1). Values outside U
            are clipped to U; NaN, infinity or a wrong shape raise ValueError.

        Returns
        -------
        The observation ``[t_{i+1}, x_{i+1}]`` (float32); the reward
        ``-(q + u^T r u) dt_k`` (plus ``sigma(x_k)`` on the last step); ``terminated`` (True on
        step k); ``truncated`` (always False); info with ``"running_cost"`` (the cost times
        ``dt_k``) and, on the last step, ``"terminal_reward"``.

        Raises
        ------
        RuntimeError
            Stepping before :meth:`reset` or after the episode terminated.
        FloatingPointError
            With ``on_divergence="raise"``: the state became infinite or NaN (the episode is then
            over). By default such a step ends the episode instead (see ``on_divergence``).
        """
        if self._needs_reset:
            raise RuntimeError("the episode is over (or was never started): call reset() before step()")
        if type(action) is np.ndarray and action.shape == self._action_shape and action.dtype.kind == "f":
            # Fast path for what SB3 passes: a float array of the right shape (no copy, no cast).
            u_list = action.tolist()
        else:
            try:
                u_array = np.asarray(action, dtype=np.float64)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"action must be an array of {self.problem.m} numbers, got {action!r}") from exc
            if u_array.shape != self._action_shape and not (u_array.shape == () and self.problem.m == 1):
                raise ValueError(f"action must have shape {self._action_shape} for {self.problem.name}, got {u_array.shape}")
            u_list = u_array.reshape(-1).tolist()
        for v in u_list:
            if not math.isfinite(v):
                raise ValueError(f"action must be finite, got {u_list}")
        # Actions outside U are clipped to U, as for any Box action space.
        u = tuple([min(max(v, lo), hi) for v, (lo, hi) in zip(u_list, self._bounds)])
        problem, dt_k = self.problem, self.dt_k
        t = self._step_index * dt_k
        try:
            running_cost = problem.running_cost_scalar(t, self._state, u)
            state = problem.integrate_scalar(t, self._state, u, dt_k, self.integrator, self.substeps)
        except OverflowError:  # math.exp or ** of a huge float: the state is leaving the finite range
            state = (math.inf,) * problem.n
        if not all(abs(v) <= FLOAT32_MAX for v in state):  # also False for NaN
            return self._diverged(state)
        reward = -running_cost * dt_k
        info: dict[str, Any] = {"running_cost": running_cost * dt_k}
        terminated = self._step_index + 1 >= self.num_steps
        if terminated:
            terminal_reward = float(problem.sigma(state))
            reward += terminal_reward
            info["terminal_reward"] = terminal_reward
        if not abs(reward) <= FLOAT32_MAX:  # a reward that float32 (SB3's buffer) holds as inf or NaN
            return self._diverged(state)
        self._state = state
        self._step_index += 1
        if terminated:
            self._needs_reset = True
        return self._observation(), float(reward), terminated, False, info

    def _diverged(self, state: tuple[float, ...]) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """End the episode at a state that is not finite: raise, or terminate with the penalty."""
        self._needs_reset = True  # a diverged state cannot be continued
        if self.on_divergence == "raise":
            raise FloatingPointError(
                f"{self.problem.name}: the state diverged to {state} at t = {self.time + self.dt_k:g} "
                "(on_divergence='terminate' ends the episode with a penalty instead)"
            )
        self._step_index += 1
        # The last finite state: the transition stays finite, and terminated makes its value unused.
        info = {"diverged": True, "divergence_penalty": self.divergence_penalty}
        return self._observation(), -self.divergence_penalty, True, False, info

    def render(self) -> np.ndarray | None:
        """The current state as an RGB image (H x W x 3 uint8) with ``render_mode="rgb_array"``, else None."""
        if self.render_mode != "rgb_array":
            return None
        from sb3_bnaf.problems.render import render_state

        return render_state(self.problem, self.time, self.state)
