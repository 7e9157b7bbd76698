"""The four algorithms as first-class citizens of the RL Baselines3 Zoo.

:func:`register` adds ``naf``, ``bnaf``, ``rb_bnaf`` and ``gb_bnaf`` to the Zoo's tables
(``rl_zoo3.utils.ALGOS``, ``rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER`` and
``HYPERPARAMS_CONVERTER``), so that the Zoo's own ``train``/``enjoy`` code paths, argument
parsing included, accept them. :class:`ExperimentManager` extends the Zoo's experiment manager
with what the paper's setting needs and the Zoo lacks:

* the project's hyperparameter files (``hyperparams/<algo>.yml``, shipped inside the package) for
  the four algorithms and for ``ddpg``, ``td3`` and ``sac`` on the problems they cover, the Zoo's own files elsewhere;
* the authors' exploration noise, ``noise_type: decaying-ornstein-uhlenbeck``
  (:class:`~sb3_bnaf.common.noise.DecayingOrnsteinUhlenbeckNoise`);
* the optimality gap: on the problems with a stored optimal value J*
  (:func:`sb3_bnaf.optimal.reference_value`), the evaluation callback also logs
  ``eval/optimal_value`` and ``eval/optimality_gap`` (J* minus the mean evaluation return);
* a clearer error when a hyperparameter file has no entry for the environment;
* an optional objective over the last evaluations of a trial (``objective_window``,
  ``--objective-window`` of ``python -m sb3_bnaf.train``) instead of the Zoo's last evaluation alone.

``python -m sb3_bnaf.train`` / ``python -m sb3_bnaf.enjoy`` (or ``sb3-bnaf train|enjoy``) are the
Zoo's scripts with all this in place; see ``docs/ZOO.md``.
"""

from __future__ import annotations

import contextlib
import functools
import importlib.resources
import math
import random
import time
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from unittest import mock

import gymnasium as gym
import numpy as np
import optuna
import rl_zoo3.callbacks
import rl_zoo3.exp_manager
import rl_zoo3.hyperparams_opt
import rl_zoo3.utils
import yaml
from gymnasium import spaces
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.vec_env import VecEnv

import sb3_bnaf
from sb3_bnaf.common.noise import DecayingOrnsteinUhlenbeckNoise

__all__ = [
    "ALGO_CLASSES",
    "DECAYING_OU",
    "PROJECT_ALGOS",
    "ExperimentManager",
    "OptimalityGapEvalCallback",
    "TrialHeartbeat",
    "WindowedTrialEvalCallback",
    "check_objective_window",
    "convert_naf_params",
    "episode_length",
    "hyperparams_file",
    "hyperparams_folder",
    "initialise_rdb_storage",
    "load_study",
    "optimal_value",
    "register",
    "sample_bnaf_params",
    "sample_gb_bnaf_params",
    "sample_naf_params",
    "set_search_options",
    "set_tuning_budget",
    "trial_entry",
]

#: The Zoo names of this package's algorithms.
ALGO_CLASSES: dict[str, type] = {
    "naf": sb3_bnaf.NAF,
    "bnaf": sb3_bnaf.BNAF,
    "rb_bnaf": sb3_bnaf.RBBNAF,
    "gb_bnaf": sb3_bnaf.GBBNAF,
}
#: The algorithms that read the project's hyperparameter files by default (DDPG is the paper's baseline;
#: TD3 and SAC are the peers of issue #17), on the environments those files list.
PROJECT_ALGOS: tuple[str, ...] = (*ALGO_CLASSES, "ddpg", "td3", "sac")
#: The extra ``noise_type`` understood in hyperparameter files.
DECAYING_OU = "decaying-ornstein-uhlenbeck"
#: Hyperparameter keys of the decaying noise besides ``noise_type`` and ``noise_std``.
_DECAY_KEYS = ("noise_decay_episodes", "noise_decay_fraction", "noise_theta", "noise_final_factor")
#: Training budget in episodes assumed by the samplers when no experiment manager told them (the authors' runs).
_DEFAULT_BUDGET_EPISODES = 1000
_tuning_budget_episodes: int | None = None
#: Whether the samplers also search the options beyond the paper (issue #17), and whether the
#: environment has a problem (the HJB term needs one); set by the experiment manager of a study.
_search_options: bool = False
_search_hjb: bool = False


# ============================================================================ hyperparameter files
def hyperparams_folder() -> Path:
    """The folder of the project's hyperparameter files, inside the installed package.

    In the source tree ``sb3_bnaf/hyperparams`` is a link to the top-level ``hyperparams/``
    folder; setuptools copies its files into the wheel (``package_data``).
    """
    return Path(str(importlib.resources.files("sb3_bnaf").joinpath("hyperparams")))


def hyperparams_file(algo: str) -> Path:
    """The project's hyperparameter file of ``algo`` (``hyperparams/<algo>.yml``); it may not exist."""
    return hyperparams_folder() / f"{algo}.yml"


def _file_entries(path: Path) -> dict[str, Any]:
    with open(path) as file:
        return yaml.safe_load(file) or {}


def default_config(algo: str, env_id: str) -> str | None:
    """The hyperparameter file the Zoo should read for ``algo`` on ``env_id`` without ``--conf-file``.

    The four algorithms always read the project's file (so a missing environment is reported
    against it); ``ddpg``, ``td3`` and ``sac`` read it when it has an entry for ``env_id`` and the Zoo's own file
    otherwise. None means the Zoo's default (``rl_zoo3/hyperparams/<algo>.yml``).
    """
    if algo not in PROJECT_ALGOS:
        return None
    path = hyperparams_file(algo)
    if algo in ALGO_CLASSES:
        return str(path)
    if path.is_file() and env_id in _file_entries(path):
        return str(path)
    return None


# ========================================================================== optimal values, episodes
def optimal_value(env_id: str, env_kwargs: dict[str, Any] | None = None) -> float | None:
    """The stored J* of ``env_id`` (:func:`sb3_bnaf.optimal.reference_value`), or None if it has none.

    Values are stored for the default environment settings and for other steps ``dt`` (the Δt
    sweep's); with other ``env_kwargs`` (``integrator``, ``initial_state``, ...) there is none
    (``python -m sb3_bnaf.optimal`` computes one).
    """
    from sb3_bnaf.optimal import reference_value

    kwargs = {key: value for key, value in (env_kwargs or {}).items() if key != "render_mode"}
    if set(kwargs) - {"dt"}:
        return None
    try:
        return float(reference_value(env_id, kwargs.get("dt")))
    except (KeyError, FileNotFoundError):
        return None


def episode_length(env: str | gym.Env | VecEnv) -> int | None:
    """Steps per episode: k of a control problem, else the id's ``max_episode_steps``, else None."""
    if isinstance(env, VecEnv):
        try:
            return int(env.get_attr("num_steps", indices=[0])[0])
        except AttributeError:
            spec = env.get_attr("spec", indices=[0])[0]
            return None if spec is None or spec.max_episode_steps is None else int(spec.max_episode_steps)
    made = gym.make(env) if isinstance(env, str) else env
    try:
        num_steps = getattr(made.unwrapped, "num_steps", None)
        if num_steps is not None:
            return int(num_steps)
        spec = made.spec
        return None if spec is None or spec.max_episode_steps is None else int(spec.max_episode_steps)
    finally:
        if isinstance(env, str):
            made.close()


# ================================================================================== action noise
def make_decaying_noise(
    n_actions: int,
    noise_std: float,
    decay_episodes: int,
    theta: float = 0.15,
    final_factor: float = 0.01,
) -> DecayingOrnsteinUhlenbeckNoise:
    """The authors' exploration noise for ``n_actions`` actions (mean 0, in SB3's [-1, 1] units)."""
    return DecayingOrnsteinUhlenbeckNoise(
        mean=np.zeros(n_actions),
        sigma=float(noise_std) * np.ones(n_actions),
        decay_episodes=int(decay_episodes),
        theta=float(theta),
        final_factor=float(final_factor),
    )


def _decay_episodes(params: dict[str, Any], budget_episodes: int | None, where: str) -> int:
    """``noise_decay_fraction`` of the run's episodes if given (it takes precedence), else ``noise_decay_episodes``.

    The precedence lets a tuned trial (``--trial-id``, whose converter gives the fraction) override
    a file's ``noise_decay_episodes``: the Zoo merges the two dicts, it cannot remove a key.
    """
    if "noise_decay_fraction" in params:
        fraction = float(params["noise_decay_fraction"])
        if not 0 < fraction:
            raise ValueError(f"{where}: noise_decay_fraction must be > 0, got {fraction}")
        budget = _DEFAULT_BUDGET_EPISODES if budget_episodes is None else budget_episodes
        return max(1, round(fraction * budget))
    return int(params.get("noise_decay_episodes", _DEFAULT_BUDGET_EPISODES))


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


class _WindowedEvaluation(EvalCallback):
    """An ``EvalCallback`` whose ``last_mean_reward`` is the mean of its last ``window`` evaluations.

    It sits between the Zoo's ``TrialEvalCallback`` and ``EvalCallback`` in the method order (see
    :class:`WindowedTrialEvalCallback`), so the Zoo's own ``_on_step`` reports the averaged value
    to the trial and its objective returns it, without a copy of either.
    """

    window: int = 1

    def _init_callback(self) -> None:
        super()._init_callback()
        #: The raw mean evaluation return of every evaluation so far, in order.
        self.evaluation_means: list[float] = []

    def _on_step(self) -> bool:
        evaluating = self.eval_freq > 0 and self.n_calls % self.eval_freq == 0
        continue_training = super()._on_step()
        if evaluating:
            self.evaluation_means.append(float(self.last_mean_reward))
            self.last_mean_reward = float(np.mean(self.evaluation_means[-self.window :]))
        return continue_training


class WindowedTrialEvalCallback(rl_zoo3.callbacks.TrialEvalCallback, _WindowedEvaluation):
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


@contextlib.contextmanager
def _study_storage(url: str, storage: optuna.storages.BaseStorage) -> Iterator[None]:
    """Within the block, the Zoo's ``optuna.create_study(storage=url)`` opens ``storage`` instead.

    The Zoo passes its ``--storage`` string to ``optuna.create_study``; a heartbeat needs a storage
    object. Only a call with exactly ``url`` is changed (checked, so a Zoo that stops making the
    call fails in the tests of the heartbeat rather than silently running without it).
    """
    create_study = optuna.create_study

    def with_storage(*args: Any, **kwargs: Any) -> optuna.Study:
        if kwargs.get("storage") == url:
            kwargs["storage"] = storage
        return create_study(*args, **kwargs)

    with mock.patch.object(rl_zoo3.exp_manager.optuna, "create_study", with_storage):
        yield


# ============================================================================ experiment manager
class ExperimentManager(rl_zoo3.exp_manager.ExperimentManager):
    """The Zoo's experiment manager with the project's hyperparameter files, noise and gap logging.

    It takes exactly the Zoo's arguments (``rl_zoo3.train`` builds it). Differences:

    * without ``config`` (``--conf-file``), ``naf``, ``bnaf``, ``rb_bnaf``, ``gb_bnaf`` and, for
      the environments it lists, ``ddpg``, ``td3``, ``sac`` read the project's ``hyperparams/<algo>.yml``;
    * ``noise_type: decaying-ornstein-uhlenbeck`` with ``noise_std`` (σ), ``noise_decay_episodes``
      (default 1000) or ``noise_decay_fraction`` (of the run's episodes; takes precedence), and optionally
      ``noise_theta`` (0.15) and ``noise_final_factor`` (0.01);
    * the evaluation callback (``--eval-freq``) also logs J* and the optimality gap where J* is known;
    * a missing environment in a hyperparameter file is reported with the file and the
      environments it does cover;
    * with ``objective_window`` = K > 1, a trial's value (and each report to the pruner) is the
      mean of its last K evaluations (:class:`WindowedTrialEvalCallback`), not the last one.

    * with an RDB storage (``--storage sqlite:///...`` or ``postgresql+psycopg://...``), trials
      write Optuna's heartbeat (``heartbeat``, a :class:`TrialHeartbeat`; on by default), so that
      the trial of a worker that died is marked failed and run again by another worker with the
      same hyperparameters.

    :param objective_window: Evaluations a trial's value averages (keyword only; 1, the Zoo's
        objective, by default; at most ``n_evaluations``).
    :param heartbeat: The heartbeat of trials in an RDB storage (keyword only; None: none).
    :param search_options: Whether a study also searches the options beyond the paper (keyword only;
        ``n_steps``, ``n_value_networks``, ``centre_penalty``, ``average_tau``, and ``hjb_weight`` where the environment
        has a problem; default False, the paper's settings only).
    """

    def __init__(
        self,
        args: Any,
        algo: str,
        env_id: str,
        *positional: Any,
        objective_window: int = 1,
        heartbeat: TrialHeartbeat | None = TrialHeartbeat(),
        search_options: bool = False,
        **kwargs: Any,
    ) -> None:
        # The Zoo passes ``config`` by keyword; fill it in before the Zoo resolves its default.
        if kwargs.get("config") is None:
            kwargs["config"] = default_config(algo, env_id)
        super().__init__(args, algo, env_id, *positional, **kwargs)
        # Checked here, before the Zoo makes folders and environments (against --n-evaluations when it is given;
        # hyperparameters_optimization checks again once the Zoo has derived it from the budget).
        self.objective_window = check_objective_window(objective_window, self.n_evaluations)
        if self.objective_window != 1 and not self.optimize_hyperparameters:
            raise ValueError(
                f"objective_window only applies to a study (-optimize), got objective_window={self.objective_window} "
                "without it; leave it at 1 or add -optimize"
            )
        self.optimal_value: float | None = None
        self.heartbeat = heartbeat
        self.search_options = search_options

    # ---------------------------------------------------------------------- hyperparameters
    def read_hyperparameters(self) -> tuple[dict[str, Any], dict[str, Any]]:
        """The Zoo's reading, with a message that names the file and what it covers when the env is missing."""
        try:
            return super().read_hyperparameters()
        except ValueError as error:
            if not str(error).startswith("Hyperparameters not found"):
                raise
            covered = []
            with contextlib.suppress(OSError, yaml.YAMLError, AttributeError):
                covered = sorted(_file_entries(Path(self.config)))
            raise ValueError(
                f"The hyperparameter file {self.config} has no entry for the environment {self.env_name.gym_id!r} "
                f"(algorithm {self.algo!r}); it covers: {', '.join(covered) or 'nothing'}. "
                f"Add an entry for {self.env_name.gym_id!r} to it, or pass your own file with --conf-file."
            ) from error

    def _preprocess_action_noise(
        self, hyperparams: dict[str, Any], saved_hyperparams: dict[str, Any], env: VecEnv
    ) -> dict[str, Any]:
        noise_type = hyperparams.get("noise_type")
        is_decaying = isinstance(noise_type, str) and noise_type.strip() == DECAYING_OU
        stray = [key for key in _DECAY_KEYS if key in hyperparams]
        if stray and not is_decaying:
            raise ValueError(f"{', '.join(stray)} only apply to noise_type '{DECAYING_OU}', got noise_type {noise_type!r}")
        budget = self._budget_episodes(env)
        if self.optimize_hyperparameters:
            # The samplers express the noise's decay as a fraction of the run (see sample_naf_params).
            set_tuning_budget(budget)
        if is_decaying:
            if not isinstance(env.action_space, spaces.Box):
                raise ValueError(f"Action noise can only be used with Box action space, not {env.action_space}")
            n_actions = env.action_space.shape[0]
            where = f"{self.config} ({self.env_name.gym_id})"
            decay_episodes = _decay_episodes(hyperparams, budget, where)
            noise = make_decaying_noise(
                n_actions,
                hyperparams["noise_std"],
                decay_episodes,
                theta=hyperparams.get("noise_theta", 0.15),
                final_factor=hyperparams.get("noise_final_factor", 0.01),
            )
            # Several environments: copies that share one episode count, also for SB3's own algorithms
            # (DDPG, TD3, SAC), whose plain per-environment copies would each count their own.
            hyperparams["action_noise"] = noise.vectorized(env.num_envs) if env.num_envs > 1 else noise
            print(f"Applying {DECAYING_OU} noise with std {hyperparams['noise_std']}, decaying over {decay_episodes} episodes")
            for key in ("noise_type", "noise_std", *_DECAY_KEYS):
                hyperparams.pop(key, None)
        # The Zoo's own noise types, and self.n_actions (used by the samplers).
        return super()._preprocess_action_noise(hyperparams, saved_hyperparams, env)

    def _budget_episodes(self, env: VecEnv) -> int | None:
        """The run's length in episodes (of all environments together), when episodes have a fixed length."""
        length = episode_length(env)
        return None if not length else max(1, self.n_timesteps // length)

    # ------------------------------------------------------------------------- optimisation
    def hyperparameters_optimization(self) -> None:
        """The Zoo's optimisation, after making sure an RDB storage's schema exists (:func:`initialise_rdb_storage`).

        With ``objective_window`` > 1 the Zoo's objective builds :class:`WindowedTrialEvalCallback`
        in place of its ``TrialEvalCallback`` (for the whole study, so that Optuna's parallel jobs
        all see the same one).
        """
        check_objective_window(self.objective_window, self.n_evaluations)
        has_problem = hasattr(gym.make(self.env_name.gym_id, **self.env_kwargs).unwrapped, "problem")
        set_search_options(self.search_options, has_problem)
        with contextlib.ExitStack() as stack:
            if self.storage is not None and not self.storage.endswith(".log"):
                initialise_rdb_storage(self.storage)
                if self.heartbeat is not None:
                    stack.enter_context(_study_storage(self.storage, self.heartbeat.storage(self.storage)))
            if self.objective_window != 1:
                window = functools.partial(WindowedTrialEvalCallback, window=self.objective_window)
                stack.enter_context(mock.patch.object(rl_zoo3.exp_manager, "TrialEvalCallback", window))
            super().hyperparameters_optimization()

    # ---------------------------------------------------------------------------- callbacks
    def create_callbacks(self) -> None:
        """The Zoo's callbacks, with its evaluation callback replaced by one that also logs the gap."""
        super().create_callbacks()
        # J* of the evaluation env (the Zoo has settled its kwargs by now).
        self.optimal_value = optimal_value(self.env_name.gym_id, self.eval_env_kwargs)
        if self.optimal_value is None:
            return
        for index, callback in enumerate(self.callbacks):
            if type(callback) is EvalCallback:
                # Same arguments as the Zoo's (exp_manager.create_callbacks), plus J*.
                self.callbacks[index] = OptimalityGapEvalCallback(
                    callback.eval_env,
                    optimal_value=self.optimal_value,
                    callback_on_new_best=callback.callback_on_new_best,
                    best_model_save_path=callback.best_model_save_path,
                    n_eval_episodes=callback.n_eval_episodes,
                    log_path=self.save_path,
                    eval_freq=callback.eval_freq,
                    deterministic=callback.deterministic,
                    verbose=callback.verbose,
                )


def initialise_rdb_storage(url: str, attempts: int = 20) -> None:
    """Create the Optuna tables of an RDB storage (SQLite, PostgreSQL, ...), retrying on a race.

    Workers started together on a fresh database all try to create its schema at once; all but
    one fail (SQLite: "table already exists", a duplicate alembic version). After one has made
    it, opening the storage is read-only, so a failed worker just waits a moment and tries again.
    The Zoo then opens the storage itself, as usual.
    """
    from sqlalchemy.exc import SQLAlchemyError

    for attempt in range(attempts):
        try:
            optuna.storages.RDBStorage(url)
            return
        except SQLAlchemyError:
            if attempt == attempts - 1:
                raise
            time.sleep(0.1 + 0.4 * random.random())


# ======================================================================================= samplers
def set_tuning_budget(episodes: int | None) -> None:
    """Tell the samplers how many episodes a trial trains (the decay length is sampled as a fraction of it)."""
    global _tuning_budget_episodes
    _tuning_budget_episodes = None if episodes is None else int(episodes)


def set_search_options(enabled: bool, has_problem: bool = True) -> None:
    """Whether the samplers also search the options beyond the paper (off: the paper's settings only).

    :param enabled: search ``n_steps``, ``n_value_networks``, ``centre_penalty``, ``average_tau`` and ``hjb_weight``.
    :param has_problem: whether the environment exposes its problem (``hjb_weight`` is searched only then).
    """
    global _search_options, _search_hjb
    _search_options, _search_hjb = bool(enabled), bool(enabled and has_problem)


def _suggest_options(trial: optuna.Trial, params: dict[str, Any], free_centre: bool) -> None:
    """The options beyond the paper, added to ``params`` when the study searches them (:func:`set_search_options`)."""
    if not _search_options:
        return
    params["n_steps"] = trial.suggest_categorical("n_steps", [1, 3, 5])
    params["n_value_networks"] = trial.suggest_categorical("n_value_networks", [1, 2])
    # The penalty acts on a centre that may leave U, and GB-BNAF's only with the loss through grad_x V.
    if free_centre and params.get("create_graph", True):
        params["centre_penalty"] = trial.suggest_categorical("centre_penalty", [0.0, 1e-3, 1e-2])
    if _search_hjb:
        params["hjb_weight"] = trial.suggest_categorical("hjb_weight", [0.0, 0.1, 1.0])
    # 0: no averaged network (the policy acts with the online one).
    params["average_tau"] = trial.suggest_categorical("average_tau", [0.0, 0.01, 0.05])


def _suggest_common(trial: optuna.Trial) -> dict[str, Any]:
    """The parameters every algorithm of the family shares (the raw values Optuna stores)."""
    return {
        "learning_rate": trial.suggest_float("learning_rate", 1e-4, 3e-3, log=True),
        "batch_size": trial.suggest_categorical("batch_size", [32, 64, 128, 256, 512]),
        "tau": trial.suggest_float("tau", 1e-3, 5e-2, log=True),
        "net_width": trial.suggest_categorical("net_width", [64, 128, 256, 512]),
        "net_depth": trial.suggest_int("net_depth", 1, 3),
        "noise_std": trial.suggest_float("noise_std", 0.05, 0.6),
        "noise_decay_fraction": trial.suggest_float("noise_decay_fraction", 0.1, 1.0),
    }


def convert_naf_params(params: dict[str, Any]) -> dict[str, Any]:
    """Optuna's stored parameters -> hyperparameter-file entries (``HYPERPARAMS_CONVERTER``).

    The network is ``depth`` ReLU layers, the first ``width`` wide and each next one half as wide
    (so width 256, depth 2 is the paper's 256-128); ``learning_starts`` follows the batch size
    (training starts when the buffer holds one batch, as in the authors' runs).
    """
    params = dict(params)
    width, depth = int(params.pop("net_width")), int(params.pop("net_depth"))
    policy_kwargs: dict[str, Any] = {"net_arch": [max(8, width >> layer) for layer in range(depth)]}
    for key in ("squash", "create_graph", "n_value_networks"):
        if key in params:
            policy_kwargs[key] = params.pop(key)
    average_tau = params.pop("average_tau", 0.0)
    if average_tau:  # 0.0: the paper's acting network (average_tau=None)
        policy_kwargs["average_tau"] = average_tau
    hyperparams = {
        "learning_rate": params.pop("learning_rate"),
        "batch_size": int(params["batch_size"]),
        "learning_starts": int(params.pop("batch_size")),
        "tau": params.pop("tau"),
        "policy_kwargs": policy_kwargs,
        "noise_type": DECAYING_OU,
        "noise_std": params.pop("noise_std"),
        "noise_decay_fraction": params.pop("noise_decay_fraction"),
    }
    hyperparams.update(params)
    return hyperparams


def _to_model_kwargs(hyperparams: dict[str, Any], n_actions: int) -> dict[str, Any]:
    """File-level entries -> constructor arguments: the noise keys become an ``action_noise``."""
    kwargs = dict(hyperparams)
    decay_episodes = _decay_episodes(kwargs, _tuning_budget_episodes, "sampled hyperparameters")
    kwargs["action_noise"] = make_decaying_noise(n_actions, kwargs["noise_std"], decay_episodes)
    for key in ("noise_type", "noise_std", *_DECAY_KEYS):
        kwargs.pop(key, None)
    return kwargs


def sample_naf_params(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> dict[str, Any]:
    """Sampler for NAF: learning rate, batch size, τ, network width and depth, noise σ and decay length.

    The decay length is sampled as a fraction of the trial's training episodes (``-n`` divided by
    the episode length), so that short tuning runs explore the same schedules as long ones.
    γ stays at the file's value (1 on the paper's finite-horizon problems).

    :param trial: The Optuna trial.
    :param n_actions: Action dimension m (for the noise).
    :param n_envs: Number of training environments (unused: one transition per step and env).
    :param additional_args: The Zoo's extra arguments (unused).
    :return: Keyword arguments for the algorithm's constructor.
    """
    params = _suggest_common(trial)
    _suggest_options(trial, params, free_centre=False)
    return _to_model_kwargs(convert_naf_params(params), n_actions)


def sample_bnaf_params(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> dict[str, Any]:
    """Sampler for BNAF and RB-BNAF: :func:`sample_naf_params` plus the squashing ("tanh" or "clip")."""
    params = _suggest_common(trial)
    params["squash"] = trial.suggest_categorical("squash", ["tanh", "clip"])
    _suggest_options(trial, params, free_centre=True)
    return _to_model_kwargs(convert_naf_params(params), n_actions)


def sample_gb_bnaf_params(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> dict[str, Any]:
    """Sampler for GB-BNAF: :func:`sample_bnaf_params` plus ``create_graph`` (the loss through grad_x V or not)."""
    params = _suggest_common(trial)
    params["squash"] = trial.suggest_categorical("squash", ["tanh", "clip"])
    params["create_graph"] = trial.suggest_categorical("create_graph", [False, True])
    _suggest_options(trial, params, free_centre=True)
    return _to_model_kwargs(convert_naf_params(params), n_actions)


_SAMPLERS = {
    "naf": sample_naf_params,
    "bnaf": sample_bnaf_params,
    "rb_bnaf": sample_bnaf_params,
    "gb_bnaf": sample_gb_bnaf_params,
}


def load_study(storage: str, study_name: str) -> optuna.Study:
    """An Optuna study from a journal file (a path ending in ``.log``, as the Zoo opens it) or an SQLAlchemy URL."""
    if storage.endswith(".log"):
        backend = optuna.storages.journal.JournalFileBackend(storage)
        return optuna.load_study(study_name=study_name, storage=optuna.storages.JournalStorage(backend))
    return optuna.load_study(study_name=study_name, storage=storage)


def trial_entry(study: optuna.Study, algo: str, env_id: str, episodes: int, trial_id: int | None = None) -> str:
    """A trial's settings as the YAML entry of a hyperparameter file (``hyperparams/tuned/``).

    The project's entry for ``env_id`` with the trial's parameters put in by the converter (the
    same one that the Zoo's ``train --storage ... --trial-id`` uses) and ``n_timesteps`` set to
    ``episodes`` episodes. The noise decay stays a fraction of the training episodes, so a trial of
    300 episodes carries over to a run of 1000. A comment names the study, the trial and its value.

    :param study: The study (see :func:`load_study`).
    :param algo: ``naf``, ``bnaf``, ``rb_bnaf`` or ``gb_bnaf``.
    :param env_id: The environment the study tuned.
    :param episodes: Training episodes of the entry.
    :param trial_id: The trial; the study's best by default.
    :return: The entry as YAML text (with its comment).
    """
    if trial_id is not None and not 0 <= trial_id < len(study.trials):
        raise ValueError(f"trial_id must be in [0, {len(study.trials) - 1}] for {study.study_name!r}, got {trial_id}")
    trial = study.best_trial if trial_id is None else study.trials[trial_id]
    if trial.state != optuna.trial.TrialState.COMPLETE:
        raise ValueError(f"trial {trial.number} of {study.study_name!r} is {trial.state.name}, not COMPLETE")
    entry = dict(_file_entries(hyperparams_file(algo))[env_id])
    converted = convert_naf_params(trial.params)
    policy_kwargs = ", ".join(f"{key}={value!r}" for key, value in converted.pop("policy_kwargs").items())
    entry.pop("noise_decay_episodes", None)  # replaced by the trial's fraction
    entry.update(converted, policy_kwargs=f"dict({policy_kwargs})")
    entry["n_timesteps"] = int(episodes) * episode_length(env_id)
    completed = sum(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials)
    window = int(trial.user_attrs.get("objective_window", 1))
    value_is = "greedy return at the trial's end"
    if window > 1:
        value_is = f"mean greedy return of its last {window} evaluations"
    header = (
        f"# {env_id}: trial {trial.number} of the Optuna study {study.study_name!r}, value {trial.value:.6g} (the\n"
        f"# {value_is}; {completed} of {len(study.trials)} trials completed).\n"
    )
    return header + yaml.safe_dump({env_id: entry}, sort_keys=False)


# =================================================================================== registration
def register() -> None:
    """Add the four algorithms to the Zoo's algorithm, sampler and converter tables (idempotent).

    The Zoo builds its ``--algo`` choices from ``ALGOS`` when it parses the command line, so
    this must run before ``rl_zoo3.train.train()`` / ``rl_zoo3.enjoy.enjoy()``; the tables are
    shared dicts, so every Zoo module sees the additions.
    """
    rl_zoo3.utils.ALGOS.update(ALGO_CLASSES)
    rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER.update(_SAMPLERS)
    rl_zoo3.hyperparams_opt.HYPERPARAMS_CONVERTER.update(dict.fromkeys(ALGO_CLASSES, convert_naf_params))


@contextlib.contextmanager
def patched_experiment_manager(
    objective_window: int = 1, heartbeat: TrialHeartbeat | None = TrialHeartbeat(), search_options: bool = False
) -> Iterator[None]:
    """Within the block, ``rl_zoo3.train`` builds this module's :class:`ExperimentManager`.

    :param objective_window: Passed on to it (see :class:`ExperimentManager`).
    :param heartbeat: Passed on to it (see :class:`ExperimentManager`).
    :param search_options: Passed on to it (see :class:`ExperimentManager`).
    """
    import rl_zoo3.train

    register()
    original = rl_zoo3.train.ExperimentManager
    manager = functools.partial(
        ExperimentManager, objective_window=objective_window, heartbeat=heartbeat, search_options=search_options
    )
    rl_zoo3.train.ExperimentManager = manager  # type: ignore[misc]
    try:
        yield
    finally:
        rl_zoo3.train.ExperimentManager = original  # type: ignore[misc]


# Importing this module is enough for Zoo code that runs afterwards (e.g. a notebook calling rl_zoo3).
register()
