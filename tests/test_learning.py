"""Learning measurably improves the greedy return (short runs, two seeds each).

Measured here (see the closing notes of the algorithms issue): on Van der Pol, RB-BNAF and GB-BNAF
improve clearly within 40 episodes, while NAF and BNAF, which must also learn P, first get worse
(greedy returns of -3 to -25 after 40 episodes from untrained returns of -0.6 to -4) and need
hundreds of episodes. All four learn Theorem 3's problem (10 steps an episode) within 200 episodes.
"""

from __future__ import annotations

import gymnasium as gym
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
# From x(0) = 1 the optimal control is interior: u* = -x(0) / (1 + T) = -0.5 throughout (x' = u is
# integrated exactly, so this holds for the discretised problem too), J* = -(T u*^2 + (1 + T u*)^2)
# = -0.5. A control pinned at a bound scores -1 (u = -1: cost 1, x(T) = 0; u = 0 or +1: x(T)^2 >= 1).
register_problem("sb3_bnaf_tests/Theorem3Interior-v0", THEOREM3, initial_state=[1.0])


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


def theorem3_case(algo, env_id):
    return lambda seed, **kwargs: train(algo, env_id, seed, episodes=200, decay_episodes=150, **kwargs)


def van_der_pol_case(algo):
    return lambda seed, **kwargs: train(
        algo, "sb3_bnaf/VanDerPol-v0", seed, episodes=40, decay_episodes=30, **{"learning_rate": 3e-3, "tau": 0.05, **kwargs}
    )


#: Each learning test's training, by name: ``CASES[name](seed, **algo_kwargs) -> (before, after)``.
#: benchmarks/learning_test_spread.py runs them over many seeds, threads and CPU kernels.
CASES = {
    **{f"theorem3/{algo.__name__}": theorem3_case(algo, "sb3_bnaf_tests/Theorem3-v0") for algo in (NAF, BNAF, RBBNAF, GBBNAF)},
    **{
        f"theorem3_interior/{algo.__name__}": theorem3_case(algo, "sb3_bnaf_tests/Theorem3Interior-v0")
        for algo in (NAF, BNAF, RBBNAF, GBBNAF)
    },
    **{f"van_der_pol_40/{algo.__name__}": van_der_pol_case(algo) for algo in (RBBNAF, GBBNAF)},
}
THRESHOLDS = dict.fromkeys(CASES, "tbd")
