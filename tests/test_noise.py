"""The authors' decaying Ornstein-Uhlenbeck noise."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from stable_baselines3.common.env_util import make_vec_env

# Theorem 3's problem of test_learning: episodes of 10 steps (importing it registers the ids).
from test_learning import INTERIOR_ID as SHORT

from sb3_bnaf import NAF, DecayingOrnsteinUhlenbeckNoise


def test_ou_recursion_and_linear_decay_to_the_floor():
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=2, sigma=0.3, theta=0.15, decay_episodes=10)
    np.random.seed(0)
    draws = np.random.normal(size=(3, 2))
    np.random.seed(0)
    xi = np.zeros(2)
    for i in range(3):
        xi = xi + 0.15 * (0 - xi) * 1.0 + 0.3 * draws[i]  # the OU recursion, Δ = 1
        np.testing.assert_allclose(noise(), xi)
    factors = []
    for _ in range(15):
        noise()
        noise.reset()
        factors.append(noise.factor)
    # Falls by 0.99 / 10 per finished episode, then stays at 0.01.
    np.testing.assert_allclose(factors[:10], 1 - 0.099 * np.arange(1, 11))
    np.testing.assert_allclose(factors[10:], 0.01)
    np.random.seed(1)
    first = noise() / noise.factor
    np.random.seed(1)
    np.testing.assert_allclose(first, 0.3 * np.random.normal(size=2))  # restarted from zero


def test_every_kth_episode_without_noise_and_the_others_unchanged():
    plain = DecayingOrnsteinUhlenbeckNoise(action_dim=1, sigma=0.3, decay_episodes=10)
    greedy = DecayingOrnsteinUhlenbeckNoise(action_dim=1, sigma=0.3, decay_episodes=10, greedy_every=3)
    episodes = []
    for noise in (plain, greedy):
        np.random.seed(0)
        draws = []
        for _ in range(7):
            draws.append([noise()[0] for _ in range(4)])
            noise.reset()
        episodes.append(np.array(draws))
    quiet = [2, 5]  # the 3rd and the 6th episode
    assert np.all(episodes[1][quiet] == 0) and np.all(episodes[0][quiet] != 0)
    loud = [0, 1, 3, 4, 6]  # the same noise as without the option: the process ran through the quiet ones
    np.testing.assert_array_equal(episodes[1][loud], episodes[0][loud])
    assert greedy.episodes == plain.episodes == 7 and greedy.factor == plain.factor  # the decay counts them too
    assert DecayingOrnsteinUhlenbeckNoise(action_dim=1).greedy_every == 0  # off by default


def test_a_reset_without_steps_is_not_an_episode():
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=4)
    noise.reset()  # SB3 resets the noise when learn() starts
    assert noise.episodes == 0 and noise.factor == 1.0
    noise()
    noise.reset()
    noise.reset()
    assert noise.episodes == 1


def test_vectorized_copies_share_the_episode_count_but_not_the_process():
    vectorized = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=8).vectorized(3)
    samples = vectorized()
    assert samples.shape == (3, 1) and len(set(samples[:, 0])) == 3
    vectorized.reset([0])
    vectorized.reset([2])
    assert all(n.episodes == 2 for n in vectorized.noises)
    assert vectorized.noises[1].noise_prev[0] != 0 and vectorized.noises[0].noise_prev[0] == 0


def test_a_deep_copy_counts_its_own_episodes():
    original = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=8)
    original()
    original.reset()
    clone = copy.deepcopy(original)  # e.g. the noise of a second model
    for _ in range(3):
        clone()
        clone.reset()
    assert (original.episodes, clone.episodes) == (1, 4)
    # A deep copy of vectorised copies keeps their sharing among themselves, not with the source.
    vectorized = original.vectorized(2)
    twin = copy.deepcopy(vectorized)
    twin()
    twin.reset([0])
    assert [n.episodes for n in twin.noises] == [2, 2] and [n.episodes for n in vectorized.noises] == [1, 1]


class RecordingNoise(DecayingOrnsteinUhlenbeckNoise):
    """Records every draw (the factor and the scaled noise)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.draws = []

    def __call__(self):
        value = super().__call__()
        self.draws.append((self.factor, *value))
        return value


def noise_sequence(chunks, n_envs=1):
    """The noise an NAF run draws in ``learn`` calls of ``chunks`` steps (no updates: learning starts later)."""
    env = make_vec_env(SHORT, n_envs=n_envs)
    noise = RecordingNoise(action_dim=1, decay_episodes=200)
    model = NAF("MlpPolicy", env, action_noise=noise, learning_starts=10**7, seed=3, policy_kwargs=dict(net_arch=[8]))
    for i, steps in enumerate(chunks):
        model.learn(steps, reset_num_timesteps=i == 0)
    noises = model.action_noise.noises if n_envs > 1 else [model.action_noise]
    draws = np.concatenate([n.draws for n in noises])  # each copy of a vectorised noise records its own
    return draws, [n.episodes for n in noises], model.replay_buffer.actions[: model.replay_buffer.pos].copy()


@pytest.mark.parametrize(
    "chunks",
    [
        [30 * 10] * 10,  # 10 chunks of 30 episodes of 10 steps
        [304, 299, 3, 300, 600, 1494],  # chunks that end inside episodes
    ],
)
def test_chunked_learning_draws_the_noise_of_one_learn_call(chunks):
    whole, whole_episodes, whole_actions = noise_sequence([3000])
    parts, parts_episodes, parts_actions = noise_sequence(chunks)
    assert whole_episodes == parts_episodes == [300]
    assert whole[-1, 0] == pytest.approx(0.01)  # the decay reached its floor after 200 episodes
    np.testing.assert_array_equal(parts, whole)
    np.testing.assert_array_equal(parts_actions, whole_actions)


def test_chunked_learning_with_several_envs_counts_every_finished_episode():
    whole, whole_episodes, _ = noise_sequence([2 * 1000], n_envs=2)
    parts, parts_episodes, _ = noise_sequence([2 * 333, 2 * 333, 2 * 334], n_envs=2)
    assert whole_episodes == parts_episodes == [200, 200]  # shared: the total over both environments
    assert len(parts) == len(whole) == 2 * 1000
    np.testing.assert_array_equal(parts, whole)
    # The last draw of each copy comes after 99 episodes of each environment: 198 in all.
    assert whole[-1, 0] == pytest.approx(1 - 198 * 0.99 / 200)
    np.testing.assert_allclose(parts[:, 0], whole[:, 0])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(sigma=-0.1), "sigma"),
        (dict(decay_episodes=0), "decay_episodes"),
        (dict(final_factor=2.0), "final_factor"),
        (dict(theta=-1.0), "theta"),
        (dict(greedy_every=-1), "greedy_every must be an integer >= 0"),
        (dict(greedy_every=2.5), "greedy_every must be an integer >= 0"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        DecayingOrnsteinUhlenbeckNoise(action_dim=1, **kwargs)
    with pytest.raises(ValueError, match="action_dim"):
        DecayingOrnsteinUhlenbeckNoise()
