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
Zoo's scripts with all this in place; see ``docs/ZOO.md``. Importing this package changes nothing
in the Zoo: code that calls ``rl_zoo3`` itself (a notebook, say) calls :func:`register` first.
"""

from sb3_bnaf.zoo.callbacks import OptimalityGapEvalCallback, TrialHeartbeat, WindowedTrialEvalCallback, check_objective_window
from sb3_bnaf.zoo.config import (
    ALGO_CLASSES,
    DECAYING_OU,
    PROJECT_ALGOS,
    default_config,
    episode_length,
    file_entries,
    hyperparams_file,
    hyperparams_folder,
    optimal_value,
)
from sb3_bnaf.zoo.experiment import ExperimentManager, experiment_manager_hook, initialise_rdb_storage, register
from sb3_bnaf.zoo.samplers import (
    convert_naf_params,
    load_study,
    sample_bnaf_params,
    sample_gb_bnaf_params,
    sample_naf_params,
    set_search_options,
    set_tuning_budget,
    trial_entry,
)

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
    "default_config",
    "episode_length",
    "experiment_manager_hook",
    "file_entries",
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
