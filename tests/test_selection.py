"""keep_best_greedy: the best network of the noise-free training episodes is the deployed policy (issue #17)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import VecNormalize

from sb3_bnaf import BNAF, GBBNAF, NAF, DecayingOrnsteinUhlenbeckNoise
from sb3_bnaf.common.evaluation import greedy_return
from sb3_bnaf.common.selection import GreedyEpisodeSelection

ENV_ID = "sb3_bnaf/VanDerPol-v0"
STEPS = 110  # Van der Pol's steps per episode
LEARNING_STARTS = 128  # after the second episode has started: that quiet episode is random, not scored


def _trained(algo: type, episodes: int, greedy_every: int, seed: int = 0, **kwargs: object) -> tuple[object, list[float]]:
    env = Monitor(gym.make(ENV_ID))
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=episodes, greedy_every=greedy_every)
    model = algo(
        "MlpPolicy",
        env,
        action_noise=noise,
        seed=seed,
        learning_starts=LEARNING_STARTS,
        batch_size=64,
        **{"policy_kwargs": dict(net_arch=[32, 32], keep_best_greedy=True), **kwargs},
    )
    model.learn(STEPS * episodes)
    return model, env.get_episode_rewards()


@pytest.mark.parametrize("algo", [NAF, BNAF])
def test_the_deployed_policy_is_the_best_noise_free_episode(algo: type) -> None:
    """Its greedy return is the best return of the quiet episodes played after learning started."""
    greedy_every, episodes = 2, 8
    model, returns = _trained(algo, episodes, greedy_every)
    # Episode i (from 0) is quiet where (i + 1) % k == 0; it is scored if it starts once training has.
    scored = [returns[i] for i in range(episodes) if (i + 1) % greedy_every == 0 and i * STEPS >= LEARNING_STARTS]
    assert len(scored) == 3 and len(set(scored)) == 3  # three different quiet returns: a choice was made
    best = max(scored)
    # The best copy's own greedy episode gives the return that episode had: the copy played it frozen,
    # while the online network trained on.
    assert greedy_return(model, ENV_ID) == pytest.approx(best, rel=1e-6)
    assert model.policy.best_greedy_return.item() == pytest.approx(best, rel=1e-5)  # float32 rewards summed
    # The rollouts act with the online network; deterministic predictions with the kept copy.
    policy = model.policy
    assert policy.playing_net(False) is policy.q_net and policy.playing_net(True) is policy.q_net_best
    obs, _ = gym.make(ENV_ID).reset()
    online, _ = model.predict(obs, deterministic=False)
    assert not np.allclose(online, model.predict(obs, deterministic=True)[0])  # two networks


def test_the_kept_network_is_saved_and_loaded(tmp_path) -> None:
    model, _ = _trained(NAF, 6, 3)
    model.save(tmp_path / "model.zip")
    loaded = NAF.load(tmp_path / "model.zip")
    assert loaded.policy.best_greedy_return.item() == model.policy.best_greedy_return.item() > -np.inf
    assert greedy_return(loaded, ENV_ID) == greedy_return(model, ENV_ID)


def test_before_any_scored_episode_the_policy_acts_with_the_online_network() -> None:
    model = NAF("MlpPolicy", ENV_ID, policy_kwargs=dict(keep_best_greedy=True))
    assert model.policy.best_greedy_return.item() == -np.inf
    assert model.policy.playing_net(True) is model.policy.q_net
    # Off (the default), the policy's saved state is what it was before the option existed.
    keys = NAF("MlpPolicy", ENV_ID).policy.state_dict()
    assert not [key for key in keys if key.startswith(("q_net_best", "q_net_candidate", "best_greedy_return"))]
    assert {key for key in model.policy.state_dict() if key.startswith("best_greedy")} == {"best_greedy_return"}


def test_keep_best_greedy_errors() -> None:
    with pytest.raises(ValueError, match="keep_best_greedy must be True or False"):
        NAF("MlpPolicy", ENV_ID, policy_kwargs=dict(keep_best_greedy="yes"))
    for noise in (None, DecayingOrnsteinUhlenbeckNoise(action_dim=1, greedy_every=0)):
        model = NAF("MlpPolicy", ENV_ID, action_noise=noise, policy_kwargs=dict(keep_best_greedy=True))
        with pytest.raises(ValueError, match="noise_greedy_every"):
            model.learn(10)
    two = NAF(
        "MlpPolicy",
        make_vec_env(ENV_ID, n_envs=2),
        action_noise=DecayingOrnsteinUhlenbeckNoise(action_dim=1, greedy_every=2),
        policy_kwargs=dict(keep_best_greedy=True),
    )
    with pytest.raises(ValueError, match="n_envs must be 1, got 2"):
        two.learn(10)


class _Noise:
    """What GreedyEpisodeSelection reads of the noise: whether an episode starts and whether it is quiet."""

    at_episode_start = True
    greedy_episode = True


def test_the_kept_copy_is_the_best_one_not_the_last() -> None:
    """Quiet episodes returning -1, -3, -2: the copy of the first is kept, and its return."""

    policy = NAF("MlpPolicy", ENV_ID, policy_kwargs=dict(net_arch=[8], keep_best_greedy=True)).policy
    selection, noise = GreedyEpisodeSelection(policy), _Noise()
    bias = list(policy.q_net.parameters())[-1]
    for marker, episode_return in ((1.0, -1.0), (3.0, -3.0), (2.0, -2.0)):
        with th.no_grad():
            bias.fill_(marker)  # tells the copies apart
        noise.at_episode_start = True
        selection.before_action(noise, learning_started=True)
        assert policy.playing_net(False) is policy.q_net_candidate
        noise.at_episode_start = False
        with th.no_grad():
            bias.fill_(-marker)  # the online network trains on: the candidate must not follow
        selection.before_action(noise, learning_started=True)
        selection.after_step(np.array([episode_return / 2]), np.array([False]))
        selection.after_step(np.array([episode_return / 2]), np.array([True]))
        assert policy.playing_net(False) is policy.q_net
    assert policy.best_greedy_return.item() == -1.0
    assert th.all(list(policy.q_net_best.parameters())[-1] == 1.0)


def test_a_learn_that_ends_inside_a_quiet_episode_acts_online_after_it() -> None:
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=10, greedy_every=2)
    model = NAF("MlpPolicy", ENV_ID, action_noise=noise, learning_starts=64, batch_size=64,
                policy_kwargs=dict(net_arch=[16], keep_best_greedy=True))  # fmt: skip
    model.learn(STEPS + 20)  # stops 20 steps into the second episode, a quiet one
    assert model._greedy_selection.playing and model.policy.playing_net(False) is model.policy.q_net
    model.learn(STEPS - 20, reset_num_timesteps=False)  # the rest of it: played and scored as one episode
    assert model.policy.best_greedy_return.item() > -np.inf


def test_model_selection_trains_the_same_run_and_deploys_a_better_copy(tmp_path) -> None:
    """model_selection_every: the online network is the run's without it; the kept copy's return is exact and higher."""
    quiet_only, scored = (_trained(NAF, 8, 2, model_selection_every=every)[0] for every in (0, 10))
    for online, same in zip(quiet_only.policy.q_net.parameters(), scored.policy.q_net.parameters()):
        assert th.equal(online, same)  # the scoring episodes neither train nor draw from a random generator
    best = scored.policy.best_greedy_return.item()
    assert best > quiet_only.policy.best_greedy_return.item() + 1.0  # measured: -1.69 against -7.25
    assert greedy_return(scored, ENV_ID) == best  # the scored copy is deployed: the same actions, the same return
    scored.save(tmp_path / "model.zip")
    loaded = NAF.load(tmp_path / "model.zip")
    assert loaded.model_selection_every == 10 and greedy_return(loaded, ENV_ID) == best


def test_model_selection_on_the_gradient_based_centre() -> None:
    """GB-BNAF's greedy action (autograd through V, with create_graph): the same training, the scored return deployed."""
    quiet_only, scored = (
        _trained(GBBNAF, 6, 2, model_selection_every=every, policy_kwargs=dict(net_arch=[32, 32], keep_best_greedy=True,
                 create_graph=True, activation_fn=th.nn.Tanh))[0]
        for every in (0, 10)
    )  # fmt: skip
    for online, same in zip(quiet_only.policy.q_net.parameters(), scored.policy.q_net.parameters()):
        assert th.equal(online, same)
    assert scored.policy.best_greedy_return.item() >= quiet_only.policy.best_greedy_return.item()
    assert greedy_return(scored, ENV_ID) == scored.policy.best_greedy_return.item()


def test_model_selection_errors() -> None:
    for every in (-1, 2.5, True):
        with pytest.raises(ValueError, match="model_selection_every must be an integer >= 0"):
            NAF("MlpPolicy", ENV_ID, model_selection_every=every)
    with pytest.raises(ValueError, match=r"needs policy_kwargs=dict\(keep_best_greedy=True\)"):
        NAF("MlpPolicy", ENV_ID, model_selection_every=5)
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, greedy_every=2)
    normalised = NAF("MlpPolicy", VecNormalize(make_vec_env(ENV_ID)), action_noise=noise, model_selection_every=5,
                     policy_kwargs=dict(keep_best_greedy=True))  # fmt: skip
    with pytest.raises(ValueError, match="without VecNormalize's statistics"):
        normalised.learn(10)
    rescaled = gym.wrappers.TransformReward(gym.make(ENV_ID), lambda reward: 10 * reward)  # the same spaces, another problem
    wrapped = NAF("MlpPolicy", rescaled, action_noise=noise, model_selection_every=5,
                  policy_kwargs=dict(keep_best_greedy=True))  # fmt: skip
    with pytest.raises(ValueError, match=r"without the wrappers \['TransformReward'\]"):
        wrapped.learn(10)
    gym_pendulum = NAF("MlpPolicy", "Pendulum-v1", action_noise=noise, model_selection_every=5,
                       policy_kwargs=dict(keep_best_greedy=True))  # fmt: skip
    with pytest.raises(ValueError, match="the environment has no problem"):  # a random initial state: no exact score
        gym_pendulum.learn(10)


@pytest.mark.parametrize(("train_freq", "scored"), [(1, [130, 140, 150, 160]), (4, [132, 140, 152, 160])])
def test_model_selection_scores_at_the_first_update_after_each_multiple_of_k(
    monkeypatch: pytest.MonkeyPatch, train_freq: int, scored: list[int]
) -> None:
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, greedy_every=2)
    model = NAF("MlpPolicy", ENV_ID, action_noise=noise, model_selection_every=10, policy_kwargs=dict(keep_best_greedy=True))
    selection, calls = model._model_selection, []
    selection.bind(model.env, None)
    monkeypatch.setattr("sb3_bnaf.common.selection.greedy_return", lambda policy, env: calls.append(step) or -1.0)
    for step in range(128, 161, train_freq):  # the updates of a run from learning_starts = 128
        selection.after_updates(step)
    assert calls == scored and model.policy.best_greedy_return.item() == -1.0
