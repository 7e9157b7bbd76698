"""Optuna samplers of the four algorithms (the Zoo's ``HYPERPARAMS_SAMPLER``/``CONVERTER``), and a trial as a file entry."""

from __future__ import annotations

from typing import Any

import optuna
import yaml
from rl_zoo3.utils import linear_schedule
from torch import nn

from sb3_bnaf.zoo.config import (
    DECAY_KEYS,
    DECAYING_OU,
    episode_length,
    file_entries,
    hyperparams_file,
    make_decaying_noise,
    resolve_decay_episodes,
)

_tuning_budget_episodes: int | None = None


#: Whether the samplers also search the options beyond the paper (issue #17), and whether the
#: environment has a problem (the HJB term and the time's scale need one); set by the experiment manager of a study.
_search_options: bool = False


_search_with_problem: bool = False

#: The hidden layers' activations the samplers search, by the name Optuna stores (the paper's ReLU first). A smooth one
#: makes grad_x V continuous: GB-BNAF's centre 1/2 r^-1 g^T grad_x V then has no jumps between ReLU's linear regions.
ACTIVATIONS: dict[str, type[nn.Module]] = {"relu": nn.ReLU, "tanh": nn.Tanh, "silu": nn.SiLU}


# ======================================================================================= samplers
def set_tuning_budget(episodes: int | None) -> None:
    """Tell the samplers how many episodes a trial trains (the decay length is sampled as a fraction of it)."""
    global _tuning_budget_episodes
    _tuning_budget_episodes = None if episodes is None else int(episodes)


def set_search_options(enabled: bool, has_problem: bool = True) -> None:
    """Whether the samplers also search the options beyond the paper (off: the paper's settings only).

    :param enabled: search ``n_steps``, ``n_value_networks``, ``centre_penalty`` (with ``centre_penalty_start``),
        ``centre_smoothness``, ``average_tau``, ``hjb_weight``, ``activation`` (the hidden layers', :data:`ACTIVATIONS`),
        ``scale_time``, ``model_actions``, ``model_states``, ``target_value_max``, ``noise_greedy_every`` (with
        ``keep_best_greedy`` where it is not 0, and ``model_selection_every`` with that) and ``lr_schedule`` (the
        learning rate constant or decaying linearly to 0).
    :param has_problem: whether the environment exposes its problem (``hjb_weight``, ``scale_time``,
        ``model_actions``, ``model_states``, ``target_value_max`` and ``model_selection_every`` are searched only then:
        they need f, g, q, r, the horizon T, the whole model, rewards known to be <= 0, a registered simulator).
    """
    global _search_options, _search_with_problem
    _search_options, _search_with_problem = bool(enabled), bool(enabled and has_problem)


def _suggest_options(trial: optuna.Trial, params: dict[str, Any], free_centre: bool) -> None:
    """The options beyond the paper, added to ``params`` when the study searches them (:func:`set_search_options`)."""
    if not _search_options:
        return
    params["n_steps"] = trial.suggest_categorical("n_steps", [1, 3, 5])
    params["n_value_networks"] = trial.suggest_categorical("n_value_networks", [1, 2])
    params["activation"] = trial.suggest_categorical("activation", list(ACTIVATIONS))
    # The penalty acts on a centre that may leave U, and GB-BNAF's only with the loss through grad_x V.
    if free_centre and params.get("create_graph", True):
        params["centre_penalty"] = trial.suggest_categorical("centre_penalty", [0.0, 1e-3, 1e-2])
        if params["centre_penalty"]:  # on from the start, or from the run's middle (after a swing-up is learned)
            params["centre_penalty_start"] = trial.suggest_categorical("centre_penalty_start", [0.0, 0.5])
    # The step of the centre between consecutive states; GB-BNAF's centre (grad_x V) has a gradient only then.
    if params.get("create_graph", True):
        params["centre_smoothness"] = trial.suggest_categorical("centre_smoothness", [0.0, 1e-3, 1e-2])
    if _search_with_problem:
        params["hjb_weight"] = trial.suggest_categorical("hjb_weight", [0.0, 0.1, 1.0])
        params["scale_time"] = trial.suggest_categorical("scale_time", [False, True])
        params["model_actions"] = trial.suggest_categorical("model_actions", [0, 1, 4])
        if params["model_actions"]:  # the drawn states get model_actions' transitions
            params["model_states"] = trial.suggest_categorical("model_states", [0, 64, 128])
        # Every reward of the sb3_bnaf problems is <= 0 (q >= 0, r > 0, sigma <= 0): so is the return to come.
        params["target_value_max"] = trial.suggest_categorical("target_value_max", [None, 0.0])
    # 0: every episode explores (the paper's); k: every k-th episode is played without noise.
    params["noise_greedy_every"] = trial.suggest_categorical("noise_greedy_every", [0, 2, 5])
    if params["noise_greedy_every"]:  # the deployed policy: the best network those quiet episodes played
        params["keep_best_greedy"] = trial.suggest_categorical("keep_best_greedy", [False, True])
        if params["keep_best_greedy"] and _search_with_problem:  # and of greedy episodes of the problem's model
            params["model_selection_every"] = trial.suggest_categorical("model_selection_every", [0, 10])
    # 0: no averaged network (the policy acts with the online one).
    params["average_tau"] = trial.suggest_categorical("average_tau", [0.0, 0.01, 0.05])
    # "linear": the Zoo's lin_<rate>, down to 0 at the run's end (a final policy that has stopped moving).
    params["lr_schedule"] = trial.suggest_categorical("lr_schedule", ["constant", "linear"])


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

    The network is ``depth`` layers (ReLU, or the sampled ``activation``), the first ``width`` wide and each next one
    half as wide (so width 256, depth 2 is the paper's 256-128); ``learning_starts`` follows the batch size
    (training starts when the buffer holds one batch, as in the authors' runs).
    """
    params = dict(params)
    width, depth = int(params.pop("net_width")), int(params.pop("net_depth"))
    policy_kwargs: dict[str, Any] = {"net_arch": [max(8, width >> layer) for layer in range(depth)]}
    for key in ("squash", "create_graph", "n_value_networks", "scale_time"):
        if key in params:
            policy_kwargs[key] = params.pop(key)
    activation = params.pop("activation", "relu")
    if activation != "relu":  # ReLU: the paper's (the policy's default)
        policy_kwargs["activation_fn"] = ACTIVATIONS[activation]
    if params.pop("keep_best_greedy", False):  # False: the paper's (no kept copy)
        policy_kwargs["keep_best_greedy"] = True
    average_tau = params.pop("average_tau", 0.0)
    if average_tau:  # 0.0: the paper's acting network (average_tau=None)
        policy_kwargs["average_tau"] = average_tau
    learning_rate = params.pop("learning_rate")
    if params.pop("lr_schedule", "constant") == "linear":
        learning_rate = f"lin_{learning_rate}"  # as a hyperparameter file writes it
    hyperparams = {
        "learning_rate": learning_rate,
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
    if isinstance(kwargs["learning_rate"], str):  # "lin_<rate>", as the Zoo reads it from a file
        kwargs["learning_rate"] = linear_schedule(kwargs["learning_rate"].removeprefix("lin_"))
    decay_episodes = resolve_decay_episodes(kwargs, _tuning_budget_episodes, "sampled hyperparameters")
    kwargs["action_noise"] = make_decaying_noise(
        n_actions, kwargs["noise_std"], decay_episodes, greedy_every=kwargs.get("noise_greedy_every", 0)
    )
    for key in ("noise_type", "noise_std", *DECAY_KEYS):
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


SAMPLERS = {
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


def _python_text(value: Any) -> str:
    """A policy keyword's value as the Zoo evaluates a file's ``policy_kwargs`` (an activation as ``nn.<name>``)."""
    if isinstance(value, type) and issubclass(value, nn.Module):
        return f"nn.{value.__name__}"
    return repr(value)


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
    entry = dict(file_entries(hyperparams_file(algo))[env_id])
    converted = convert_naf_params(trial.params)
    policy_kwargs = ", ".join(f"{key}={_python_text(value)}" for key, value in converted.pop("policy_kwargs").items())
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
