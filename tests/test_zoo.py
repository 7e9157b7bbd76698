"""The RL Zoo integration: ``sb3-bnaf train|enjoy|plot-trajectory``, hyperparameter files, samplers, Optuna storage.

Budgets are tiny (a few hundred steps, 32-unit networks, one torch thread): these tests check
the plumbing, not learning. Most runs go through the ``sb3-bnaf`` command in-process
(:func:`sb3_bnaf.cli.main`); a few start real processes (``python -m ...``).
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import re
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import gymnasium as gym
import numpy as np
import optuna
import pytest
import torch as th
import yaml
from huggingface_sb3 import EnvironmentName
from optuna.trial import TrialState

import sb3_bnaf
from sb3_bnaf import BNAF, GBBNAF, NAF, PAPER_PROBLEMS, RBBNAF, DecayingOrnsteinUhlenbeckNoise
from sb3_bnaf.cli import main as cli_main
from sb3_bnaf.optimal import reference_value
from sb3_bnaf.zoo import (
    ALGO_CLASSES,
    DECAYING_OU,
    ExperimentManager,
    WindowedTrialEvalCallback,
    check_objective_window,
    convert_naf_params,
    default_config,
    episode_length,
    hyperparams_file,
    hyperparams_folder,
    load_study,
    register,
    sample_bnaf_params,
    sample_gb_bnaf_params,
    sample_naf_params,
    set_search_options,
    set_tuning_budget,
    trial_entry,
)
from sb3_bnaf.zoo.hooks import UnsupportedZooError, ZooHook

REPO = Path(__file__).resolve().parents[1]
PROBLEMS = list(PAPER_PROBLEMS)
ZOO_ALGOS = [*ALGO_CLASSES, "ddpg"]
CLASSES = {"naf": NAF, "bnaf": BNAF, "rb_bnaf": RBBNAF, "gb_bnaf": GBBNAF}
# Small and quick: one thread (the default thread pool slows small networks down on few cores).
TINY = ["--num-threads", "1", "--verbose", "0", "-params", "policy_kwargs:dict(net_arch=[32])"]
GAP_LINE = re.compile(r"return (-?[\d.e+-]+) \+/- \S+, J\* = (-?[\d.e+-]+), gap = (-?[\d.e+-]+)")


@pytest.fixture(autouse=True)
def _zoo_knows_the_algorithms() -> None:
    # The entry points call register() before they build an ExperimentManager; the tests that build
    # one directly must not depend on an earlier test (or its order under xdist) having done so.
    register()


def _env_name(env_id: str) -> str:
    return str(EnvironmentName(env_id))


def _train(tmp_path: Path, algo: str, env_id: str, *extra: str, n: int = 300) -> Path:
    """Train through the CLI (in-process); return the Zoo's experiment folder."""
    args = ["train", "--algo", algo, "--env", env_id, "-n", str(n), "-f", str(tmp_path), "--seed", "0", "--eval-freq", "-1"]
    assert cli_main([*args, *TINY, *extra]) == 0
    runs = sorted((tmp_path / algo).glob(f"{_env_name(env_id)}_*"))
    assert runs, f"no experiment folder under {tmp_path / algo}"
    return runs[-1]


def _subprocess(*args: str, cwd: Path | None = None, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=300)


# =============================================================================== hyperparameters
def _entries(algo: str) -> dict:
    with open(hyperparams_file(algo)) as file:
        return yaml.safe_load(file)


@pytest.mark.parametrize("algo", ZOO_ALGOS)
def test_hyperparameter_files_have_the_authors_settings(algo: str) -> None:
    entries = _entries(algo)
    for env_id in PROBLEMS:
        entry = entries[env_id]
        assert entry["n_timesteps"] == 1000 * episode_length(env_id)  # 1000 episodes
        assert entry["learning_rate"] == 1e-3
        assert entry["batch_size"] == 128
        assert entry["tau"] == 0.01
        assert entry["gamma"] == 1
        assert entry["learning_starts"] == 128
        assert entry["train_freq"] == 1 and entry["gradient_steps"] == 1
        assert eval(entry["policy_kwargs"]) == {"net_arch": [256, 128]}
        assert entry["noise_type"] == DECAYING_OU
        assert entry["noise_std"] == 0.3 and entry["noise_decay_episodes"] == 1000
    if algo in ("naf", "bnaf", "ddpg"):
        assert {"Pendulum-v1", "MountainCarContinuous-v0"} <= set(entries)


def test_hyperparameter_files_ship_inside_the_package() -> None:
    folder = hyperparams_folder()
    assert folder.is_relative_to(Path(sb3_bnaf.__file__).parent)
    for algo in ZOO_ALGOS:
        # The package's files are the top-level hyperparams/ files (a link in the source tree).
        assert (folder / f"{algo}.yml").read_text() == (REPO / "hyperparams" / f"{algo}.yml").read_text()


def test_default_config_resolution() -> None:
    for algo in ALGO_CLASSES:
        assert default_config(algo, "sb3_bnaf/VanDerPol-v0") == str(hyperparams_file(algo))
        # An environment the file lacks still resolves to the project's file, which then names it.
        assert default_config(algo, "CartPole-v1") == str(hyperparams_file(algo))
    assert default_config("ddpg", "sb3_bnaf/DubinsCar-v0") == str(hyperparams_file("ddpg"))
    assert default_config("ddpg", "Pendulum-v1") == str(hyperparams_file("ddpg"))
    assert default_config("ddpg", "LunarLanderContinuous-v3") is None  # the Zoo's own file
    # The peers of issue #17 read the project's files on the problems, the Zoo's own elsewhere.
    for algo in ("td3", "sac"):
        assert default_config(algo, "sb3_bnaf/VanDerPol-v0") == str(hyperparams_file(algo))
        assert default_config(algo, "Pendulum-v1") is None


def _manager(
    tmp_path: Path, algo: str, env_id: str, hyperparams: dict | None = None, n_timesteps: int = 0
) -> ExperimentManager:
    return ExperimentManager(
        argparse.Namespace(), algo, env_id, str(tmp_path), n_timesteps=n_timesteps, eval_freq=-1, hyperparams=hyperparams
    )


@pytest.mark.parametrize("algo", ["rb_bnaf", "gb_bnaf"])
def test_rb_and_gb_bnaf_on_gymnasiums_pendulum(tmp_path: Path, algo: str) -> None:
    """The Pendulum-v1 entries: P = r dt = 0.02 x 0.05, and GB-BNAF's centre 1/2 r^-1 g^T grad V = 75 dV/dtheta'."""
    model, _ = _manager(tmp_path, algo, "Pendulum-v1", {"learning_starts": 64}, n_timesteps=200).setup_experiment()
    model.learn(200)
    assert model.num_timesteps == 200 and np.isfinite(model.logger.name_to_value["train/loss"])
    obs = th.as_tensor(model.replay_buffer.sample(16).observations)
    parts = model.policy.parts(obs)
    th.testing.assert_close(parts.precision, th.full((16, 1, 1), 0.001))
    if algo == "gb_bnaf":
        obs = obs.clone().requires_grad_(True)
        (grad,) = th.autograd.grad(model.q_net.value(obs).sum(), obs)
        th.testing.assert_close(parts.centre[:, 0], 0.5 / 0.02 * 3.0 * grad[:, 2])
    # The reward of the entry's derivation: -(q + r u^2) dt with r = 0.02, dt = 0.05, on the environment itself.
    env = gym.make("Pendulum-v1").unwrapped
    env.reset(seed=0)
    theta, speed = env.state
    _, reward, *_ = env.step(np.array([1.5], np.float32))
    wrapped = (theta + np.pi) % (2 * np.pi) - np.pi
    assert reward == pytest.approx(-(wrapped**2 + 0.1 * speed**2) - 0.02 * 1.5**2 * 0.05, rel=1e-6)


def test_decaying_noise_from_the_file(tmp_path: Path) -> None:
    model, saved = _manager(tmp_path, "rb_bnaf", "sb3_bnaf/TargetProblem-v0").setup_experiment()
    noise = model.action_noise
    assert isinstance(noise, DecayingOrnsteinUhlenbeckNoise)
    assert noise.decay_episodes == 1000 and noise.final_factor == 0.01
    np.testing.assert_allclose(noise._sigma, [0.3, 0.3])
    assert noise._theta == 0.15
    assert (model.lr_schedule(1.0), model.batch_size, model.tau, model.gamma, model.learning_starts) == (
        1e-3,
        128,
        0.01,
        1,
        128,
    )
    assert saved["noise_type"] == DECAYING_OU  # config.yml keeps the file's spelling


def test_decay_fraction_and_stray_noise_keys(tmp_path: Path) -> None:
    hyperparams = {"noise_decay_fraction": 0.5, "noise_theta": 0.2, "noise_final_factor": 0.1, "noise_greedy_every": 4}
    model, _ = _manager(tmp_path, "naf", "sb3_bnaf/VanDerPol-v0", hyperparams, n_timesteps=2200).setup_experiment()
    assert model.action_noise.decay_episodes == 10  # half of 2200 / 110 episodes
    assert model.action_noise.greedy_every == 4
    assert (model.action_noise._theta, model.action_noise.final_factor) == (0.2, 0.1)
    manager = _manager(tmp_path, "naf", "sb3_bnaf/VanDerPol-v0", {"noise_type": "normal", "noise_decay_episodes": 10})
    with pytest.raises(ValueError, match="only apply to noise_type 'decaying-ornstein-uhlenbeck'"):
        manager.setup_experiment()


# ===================================================================================== samplers
_BASE_PARAMS = {
    "learning_rate": 5e-4,
    "batch_size": 64,
    "tau": 0.02,
    "net_width": 256,
    "net_depth": 2,
    "noise_std": 0.2,
    "noise_decay_fraction": 0.5,
}


def _fixed(**params) -> optuna.trial.FixedTrial:
    return optuna.trial.FixedTrial({**_BASE_PARAMS, **params})


def test_samplers() -> None:
    set_tuning_budget(400)
    try:
        kwargs = sample_naf_params(_fixed(), n_actions=2, n_envs=1, additional_args={})
        assert kwargs["policy_kwargs"] == {"net_arch": [256, 128]}
        assert (kwargs["learning_rate"], kwargs["batch_size"], kwargs["learning_starts"], kwargs["tau"]) == (
            5e-4,
            64,
            64,
            0.02,
        )
        assert isinstance(kwargs["action_noise"], DecayingOrnsteinUhlenbeckNoise)
        assert kwargs["action_noise"].decay_episodes == 200
        np.testing.assert_allclose(kwargs["action_noise"]._sigma, [0.2, 0.2])
        kwargs = sample_bnaf_params(_fixed(squash="clip", net_depth=3), 1, 1, {})
        assert kwargs["policy_kwargs"] == {"net_arch": [256, 128, 64], "squash": "clip"}
        kwargs = sample_gb_bnaf_params(_fixed(squash="tanh", create_graph=True), 1, 1, {})
        assert kwargs["policy_kwargs"] == {"net_arch": [256, 128], "squash": "tanh", "create_graph": True}
    finally:
        set_tuning_budget(None)
    # The converter (--trial-id) gives file-level entries, the noise as a fraction of the run.
    converted = convert_naf_params({**_BASE_PARAMS, "squash": "clip"})
    assert converted["noise_type"] == DECAYING_OU and converted["noise_decay_fraction"] == 0.5
    assert converted["policy_kwargs"]["squash"] == "clip"
    from rl_zoo3.hyperparams_opt import HYPERPARAMS_CONVERTER, HYPERPARAMS_SAMPLER
    from rl_zoo3.utils import ALGOS

    register()
    register()  # idempotent
    for algo, cls in CLASSES.items():
        assert ALGOS[algo] is cls and algo in HYPERPARAMS_SAMPLER and algo in HYPERPARAMS_CONVERTER


def test_importing_the_zoo_package_changes_nothing_in_the_zoo() -> None:
    """Only register() (which the entry points call) adds the algorithms to the Zoo's tables; the import does not."""
    code = (
        "import sb3_bnaf, sb3_bnaf.zoo, sb3_bnaf.train, sb3_bnaf.enjoy\n"
        "from rl_zoo3.utils import ALGOS\n"
        "assert 'naf' not in ALGOS, sorted(ALGOS)\n"
        "sb3_bnaf.zoo.register()\n"
        "assert ALGOS['gb_bnaf'] is sb3_bnaf.GBBNAF\n"
    )
    result = _subprocess("-c", code)
    assert result.returncode == 0, result.stderr


def model_policy_keeps_best(kwargs: dict) -> bool:
    """Whether sampled kwargs build a BNAF whose policy keeps the best noise-free episode's network."""
    model = CLASSES["bnaf"]("MlpPolicy", "sb3_bnaf/VanDerPol-v0", **kwargs)
    return model.policy.q_net_best is not None and model._greedy_selection is not None


def test_samplers_search_the_options_beyond_the_paper_only_when_asked() -> None:
    options = dict(
        n_steps=5,
        n_value_networks=2,
        activation="tanh",
        centre_penalty=1e-3,
        centre_penalty_start=0.5,
        centre_smoothness=1e-2,
        hjb_weight=0.1,
        average_tau=0.05,
        lr_schedule="linear",
        scale_time=True,
        model_actions=4,
        model_states=64,
        target_value_max=0.0,
        noise_greedy_every=5,
        keep_best_greedy=True,
        model_selection_every=10,
    )
    try:
        set_search_options(True, has_problem=True)
        kwargs = sample_bnaf_params(_fixed(squash="clip", **options), 1, 1, {})
        # The learning rate decays linearly from the sampled one to 0 at the run's end.
        learning_rate = _BASE_PARAMS["learning_rate"]
        assert [kwargs["learning_rate"](p) for p in (1.0, 0.25, 0.0)] == [learning_rate, learning_rate / 4, 0.0]
        entry = convert_naf_params({**_BASE_PARAMS, "lr_schedule": "linear"})
        assert entry["learning_rate"] == f"lin_{learning_rate}"  # a file entry the Zoo reads as the same schedule
        assert kwargs["policy_kwargs"] == {
            "net_arch": [256, 128],
            "squash": "clip",
            "n_value_networks": 2,
            "scale_time": True,
            "activation_fn": th.nn.Tanh,
            "keep_best_greedy": True,
            "average_tau": 0.05,
        }
        assert model_policy_keeps_best(sample_bnaf_params(_fixed(squash="clip", **options), 1, 1, {}))
        no_quiet = sample_bnaf_params(_fixed(squash="clip", **{**options, "noise_greedy_every": 0}), 1, 1, {})
        assert "keep_best_greedy" not in no_quiet["policy_kwargs"]  # no quiet episodes: nothing to keep
        assert (
            "average_tau"
            not in sample_bnaf_params(_fixed(squash="clip", **{**options, "average_tau": 0.0}), 1, 1, {})["policy_kwargs"]
        )  # 0: no averaged network
        assert (kwargs["n_steps"], kwargs["centre_penalty"], kwargs["hjb_weight"]) == (5, 1e-3, 0.1)
        model = CLASSES["bnaf"]("MlpPolicy", "sb3_bnaf/VanDerPol-v0", **kwargs)  # the sampled kwargs build a model
        assert model.n_steps == 5 and model.q_net.n_value_networks == 2 and model.hjb_weight == 0.1
        assert model.centre_penalty_start == 0.5
        no_penalty = sample_bnaf_params(_fixed(squash="clip", **{**options, "centre_penalty": 0.0}), 1, 1, {})
        assert "centre_penalty_start" not in no_penalty  # nothing to delay
        assert isinstance(model.q_net.mlp.activation, th.nn.Tanh)
        relu = sample_bnaf_params(_fixed(squash="clip", **{**options, "activation": "relu"}), 1, 1, {})
        assert "activation_fn" not in relu["policy_kwargs"]  # the paper's: the policy's default
        assert model.policy.scale_time and model.q_net.observation_scale[0] == pytest.approx(1 / 11)
        assert model.model_actions == 4 and model._model_transitions.num_actions == 4
        assert model.model_states == 64 and model._model_transitions.num_states == 64
        assert model.target_value_max == 0.0 and kwargs["action_noise"].greedy_every == 5
        assert model.model_selection_every == 10 and model._model_selection.every == 10
        without_kept_copy = sample_bnaf_params(_fixed(squash="clip", **{**options, "keep_best_greedy": False}), 1, 1, {})
        assert "model_selection_every" not in without_kept_copy  # nothing to deploy the scored networks as
        assert model.centre_smoothness == 1e-2 and "centre_smoothness" in sample_naf_params(_fixed(**options), 1, 1, {})
        no_model = sample_bnaf_params(_fixed(squash="clip", **{**options, "model_actions": 0}), 1, 1, {})
        assert "model_states" not in no_model  # drawn states need the drawn actions
        assert model.lr_schedule(0.5) == learning_rate / 2
        # NAF's centre is in U: no penalty; GB-BNAF's only with create_graph.
        assert "centre_penalty" not in sample_naf_params(_fixed(**options), 1, 1, {})
        assert "centre_penalty" not in sample_gb_bnaf_params(_fixed(squash="tanh", create_graph=False, **options), 1, 1, {})
        assert "centre_penalty" in sample_gb_bnaf_params(_fixed(squash="tanh", create_graph=True, **options), 1, 1, {})
        gb_without_graph = sample_gb_bnaf_params(_fixed(squash="tanh", create_graph=False, **options), 1, 1, {})
        assert "centre_smoothness" not in gb_without_graph  # its greedy action would have no gradient
        set_search_options(True, has_problem=False)  # e.g. Pendulum-v1: no HJB term
        kwargs = sample_bnaf_params(_fixed(squash="clip", **options), 1, 1, {})
        assert not {"hjb_weight", "model_actions", "model_states", "target_value_max", "model_selection_every"} & set(kwargs)
        assert kwargs["n_steps"] == 5
        assert "scale_time" not in kwargs["policy_kwargs"]
    finally:
        set_search_options(False)
    kwargs = sample_bnaf_params(_fixed(squash="clip", **options), 1, 1, {})
    assert not {"n_steps", "centre_penalty", "centre_smoothness", "hjb_weight"} & set(kwargs)
    assert kwargs["learning_rate"] == _BASE_PARAMS["learning_rate"]  # constant: the paper's
    assert not {"n_value_networks", "average_tau"} & set(kwargs["policy_kwargs"])


def test_a_trial_becomes_a_tuned_hyperparameter_file(tmp_path: Path) -> None:
    """A study's best trial, written as a file entry, builds the model the trial trained (at another length)."""
    storage = str(tmp_path / "study.log")
    study = optuna.create_study(
        study_name="s",
        direction="maximize",
        storage=optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(storage)),
    )
    params = {**_BASE_PARAMS, "squash": "clip", "create_graph": True, "activation": "silu"}
    distributions = {key: optuna.distributions.CategoricalDistribution([value]) for key, value in params.items()}
    for value in (-2.0, -0.5, -1.0):  # trial 1 is the best
        study.add_trial(optuna.trial.create_trial(params=params, distributions=distributions, value=value))
    study.add_trial(optuna.trial.create_trial(state=optuna.trial.TrialState.FAIL))
    text = trial_entry(load_study(storage, "s"), "gb_bnaf", "sb3_bnaf/VanDerPol-v0", episodes=40)
    assert text.startswith("# sb3_bnaf/VanDerPol-v0: trial 1 of the Optuna study 's', value -0.5")
    assert "3 of 4 trials completed" in text
    assert "(the\n# greedy return at the trial's end;" in text  # no objective_window recorded: the Zoo's objective
    assert "noise_decay_episodes" not in text  # the file's 1000 episodes would contradict the trial's fraction
    with pytest.raises(ValueError, match="trial 3 of 's' is FAIL"):
        trial_entry(study, "gb_bnaf", "sb3_bnaf/VanDerPol-v0", episodes=40, trial_id=3)
    with pytest.raises(ValueError, match=r"trial_id must be in \[0, 3\]"):
        trial_entry(study, "gb_bnaf", "sb3_bnaf/VanDerPol-v0", episodes=40, trial_id=-1)
    conf = tmp_path / "tuned.yml"
    conf.write_text(text)
    model, _ = ExperimentManager(
        argparse.Namespace(), "gb_bnaf", "sb3_bnaf/VanDerPol-v0", str(tmp_path), eval_freq=-1, config=str(conf)
    ).setup_experiment()
    assert (model.lr_schedule(1.0), model.batch_size, model.learning_starts, model.tau) == (5e-4, 64, 64, 0.02)
    assert (model.policy.net_arch, model.policy.squash, model.policy.create_graph) == ([256, 128], "clip", True)
    assert "activation_fn=nn.SiLU" in text and isinstance(model.q_net.mlp.activation, th.nn.SiLU)
    assert model.action_noise.decay_episodes == 20  # the trial's fraction 0.5 of the entry's 40 episodes
    assert yaml.safe_load(text)["sb3_bnaf/VanDerPol-v0"]["n_timesteps"] == 40 * 110


TUNED_FILES = sorted((hyperparams_folder() / "tuned").glob("*.yml"))


def test_the_tuned_settings_are_there() -> None:
    # Keeps the test below from running on nothing.
    assert [path.name for path in TUNED_FILES] == ["bnaf.yml", "gb_bnaf.yml", "rb_bnaf.yml"]


@pytest.mark.parametrize("conf", TUNED_FILES, ids=lambda p: p.name)
def test_tuned_files_build_their_models(tmp_path: Path, conf: Path) -> None:
    """Every entry of hyperparams/tuned/ is a complete Zoo entry that names its study."""
    algo = conf.stem
    text = conf.read_text()
    for env_id, entry in yaml.safe_load(text).items():
        assert f"# {env_id}: trial " in text and "of the Optuna study" in text
        model, _ = ExperimentManager(
            argparse.Namespace(), algo, env_id, str(tmp_path), eval_freq=-1, config=str(conf)
        ).setup_experiment()
        assert type(model) is ALGO_CLASSES[algo]
        assert (model.lr_schedule(1.0), model.batch_size, model.tau) == (
            entry["learning_rate"],
            entry["batch_size"],
            entry["tau"],
        )


# ======================================================================== train / enjoy matrix
@pytest.mark.parametrize("env_id", PROBLEMS)
@pytest.mark.parametrize("algo", ZOO_ALGOS)
def test_train_load_enjoy(tmp_path: Path, capsys: pytest.CaptureFixture, algo: str, env_id: str) -> None:
    run = _train(tmp_path, algo, env_id)
    name = _env_name(env_id)
    assert run.name == f"{name}_1"
    config = yaml.load((run / name / "config.yml").read_text(), Loader=yaml.UnsafeLoader)
    assert config["noise_type"] == DECAYING_OU  # the project's file was read
    model_path = run / f"{name}.zip"
    if algo == "ddpg":
        from stable_baselines3 import DDPG

        model = DDPG.load(model_path, buffer_size=1)
    else:
        model = CLASSES[algo].load(model_path, buffer_size=1)
    assert model.num_timesteps == 300
    assert model.action_space.shape == (PAPER_PROBLEMS[env_id].m,)

    capsys.readouterr()
    k = episode_length(env_id)
    assert cli_main(["enjoy", "--algo", algo, "--env", env_id, "-f", str(tmp_path), "--no-render", "-n", str(k)]) == 0
    out = capsys.readouterr().out
    match = GAP_LINE.search(out)
    assert match, out
    value, optimum, gap = (float(group) for group in match.groups())
    assert optimum == pytest.approx(reference_value(env_id), rel=1e-5)
    assert gap == pytest.approx(optimum - value, rel=1e-4, abs=1e-4)  # printed to 6 significant digits
    assert gap >= -1e-6  # nothing beats J*


def test_enjoy_without_no_render_and_exp_id(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    _train(tmp_path, "naf", "sb3_bnaf/Pendulum-v0", n=150)
    _train(tmp_path, "naf", "sb3_bnaf/Pendulum-v0", n=150)
    capsys.readouterr()
    # No --no-render: the problems have no on-screen rendering, so enjoy turns it off itself.
    assert (
        cli_main(
            ["enjoy", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-f", str(tmp_path), "--exp-id", "1", "-n", "100"]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "sb3_bnaf-Pendulum-v0_1" in out and "over 2 episode(s)" in out
    # Another step dt with a stored J*(dt) (the Δt sweep's): the gap against that value.
    enjoy = ["enjoy", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-f", str(tmp_path), "-n", "100"]
    assert cli_main([*enjoy, "--env-kwargs", "dt:0.05"]) == 0
    out = capsys.readouterr().out
    assert f"J* = {reference_value('sb3_bnaf/Pendulum-v0', 0.05):.6f}" in out and GAP_LINE.search(out)
    # Other env settings: no stored J* applies, and enjoy says so instead of a wrong gap.
    assert cli_main([*enjoy, "--env-kwargs", "integrator:'euler'"]) == 0
    out = capsys.readouterr().out
    assert "No optimality gap: the stored J* of sb3_bnaf/Pendulum-v0 is for its default settings" in out
    assert not GAP_LINE.search(out)


def test_eval_callback_logs_the_gap(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    args = ["train", "--algo", "bnaf", "--env", "sb3_bnaf/DubinsCar-v0", "-n", "252", "-f", str(tmp_path), "--seed", "0"]
    assert cli_main([*args, "--eval-freq", "126", "--eval-episodes", "2", "-params", "policy_kwargs:dict(net_arch=[32])"]) == 0
    out = capsys.readouterr().out
    assert out.count("Optimality gap:") == 2
    assert "eval/optimal_value" in out or "optimal_value" in out
    assert "optimality_gap" in out
    evaluations = np.load(next(tmp_path.glob("bnaf/*/evaluations.npz")))
    mean_return = float(np.mean(evaluations["results"][-1]))
    gaps = [float(v) for v in re.findall(r"Optimality gap: (-?[\d.e+-]+)", out)]
    assert gaps[-1] == pytest.approx(reference_value("sb3_bnaf/DubinsCar-v0") - mean_return, rel=1e-3, abs=1e-4)


def test_zoo_flags_checkpoint_continue_and_progress(tmp_path: Path) -> None:
    run = _train(tmp_path, "gb_bnaf", "sb3_bnaf/VanDerPol-v0", "--save-freq", "100", "-P")
    checkpoints = sorted(run.glob("rl_model_*_steps.zip"))
    assert [path.name for path in checkpoints] == [
        "rl_model_100_steps.zip",
        "rl_model_200_steps.zip",
        "rl_model_300_steps.zip",
    ]
    model_path = run / f"{_env_name('sb3_bnaf/VanDerPol-v0')}.zip"
    # -i: continue training the saved agent (the Zoo's path; policy_kwargs are taken from the file).
    args = [
        "train",
        "--algo",
        "gb_bnaf",
        "--env",
        "sb3_bnaf/VanDerPol-v0",
        "-n",
        "110",
        "-f",
        str(tmp_path),
        "-i",
        str(model_path),
    ]
    assert cli_main([*args, "--num-threads", "1", "--verbose", "0", "--eval-freq", "-1"]) == 0
    continued = GBBNAF.load(tmp_path / "gb_bnaf" / f"{_env_name('sb3_bnaf/VanDerPol-v0')}_2" / model_path.name, buffer_size=1)
    # The saved agent was loaded (its 32-unit network, not the file's 256-128) and trained on.
    assert continued.policy_kwargs["net_arch"] == [32]
    assert continued.num_timesteps == 110  # the Zoo restarts the step count


@pytest.fixture
def quick_solve(monkeypatch: pytest.MonkeyPatch) -> None:
    """A coarse optimal solve (a few seconds less per call): these tests check the plumbing, not J*."""
    import sb3_bnaf.optimal

    monkeypatch.setattr(
        sb3_bnaf.optimal, "solve", functools.partial(sb3_bnaf.optimal.solve, dp_points=41, dp_controls=9, max_iter=30)
    )


def test_plot_trajectory(tmp_path: Path, capsys: pytest.CaptureFixture, quick_solve: None) -> None:
    env_id = "sb3_bnaf/Pendulum-v0"
    _train(tmp_path, "rb_bnaf", env_id, n=150)
    output = tmp_path / "trajectory.png"
    capsys.readouterr()
    assert cli_main(["plot-trajectory", "--algo", "rb_bnaf", "--env", env_id, "-f", str(tmp_path), "-o", str(output)]) == 0
    out = capsys.readouterr().out
    assert output.stat().st_size > 10_000 and output.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    match = re.search(r"Greedy return on \S+: (-?[\d.e+-]+), J\* = (-?[\d.e+-]+), gap = (-?[\d.e+-]+)", out)
    assert match, out
    value, optimum, gap = (float(group) for group in match.groups())
    assert optimum >= reference_value(env_id) - 1e-9 and gap == pytest.approx(optimum - value, rel=1e-4, abs=1e-4)
    # Default output: beside the model, in the Zoo's experiment folder.
    assert cli_main(["plot-trajectory", "--algo", "rb_bnaf", "--env", env_id, "-f", str(tmp_path), "--no-optimal"]) == 0
    assert (tmp_path / "rb_bnaf" / f"{_env_name(env_id)}_1" / f"{_env_name(env_id)}_trajectory.png").is_file()


def test_main_job_runs(tmp_path: Path, capsys: pytest.CaptureFixture, quick_solve: None) -> None:
    from sb3_bnaf.main_job import main

    assert main(["--episodes", "2", "-f", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert (tmp_path / "gb_bnaf_vdp_trajectory.png").is_file()
    assert re.search(r"final model +greedy return +-?[\d.]+ +gap J\* - return +-?[\d.]+", out), out
    assert "J* = " in out
    assert "Settings: the authors' (hyperparams/gb_bnaf.yml); hyperparams/improved/ has no preset of gb_bnaf" in out
    # The chattering of the final model's control and of the optimal one, as the total variation and largest step.
    from sb3_bnaf.common.evaluation import largest_step, total_variation
    from sb3_bnaf.plot_trajectory import agent_rollout

    final = agent_rollout("gb_bnaf", "sb3_bnaf/VanDerPol-v0", str(tmp_path), 1)[0]
    line = re.search(r"final model .*control: total variation +([\d.]+), largest step ([\d.]+)", out)
    assert line and float(line[1]) == pytest.approx(total_variation(final.controls), abs=1e-3), out
    assert float(line[2]) == pytest.approx(largest_step(final.controls), abs=1e-3)
    assert re.search(r"optimal +return +-?[\d.]+ .*control: total variation +[\d.]+, largest step [\d.]+", out), out


# =============================================================================== optimisation
@pytest.mark.parametrize("algo, search_options", [*((algo, False) for algo in ALGO_CLASSES), ("gb_bnaf", True)])
def test_optimize(tmp_path: Path, algo: str, search_options: bool) -> None:
    storage, load_study = _storage("sqlite" if algo == "naf" else "journal", tmp_path)
    args = ["train", "--algo", algo, "--env", "sb3_bnaf/Pendulum-v0", "-n", "200", "-f", str(tmp_path), "--seed", "0"]
    args += ["-optimize", "--n-trials", "2", "--n-evaluations", "1", "--eval-episodes", "1", "--no-optim-plots"]
    args += ["--storage", storage, "--study-name", "s", "--num-threads", "1", "--verbose", "0"]
    args += ["--search-options"] if search_options else []
    assert cli_main(args) == 0
    trials = load_study("s").trials
    assert [trial.state for trial in trials] == [TrialState.COMPLETE] * 2
    params = set(trials[0].params)
    assert {"learning_rate", "batch_size", "tau", "net_width", "net_depth", "noise_std", "noise_decay_fraction"} <= params
    assert ("squash" in params) == (algo != "naf")
    assert ("create_graph" in params) == (algo == "gb_bnaf")
    # The problem is known: HJB is searched.
    options = {"n_steps", "n_value_networks", "hjb_weight", "average_tau", "lr_schedule"}
    assert options <= params if search_options else not options & params
    for trial in trials:  # GB-BNAF's centre penalty and smoothness only with the loss through grad_x V
        assert ("centre_penalty" in trial.params) == (search_options and trial.params["create_graph"])
        assert ("centre_smoothness" in trial.params) == (search_options and trial.params["create_graph"])
    assert list((tmp_path / algo).glob("report_*.csv"))  # the Zoo's report (pandas)


# ============================================================ objective over the last evaluations
@pytest.mark.parametrize("window", [1, 3])
def test_windowed_trial_callback_reports_the_mean_of_the_last_evaluations(tmp_path: Path, window: int) -> None:
    """Each report is the mean of the latest ``window`` raw evaluations, which SB3 records itself."""
    import gymnasium as gym
    from stable_baselines3.common.monitor import Monitor

    study = optuna.create_study(direction="maximize")
    trial = study.ask()
    # Training from the first steps on, so the greedy policy (and its return) changes between evaluations.
    model = NAF("MlpPolicy", "sb3_bnaf/Pendulum-v0", learning_starts=2, batch_size=2, learning_rate=0.05, seed=0)
    callback = WindowedTrialEvalCallback(
        Monitor(gym.make("sb3_bnaf/Pendulum-v0")), trial, n_eval_episodes=1, eval_freq=1, log_path=str(tmp_path), window=window
    )
    model.learn(6, callback=callback)
    raw = [float(np.mean(returns)) for returns in callback.evaluations_results]  # SB3's own log of each evaluation
    assert len(raw) == 6 and len(set(raw)) > 1, raw
    assert callback.evaluation_means == pytest.approx(raw, abs=0)
    reported = [trial.storage.get_trial(trial._trial_id).intermediate_values[step] for step in range(1, 7)]
    expected = [np.mean(raw[max(0, k + 1 - window) : k + 1]) for k in range(6)]
    assert reported == pytest.approx(expected, rel=1e-12)
    assert callback.last_mean_reward == pytest.approx(expected[-1], rel=1e-12)
    assert trial.storage.get_trial(trial._trial_id).user_attrs["objective_window"] == window


def test_objective_window_checks() -> None:
    assert check_objective_window(4, n_evaluations=4) == 4
    for bad in (0, -1, 1.5, True, "2"):
        with pytest.raises(ValueError, match=r"objective_window must be an integer >= 1"):
            check_objective_window(bad)
    with pytest.raises(ValueError, match=r"objective_window must be in \[1, n_evaluations = 3\].*got 4"):
        check_objective_window(4, n_evaluations=3)
    with pytest.raises(ValueError, match="objective_window"):
        ExperimentManager(argparse.Namespace(), "naf", "sb3_bnaf/Pendulum-v0", "logs", objective_window=0)


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--objective-window", "0", "-optimize"], "must be an integer >= 1, got 0"),
        (["--objective-window=-2", "-optimize"], "must be an integer >= 1, got -2"),
        (["--objective-window", "x", "-optimize"], "invalid int value"),
    ],
)
def test_objective_window_flag_errors(capsys: pytest.CaptureFixture, flags: list[str], message: str) -> None:
    with pytest.raises(SystemExit) as exit_info:
        cli_main(["train", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", *flags])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "argument --objective-window" in err and message in err


def test_objective_window_needs_a_study(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="objective_window only applies to a study"):
        cli_main(["train", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-f", str(tmp_path), "--objective-window", "2"])
    assert not list(tmp_path.iterdir())  # refused before the Zoo made anything


def test_help_names_the_objective_window(capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit) as exit_info:
        cli_main(["train", "--help"])
    assert exit_info.value.code == 0
    out = capsys.readouterr().out
    assert "--objective-window K" in out and "--n-evaluations" in out  # ours, then the Zoo's own help


def test_objective_window_longer_than_the_evaluations(tmp_path: Path) -> None:
    args = ["train", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-n", "100", "-f", str(tmp_path), "-optimize"]
    args += ["--n-trials", "1", "--n-evaluations", "2", "--objective-window", "3", "--no-optim-plots", "--verbose", "0"]
    with pytest.raises(ValueError, match=r"objective_window must be in \[1, n_evaluations = 2\]"):
        cli_main(args)
    assert not list(tmp_path.iterdir())  # refused before the Zoo made anything
    # --optimize is the Zoo's abbreviation of --optimize-hyperparameters: a study too, so a window of 2 is fine
    # up to the check against --n-evaluations 1.
    args[args.index("-optimize")] = "--optimize"
    args[args.index("--n-evaluations") + 1] = "1"
    args[args.index("--objective-window") + 1] = "2"
    with pytest.raises(ValueError, match=r"n_evaluations = 1\]"):
        cli_main(args)


def test_optimize_with_an_objective_window(tmp_path: Path) -> None:
    """Through the Zoo's own -optimize: the trial's value is its last report, the mean of its last 2 evaluations."""
    storage, load_study = _storage("journal", tmp_path)
    args = ["train", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-n", "300", "-f", str(tmp_path), "--seed", "0"]
    args += ["-optimize", "--n-trials", "1", "--n-evaluations", "3", "--eval-episodes", "1", "--no-optim-plots"]
    args += ["--objective-window", "2", "--pruner", "none", "--storage", storage, "--study-name", "w", "--verbose", "0"]
    args += ["-params", "learning_starts:2", "--num-threads", "1", "--optimization-log-path", str(tmp_path / "opt")]
    assert cli_main(args) == 0
    study = load_study("w")
    (trial,) = study.trials
    assert trial.state == TrialState.COMPLETE
    assert trial.user_attrs["objective_window"] == 2 and study.user_attrs["objective_window"] == 2
    # The raw evaluations, as SB3's EvalCallback saved them for the trial.
    raw = np.load(tmp_path / "opt" / "trial_0" / "evaluations.npz")["results"].mean(axis=1)
    assert len(raw) == 3 and len(set(raw)) > 1, raw
    assert [trial.intermediate_values[step] for step in (1, 2, 3)] == pytest.approx(
        [raw[0], (raw[0] + raw[1]) / 2, (raw[1] + raw[2]) / 2], rel=1e-12
    )
    assert trial.value == pytest.approx((raw[1] + raw[2]) / 2, rel=1e-12)  # the objective: the last 2, not the last
    entry = trial_entry(study, "naf", "sb3_bnaf/Pendulum-v0", episodes=10)
    assert "(the\n# mean greedy return of its last 2 evaluations;" in entry
    # Another window in the same study would mix incomparable values.
    args[args.index("--objective-window") + 1] = "3"
    with pytest.raises(ValueError, match="objective_window must be 2 for the study 'w'"):
        cli_main(args)
    import rl_zoo3.callbacks
    import rl_zoo3.exp_manager

    assert rl_zoo3.exp_manager.TrialEvalCallback is rl_zoo3.callbacks.TrialEvalCallback  # put back afterwards


@pytest.fixture(scope="module")
def postgresql_url(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """A real PostgreSQL 16 server (the ``pgserver`` wheel, started without root in a temporary folder)."""
    try:
        import pgserver
        import psycopg  # noqa: F401  (SQLAlchemy's postgresql+psycopg driver)

        server = pgserver.get_server(tmp_path_factory.mktemp("postgres"), cleanup_mode="stop")
    except Exception as error:  # pgserver's binaries cannot run here: skip, saying why
        pytest.skip(f"a PostgreSQL server could not be started with pgserver: {error!r}")
    # pgserver's URI connects through the server's Unix socket: postgresql://postgres:@/postgres?host=...
    yield server.get_uri().replace("postgresql://", "postgresql+psycopg://", 1)
    server.cleanup()


def _storage(
    kind: str, tmp_path: Path, request: pytest.FixtureRequest | None = None
) -> tuple[str, Callable[[str], optuna.Study]]:
    """The --storage argument of a kind, and a loader of a study from it (after the workers made it).

    ``request`` is needed for ``"postgresql"`` only (it starts the server fixture).
    """
    if kind in ("sqlite", "postgresql"):
        url = f"sqlite:///{tmp_path / 'study.db'}" if kind == "sqlite" else request.getfixturevalue("postgresql_url")
        return url, lambda name: optuna.load_study(study_name=name, storage=url)
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    path = str(tmp_path / "shared" / "study.log")  # the Zoo creates the folder
    return path, lambda name: optuna.load_study(study_name=name, storage=JournalStorage(JournalFileBackend(path)))


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["journal", "sqlite", "postgresql"])
def test_two_workers_share_one_storage(tmp_path: Path, kind: str, request: pytest.FixtureRequest) -> None:
    """Two processes tune one study through one storage: all 2 x 3 trials are there, once each."""
    storage, load_study = _storage(kind, tmp_path, request)
    study_name = f"shared-{kind}"
    command = ["-m", "sb3_bnaf.train", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-n", "100", "-optimize"]
    command += ["--n-trials", "3", "--n-evaluations", "1", "--eval-episodes", "1", "--no-optim-plots", "--num-threads", "1"]
    command += [
        "--storage",
        str(storage),
        "--study-name",
        study_name,
        "--verbose",
        "0",
        "-params",
        "policy_kwargs:dict(net_arch=[32])",
    ]
    workers = []
    for i in range(2):
        worker_command = [sys.executable, *command, "-f", str(tmp_path / f"w{i}"), "--seed", str(i)]
        workers.append(subprocess.Popen(worker_command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
    outputs = [worker.communicate(timeout=300)[0] for worker in workers]
    for worker, output in zip(workers, outputs):
        assert worker.returncode == 0, output[-3000:]
    study = load_study(study_name)
    assert len(study.trials) == 6
    assert sorted(trial.number for trial in study.trials) == list(range(6))
    assert all(trial.state == TrialState.COMPLETE for trial in study.trials)
    # Each worker ran its own 3 (their parameter sets differ: the samplers are seeded differently).
    assert len({tuple(sorted(trial.params.items())) for trial in study.trials}) == 6


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::optuna.exceptions.ExperimentalWarning")
@pytest.mark.parametrize("kind", ["sqlite", "postgresql"])
def test_a_killed_workers_trial_is_retried_by_the_other_worker(
    tmp_path: Path, kind: str, request: pytest.FixtureRequest
) -> None:
    """SIGKILL one worker during its trial: the other marks it failed (no heartbeat) and runs it again."""
    import os
    import signal
    import time

    storage, load_study = _storage(kind, tmp_path, request)
    study_name = f"retried-{kind}"
    command = [sys.executable, "-m", "sb3_bnaf.train", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-optimize"]
    command += ["--n-trials", "10", "--max-total-trials", "3", "--n-evaluations", "1", "--eval-episodes", "1"]
    command += ["--no-optim-plots", "--storage", storage, "--study-name", study_name, *TINY]
    command += ["--heartbeat-interval", "1", "--grace-period", "2", "--trial-retries", "2"]
    # The first worker's trials are long (its trial is killed midway), the second's short.
    doomed = subprocess.Popen([*command, "-n", "200000", "-f", str(tmp_path / "w0"), "--seed", "0"])
    try:
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline:
            with contextlib.suppress(Exception):  # the study may not exist yet
                if any(t.state == TrialState.RUNNING for t in load_study(study_name).trials):
                    break
            time.sleep(0.5)
        else:
            pytest.fail("the first worker never started a trial")
        time.sleep(2.0)  # a heartbeat or two
        os.kill(doomed.pid, signal.SIGKILL)
    finally:
        doomed.kill()  # a no-op when SIGKILL got there first
        doomed.wait()
    time.sleep(3.0)  # past the grace period
    survivor = _subprocess(*command[1:], "-n", "100", "-f", str(tmp_path / "w1"), "--seed", "1")
    assert survivor.returncode == 0, survivor.stdout[-3000:] + survivor.stderr[-3000:]
    trials = load_study(study_name).trials
    failed = [t for t in trials if t.state == TrialState.FAIL]
    complete = [t for t in trials if t.state == TrialState.COMPLETE]
    assert len(failed) == 1 and failed[0].number == 0, [(t.number, t.state) for t in trials]
    assert len(complete) == 3  # the requested number (--max-total-trials)
    retry = getattr(optuna.storages, "RetryHeartbeatStaleTrialCallback", optuna.storages.RetryFailedTrialCallback)
    retried = [t for t in complete if retry.retried_trial_number(t) == 0]
    assert len(retried) == 1 and retried[0].params == failed[0].params


# ================================================================================== bad input
def test_unknown_algorithm_lists_the_choices(capsys: pytest.CaptureFixture) -> None:
    for command in ("train", "enjoy", "plot-trajectory"):
        with pytest.raises(SystemExit) as exit_info:
            cli_main([command, "--algo", "nope", "--env", "sb3_bnaf/VanDerPol-v0"])
        assert exit_info.value.code == 2
        err = capsys.readouterr().err
        assert "invalid choice: 'nope'" in err and all(f"'{algo}'" in err for algo in ZOO_ALGOS)
    with pytest.raises(SystemExit) as exit_info:
        cli_main(["fly"])
    assert exit_info.value.code == 2
    assert "choose from 'train', 'enjoy', 'optimal', 'plot-trajectory'" in capsys.readouterr().err


def test_unknown_environment(tmp_path: Path) -> None:
    with pytest.raises(
        ValueError, match=r"sb3_bnaf/VanDerPol-v9 not found in gym registry, you maybe meant sb3_bnaf/VanDerPol-v0"
    ):
        cli_main(["train", "--algo", "naf", "--env", "sb3_bnaf/VanDerPol-v9", "-f", str(tmp_path)])
    result = _subprocess("-m", "sb3_bnaf.cli", "train", "--algo", "naf", "--env", "NoSuchEnv-v0", "-f", str(tmp_path))
    assert result.returncode != 0
    assert "NoSuchEnv-v0 not found in gym registry" in result.stderr


def test_problem_missing_from_a_hyperparameter_file(tmp_path: Path) -> None:
    path = re.escape(str(hyperparams_file("rb_bnaf")))
    with pytest.raises(
        ValueError,
        match=rf"{path} has no entry for the environment 'MountainCarContinuous-v0'.*covers: Pendulum-v1, sb3_bnaf/Dubins",
    ):
        cli_main(["train", "--algo", "rb_bnaf", "--env", "MountainCarContinuous-v0", "-f", str(tmp_path)])
    conf = tmp_path / "mine.yml"
    conf.write_text(yaml.safe_dump({"sb3_bnaf/VanDerPol-v0": {"n_timesteps": 100, "policy": "MlpPolicy"}}))
    with pytest.raises(ValueError, match=rf"{re.escape(str(conf))} has no entry for the environment 'sb3_bnaf/Pendulum-v0'"):
        cli_main(["train", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-f", str(tmp_path), "-conf", str(conf)])


def test_python_m_entry_points(tmp_path: Path) -> None:
    """The modules run as scripts (``python -m``), as the docs and ``make train`` use them."""
    env_id = "sb3_bnaf/TargetProblem-v0"
    result = _subprocess("-m", "sb3_bnaf.train", "--algo", "naf", "--env", env_id, "-n", "200", "-f", str(tmp_path), *TINY)
    assert result.returncode == 0, result.stderr[-3000:]
    result = _subprocess(
        "-m", "sb3_bnaf.enjoy", "--algo", "naf", "--env", env_id, "-f", str(tmp_path), "--no-render", "-n", "100"
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert GAP_LINE.search(result.stdout), result.stdout
    help_text = _subprocess("-m", "sb3_bnaf.cli", "--help").stdout
    assert all(command in help_text for command in ("train", "enjoy", "optimal", "plot-trajectory"))


def test_setup_cfg_declares_the_console_script_and_the_files() -> None:
    import configparser

    config = configparser.ConfigParser()
    config.read(REPO / "setup.cfg")
    assert "sb3-bnaf = sb3_bnaf.cli:main" in config["options.entry_points"]["console_scripts"]
    assert "hyperparams/*.yml" in config["options.package_data"]["sb3_bnaf"]


def test_decaying_noise_of_several_environments_shares_one_count_for_sb3_algorithms(tmp_path: Path) -> None:
    """The Zoo's DDPG with n_envs = 2: its copies of the noise count the episodes of both environments."""
    from stable_baselines3.common.noise import VectorizedActionNoise

    from sb3_bnaf.benchmark import RunSpec
    from sb3_bnaf.benchmark.runs import _build_model

    model, _ = _build_model(RunSpec("ddpg", "sb3_bnaf/Pendulum-v0", 0, 2, 1, overrides=(("n_envs", 2),)), tmp_path)
    noise = model.action_noise
    assert isinstance(noise, VectorizedActionNoise) and len(noise.noises) == 2
    noise()
    noise.reset([0])
    assert [n.episodes for n in noise.noises] == [1, 1]


def test_heartbeat_flags() -> None:
    from sb3_bnaf.train import split_arguments
    from sb3_bnaf.zoo import TrialHeartbeat

    own, rest = split_arguments(["--algo", "naf", "--heartbeat-interval", "5", "--grace-period", "20"], "prog")
    assert own.heartbeat == TrialHeartbeat(5, 20, 3) and rest == ["--algo", "naf"]
    assert split_arguments([], "prog")[0].heartbeat == TrialHeartbeat()  # on by default
    assert split_arguments(["--heartbeat-interval", "0"], "prog")[0].heartbeat is None  # off
    assert split_arguments(["--search-options"], "prog")[0].search_options
    assert not split_arguments([], "prog")[0].search_options
    for bad in (
        ["--heartbeat-interval", "-1"],
        ["--heartbeat-interval", "10", "--grace-period", "5"],
        ["--trial-retries", "-1"],
    ):
        with pytest.raises(SystemExit) as exit_info:
            split_arguments(bad, "prog")
        assert exit_info.value.code == 2
    with pytest.raises(ValueError, match="whole number"):
        TrialHeartbeat(1.5, 10)


# ============================================================================= the Zoo's names
def test_a_zoo_hook_refuses_a_changed_zoo_and_restores_the_name() -> None:
    """ZooHook: a missing name or another object there is refused by name; the original comes back, also on an error."""
    import types

    module = types.ModuleType("fake_zoo")
    module.make = original = lambda: "zoo"
    hook = ZooHook(module, "make", lambda: "ours", expected=original)
    with pytest.raises(RuntimeError, match="boom"), hook.installed():
        assert module.make() == "ours" and hook.calls == 1
        raise RuntimeError("boom")
    assert module.make is original
    hook.check_used("the block")  # one call: used
    with hook.installed():
        pass
    with pytest.raises(UnsupportedZooError, match=r"the block finished without calling fake_zoo\.make"):
        hook.check_used("the block")
    absent = ZooHook(module, "absent", str)
    with pytest.raises(UnsupportedZooError, match=r"fake_zoo\.absent does not exist"), absent.installed():
        pass
    module.make = lambda: "a new release's"
    with pytest.raises(UnsupportedZooError, match=r"fake_zoo\.make is .*, not "), hook.installed():
        pass
    counted = ZooHook(module, "make", lambda **kwargs: kwargs, counts=lambda **kwargs: kwargs.get("storage") == "url")
    with counted.installed():
        module.make(storage="other")
        assert counted.calls == 0
        module.make(storage="url")
    assert counted.calls == 1


def test_train_and_enjoy_fail_loudly_when_the_zoo_bypasses_their_hooks(monkeypatch: pytest.MonkeyPatch) -> None:
    """A Zoo whose train()/enjoy() no longer build the replaced class/env raises, naming the name, instead of running plain."""
    import rl_zoo3.enjoy
    import rl_zoo3.train

    # Stand-ins for a release that builds its own manager / env: they return without calling the hooked names.
    monkeypatch.setattr(rl_zoo3.train, "train", lambda: None)
    bypassed = r"rl_zoo3\.train\.train\(\) finished without calling rl_zoo3\.train\.ExperimentManager"
    with pytest.raises(UnsupportedZooError, match=bypassed):
        cli_main(["train", "--algo", "naf", "--env", "sb3_bnaf/VanDerPol-v0"])
    monkeypatch.setattr(rl_zoo3.enjoy, "enjoy", lambda: None)
    bypassed = r"rl_zoo3\.enjoy\.enjoy\(\) finished without calling rl_zoo3\.enjoy\.create_test_env"
    with pytest.raises(UnsupportedZooError, match=bypassed):
        cli_main(["enjoy", "--algo", "naf", "--env", "sb3_bnaf/VanDerPol-v0"])
    # A release that imports ExperimentManager under another name: refused before anything runs.
    monkeypatch.setattr(rl_zoo3.train, "ExperimentManager", object)
    with pytest.raises(UnsupportedZooError, match=r"rl_zoo3\.train\.ExperimentManager is <class 'object'>"):
        cli_main(["train", "--algo", "naf", "--env", "sb3_bnaf/VanDerPol-v0"])


# ======================================================================== the improved presets (issue #17)
IMPROVED_FILES = sorted((hyperparams_folder() / "improved").glob("*.yml"))
#: The keys a preset may change or add to the authors' entry: the options beyond the paper.
OPTION_KEYS = {
    "model_actions", "model_states", "target_value_max", "centre_penalty", "centre_penalty_start", "centre_smoothness",
    "hjb_weight", "n_steps", "noise_greedy_every", "noise_final_factor", "gradient_steps", "learning_rate",
    "model_selection_every",
}  # fmt: skip
#: The option keys that the algorithm keeps as attributes of the same name.
MODEL_ATTRIBUTE_KEYS = {
    "model_actions", "model_states", "target_value_max", "centre_penalty", "centre_penalty_start", "centre_smoothness",
    "model_selection_every",
}  # fmt: skip
#: The policy keywords a preset may change or add to the authors' policy_kwargs: the options beyond the paper.
POLICY_OPTION_KEYS = {"keep_best_greedy", "n_value_networks", "average_tau", "scale_time", "create_graph", "activation_fn"}


def test_the_improved_presets_are_there() -> None:
    # Keeps the test below from running on nothing.
    assert [path.name for path in IMPROVED_FILES] == ["bnaf.yml", "gb_bnaf.yml", "naf.yml"]


@pytest.mark.parametrize("conf", IMPROVED_FILES, ids=lambda p: p.name)
def test_an_improved_preset_is_the_authors_entry_plus_options(tmp_path: Path, conf: Path) -> None:
    """Each entry is hyperparams/<algo>.yml's entry with options beyond the paper on top, and builds its model."""
    algo = conf.stem
    authors = yaml.safe_load((hyperparams_folder() / f"{algo}.yml").read_text())
    for env_id, entry in yaml.safe_load(conf.read_text()).items():
        changed = {key for key in {*entry, *authors[env_id]} if entry.get(key) != authors[env_id].get(key)}
        # The Zoo evaluates policy_kwargs with torch's nn in scope (an activation is nn.<name>).
        ours, theirs = (eval(e.get("policy_kwargs", "dict()"), {"dict": dict, "nn": th.nn}) for e in (entry, authors[env_id]))
        changed_policy = {key for key in {*ours, *theirs} if ours.get(key) != theirs.get(key)}
        assert changed_policy <= POLICY_OPTION_KEYS, changed_policy
        assert changed and changed - {"policy_kwargs"} <= OPTION_KEYS, changed
        model, _ = ExperimentManager(
            argparse.Namespace(), algo, env_id, str(tmp_path), eval_freq=-1, config=str(conf)
        ).setup_experiment()
        assert type(model) is ALGO_CLASSES[algo]
        for key in changed & MODEL_ATTRIBUTE_KEYS:
            assert getattr(model, key) == entry[key]
        if "noise_greedy_every" in changed:
            assert model.action_noise.greedy_every == entry["noise_greedy_every"]
        for key in changed_policy:
            assert getattr(model.policy, key) == ours[key]


def test_main_job_uses_an_improved_preset_where_there_is_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import sb3_bnaf.main_job as main_job

    assert main_job.improved_preset("gb_bnaf") is None  # none chosen for GB-BNAF on Van der Pol
    assert main_job.improved_preset("bnaf") == hyperparams_folder() / "improved" / "bnaf.yml"
    assert main_job.improved_preset("bnaf", "sb3_bnaf/TargetProblem-v0") is None  # no entry for that problem
    folder = tmp_path / "hyperparams"
    (folder / "improved").mkdir(parents=True)
    (folder / "improved" / "gb_bnaf.yml").write_text("sb3_bnaf/VanDerPol-v0:\n  n_timesteps: 10\n")
    monkeypatch.setattr(main_job, "hyperparams_folder", lambda: folder)
    preset = main_job.improved_preset()
    assert preset == folder / "improved" / "gb_bnaf.yml"
    arguments = main_job.zoo_arguments(3, 0, "logs", preset)
    assert arguments[:2] == ["--conf-file", str(preset)] and "--conf-file" not in main_job.zoo_arguments(3, 0, "logs")
    assert main_job.settings_line(preset).startswith("Settings: the improved preset improved/gb_bnaf.yml")
