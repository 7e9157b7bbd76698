"""The authors' decaying Ornstein-Uhlenbeck noise."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from stable_baselines3.common.noise import VectorizedActionNoise

from sb3_bnaf import DecayingOrnsteinUhlenbeckNoise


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


def test_a_reset_without_steps_is_not_an_episode():
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=4)
    noise.reset()  # SB3 resets the noise when learn() starts
    assert noise.episodes == 0 and noise.factor == 1.0
    noise()
    noise.reset()
    noise.reset()
    assert noise.episodes == 1


def test_vectorized_copies_share_the_episode_count_but_not_the_process():
    vectorized = VectorizedActionNoise(DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=8), n_envs=3)
    samples = vectorized()
    assert samples.shape == (3, 1) and len(set(samples[:, 0])) == 3
    vectorized.reset([0])
    vectorized.reset([2])
    assert all(n.episodes == 2 for n in vectorized.noises)
    assert vectorized.noises[1].noise_prev[0] != 0 and vectorized.noises[0].noise_prev[0] == 0
    clone = copy.deepcopy(vectorized.noises[0])
    clone()
    clone.reset()
    assert vectorized.noises[0].episodes == 3


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(sigma=-0.1), "sigma"),
        (dict(decay_episodes=0), "decay_episodes"),
        (dict(final_factor=2.0), "final_factor"),
        (dict(theta=-1.0), "theta"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        DecayingOrnsteinUhlenbeckNoise(action_dim=1, **kwargs)
    with pytest.raises(ValueError, match="action_dim"):
        DecayingOrnsteinUhlenbeckNoise()
