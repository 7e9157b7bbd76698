"""The experiment manager with the project's additions, and the registration of the algorithms in the Zoo."""

from __future__ import annotations

import contextlib
import functools
import random
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import optuna
import rl_zoo3.callbacks
import rl_zoo3.exp_manager
import rl_zoo3.hyperparams_opt
import rl_zoo3.utils
import yaml
from gymnasium import spaces
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.vec_env import VecEnv

from sb3_bnaf.zoo.callbacks import OptimalityGapEvalCallback, TrialHeartbeat, WindowedTrialEvalCallback, check_objective_window
from sb3_bnaf.zoo.config import (
    ALGO_CLASSES,
    DECAY_KEYS,
    DECAYING_OU,
    default_config,
    episode_length,
    file_entries,
    make_decaying_noise,
    optimal_value,
    resolve_decay_episodes,
)
from sb3_bnaf.zoo.hooks import ZooHook
from sb3_bnaf.zoo.samplers import SAMPLERS, convert_naf_params, set_search_options, set_tuning_budget


def study_storage(url: str, storage: optuna.storages.BaseStorage) -> ZooHook:
    """A hook: within its block, the Zoo's ``optuna.create_study(storage=url)`` opens ``storage`` instead.

    The Zoo passes its ``--storage`` string to ``optuna.create_study``; a heartbeat needs a storage
    object. Only a call with exactly ``url`` is changed, and only such a call counts as the hook's
    use (:meth:`ZooHook.check_used`).
    """
    create_study = optuna.create_study

    def is_the_zoos(*args: Any, **kwargs: Any) -> bool:
        return kwargs.get("storage") == url

    def with_storage(*args: Any, **kwargs: Any) -> optuna.Study:
        if is_the_zoos(*args, **kwargs):
            kwargs["storage"] = storage
        return create_study(*args, **kwargs)

    return ZooHook(rl_zoo3.exp_manager.optuna, "create_study", with_storage, counts=is_the_zoos)


# ============================================================================ experiment manager
class ExperimentManager(rl_zoo3.exp_manager.ExperimentManager):
    """The Zoo's experiment manager with the project's hyperparameter files, noise and gap logging.

    It takes exactly the Zoo's arguments (``rl_zoo3.train`` builds it). Differences:

    * without ``config`` (``--conf-file``), ``naf``, ``bnaf``, ``rb_bnaf``, ``gb_bnaf`` and, for
      the environments it lists, ``ddpg``, ``td3``, ``sac`` read the project's ``hyperparams/<algo>.yml``;
    * ``noise_type: decaying-ornstein-uhlenbeck`` with ``noise_std`` (σ), ``noise_decay_episodes``
      (default 1000) or ``noise_decay_fraction`` (of the run's episodes; takes precedence), and optionally
      ``noise_theta`` (0.15), ``noise_final_factor`` (0.01) and ``noise_greedy_every`` (0: off; every k-th
      episode without noise);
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
        #: Within a study with objective_window > 1: the hook that builds WindowedTrialEvalCallback.
        self._trial_callback_hook: ZooHook | None = None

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
                covered = sorted(file_entries(Path(self.config)))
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
        stray = [key for key in DECAY_KEYS if key in hyperparams]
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
            decay_episodes = resolve_decay_episodes(hyperparams, budget, where)
            noise = make_decaying_noise(
                n_actions,
                hyperparams["noise_std"],
                decay_episodes,
                theta=hyperparams.get("noise_theta", 0.15),
                final_factor=hyperparams.get("noise_final_factor", 0.01),
                greedy_every=hyperparams.get("noise_greedy_every", 0),
            )
            # Several environments: copies that share one episode count, also for SB3's own algorithms
            # (DDPG, TD3, SAC), whose plain per-environment copies would each count their own.
            hyperparams["action_noise"] = noise.vectorized(env.num_envs) if env.num_envs > 1 else noise
            print(f"Applying {DECAYING_OU} noise with std {hyperparams['noise_std']}, decaying over {decay_episodes} episodes")
            for key in ("noise_type", "noise_std", *DECAY_KEYS):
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
        storage_hook = None
        with contextlib.ExitStack() as stack:
            if self.storage is not None and not self.storage.endswith(".log"):
                initialise_rdb_storage(self.storage)
                if self.heartbeat is not None:
                    storage_hook = study_storage(self.storage, self.heartbeat.storage(self.storage))
                    stack.enter_context(storage_hook.installed())
            if self.objective_window != 1:
                window = functools.partial(WindowedTrialEvalCallback, window=self.objective_window)
                self._trial_callback_hook = ZooHook(
                    rl_zoo3.exp_manager, "TrialEvalCallback", window, expected=rl_zoo3.callbacks.TrialEvalCallback
                )
                stack.enter_context(self._trial_callback_hook.installed())
            try:
                super().hyperparameters_optimization()
            finally:
                self._trial_callback_hook = None
            if storage_hook is not None:
                storage_hook.check_used("ExperimentManager.hyperparameters_optimization()")

    def objective(self, trial: optuna.Trial) -> float:
        """The Zoo's objective; with ``objective_window`` > 1, checked to have built the windowed callback."""
        hook = self._trial_callback_hook
        calls_before = 0 if hook is None else hook.calls
        value = super().objective(trial)
        if hook is not None:
            hook.check_used("ExperimentManager.objective()", since=calls_before)
        return value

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


# =================================================================================== registration
def register() -> None:
    """Add the four algorithms to the Zoo's algorithm, sampler and converter tables (idempotent).

    The Zoo builds its ``--algo`` choices from ``ALGOS`` when it parses the command line, so
    this must run before ``rl_zoo3.train.train()`` / ``rl_zoo3.enjoy.enjoy()``; the tables are
    shared dicts, so every Zoo module sees the additions.
    """
    rl_zoo3.utils.ALGOS.update(ALGO_CLASSES)
    rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER.update(SAMPLERS)
    rl_zoo3.hyperparams_opt.HYPERPARAMS_CONVERTER.update(dict.fromkeys(ALGO_CLASSES, convert_naf_params))


def experiment_manager_hook(
    objective_window: int = 1, heartbeat: TrialHeartbeat | None = TrialHeartbeat(), search_options: bool = False
) -> ZooHook:
    """A hook: within its block, ``rl_zoo3.train.train()`` builds this module's :class:`ExperimentManager`.

    After ``train()`` returns, :meth:`ZooHook.check_used` raises if the Zoo built another one (a
    release that no longer looks the class up in ``rl_zoo3.train``).

    :param objective_window: Passed on to it (see :class:`ExperimentManager`).
    :param heartbeat: Passed on to it (see :class:`ExperimentManager`).
    :param search_options: Passed on to it (see :class:`ExperimentManager`).
    """
    import rl_zoo3.train

    register()
    manager = functools.partial(
        ExperimentManager, objective_window=objective_window, heartbeat=heartbeat, search_options=search_options
    )
    return ZooHook(rl_zoo3.train, "ExperimentManager", manager, expected=rl_zoo3.exp_manager.ExperimentManager)
