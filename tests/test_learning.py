"""Learning measurably improves the greedy return (short runs, two seeds each).

Measured here (see the closing notes of the algorithms issue): on Van der Pol, RB-BNAF and GB-BNAF
improve clearly within 40 episodes, while NAF and BNAF, which must also learn P, first get worse
(greedy returns of -3 to -25 after 40 episodes from untrained returns of -0.6 to -4) and need
hundreds of episodes. All four learn Theorem 3's problem (10 steps an episode) within 200 episodes.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th

import sb3_bnaf  # noqa: F401  (registers the environments)
from sb3_bnaf import BNAF, GBBNAF, NAF, RBBNAF, ControlAffineProblem, DecayingOrnsteinUhlenbeckNoise, register_problem
from sb3_bnaf.common.evaluation import greedy_return

THEOREM3 = ControlAffineProblem(
    name="Theorem 3",
    horizon=1.0,
    low=[-1.0],
    high=[1.0],
    initial_state=[2.0],
    drift=lambda t, x, ops: ops.stack([0.0]),
    control_matrix=lambda t, x, ops: ops.matrix([[1.0]]),
    control_cost=1.0,
    terminal_reward=lambda x, ops: -(x[0] ** 2),
)
register_problem("sb3_bnaf_tests/Theorem3-v0", THEOREM3)


@pytest.fixture(autouse=True)
def one_thread():
    """Small networks: one thread is as fast and steadier on a busy machine (restored afterwards)."""
    threads = th.get_num_threads()
    th.set_num_threads(1)
    yield
    th.set_num_threads(threads)


def train(algo, env_id, seed, episodes, decay_episodes, **kwargs):
    k = gym.make(env_id).unwrapped.num_steps
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=decay_episodes)
    model = algo("MlpPolicy", env_id, action_noise=noise, seed=seed, policy_kwargs=dict(net_arch=[64, 64]), **kwargs)
    before = greedy_return(model, env_id)
    model.learn(k * episodes)
    return before, greedy_return(model, env_id)


@pytest.mark.parametrize("algo", [NAF, BNAF, RBBNAF, GBBNAF])
def test_all_four_learn_theorem3_problem(algo):
    # J* = -2 (u = -1 throughout: x(T) = 1, cost 1); random inits start near -4.
    optimum = -2.0
    for seed in (0, 1):
        before, after = train(algo, "sb3_bnaf_tests/Theorem3-v0", seed, episodes=200, decay_episodes=150)
        assert after > before + 0.8, (seed, before, after)
        assert after > optimum - 0.15, (seed, before, after)


@pytest.mark.parametrize("algo", [RBBNAF, GBBNAF])
def test_rb_and_gb_improve_van_der_pol_in_40_episodes(algo):
    returns = [
        train(algo, "sb3_bnaf/VanDerPol-v0", seed, episodes=40, decay_episodes=30, learning_rate=3e-3, tau=0.05)
        for seed in (0, 1)
    ]
    before, after = np.array(returns).T
    assert np.all(after > before + 3.0), returns  # untrained: -9 to -22 (the centre saturates at first)
    assert after.mean() > -2.5, returns
