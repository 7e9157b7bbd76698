"""Aggregate statistics of several seeds, as the field reports them (Agarwal et al. 2021, ``rliable``).

* the interquartile mean (IQM): the mean of the middle 50 % of the runs (a 25 % trimmed mean), robust
  to one outlying seed and less noisy than the median;
* its 95 % *stratified* bootstrap interval: runs are resampled with replacement within each task
  (problem), and the percentile interval of the statistic over the resamples is reported;
* the probability of improvement P(X > Y): the chance that a run of X beats a run of Y on a task
  (ties count one half), averaged over tasks;
* the normalised score (J - J_0) / (J* - J_0): 0 for the zero control, 1 at the optimum.

These are ``rliable``'s estimators (``metrics.aggregate_iqm``, ``library.get_interval_estimates``
with its percentile ``StratifiedBootstrap``, ``metrics.probability_of_improvement``) written out in
numpy: ``rliable`` 1.2.0 does not import with the current ``arch`` (7.2) and pandas 3 (a
``deprecate_kwarg`` TypeError at import), and these few lines need neither.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np
from scipy import stats

Scores = Mapping[str, Sequence[float]]


def iqm(scores: Sequence[float] | np.ndarray) -> float:
    """The interquartile mean: ``scipy.stats.trim_mean`` with 25 % cut from each end, over all runs."""
    values = np.asarray(scores, dtype=np.float64).reshape(-1)
    if values.size == 0:
        raise ValueError("iqm needs at least one score")
    return float(stats.trim_mean(values, proportiontocut=0.25))


def stratified_bootstrap_interval(
    scores: Scores,
    statistic: Callable[[np.ndarray], float] = iqm,
    repetitions: int = 2000,
    confidence: float = 0.95,
    seed: int = 0,
) -> tuple[float, float]:
    """The percentile interval of ``statistic`` of the pooled runs, resampling runs within each task.

    :param scores: the runs' scores per task (e.g. per problem), each a sequence over seeds.
    :param statistic: a function of the pooled scores (default: :func:`iqm`).
    :param repetitions: bootstrap resamples (rliable's default is 2000).
    :param confidence: the interval's coverage, in (0, 1).
    :param seed: the resampling's random seed (the interval is reproducible).
    """
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    if repetitions < 1:
        raise ValueError(f"repetitions must be >= 1, got {repetitions!r}")
    tasks = [np.asarray(v, dtype=np.float64).reshape(-1) for v in scores.values()]
    if not tasks or any(t.size == 0 for t in tasks):
        raise ValueError("every task needs at least one score")
    rng = np.random.default_rng(seed)
    samples = np.empty(repetitions)
    for i in range(repetitions):
        samples[i] = statistic(np.concatenate([t[rng.integers(0, t.size, t.size)] for t in tasks]))
    alpha = (1 - confidence) / 2
    low, high = np.quantile(samples, [alpha, 1 - alpha])
    return float(low), float(high)


def probability_of_improvement(x: Scores, y: Scores) -> float:
    """P(X > Y): over each task's pairs of a run of X and a run of Y, the share X wins (ties 1/2), averaged over tasks."""
    missing = set(x) ^ set(y)
    if missing:
        raise ValueError(f"x and y need the same tasks; only one of them has {sorted(missing)}")
    shares = []
    for task in x:
        a = np.asarray(x[task], dtype=np.float64).reshape(-1, 1)
        b = np.asarray(y[task], dtype=np.float64).reshape(1, -1)
        if a.size == 0 or b.size == 0:
            raise ValueError(f"task {task!r} needs at least one score of each")
        shares.append(float(np.mean((a > b) + 0.5 * (a == b))))
    return float(np.mean(shares))


def normalised_score(returns: Sequence[float] | np.ndarray, zero_control: float, optimum: float) -> np.ndarray:
    """(J - J_0) / (J* - J_0): 0 at the zero control's return J_0, 1 at the optimum J*."""
    if not optimum > zero_control:
        raise ValueError(f"the optimum J* ({optimum}) must exceed the zero control's return J_0 ({zero_control})")
    return (np.asarray(returns, dtype=np.float64) - zero_control) / (optimum - zero_control)
