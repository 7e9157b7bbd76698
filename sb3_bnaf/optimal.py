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
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import importlib.resources
import itertools
import json
import math
import platform
import sys
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from scipy import optimize, sparse
from tqdm.auto import tqdm

import sb3_bnaf  # noqa: F401  (registers the paper's environments)
from sb3_bnaf.problems.problem import ControlAffineProblem

__all__ = [
    "NOTES_VALUES",
    "OptimalSolution",
    "known_env_ids",
    "load_reference_values",
    "main",
    "plot_solution",
    "reference_entry",
    "reference_value",
    "solve",
]

#: The best values reported in the project notes (Table 1 problems, default settings). The stored
#: reference values are at least these (within 1e-3); the solver is tested against them.
NOTES_VALUES: dict[str, float] = {
    "sb3_bnaf/VanDerPol-v0": -0.0384,
    "sb3_bnaf/Pendulum-v0": -0.0400,
    "sb3_bnaf/DubinsCar-v0": -0.1656,
    "sb3_bnaf/TargetProblem-v0": -0.00154,
}

_DATA_PACKAGE = "sb3_bnaf"
_DATA_FILE = "data/optimal_values.json"


# ======================================================================================= result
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


# =============================================================================== discretisation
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


class _Discretised:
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


# ========================================================================= local stage: L-BFGS-B
def _refine(
    disc: _Discretised,
    start: np.ndarray,
    max_iter: int,
    max_fun: int | None = None,
    restarts: int = 2,
) -> tuple[float, np.ndarray]:
    """Maximise J_k from ``start`` by L-BFGS-B in the box, with exact gradients.

    The terminal rewards have kinks (absolute values), where L-BFGS-B's line search can give up
    early; restarting from the best point with a fresh curvature memory recovers most of that.
    The best point ever evaluated is returned (L-BFGS-B's last iterate need not be it).
    ``max_iter`` and ``max_fun`` (default ``2 * max_iter``) bound the iterations and the
    evaluations over all restarts.
    """
    bounds = [(float(lo), float(hi)) for _ in range(disc.k) for lo, hi in zip(disc.low, disc.high)]
    best_value, _ = disc.simulate(start)
    best = [best_value, disc.clip(start).copy()]

    def objective(flat: np.ndarray) -> tuple[float, np.ndarray]:
        controls = flat.reshape(disc.k, disc.m)
        value, grad, _ = disc.value_and_grad(controls)
        if not math.isfinite(value):
            return 1e10, np.zeros_like(flat)  # a diverging trajectory: L-BFGS-B backtracks
        if value > best[0]:
            best[0], best[1] = value, controls.copy()
        return -value, -grad.ravel()

    iterations, evaluations = max_iter, 2 * max_iter if max_fun is None else max_fun
    for _ in range(restarts + 1):
        before = best[0]
        result = optimize.minimize(
            objective,
            best[1].ravel(),
            jac=True,
            method="L-BFGS-B",
            bounds=bounds,
            options={"maxiter": iterations, "maxfun": evaluations, "maxcor": 30, "ftol": 1e-15, "gtol": 1e-11},
        )
        iterations -= int(result.nit)
        evaluations -= int(result.nfev)
        if iterations <= 0 or evaluations <= 0 or best[0] - before < 1e-10:
            break
    return float(best[0]), np.asarray(best[1])


def _refine_many(
    disc: _Discretised,
    starts: Sequence[np.ndarray],
    brief_fun: int,
    keep: int,
    max_iter: int,
    progress: tqdm | None = None,
) -> tuple[float, np.ndarray, int]:
    """Refine the ``starts`` briefly (``brief_fun`` evaluations each), then the best ``keep`` fully.

    Returns the best value, its controls and the number of starts refined.

    The start ranking predicts the refined ranking only roughly (a start far from any optimum
    may lie in the best basin), hence a brief look at many before the full refinement of a few.
    As soon as three brief refinements agree on the best value (a single basin, as in a concave
    problem), the remaining starts are skipped.
    """
    refined: list[tuple[float, np.ndarray]] = []
    for start in starts:
        refined.append(_refine(disc, start, brief_fun, brief_fun, restarts=0))
        if progress is not None:
            progress.update(1)
        values = sorted((value for value, _ in refined), reverse=True)
        if len(values) >= 3 and values[0] - values[2] < 1e-7 * max(1.0, abs(values[0])):
            break
    refined.sort(key=lambda item: -item[0])
    finals = [_refine(disc, controls, max_iter) for _value, controls in refined[:keep]]
    if progress is not None:
        progress.update(len(finals))
    value, controls = max(finals + refined, key=lambda item: item[0])
    return value, controls, len(refined)


# ================================================================= global stage: dynamic programming
def _multilinear(axes: Sequence[np.ndarray], points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Flat corner indices and weights, both ``(P, 2**n)``, of multilinear interpolation.

    The grid is ``np.meshgrid(*axes, indexing="ij")`` flattened in C order; points outside the
    grid box are clamped to it (the value there is taken from the nearest face).
    """
    num, n = points.shape
    shape = [len(a) for a in axes]
    strides = [int(np.prod(shape[d + 1 :])) for d in range(n)]
    lower, frac = [], []
    for d, axis in enumerate(axes):
        step = (axis[-1] - axis[0]) / (len(axis) - 1)
        coord = np.nan_to_num(points[:, d], nan=axis[0], posinf=axis[-1], neginf=axis[0])
        s = (np.clip(coord, axis[0], axis[-1]) - axis[0]) / step
        i = np.minimum(np.floor(s).astype(np.int64), len(axis) - 2)
        lower.append(i)
        frac.append(s - i)
    index = np.empty((num, 2**n), dtype=np.int64)
    weight = np.empty((num, 2**n), dtype=np.float64)
    for corner in range(2**n):
        flat = np.zeros(num, dtype=np.int64)
        w = np.ones(num, dtype=np.float64)
        for d in range(n):
            bit = (corner >> d) & 1
            flat += (lower[d] + bit) * strides[d]
            w *= frac[d] if bit else 1.0 - frac[d]
        index[:, corner] = flat
        weight[:, corner] = w
    return index, weight


def _interpolate(axes: Sequence[np.ndarray], values: np.ndarray, points: np.ndarray) -> np.ndarray:
    """The multilinear interpolant of grid ``values`` at ``points`` ``(P, n)``."""
    index, weight = _multilinear(axes, points)
    return np.sum(values[index] * weight, axis=1)


def _control_set(disc: _Discretised, levels: int) -> np.ndarray:
    """The finite control set ``(C, m)``: a product grid with ``levels`` values per component."""
    grids = [np.linspace(lo, hi, levels) for lo, hi in zip(disc.low, disc.high)]
    return np.array(list(itertools.product(*grids)), dtype=np.float64)


def _is_autonomous(disc: _Discretised, bounds: np.ndarray, rng: np.random.Generator) -> bool:
    """Whether f, g, q and r do not depend on t (checked at random points and times).

    Then one transition table serves every step of the DP, which makes it cheap.
    """
    points = rng.uniform(bounds[:, 0], bounds[:, 1], size=(64, disc.n))
    controls = rng.uniform(disc.low, disc.high, size=(64, disc.m))
    reference = disc.step_batch(0.0, points, controls)
    for t in (0.37, 0.81, 1.0):
        other = disc.step_batch(t * disc.problem.horizon, points, controls)
        if not all(np.array_equal(a, b, equal_nan=True) for a, b in zip(reference, other)):
            return False
    return True


@dataclass
class _ValueGrid:
    """The DP value functions V_0..V_k on one grid."""

    axes: list[np.ndarray]
    values: list[np.ndarray]

    @property
    def spacing(self) -> np.ndarray:
        return np.array([a[1] - a[0] for a in self.axes])


def _value_iteration(
    disc: _Discretised,
    bounds: np.ndarray,
    points: int,
    controls: np.ndarray,
    substeps: int,
    autonomous: bool,
    verbose: bool,
    label: str,
) -> _ValueGrid:
    """Backward value iteration V_i(x) = max_u [-c(t_i,x,u) dt + V_{i+1}(x_{i+1})] on a grid.

    The next states of all (control, grid point) pairs and their interpolation weights form
    sparse matrices (one per chunk of controls, to bound the memory of building them), so a
    backward step is a few sparse products and a max over controls. For autonomous problems the
    matrices are built once; otherwise once per step.
    """
    dt, k, n = disc.dt, disc.k, disc.n
    axes = [np.linspace(lo, hi, points) for lo, hi in bounds]
    grid = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=-1)
    size = grid.shape[0]
    per_chunk = max(1, 1_000_000 // size)
    chunks = [controls[a : a + per_chunk] for a in range(0, controls.shape[0], per_chunk)]
    corners = 2**n

    def transition(t: float) -> list[tuple[sparse.csr_matrix, np.ndarray]]:
        blocks = []
        for chunk in chunks:
            nxt = np.empty((len(chunk), size, n))
            stage = np.empty((len(chunk), size))
            for c, u in enumerate(chunk):
                nxt[c], cost = disc.step_batch(t, grid, np.broadcast_to(u, (size, disc.m)), substeps)
                stage[c] = -dt * cost
            index, weight = _multilinear(axes, nxt.reshape(-1, n))
            rows = len(chunk) * size
            matrix = sparse.csr_matrix(
                (weight.ravel(), index.ravel().astype(np.int32), np.arange(0, rows * corners + 1, corners)),
                shape=(rows, size),
            )
            blocks.append((matrix, stage))
        return blocks

    values: list[np.ndarray] = [np.empty(0)] * (k + 1)
    values[k] = np.array(disc.sigma_batch(grid), dtype=np.float64)
    blocks: list[tuple[sparse.csr_matrix, np.ndarray]] = []
    steps = tqdm(range(k - 1, -1, -1), desc=label, disable=not verbose, leave=False, file=sys.stderr)
    for i in steps:
        if not blocks or not autonomous:
            blocks = transition(disc.times[i])
        best = np.full(size, -np.inf)
        for matrix, stage in blocks:
            q = (matrix @ values[i + 1]).reshape(stage.shape) + stage
            np.maximum(best, q.max(axis=0), out=best)
        values[i] = best
    return _ValueGrid(axes, values)


def _greedy_rollout(disc: _Discretised, value_grid: _ValueGrid, controls: np.ndarray) -> np.ndarray:
    """The DP's greedy policy from z with the exact dynamics: controls ``(k, m)``."""
    problem, dt = disc.problem, disc.dt
    chosen = np.empty((disc.k, disc.m))
    x = tuple(float(v) for v in disc.initial_state)
    with np.errstate(all="ignore"):
        for i in range(disc.k):
            t = i * dt
            batch_x = np.broadcast_to(np.asarray(x), (controls.shape[0], disc.n))
            nxt, cost = disc.step_batch(t, batch_x, controls)
            q = -dt * cost + _interpolate(value_grid.axes, value_grid.values[i + 1], nxt)
            chosen[i] = controls[int(np.nanargmax(np.where(np.isfinite(q), q, -np.inf)))]
            x = problem.integrate_scalar(t, x, tuple(chosen[i].tolist()), dt, disc.integrator, disc.substeps)
    return chosen


def _explore_bounds(disc: _Discretised, rng: np.random.Generator) -> np.ndarray:
    """A first state box ``(n, 2)``: where simple control sequences take the state, with a margin."""
    starts = _structured_starts(disc, 256, rng)
    _, states = disc.batch_returns(starts, keep_states=True)
    assert states is not None
    states = states[np.all(np.isfinite(states), axis=(1, 2))]
    lo, hi = states.min(axis=(0, 1)), states.max(axis=(0, 1))
    width = np.maximum(hi - lo, 0.5 * np.maximum(1.0, np.abs(disc.initial_state)))
    center = (lo + hi) / 2
    return np.stack([center - 0.6 * width, center + 0.6 * width], axis=-1)


def _grow_bounds(bounds: np.ndarray, states: np.ndarray, spacing: np.ndarray) -> tuple[np.ndarray, bool]:
    """Enlarge each face of the box that the trajectory comes within two cells of."""
    bounds = bounds.copy()
    width = bounds[:, 1] - bounds[:, 0]
    grown = False
    for d in range(bounds.shape[0]):
        if states[:, d].min() < bounds[d, 0] + 2 * spacing[d]:
            bounds[d, 0] -= 0.5 * width[d]
            grown = True
        if states[:, d].max() > bounds[d, 1] - 2 * spacing[d]:
            bounds[d, 1] += 0.5 * width[d]
            grown = True
    return bounds, grown


def _zoom_bounds(bounds: np.ndarray, states: np.ndarray, spacing: np.ndarray) -> np.ndarray:
    """The trajectory's bounding box with a margin (half its extent, at least 8 cells), within ``bounds``."""
    lo, hi = states.min(axis=0), states.max(axis=0)
    margin = np.maximum(0.5 * (hi - lo), 8 * spacing)
    return np.stack([np.maximum(bounds[:, 0], lo - margin), np.minimum(bounds[:, 1], hi + margin)], axis=-1)


def _dp_stage(
    disc: _Discretised,
    points: int,
    levels: int,
    rng: np.random.Generator,
    verbose: bool,
    dp_substeps: int | None,
    zoom: bool = True,
) -> tuple[list[np.ndarray], str]:
    """Rollouts of DP policies (coarse grids while fitting the box, then the fine grid)."""
    if disc.n > 3:
        raise ValueError(f"dynamic programming is offered for n <= 3 only, {disc.problem.name} has n = {disc.n}")
    # The DP only has to find the right basin (the refinement uses the exact dynamics), so by
    # default its transition table uses two RK4 sub-steps: five times cheaper than ten, and
    # close enough at dt = 0.1.
    substeps = min(disc.substeps, 2) if dp_substeps is None else int(dp_substeps)
    bounds = _explore_bounds(disc, rng)
    autonomous = _is_autonomous(disc, bounds, rng)
    if not autonomous and dp_substeps is None:
        substeps = 1  # a time-dependent problem needs a transition table per step
    coarse_points = max(21, points // 4 + 1)
    coarse_controls = _control_set(disc, max(5, levels // 2 + 1))
    fine_controls = _control_set(disc, levels)
    # The greedy rollout chooses among more controls than the DP (its cost is one state per step).
    rollout_controls = _control_set(disc, 4 * (levels - 1) + 1) if disc.m == 1 else fine_controls
    rollouts: list[np.ndarray] = []
    for round_ in range(8):  # fit the box on a coarse grid: the optimal path must stay inside
        label = f"DP box {round_}"
        grid = _value_iteration(disc, bounds, coarse_points, coarse_controls, substeps, autonomous, verbose, label)
        controls = _greedy_rollout(disc, grid, rollout_controls)
        _, states = disc.simulate(controls)
        bounds, grown = _grow_bounds(bounds, states, grid.spacing)
        if not grown:
            rollouts.append(controls)
            break
    if zoom:
        # Zoom in on the coarse optimum: the fine grid then resolves the region the optimal path
        # lives in (often a small part of where simple controls go). A fine rollout that reaches
        # the edge of the zoomed box grows it again below.
        bounds = _zoom_bounds(bounds, states, grid.spacing)
    for _ in range(3):
        grid = _value_iteration(disc, bounds, points, fine_controls, substeps, autonomous, verbose, f"DP {points}^{disc.n}")
        controls = _greedy_rollout(disc, grid, rollout_controls)
        _, states = disc.simulate(controls)
        rollouts.append(controls)
        # Only a rollout that (nearly) touches the box is suspect: the coarse rounds left two
        # coarse cells of margin, so this rarely repeats.
        bounds, grown = _grow_bounds(bounds, states, grid.spacing / 2)
        if not grown:
            break
    rollouts.reverse()  # the fine grid's rollout first
    box = " x ".join(f"[{lo:.3g}, {hi:.3g}]" for lo, hi in bounds)
    method = f"DP {points}^{disc.n} grid on {box}, {fine_controls.shape[0]} controls, greedy rollout"
    return rollouts, method


# ======================================================================= global stage: many starts
def _structured_starts(disc: _Discretised, count: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` open-loop starts ``(count, k, m)`` of simple shapes.

    Optimal controls of these problems are typically bang-bang-like arcs joined by smooth
    pieces, so the starts cover: every constant on a level grid, one switch between two levels
    at a grid of times, two switches, random piecewise-constant sequences and random smooth ones.
    """
    k, m, low, high = disc.k, disc.m, disc.low, disc.high
    levels = np.linspace(low, high, 9)  # (9, m)
    level_set = np.array(list(itertools.product(*[levels[:, j] for j in range(m)])))  # (9^m, m)
    switch_steps = np.unique(np.linspace(1, k - 1, 15).round().astype(int))
    starts: list[np.ndarray] = [np.broadcast_to(v, (k, m)) for v in level_set]

    def pieces(values: Sequence[np.ndarray], cuts: Sequence[int]) -> np.ndarray:
        out = np.empty((k, m))
        edges = [0, *cuts, k]
        for v, a, b in zip(values, edges[:-1], edges[1:]):
            out[a:b] = v
        return out

    one_switch = [(a, b, s) for a in range(len(level_set)) for b in range(len(level_set)) if a != b for s in switch_steps]
    quota = max(0, count // 3 - len(starts))
    if len(one_switch) > quota:
        one_switch = [one_switch[i] for i in rng.choice(len(one_switch), quota, replace=False)]
    starts += [pieces([level_set[a], level_set[b]], [s]) for a, b, s in one_switch]
    two_switch_count = max(0, (2 * count) // 3 - len(starts)) if len(switch_steps) >= 2 else 0
    for _ in range(two_switch_count):
        a, b, c = rng.integers(len(level_set), size=3)
        s1, s2 = np.sort(rng.choice(switch_steps, 2, replace=False))
        starts.append(pieces([level_set[a], level_set[b], level_set[c]], [s1, s2]))
    remaining = count - len(starts)
    tau = (np.arange(k) + 0.5) / k
    for j in range(max(0, remaining)):
        if j % 2 == 0:  # random piecewise constant with 3-6 pieces, values anywhere in the box
            cuts = np.sort(rng.choice(np.arange(1, k), min(int(rng.integers(2, 6)), k - 1), replace=False))
            values = rng.uniform(low, high, size=(len(cuts) + 1, m))
            starts.append(pieces(list(values), list(cuts)))
        else:  # random smooth: a few cosine modes around a random level, clipped to the box
            center = rng.uniform(low, high, size=m)
            modes = rng.normal(size=(4, m)) * (high - low) / (2 * np.arange(1, 5))[:, None]
            phases = rng.uniform(0, 2 * np.pi, size=(4, m))
            angles = np.pi * np.arange(1, 5)[None, :, None] * tau[:, None, None] + phases[None]  # (k, 4, m)
            wave = np.sum(modes[None] * np.cos(angles), axis=1)
            starts.append(np.clip(center + wave, low, high))
    return np.stack(starts[:count]).astype(np.float64)


def _distinct_best(starts: np.ndarray, returns: np.ndarray, count: int, scale: np.ndarray) -> list[np.ndarray]:
    """The best ``count`` starts, skipping near-duplicates of better ones (they share a basin)."""
    chosen: list[np.ndarray] = []
    for index in np.argsort(-returns):
        if not np.isfinite(returns[index]) or len(chosen) >= count:
            break
        candidate = starts[index]
        if all(np.sqrt(np.mean(((candidate - c) / scale) ** 2)) > 0.05 for c in chosen):
            chosen.append(candidate)
    return chosen


def _multistart_stage(
    disc: _Discretised, count: int, rng: np.random.Generator, verbose: bool, chunk: int = 2048
) -> tuple[np.ndarray, np.ndarray]:
    """Structured starts and their (batched) returns."""
    starts = _structured_starts(disc, count, rng)
    returns = np.empty(len(starts))
    for a in tqdm(range(0, len(starts), chunk), desc="starts", disable=not verbose, leave=False, file=sys.stderr):
        returns[a : a + chunk], _ = disc.batch_returns(starts[a : a + chunk])
    return starts, returns


# ====================================================================================== solve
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


_DEFAULT = _Settings(dp_points=(241,), dp_controls=41, num_starts=8192, num_refine=10, keep=2, brief_fun=60, max_iter=200)
# Which basin a DP rollout lands in depends on the grid somewhat erratically, so the thorough
# setting tries several resolutions (and refines the best of their rollouts much longer).
_THOROUGH = _Settings(
    dp_points=(201, 241, 281, 321, 401), dp_controls=81, num_starts=65536, num_refine=48, keep=4, brief_fun=150, max_iter=3000
)


def _make_env(env: str | gym.Env, env_kwargs: Mapping[str, Any]) -> tuple[gym.Env, str | None, dict[str, Any]]:
    if isinstance(env, str):
        return gym.make(env, **env_kwargs), env, dict(env_kwargs)
    if env_kwargs:
        raise TypeError(f"env kwargs {sorted(env_kwargs)} can only be given with an environment id, not an instance")
    spec = getattr(env, "spec", None)
    kwargs = {key: v for key, v in (spec.kwargs.items() if spec is not None else ()) if key != "problem"}
    return env, (spec.id if spec is not None else None), kwargs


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
    **env_kwargs: Any,
) -> OptimalSolution:
    """The best control sequence of an environment's discretised problem, and J*.

    The problem, step, integrator, sub-steps and initial state are read from ``env.unwrapped``
    (a :class:`~sb3_bnaf.problems.env.ControlProblemEnv`), so J* is for exactly the MDP the
    environment runs. A global stage (dynamic programming for n <= 2, many structured starts
    otherwise) is refined by L-BFGS-B with exact gradients; see the module docstring.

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
        Grid points per state dimension (default 241), or several resolutions, each giving a
        rollout to refine (thorough: 201, 241, 281, 321 and 401).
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
        the best two (four) of those are then refined fully.
    max_iter:
        L-BFGS-B iterations of a full refinement (default 200; 3000 thorough).
    seed:
        Seed of the random starts (the result is deterministic given the seed).
    verbose:
        Show progress bars (tqdm, on stderr).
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
    base = made.unwrapped
    for attribute in ("problem", "dt_k", "num_steps", "integrator", "substeps", "initial_state"):
        if not hasattr(base, attribute):
            raise TypeError(
                f"solve() needs a ControlProblemEnv (its unwrapped env lacks {attribute!r}), got {type(base).__name__}"
            )
    disc = _Discretised(base.problem, base.dt_k, base.num_steps, base.integrator, base.substeps, base.initial_state)
    if isinstance(env, str):
        made.close()
    settings = _THOROUGH if thorough else _DEFAULT
    if dp_points is None:
        dp_points = settings.dp_points
    resolutions = (int(dp_points),) if isinstance(dp_points, (int, np.integer)) else tuple(int(p) for p in dp_points)
    dp_controls = settings.dp_controls if dp_controls is None else int(dp_controls)
    num_starts = settings.num_starts if num_starts is None else int(num_starts)
    num_refine = settings.num_refine if num_refine is None else int(num_refine)
    max_iter = settings.max_iter if max_iter is None else int(max_iter)
    if method == "auto":
        method = "dp" if disc.n <= 2 else "multistart"
    rng = np.random.default_rng(seed)
    levels = dp_controls if disc.m == 1 else max(3, round(dp_controls ** (1 / disc.m)))
    history: dict[str, float] = {}
    candidates: list[tuple[float, np.ndarray]] = []
    descriptions = []

    if method in ("dp", "both"):
        rollouts, stage_descriptions = [], []
        for points in resolutions:
            stage_rollouts, description = _dp_stage(disc, points, levels, rng, verbose, dp_substeps)
            rollouts.append(stage_rollouts[0])  # the fine grid's rollout
            stage_descriptions.append(description)
        history["dp_rollout"] = max(disc.simulate(rollout)[0] for rollout in rollouts)
        if len(rollouts) == 1:
            candidates.append(_refine(disc, rollouts[0], max_iter))
        else:
            keep = min(2, len(rollouts))
            refine_bar = tqdm(total=len(rollouts) + keep, desc="L-BFGS-B", disable=not verbose, leave=False, file=sys.stderr)
            value, controls, _ = _refine_many(disc, rollouts, max_iter // 5, keep, max_iter, refine_bar)
            candidates.append((value, controls))
            refine_bar.close()
        history["dp_refined"] = candidates[-1][0]
        if len(resolutions) == 1:
            descriptions.append(stage_descriptions[0])
        else:
            grids = ", ".join(f"{points}^{disc.n}" for points in resolutions)
            descriptions.append(f"DP on {grids} grids ({levels**disc.m} controls, each box fitted), greedy rollouts")
    if method in ("multistart", "both"):
        starts, returns = _multistart_stage(disc, num_starts, rng, verbose)
        chosen = _distinct_best(starts, returns, num_refine, (disc.high - disc.low) / 2)
        history["best_start"] = float(np.max(returns))
        keep = min(settings.keep, len(chosen))
        refine_bar = tqdm(total=len(chosen) + keep, desc="L-BFGS-B", disable=not verbose, leave=False, file=sys.stderr)
        value, controls, refined = _refine_many(disc, chosen, settings.brief_fun, keep, max_iter, refine_bar)
        candidates.append((value, controls))
        refine_bar.close()
        history["multistart_refined"] = value
        fully = min(keep, refined)
        descriptions.append(f"{num_starts} structured starts, the best {refined} refined briefly, {fully} of them fully")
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


# ============================================================================ reference values
def _data_path() -> Path:
    return Path(str(importlib.resources.files(_DATA_PACKAGE).joinpath(_DATA_FILE)))


def load_reference_values() -> dict[str, dict[str, Any]]:
    """All stored reference entries: env id -> ``{"value", "method", "command", ...}``."""
    text = importlib.resources.files(_DATA_PACKAGE).joinpath(_DATA_FILE).read_text(encoding="utf-8")
    return {key: entry for key, entry in json.loads(text).items() if not key.startswith("_")}


def known_env_ids() -> list[str]:
    """The env ids that have a stored reference value."""
    return sorted(load_reference_values())


def reference_entry(env_id: str) -> dict[str, Any]:
    """The stored record of ``env_id``'s J* (value, how it was found, the regenerating command).

    Raises
    ------
    KeyError
        If no value is stored for ``env_id``; the message lists the known ids.
    """
    entries = load_reference_values()
    if env_id not in entries:
        raise KeyError(f"no stored optimal value for {env_id!r}; known env ids: {', '.join(sorted(entries))}")
    return dict(entries[env_id])


def reference_value(env_id: str) -> float:
    """The stored J* of a registered problem at its default environment settings.

    Parameters
    ----------
    env_id:
        A registered id, e.g. ``"sb3_bnaf/Pendulum-v0"``.

    Returns
    -------
    float
        The best return of any control sequence found for the environment (``gym.make(env_id)``).

    Raises
    ------
    KeyError
        If no value is stored for ``env_id``; the message lists the known ids.
    """
    return float(reference_entry(env_id)["value"])


def _write_reference(solution: OptimalSolution, command: str) -> bool:
    """Store ``solution`` as the reference of its env id unless a better value is stored."""
    if solution.env_id is None or solution.env_kwargs:
        raise ValueError("only solutions of a registered id at default settings can be stored")
    path = _data_path()
    data = json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}
    old = data.get(solution.env_id)
    if old is not None and old["value"] > solution.value + 1e-12:
        return False
    data[solution.env_id] = {
        "problem": solution.problem_name,
        "value": solution.value,
        "num_steps": solution.num_steps,
        "dt": solution.dt,
        "integrator": solution.integrator,
        "substeps": solution.substeps,
        "method": solution.method,
        "command": command,
        "notes_value": NOTES_VALUES.get(solution.env_id),
        "solve_time_s": round(solution.solve_time, 1),
        "date": datetime.date.today().isoformat(),
    }
    ordered = {key: data[key] for key in sorted(data, key=lambda key: (not key.startswith("_"), key))}
    path.write_text(json.dumps(ordered, indent=2) + "\n", encoding="utf-8")
    return True


# ====================================================================================== plots
def plot_solution(
    solution: OptimalSolution,
    path: str | Path,
    extra: Mapping[str, Any] | Sequence[Mapping[str, Any]] | None = None,
    title: str | None = None,
) -> Path:
    """Plot each state component and control of ``solution`` against time into a PNG.

    States are drawn as lines, controls as steps (held over each step). Other trajectories can
    be overlaid, e.g. a trained agent's greedy rollout.

    Parameters
    ----------
    solution:
        The optimal solution (solid lines, labelled with J*).
    path:
        The output file (PNG, or any format the Agg canvas writes, by its suffix).
    extra:
        One trajectory or a list of them, each a mapping with the keys ``label`` (str),
        ``times`` (``(k' + 1,)``; default ``solution.times``), ``states`` (``(k' + 1, n)``,
        optional) and ``controls`` (``(k', m)``, optional), and optionally ``value`` (its
        return, shown in the legend).
    title:
        The figure title (default: the problem name and J*).

    Returns
    -------
    Path
        ``path``.
    """
    # A bare Figure with the Agg canvas: no pyplot state, so callers' backends are left alone.
    from matplotlib import rcParams
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    extras = [] if extra is None else [extra] if isinstance(extra, Mapping) else list(extra)
    n, m = solution.states.shape[1], solution.controls.shape[1]
    problem = solution.problem
    state_labels = [f"x{i + 1}" for i in range(n)]
    control_labels = [f"u{j + 1}" for j in range(m)]
    if problem is not None and problem.state_labels:
        state_labels = list(problem.state_labels)
    if problem is not None and problem.control_labels:
        control_labels = list(problem.control_labels)
    fig = Figure(figsize=(8, 1.7 * (n + m) + 0.8))
    FigureCanvasAgg(fig)
    axes = fig.subplots(n + m, 1, sharex=True, squeeze=False)[:, 0]
    optimum_label = f"optimal (J* = {solution.value:.5g})"
    for i in range(n):
        axes[i].plot(solution.times, solution.states[:, i], color="black", lw=1.6, label=optimum_label)
        axes[i].set_ylabel(state_labels[i])
    for j in range(m):
        axes[n + j].stairs(solution.controls[:, j], solution.times, color="black", lw=1.6, label=optimum_label, baseline=None)
        axes[n + j].set_ylabel(control_labels[j])
    colors = rcParams["axes.prop_cycle"].by_key()["color"]
    for e, trajectory in enumerate(extras):
        color = colors[e % len(colors)]
        label = str(trajectory.get("label", f"trajectory {e + 1}"))
        if trajectory.get("value") is not None:
            label += f" (J = {float(trajectory['value']):.5g})"
        times = np.asarray(trajectory.get("times", solution.times), dtype=np.float64)
        if trajectory.get("states") is not None:
            states = np.asarray(trajectory["states"], dtype=np.float64).reshape(len(times), -1)
            for i in range(min(n, states.shape[1])):
                axes[i].plot(times, states[:, i], color=color, lw=1.2, ls="--", label=label)
        if trajectory.get("controls") is not None:
            controls = np.asarray(trajectory["controls"], dtype=np.float64).reshape(len(times) - 1, -1)
            for j in range(min(m, controls.shape[1])):
                axes[n + j].stairs(controls[:, j], times, color=color, lw=1.2, ls="--", label=label, baseline=None)
    axes[-1].set_xlabel("t")
    for ax in axes:
        ax.grid(alpha=0.3)
    # One legend for every trajectory, also those drawn only on the control axes.
    legend: dict[str, Any] = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    axes[0].legend(list(legend.values()), list(legend), loc="best", fontsize="small")
    fig.suptitle(title or f"{solution.problem_name}: J* = {solution.value:.6g}")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path


# ======================================================================================== CLI
def main(argv: Sequence[str] | None = None) -> int:
    """``python -m sb3_bnaf.optimal``: solve one or all problems, print J*, optionally plot/store."""
    parser = argparse.ArgumentParser(prog="python -m sb3_bnaf.optimal", description=main.__doc__)
    parser.add_argument("--env", required=True, help=f"a registered id or 'all' ({', '.join(NOTES_VALUES)})")
    parser.add_argument("--dt", type=float, default=None, help="the env's dt (default: the env's default, 0.1)")
    parser.add_argument("--integrator", choices=("rk4", "euler"), default=None)
    parser.add_argument("--substeps", type=int, default=None)
    parser.add_argument("--thorough", action="store_true", help="more effort (for regenerating the stored values)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--plot", default=None, help="write a PNG of the solution (with --env all: one per problem)")
    parser.add_argument("--write", action="store_true", help="store the value in the package data (default settings only)")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    args = parser.parse_args(argv)

    env_ids = list(NOTES_VALUES) if args.env == "all" else [args.env]
    env_kwargs = {key: v for key in ("dt", "integrator", "substeps") if (v := getattr(args, key)) is not None}
    if args.write and env_kwargs:
        parser.error("--write stores values for the default env settings only (drop --dt/--integrator/--substeps)")
    total = 0.0
    for env_id in env_ids:
        solution = solve(env_id, thorough=args.thorough, seed=args.seed, verbose=not args.quiet, **env_kwargs)
        total += solution.solve_time
        line = f"{solution.problem_name} ({env_id}): J* = {solution.value:.8f}  (k = {solution.num_steps}"
        line += f", {solution.solve_time:.1f} s)"
        if not env_kwargs:
            with contextlib.suppress(KeyError, FileNotFoundError):
                line += f"  stored: {reference_value(env_id):.8f}"
            if env_id in NOTES_VALUES:
                line += f"  notes: {NOTES_VALUES[env_id]}"
        print(line)
        print(f"    {solution.method}")
        if args.plot:
            path = Path(args.plot)
            if len(env_ids) > 1:
                path = path.with_name(f"{path.stem}_{env_id.split('/')[-1]}{path.suffix or '.png'}")
            print(f"    plot: {plot_solution(solution, path)}")
        if args.write:
            command = f"python -m sb3_bnaf.optimal --env {env_id}" + (" --thorough" if args.thorough else "") + " --write"
            if args.seed:
                command = command.replace(" --write", f" --seed {args.seed} --write")
            stored = _write_reference(solution, command)
            print(f"    {'stored in' if stored else 'kept the better stored value in'} {_data_path()}")
    if len(env_ids) > 1:
        print(f"total {total:.1f} s on {platform.node() or 'this machine'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
