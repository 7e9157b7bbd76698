"""The solver :func:`solve`, its effort settings and its result :class:`OptimalSolution`.

The stages are in :mod:`~sb3_bnaf.optimal.dynamic_programming` and
:mod:`~sb3_bnaf.optimal.multistart` (global) and :mod:`~sb3_bnaf.optimal.local` (L-BFGS-B);
the overview is in :mod:`sb3_bnaf.optimal`.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np
from tqdm.auto import tqdm

import sb3_bnaf  # noqa: F401  (registers the paper's environments)
from sb3_bnaf.optimal.discretised import Discretised
from sb3_bnaf.optimal.dynamic_programming import control_levels, dp_rollouts
from sb3_bnaf.optimal.local import refine, refine_many
from sb3_bnaf.optimal.multistart import distinct_best, multistart_stage
from sb3_bnaf.problems.problem import ControlAffineProblem

__all__ = ["OptimalSolution", "solve"]


@dataclass(frozen=True, eq=False)
class OptimalSolution:
    """The best control sequence found for one discretised problem, and its return.

    Attributes
    ----------
    value:
        J*, the return of ``controls`` on the environment (the sum of its rewards), computed
        with the environment's own arithmetic.
    controls:
        The optimal open-loop controls, shape ``(k, m)``; control ``i`` is held on
        ``[times[i], times[i + 1])``.
    states:
        The states ``x_0 = z, ..., x_k``, shape ``(k + 1, n)``.
    times:
        The step times ``t_i = i * dt``, shape ``(k + 1,)`` (``times[-1] = T``).
    problem_name:
        The problem's name (for plots and messages).
    env_id:
        The registered environment id, or None when an unregistered environment was solved.
    env_kwargs:
        The keyword arguments the environment was made with (empty: the defaults).
    dt:
        The step ``dt_k = T / k`` actually used.
    integrator, substeps:
        The environment's integrator and sub-steps per step.
    initial_state:
        The initial state z the value is for.
    method:
        How the solution was found (global stage, then the local refinement).
    solve_time:
        Wall-clock seconds :func:`solve` took.
    problem:
        The optimal control problem (labels for plots, the model for further checks).
    history:
        Values along the way (the global stage's best, after refinement, evaluations).
    """

    value: float
    controls: np.ndarray
    states: np.ndarray
    times: np.ndarray
    problem_name: str
    env_id: str | None
    env_kwargs: dict[str, Any]
    dt: float
    integrator: str
    substeps: int
    initial_state: np.ndarray
    method: str
    solve_time: float = 0.0
    problem: ControlAffineProblem | None = field(default=None, repr=False)
    history: dict[str, float] = field(default_factory=dict, repr=False)

    @property
    def num_steps(self) -> int:
        """k, the number of environment steps."""
        return int(self.controls.shape[0])

    def __repr__(self) -> str:
        return (
            f"OptimalSolution(problem={self.problem_name!r}, env_id={self.env_id!r}, value={self.value:.6f}, "
            f"k={self.num_steps}, method={self.method!r}, solve_time={self.solve_time:.1f}s)"
        )


@dataclass(frozen=True)
class _Settings:
    """Solver effort (see :func:`solve`)."""

    dp_points: tuple[int, ...]  # one DP (and one refined rollout) per grid resolution
    dp_controls: int
    num_starts: int
    num_refine: int
    keep: int
    brief_fun: int
    max_iter: int
    dp_brief_iter: int  # L-BFGS-B iterations of the brief refinement of each DP rollout (several grids)


# Two DP grids: which basin a DP rollout lands in depends on the grid somewhat erratically (one 241^2
# grid put the pendulum 4e-3 below J*). 600 iterations and the best 4 starts refined fully: with 200
# and 2 the Dubins car's refinement stopped 2.6e-3 below J*, with 1000 and 2 it landed within 1e-3 at
# two threads but not at one (1.2e-3). benchmarks/results/optimal_speed.txt: all four in 115 s.
_DEFAULT = _Settings(
    dp_points=(201, 281), dp_controls=41, num_starts=8192, num_refine=10, keep=4, brief_fun=60, max_iter=600, dp_brief_iter=40
)
# Which basin a DP rollout lands in depends on the grid somewhat erratically, so the thorough
# setting tries several resolutions (and refines the best of their rollouts much longer).
_THOROUGH = _Settings(
    dp_points=(201, 241, 281, 321, 401),
    dp_controls=81,
    num_starts=65536,
    num_refine=48,
    keep=4,
    brief_fun=150,
    max_iter=3000,
    dp_brief_iter=600,
)


def _make_env(env: str | gym.Env, env_kwargs: Mapping[str, Any]) -> tuple[gym.Env, str | None, dict[str, Any]]:
    if isinstance(env, str):
        return gym.make(env, **env_kwargs), env, dict(env_kwargs)
    if env_kwargs:
        raise TypeError(f"env kwargs {sorted(env_kwargs)} can only be given with an environment id, not an instance")
    spec = getattr(env, "spec", None)
    kwargs = {key: v for key, v in (spec.kwargs.items() if spec is not None else ()) if key != "problem"}
    return env, (spec.id if spec is not None else None), kwargs


def resample_controls(controls: np.ndarray, dt_from: float, num_steps: int, dt_to: float) -> np.ndarray:
    """A piecewise-constant control sequence of step ``dt_from`` on ``num_steps`` steps of ``dt_to`` (same times)."""
    controls = np.asarray(controls, dtype=np.float64)
    index = np.minimum(((np.arange(num_steps) + 0.5) * dt_to / dt_from).astype(int), len(controls) - 1)
    return controls[index]


def solve(
    env: str | gym.Env,
    *,
    thorough: bool = False,
    method: str = "auto",
    dp_points: int | Sequence[int] | None = None,
    dp_controls: int | None = None,
    dp_substeps: int | None = None,
    num_starts: int | None = None,
    num_refine: int | None = None,
    max_iter: int | None = None,
    seed: int = 0,
    verbose: bool = False,
    initial_guesses: Sequence[np.ndarray] = (),
    **env_kwargs: Any,
) -> OptimalSolution:
    """The best control sequence of an environment's discretised problem, and J*.

    The problem, step, integrator, sub-steps and initial state are read from ``env.unwrapped``
    (a :class:`~sb3_bnaf.problems.env.ControlProblemEnv`), so J* is for exactly the MDP the
    environment runs. A global stage (dynamic programming for n <= 2, many structured starts
    otherwise) is refined by L-BFGS-B with exact gradients; see :mod:`sb3_bnaf.optimal`.

    Parameters
    ----------
    env:
        A registered environment id (made with ``gym.make(env, **env_kwargs)``) or an
        environment instance.
    thorough:
        Spend more effort (several DP grids, more starts, longer refinements): for regenerating
        the stored reference values. Takes minutes.
    method:
        ``"auto"`` (DP for n <= 2, multi-start otherwise), ``"dp"``, ``"multistart"`` or
        ``"both"``.
    dp_points:
        Grid points per state dimension, or several resolutions, each giving a rollout to refine
        (default 201 and 281; thorough: 201, 241, 281, 321 and 401).
    dp_controls:
        Control levels per component of the DP's control set (default 41; 81 when thorough).
        For m >= 2 the per-component levels are ``round(dp_controls ** (1 / m))``.
    dp_substeps:
        Integrator sub-steps for the DP's transition table (default: the environment's). The
        refinement always uses the exact dynamics.
    num_starts:
        Number of structured starts of the multi-start stage (default 8192; 65536 thorough).
    num_refine:
        Number of distinct best starts refined briefly by L-BFGS-B (default 10; 48 thorough);
        the best four of those are then refined fully.
    max_iter:
        L-BFGS-B iterations of a full refinement (default 600; 3000 thorough).
    seed:
        Seed of the random starts (the result is deterministic given the seed).
    verbose:
        Show progress bars (tqdm, on stderr).
    initial_guesses:
        More control sequences, each ``(k, m)``, refined fully beside the global stage's (e.g. a
        coarser step's optimum with each control repeated, for a finer Δt).
    **env_kwargs:
        Keyword arguments for ``gym.make`` (``dt``, ``integrator``, ``substeps``,
        ``initial_state``), only with an environment id.

    Returns
    -------
    OptimalSolution
        The solution; ``solution.value`` is the return of ``solution.controls`` on the
        environment, computed with the environment's arithmetic.
    """
    start_time = time.perf_counter()
    methods = ("auto", "dp", "multistart", "both")
    if method not in methods:
        raise ValueError(f"method must be one of {methods}, got {method!r}")
    made, env_id, kwargs = _make_env(env, env_kwargs)
    try:
        disc = Discretised.from_env(made)
    finally:
        if isinstance(env, str):
            made.close()
    guesses = [np.asarray(guess, dtype=np.float64) for guess in initial_guesses]
    for guess in guesses:  # checked before the global stage's minutes
        if guess.shape != (disc.k, disc.m):
            raise ValueError(f"initial_guesses: each must have shape (k, m) = ({disc.k}, {disc.m}), got {guess.shape}")
    settings = _THOROUGH if thorough else _DEFAULT
    if dp_points is None:
        dp_points = settings.dp_points
    resolutions = (int(dp_points),) if isinstance(dp_points, (int, np.integer)) else tuple(int(p) for p in dp_points)
    dp_controls = settings.dp_controls if dp_controls is None else int(dp_controls)
    num_starts = settings.num_starts if num_starts is None else int(num_starts)
    num_refine = settings.num_refine if num_refine is None else int(num_refine)
    max_iter_given = max_iter
    max_iter = settings.max_iter if max_iter is None else int(max_iter)
    if method == "auto":
        method = "dp" if disc.n <= 2 else "multistart"
    rng = np.random.default_rng(seed)
    levels = control_levels(disc, dp_controls)
    history: dict[str, float] = {}
    candidates: list[tuple[float, np.ndarray]] = []
    descriptions = []

    if method in ("dp", "both"):
        rollouts, stage_descriptions = [], []
        for points in resolutions:
            (stage_rollouts,), description = dp_rollouts([disc], points, levels, rng, verbose, dp_substeps)
            rollouts.append(stage_rollouts[0])  # the fine grid's rollout
            stage_descriptions.append(description)
        history["dp_rollout"] = max(disc.simulate(rollout)[0] for rollout in rollouts)
        if len(rollouts) == 1:
            candidates.append(refine(disc, rollouts[0], max_iter))
        else:
            keep = min(2, len(rollouts))
            refine_bar = tqdm(total=len(rollouts) + keep, desc="L-BFGS-B", disable=not verbose, leave=False, file=sys.stderr)
            # Brief: longer brief refinements of the pendulum's two rollouts wandered into worse basins,
            # and into which one depended on the rounding of the thread count (-0.0344 at one thread).
            brief = settings.dp_brief_iter if max_iter_given is None else max(1, max_iter // 5)
            value, controls, _ = refine_many(disc, rollouts, brief, keep, max_iter, refine_bar)
            candidates.append((value, controls))
            refine_bar.close()
        history["dp_refined"] = candidates[-1][0]
        if len(resolutions) == 1:
            descriptions.append(stage_descriptions[0])
        else:
            grids = ", ".join(f"{points}^{disc.n}" for points in resolutions)
            descriptions.append(f"DP on {grids} grids ({levels**disc.m} controls, each box fitted), greedy rollouts")
    if method in ("multistart", "both"):
        starts, returns = multistart_stage(disc, num_starts, rng, verbose)
        chosen = distinct_best(starts, returns, num_refine, (disc.high - disc.low) / 2)
        history["best_start"] = float(np.max(returns))
        keep = min(settings.keep, len(chosen))
        refine_bar = tqdm(total=len(chosen) + keep, desc="L-BFGS-B", disable=not verbose, leave=False, file=sys.stderr)
        value, controls, refined = refine_many(disc, chosen, settings.brief_fun, keep, max_iter, refine_bar)
        candidates.append((value, controls))
        refine_bar.close()
        history["multistart_refined"] = value
        fully = min(keep, refined)
        descriptions.append(f"{num_starts} structured starts, the best {refined} refined briefly, {fully} of them fully")
    candidates.extend(refine(disc, guess, max_iter) for guess in guesses)
    if guesses:
        descriptions.append(f"{len(guesses)} given initial guess(es) refined fully")
    value, controls = max(candidates, key=lambda item: item[0])
    value, states = disc.simulate(controls)  # the reported value: the env's arithmetic, once more
    history["evaluations"] = float(disc.evaluations)
    return OptimalSolution(
        value=float(value),
        controls=disc.clip(controls),
        states=states,
        times=disc.times.copy(),
        problem_name=disc.problem.name,
        env_id=env_id,
        env_kwargs=kwargs,
        dt=disc.dt,
        integrator=disc.integrator,
        substeps=disc.substeps,
        initial_state=disc.initial_state.copy(),
        method=" + ".join(descriptions) + ", then L-BFGS-B with exact (autograd) gradients",
        solve_time=time.perf_counter() - start_time,
        problem=disc.problem,
        history=history,
    )
