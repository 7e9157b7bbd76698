"""Evaluation callbacks: the optimality gap, an objective over the last evaluations, and a trial's heartbeat."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
import optuna
import rl_zoo3.callbacks
import rl_zoo3.exp_manager
import rl_zoo3.hyperparams_opt
import rl_zoo3.utils
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.vec_env import VecEnv


# ===================================================================================== callbacks
class OptimalityGapEvalCallback(EvalCallback):
    """The Zoo's evaluation callback that also logs J* and the optimality gap.

    At each evaluation, besides ``eval/mean_reward``, it records ``eval/optimal_value`` (J*) and
    ``eval/optimality_gap`` (J* minus the mean evaluation return; >= 0 up to the accuracy of J*),
    in the same logger dump as the Zoo's keys, and prints the gap when ``verbose >= 1``.

    :param eval_env: The environment used for evaluation.
    :param optimal_value: J* of the evaluation environment.
    :param kwargs: The remaining :class:`~stable_baselines3.common.callbacks.EvalCallback` arguments.
    """

    def __init__(self, eval_env: gym.Env | VecEnv, optimal_value: float, **kwargs: Any) -> None:
        super().__init__(eval_env, **kwargs)
        self.optimal_value = float(optimal_value)
        self.last_optimality_gap = math.nan
        self._episode_returns: list[float] = []

    def _log_success_callback(self, locals_: dict[str, Any], globals_: dict[str, Any]) -> None:
        # evaluate_policy calls this once per counted step, before the EvalCallback dumps its
        # logger: recording here puts J* and the gap in the same dump as eval/mean_reward.
        super()._log_success_callback(locals_, globals_)
        if not locals_["done"]:
            return
        episode = locals_["info"].get("episode")
        # Monitor's return when wrapped (evaluate_policy trusts it too), else the running sum.
        episode_return = episode["r"] if episode is not None else locals_["current_rewards"][locals_["i"]]
        self._episode_returns.append(float(episode_return))
        self.last_optimality_gap = self.optimal_value - float(np.mean(self._episode_returns))
        self.logger.record("eval/optimal_value", self.optimal_value)
        self.logger.record("eval/optimality_gap", self.last_optimality_gap)

    def _on_step(self) -> bool:
        evaluating = self.eval_freq > 0 and self.n_calls % self.eval_freq == 0
        if evaluating:
            self._episode_returns = []
        continue_training = super()._on_step()
        if evaluating and self.verbose >= 1 and self._episode_returns:
            print(f"Optimality gap: {self.last_optimality_gap:.5g} (J* = {self.optimal_value:.5g})")
        return continue_training


def check_objective_window(window: int, n_evaluations: int | None = None) -> int:
    """``window`` as an int after checking it: 1 <= window (<= n_evaluations where that is known).

    :param window: How many of a trial's latest evaluations its value averages.
    :param n_evaluations: The evaluations a trial makes (``--n-evaluations``), when known; a
        window of 1 (the Zoo's objective) is never checked against it.
    :return: ``window`` as an int.
    :raises ValueError: naming ``objective_window`` and the allowed range.
    """
    if isinstance(window, bool) or not isinstance(window, (int, np.integer)) or window < 1:
        raise ValueError(f"objective_window must be an integer >= 1 (evaluations averaged), got {window!r}")
    if n_evaluations is not None and window > 1 and window > n_evaluations:
        raise ValueError(
            f"objective_window must be in [1, n_evaluations = {n_evaluations}] (a trial makes {n_evaluations} "
            f"evaluations), got {window}; raise --n-evaluations or lower --objective-window"
        )
    return int(window)


class WindowedTrialEvalCallback(rl_zoo3.callbacks.TrialEvalCallback):
    """The Zoo's trial evaluation, reporting the mean of the last ``window`` evaluations.

    The greedy return of these problems swings from one evaluation to the next (one deterministic
    episode is exact, but the policy keeps changing), and the Zoo's objective is the last
    evaluation alone: a study then picks settings whose final episode was lucky
    (``docs/benchmark/TUNING.md`` §4E). Averaging the last ``window`` evaluations scores where a
    run has settled instead. Each report to the pruner is the mean of the evaluations so far,
    at most ``window`` of them; ``window=1`` is the Zoo's behaviour exactly.

    :param args: The Zoo's ``TrialEvalCallback`` arguments (``eval_env``, ``trial``, ...).
    :param window: How many of the latest evaluations the reported value averages (>= 1).
    :param kwargs: The Zoo's ``TrialEvalCallback`` keyword arguments.
    """

    def __init__(self, *args: Any, window: int = 1, **kwargs: Any) -> None:
        self.window = check_objective_window(window)
        super().__init__(*args, **kwargs)
        # Values of different windows are not comparable: one study, one window (workers included).
        study_window = self.trial.study.user_attrs.get("objective_window")
        if study_window is None:
            self.trial.study.set_user_attr("objective_window", self.window)
        elif study_window != self.window:
            raise ValueError(
                f"objective_window must be {study_window} for the study {self.trial.study.study_name!r} (its trials "
                f"average {study_window} evaluations), got {self.window}; use a new --study-name for another window"
            )
        # Kept with the trial in the storage, so that its value can be read correctly later (trial_entry).
        self.trial.set_user_attr("objective_window", self.window)

    def _init_callback(self) -> None:
        super()._init_callback()
        #: The raw mean evaluation return of every evaluation so far, in order.
        self.evaluation_means: list[float] = []

    def _on_step(self) -> bool:
        # The Zoo's TrialEvalCallback._on_step, with one change: the value reported to the trial, and
        # last_mean_reward (which the Zoo's objective returns), is the mean of the last `window` evaluations.
        if not (self.eval_freq > 0 and self.n_calls % self.eval_freq == 0):
            return True
        EvalCallback._on_step(self)  # the evaluation itself (SB3's), not the Zoo's report of it
        self.evaluation_means.append(float(self.last_mean_reward))
        self.last_mean_reward = float(np.mean(self.evaluation_means[-self.window :]))
        self.eval_idx += 1
        self.trial.report(self.last_mean_reward, self.eval_idx)
        if self.trial.should_prune():
            self.is_pruned = True
            return False
        return True


# ============================================================================ trials of dead workers
@dataclass(frozen=True)
class TrialHeartbeat:
    """Optuna's heartbeat for a study in an RDB storage, so that a dead worker's trial is retried.

    A running trial writes a heartbeat every ``interval`` seconds. When a worker starts a trial,
    Optuna first marks every running trial whose last heartbeat is older than ``grace_period`` as
    failed, and Optuna's retry callback (``RetryHeartbeatStaleTrialCallback``) enqueues it again
    with the same hyperparameters (at most ``max_retry`` times), for the next free worker.

    Parameters
    ----------
    interval:
        Whole seconds between heartbeats (> 0).
    grace_period:
        Whole seconds without a heartbeat after which a running trial counts as dead (> ``interval``).
    max_retry:
        How often a trial is retried (>= 0).
    """

    interval: int = 60
    grace_period: int = 180
    max_retry: int = 3

    def __post_init__(self) -> None:
        # Whole seconds, as Optuna's RDBStorage declares them (and the command-line flags give).
        if not (isinstance(self.interval, int) and self.interval > 0):
            raise ValueError(f"the heartbeat interval must be a whole number of seconds > 0, got {self.interval!r}")
        if not (isinstance(self.grace_period, int) and self.grace_period > self.interval):
            raise ValueError(
                f"the grace period must be a whole number of seconds > the heartbeat interval ({self.interval}), "
                f"got {self.grace_period!r}"
            )
        if not (isinstance(self.max_retry, int) and self.max_retry >= 0):
            raise ValueError(f"max_retry must be an integer >= 0, got {self.max_retry!r}")

    def storage(self, url: str) -> optuna.storages.RDBStorage:
        """The RDB storage at ``url`` with this heartbeat and the retry of failed trials."""
        # Optuna 4.9 renamed the retry callback and its argument; older versions know the old names.
        retry = getattr(optuna.storages, "RetryHeartbeatStaleTrialCallback", None)
        with warnings.catch_warnings():  # the heartbeat is used on purpose: no "experimental feature" warnings
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            if retry is not None:
                callback = {"heartbeat_stale_trial_callback": retry(max_retry=self.max_retry)}
            else:
                callback = {"failed_trial_callback": optuna.storages.RetryFailedTrialCallback(max_retry=self.max_retry)}
            return optuna.storages.RDBStorage(
                url, heartbeat_interval=self.interval, grace_period=self.grace_period, **callback
            )
