"""The SB3 contract of NAF, BNAF, RB-BNAF and GB-BNAF: construction, learn, predict, save/load, VecEnvs."""

from __future__ import annotations

import runpy
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import KVWriter, Logger
from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import sb3_bnaf
from sb3_bnaf import BNAF, GBBNAF, NAF, RBBNAF, DecayingOrnsteinUhlenbeckNoise
from sb3_bnaf.bnaf.policies import BNAFPolicy
from sb3_bnaf.common.evaluation import greedy_return
from sb3_bnaf.gb_bnaf.policies import GBBNAFPolicy
from sb3_bnaf.naf.policies import NAFPolicy
from sb3_bnaf.rb_bnaf.policies import RBBNAFPolicy

ALGOS = [NAF, BNAF, RBBNAF, GBBNAF]
SMALL = dict(net_arch=[32, 32])
VDP = "sb3_bnaf/VanDerPol-v0"


def small_model(algo, env=VDP, **kwargs):
    kwargs.setdefault("policy_kwargs", dict(SMALL))
    kwargs.setdefault("batch_size", 32)
    return algo("MlpPolicy", env, **kwargs)


def test_policy_aliases_and_defaults():
    expected = {NAF: NAFPolicy, BNAF: BNAFPolicy, RBBNAF: RBBNAFPolicy, GBBNAF: GBBNAFPolicy}
    for algo, policy_class in expected.items():
        model = algo("MlpPolicy", VDP)
        assert type(model.policy) is policy_class
        assert (model.learning_rate, model.batch_size, model.tau, model.gamma) == (1e-3, 128, 0.01, 1.0)
        assert model.learning_starts == 128 and model.gradient_steps == 1
        assert model.policy.net_arch == [256, 128]
    # Which networks each variant has: V (+ centre) (+ L).
    assert NAF("MlpPolicy", VDP).q_net.mlp.num_nets == 3
    assert RBBNAF("MlpPolicy", VDP).q_net.mlp.num_nets == 2
    assert GBBNAF("MlpPolicy", VDP).q_net.mlp.num_nets == 1


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(batch_size=0), "batch_size"),
        (dict(tau=0.0), "tau"),
        (dict(tau=1.5), "tau"),
        (dict(gamma=-0.1), "gamma"),
        (dict(gamma=1.01), "gamma"),
        (dict(loss="l1"), "loss"),
        (dict(policy_kwargs=dict(squash="sigmoid")), "squash"),
    ],
)
def test_bad_hyperparameters_are_value_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        BNAF("MlpPolicy", VDP, **kwargs)


def test_torch_compile_without_a_compiler_is_a_value_error(monkeypatch):
    monkeypatch.setenv("CXX", "no-such-compiler")
    with pytest.raises(ValueError, match="torch_compile=True needs a C"):
        BNAF("MlpPolicy", VDP, torch_compile=True, device="cpu")


def test_non_box_action_space_is_a_value_error():
    for algo in ALGOS:
        with pytest.raises(ValueError, match="Box"):
            algo("MlpPolicy", "CartPole-v1")


def test_rb_and_gb_need_the_model_or_explicit_kwargs():
    with pytest.raises(ValueError, match="control_cost"):
        RBBNAF("MlpPolicy", "Pendulum-v1")
    with pytest.raises(ValueError, match="control_matrix"):
        GBBNAF("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(control_cost=0.1, dt_k=0.05))
    # Gymnasium's Pendulum-v1 has no time in its observation (cos, sin, thetadot).
    model = GBBNAF(
        "MlpPolicy",
        "Pendulum-v1",
        policy_kwargs=dict(control_cost=0.001, control_matrix=[[0.0], [0.0], [1.0]], dt_k=0.05, time_in_observation=False),
    )
    model.learn(200)
    model = RBBNAF("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(control_cost=0.001, dt_k=0.05))
    model.learn(200)


def test_rb_reads_r_and_dt_from_the_environment():
    model = RBBNAF("MlpPolicy", "sb3_bnaf/DubinsCar-v0", policy_kwargs=SMALL)
    env = model.get_env()
    assert model.policy.dt_k == pytest.approx(2 * np.pi / 63)
    assert model.policy.problem is env.get_attr("problem")[0]
    obs = th.zeros(1, 4)
    precision = model.policy.parts(obs).precision
    assert precision.item() == pytest.approx(0.05 * 2 * np.pi / 63, rel=1e-6)


@pytest.mark.parametrize("algo", [NAF, BNAF])
def test_naf_and_bnaf_run_on_any_box_env(algo):
    model = small_model(algo, "Pendulum-v1", learning_starts=50)
    model.learn(150)
    action, _ = model.predict(model.get_env().reset(), deterministic=True)
    assert action.shape == (1, 1) and np.all(np.abs(action) <= 2.0)


@pytest.mark.parametrize("algo", ALGOS)
def test_learn_predict_save_load_continue(algo, tmp_path):
    model = small_model(algo, seed=0, action_noise=DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=5))
    model.learn(300)
    assert model.num_timesteps == 300 and model._n_updates > 0
    obs = np.array([[0.0, 1.0, 0.0], [3.0, -0.5, 0.7]], dtype=np.float32)
    actions, _ = model.predict(obs, deterministic=True)
    assert actions.shape == (2, 1) and np.all(np.abs(actions) <= 1.0)
    model.save(tmp_path / "model")
    loaded = algo.load(tmp_path / "model")
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], actions)
    th.testing.assert_close(
        loaded.policy.q_values(th.as_tensor(obs), th.zeros(2, 1)), model.policy.q_values(th.as_tensor(obs), th.zeros(2, 1))
    )
    # Continue training on a new environment.
    loaded.set_env(make_vec_env(VDP, n_envs=1))
    loaded.learn(120, reset_num_timesteps=False)
    assert loaded.num_timesteps == 420


@pytest.mark.parametrize("algo", ALGOS)
def test_seeding_reproduces_a_short_run_exactly(algo):
    def run():
        model = small_model(algo, seed=7, action_noise=DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=3))
        model.learn(250)
        return [p.detach().clone() for p in model.policy.parameters()], greedy_return(model, VDP)

    (params_a, return_a), (params_b, return_b) = run(), run()
    assert return_a == return_b
    for a, b in zip(params_a, params_b):
        assert th.equal(a, b)


@pytest.mark.parametrize("vec_env_cls", [DummyVecEnv, SubprocVecEnv])
def test_vec_envs_with_several_envs(vec_env_cls):
    # A worker started from the forkserver has not imported sb3_bnaf: the "module:" prefix makes gymnasium do it.
    env = make_vec_env(f"sb3_bnaf:{VDP}", n_envs=2, vec_env_cls=vec_env_cls)
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=4)
    model = small_model(GBBNAF, env, action_noise=noise, learning_starts=64)
    model.learn(2 * 110 + 20)
    # Both environments finished an episode; their noise copies share the count.
    assert model.action_noise.noises[0].episodes == 2 == model.action_noise.noises[1].episodes
    assert model.action_noise.noises[0].factor == pytest.approx(1 - 2 * 0.99 / 4)
    env.close()


def test_sb3_noises_and_callbacks_and_logger():
    class Counter(BaseCallback):
        calls = 0

        def _on_step(self) -> bool:
            Counter.calls += 1
            return True

    noises = (NormalActionNoise(np.zeros(1), 0.1 * np.ones(1)), OrnsteinUhlenbeckActionNoise(np.zeros(1), 0.2 * np.ones(1)))
    for noise in noises:
        model = small_model(BNAF, action_noise=noise, learning_starts=40)
        model.learn(100, callback=Counter())
    assert Counter.calls == 200


def test_head_statistics_are_logged_with_every_dump():
    class Capture(KVWriter):
        def __init__(self) -> None:
            self.dumps: list[dict] = []

        def write(self, key_values, key_excluded, step=0) -> None:
            self.dumps.append(dict(key_values))

    capture = Capture()
    model = small_model(BNAF, learning_starts=40)
    model.set_logger(Logger(None, [capture]))
    computed = []
    record = model._record_head_statistics
    model._record_head_statistics = lambda parts: computed.append(1) or record(parts)
    model.learn(2 * 110 + 10, log_interval=1)  # two episodes end: two dumps
    assert len(capture.dumps) == 2
    assert len(computed) == 2 < model._n_updates  # computed per dump, not per update
    for logged in capture.dumps:
        for key in (
            "train/loss",
            "train/value_mean",
            "train/centre_gap",
            "train/precision_eig_min",
            "train/precision_eig_max",
        ):
            assert np.isfinite(logged[key])
        assert 0 < logged["train/precision_eig_min"] <= logged["train/precision_eig_max"]
    assert capture.dumps[0]["train/value_mean"] != capture.dumps[1]["train/value_mean"]  # recomputed, not stale


@pytest.mark.parametrize(
    "device", ["cpu", pytest.param("cuda", marks=pytest.mark.skipif(not th.cuda.is_available(), reason="no GPU"))]
)
def test_devices(device):
    for algo in ALGOS:
        model = small_model(algo, device=device, learning_starts=32)
        model.learn(64)
        assert all(p.device.type == device for p in model.policy.parameters())
        assert model.predict(np.zeros(3, dtype=np.float32), deterministic=True)[0].shape == (1,)


def test_float64_observations_are_cast_like_sb3_does():
    env = gym.make(VDP)
    space = gym.spaces.Box(-np.inf, np.inf, shape=(3,), dtype=np.float64)
    env = gym.wrappers.TransformObservation(env, lambda obs: obs.astype(np.float64), observation_space=space)
    model = small_model(BNAF, env, learning_starts=32)
    model.learn(64)


def test_importing_the_package_changes_no_multiprocessing_setting():
    script = "import multiprocessing.forkserver as f; import sb3_bnaf; print(f._forkserver._preload_modules)"
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.strip() in ("[]", "['__main__']"), result.stdout + result.stderr


def test_user_problem_in_subprocesses():
    """A problem made of lambdas reaches SubprocVecEnv workers and comes back (RB-BNAF reads it)."""
    from sb3_bnaf import ControlProblemEnv

    # The README's double integrator, a problem made of lambdas.
    problem = runpy.run_path(str(Path(__file__).resolve().parents[1] / "examples" / "double_integrator.py"))["problem"]
    env = SubprocVecEnv([lambda: ControlProblemEnv(problem)] * 2)
    model = small_model(RBBNAF, env, learning_starts=32)
    model.learn(80)
    assert model.policy.problem.name == "Double integrator" and model.policy.dt_k == pytest.approx(0.1)
    env.close()


def test_rb_and_gb_refuse_normalised_observations():
    from stable_baselines3.common.vec_env import VecNormalize

    for algo in (RBBNAF, GBBNAF):
        with pytest.raises(ValueError, match="normalise"):
            small_model(algo, VecNormalize(make_vec_env(VDP)))
    small_model(BNAF, VecNormalize(make_vec_env(VDP)))  # BNAF does not read the problem


def test_rb_and_gb_refuse_normalised_rewards():
    """P = r dt and mu~ = 1/2 r^-1 g^T grad_x V hold for the raw reward, not one divided by a running std."""
    from stable_baselines3.common.vec_env import VecNormalize

    for algo in (RBBNAF, GBBNAF):
        with pytest.raises(ValueError, match="norm_reward=False"):
            small_model(algo, VecNormalize(make_vec_env(VDP), norm_obs=False, norm_reward=True))
        small_model(algo, VecNormalize(make_vec_env(VDP), norm_obs=False, norm_reward=False))
    small_model(NAF, VecNormalize(make_vec_env(VDP), norm_obs=False, norm_reward=True))


class BatchNormExtractor(BaseFeaturesExtractor):
    """Batch norm of the observation: its running statistics move only in training mode."""

    def __init__(self, observation_space):
        super().__init__(observation_space, features_dim=observation_space.shape[0])
        self.norm = th.nn.BatchNorm1d(observation_space.shape[0])

    def forward(self, observations):
        return self.norm(observations)


@pytest.mark.parametrize("algo", [NAF, GBBNAF])
def test_a_batch_norm_extractor_trains_in_training_mode_and_its_target_follows(algo):
    policy_kwargs = dict(SMALL, features_extractor_class=BatchNormExtractor)
    model = small_model(algo, learning_starts=32, policy_kwargs=policy_kwargs, seed=0)
    model.learn(120)
    online = model.q_net.features_extractor.norm
    target = model.q_net_target.features_extractor.norm
    # The observations [t, x] have a mean far from BatchNorm's initial 0 (t alone averages about 1).
    assert online.running_mean.abs().max() > 0.1 and online.num_batches_tracked.item() > 0
    th.testing.assert_close(target.running_mean, online.running_mean)
    th.testing.assert_close(target.running_var, online.running_var)
    assert not target.training  # the target stays in evaluation mode, as in TD3
    action, _ = model.predict(model.env.reset(), deterministic=True)  # one observation: evaluation mode
    assert action.shape == (1, 1)


def test_nan_loss_is_an_error_not_silent():
    model = small_model(BNAF, learning_rate=1e12, learning_starts=32)
    with pytest.raises(FloatingPointError, match="learning_rate"):
        model.learn(3000)


def test_saved_model_refers_to_the_paper_problem(tmp_path):
    model = small_model(RBBNAF)
    model.save(tmp_path / "rb")
    loaded = RBBNAF.load(tmp_path / "rb")
    assert loaded.policy.problem is sb3_bnaf.problems.VAN_DER_POL


@pytest.mark.parametrize("create_graph", [False, True])
def test_gb_bnaf_trains_with_the_eager_loss_when_asked_to_compile(create_graph):
    """GB-BNAF's grad_x V inside the loss: the compiled loss was slower (and needed a process-wide switch)."""
    from sb3_bnaf.common.loss import bellman_loss

    with pytest.warns(UserWarning, match="torch_compile=True is not used"):
        model = GBBNAF(
            "MlpPolicy",
            VDP,
            seed=0,
            batch_size=32,
            torch_compile=True,
            policy_kwargs=dict(net_arch=[16, 16], create_graph=create_graph),
            device="cpu",
        )
    assert model._loss_function is bellman_loss and model._loss_and_gradients is None
    before = [p.detach().clone() for p in model.q_net.parameters()]
    model.learn(80)
    assert any(not th.equal(a, b) for a, b in zip(before, model.q_net.parameters()))
