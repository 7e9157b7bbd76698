"""The local stage of :func:`~sb3_bnaf.optimal.solve`: bounded L-BFGS-B on the k*m controls.

The gradients are exact (:meth:`~sb3_bnaf.optimal.discretised.Discretised.value_and_grad`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import optimize
from tqdm.auto import tqdm

from sb3_bnaf.optimal.discretised import Discretised

__all__ = ["refine", "refine_many"]


def refine(
    disc: Discretised,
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


def refine_many(
    disc: Discretised,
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
        refined.append(refine(disc, start, brief_fun, brief_fun, restarts=0))
        if progress is not None:
            progress.update(1)
        values = sorted((value for value, _ in refined), reverse=True)
        if len(values) >= 3 and values[0] - values[2] < 1e-7 * max(1.0, abs(values[0])):
            break
    refined.sort(key=lambda item: -item[0])
    finals = [refine(disc, controls, max_iter) for _value, controls in refined[:keep]]
    if progress is not None:
        progress.update(len(finals))
    value, controls = max(finals + refined, key=lambda item: item[0])
    return value, controls, len(refined)
