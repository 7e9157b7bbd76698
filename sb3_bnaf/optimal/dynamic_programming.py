"""The global stage of :func:`~sb3_bnaf.optimal.solve` for n <= 2: dynamic programming on a state grid.

Value iteration backward in time with multilinear interpolation, controls from a finite set;
the greedy rollout of its policy from z is the start of the refinement. The grid box is found by
exploring rollouts and grown until the rollout stays inside.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from tqdm.auto import tqdm

from sb3_bnaf.optimal.discretised import Discretised
from sb3_bnaf.optimal.multistart import structured_starts

__all__ = ["control_levels", "dp_rollouts", "is_autonomous"]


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


def _control_set(disc: Discretised, levels: int) -> np.ndarray:
    """The finite control set ``(C, m)``: a product grid with ``levels`` values per component."""
    grids = [np.linspace(lo, hi, levels) for lo, hi in zip(disc.low, disc.high)]
    return np.array(list(itertools.product(*grids)), dtype=np.float64)


def is_autonomous(disc: Discretised, bounds: np.ndarray, rng: np.random.Generator) -> bool:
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
    disc: Discretised,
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


def _greedy_rollout(disc: Discretised, value_grid: _ValueGrid, controls: np.ndarray) -> np.ndarray:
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


def _explore_bounds(disc: Discretised, rng: np.random.Generator) -> np.ndarray:
    """A first state box ``(n, 2)``: where simple control sequences take the state, with a margin."""
    starts = structured_starts(disc, 256, rng)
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


def control_levels(disc: Discretised, dp_controls: int) -> int:
    """Control levels per component for about ``dp_controls`` controls in all (m = 1: exactly that many)."""
    return dp_controls if disc.m == 1 else max(3, round(dp_controls ** (1 / disc.m)))


def dp_rollouts(
    discs: Sequence[Discretised],
    points: int,
    levels: int,
    rng: np.random.Generator,
    verbose: bool,
    dp_substeps: int | None,
    zoom: bool = True,
) -> tuple[list[list[np.ndarray]], str]:
    """Rollouts of DP policies from the initial states of ``discs`` (one problem, one step), on one shared grid.

    The box is fitted on coarse grids until every state's greedy path stays inside, then (``zoom``)
    narrowed to where those paths go, then the fine grid is solved (grown again if a path reaches
    its edge). Returns, per state, the rollouts of the grids that fitted (the fine grid's first),
    and a description.
    """
    disc = discs[0]
    if disc.n > 3:
        raise ValueError(f"dynamic programming is offered for n <= 3 only, {disc.problem.name} has n = {disc.n}")
    # The DP only has to find the right basin (the refinement uses the exact dynamics), so by
    # default its transition table uses two RK4 sub-steps: five times cheaper than ten, and
    # close enough at dt = 0.1.
    substeps = min(disc.substeps, 2) if dp_substeps is None else int(dp_substeps)
    boxes = np.stack([_explore_bounds(d, rng) for d in discs])
    bounds = np.stack([boxes[:, :, 0].min(axis=0), boxes[:, :, 1].max(axis=0)], axis=-1)
    autonomous = is_autonomous(disc, bounds, rng)
    if not autonomous and dp_substeps is None:
        substeps = 1  # a time-dependent problem needs a transition table per step
    coarse_points = max(21, points // 4 + 1)
    coarse_controls = _control_set(disc, max(5, levels // 2 + 1))
    fine_controls = _control_set(disc, levels)
    # The greedy rollout chooses among more controls than the DP (its cost is one state per step).
    rollout_controls = _control_set(disc, 4 * (levels - 1) + 1) if disc.m == 1 else fine_controls
    rollouts: list[list[np.ndarray]] = [[] for _ in discs]

    def on_grid(grid: _ValueGrid, margin: np.ndarray) -> tuple[list[np.ndarray], list[np.ndarray], bool]:
        nonlocal bounds
        controls = [_greedy_rollout(d, grid, rollout_controls) for d in discs]
        paths = [d.simulate(c)[1] for d, c in zip(discs, controls)]
        grown = False
        for path in paths:
            bounds, grew = _grow_bounds(bounds, path, margin)
            grown = grown or grew
        return controls, paths, grown

    for round_ in range(8):  # fit the box on a coarse grid: the optimal paths must stay inside
        label = f"DP box {round_}"
        grid = _value_iteration(disc, bounds, coarse_points, coarse_controls, substeps, autonomous, verbose, label)
        controls, paths, grown = on_grid(grid, grid.spacing)
        if not grown:
            for own, rollout in zip(rollouts, controls):
                own.append(rollout)
            break
    if zoom:
        # Zoom in on the coarse optima: the fine grid then resolves the region the optimal paths
        # live in (often a small part of where simple controls go). A fine rollout that reaches
        # the edge of the zoomed box grows it again below.
        zoomed = np.stack([_zoom_bounds(bounds, path, grid.spacing) for path in paths])
        bounds = np.stack([zoomed[:, :, 0].min(axis=0), zoomed[:, :, 1].max(axis=0)], axis=-1)
    for _ in range(3):
        grid = _value_iteration(disc, bounds, points, fine_controls, substeps, autonomous, verbose, f"DP {points}^{disc.n}")
        # Only a rollout that (nearly) touches the box is suspect: the coarse rounds left two
        # coarse cells of margin, so this rarely repeats.
        controls, paths, grown = on_grid(grid, grid.spacing / 2)
        for own, rollout in zip(rollouts, controls):
            own.append(rollout)
        if not grown:
            break
    for own in rollouts:
        own.reverse()  # the fine grid's rollout first
    box = " x ".join(f"[{lo:.3g}, {hi:.3g}]" for lo, hi in bounds)
    method = f"DP {points}^{disc.n} grid on {box}, {fine_controls.shape[0]} controls, greedy rollout"
    return rollouts, method
