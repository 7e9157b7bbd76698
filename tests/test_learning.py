"""Learning measurably improves the greedy return (short runs, two seeds each), on any CPU.

A short learning run amplifies the rounding of the CPU's kernels into a different policy, so each
threshold sits with a margin below the worst outcome of seeds 0-9 measured at 1 and 2 torch threads
and with torch's AVX2 and non-vector ("default") kernels, by ``benchmarks/learning_test_spread.py``
(recorded in ``benchmarks/results/learning_spread.md``; rerun it after changing the training step).
A run with ``learning_rate=0`` keeps its untrained return and fails every test below.

On Van der Pol, RB-BNAF and GB-BNAF improve clearly within 40 episodes, while NAF and BNAF, which
must also learn P, first get worse and need hundreds of episodes. All four learn Theorem 3's
problem (10 steps an episode) within 200 episodes, from x(0) = 2, where u* = -1 is on the bound
(so a policy pinned at the bound also scores J*), and from x(0) = 1, where u* = -0.5 is interior
(a policy pinned at a bound scores -1 there, 0.5 below J*).
"""

from __future__ import annotations

import gymnasium as gym
import pytest
import torch as th
from theorem3 import THEOREM3

import sb3_bnaf  # noqa: F401  (registers the environments)
from sb3_bnaf import BNAF, GBBNAF, NAF, RBBNAF, DecayingOrnsteinUhlenbeckNoise, register_problem
from sb3_bnaf.common.evaluation import greedy_return

register_problem("sb3_bnaf_tests/Theorem3-v0", THEOREM3)
# From x(0) = 1 the optimal control is interior: u* = -x(0) / (1 + T) = -0.5 throughout (x' = u is
# integrated exactly, so this holds for the discretised problem too), J* = -(T u*^2 + (1 + T u*)^2)
# = -0.5. A control pinned at a bound scores -1 (u = -1: cost 1, x(T) = 0; u = 0 or +1: x(T)^2 >= 1).
INTERIOR_ID = "sb3_bnaf_tests/Theorem3Interior-v0"
register_problem(INTERIOR_ID, THEOREM3, initial_state=[1.0])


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
    **{f"theorem3_interior/{algo.__name__}": theorem3_case(algo, INTERIOR_ID) for algo in (NAF, BNAF, RBBNAF, GBBNAF)},
    **{f"van_der_pol_40/{algo.__name__}": van_der_pol_case(algo) for algo in (RBBNAF, GBBNAF)},
}

#: (J*, the largest gap to J* allowed after training, the smallest gain over the untrained return).
THEOREM3_TARGETS = {
    # Worst of 30 runs per algorithm (seeds 0-9 x 3 settings): -2.293 (BNAF), gain 1.05 (RB-BNAF).
    "theorem3": (-2.0, 0.45, 0.8),
    # Worst: -0.5155 (NAF), gain 0.198 (RB-BNAF). A control pinned at a bound scores -1.
    "theorem3_interior": (-0.5, 0.05, 0.1),
}
#: Van der Pol after 40 episodes: (seeds, the worst return allowed after training, the smallest gain).
#: Outcomes here spread widely with the CPU's rounding (GB-BNAF seed 7: -1.71 with AVX2 kernels, -4.54
#: without), so the floors sit well below the worst of seeds 0-9 in all settings (RB-BNAF -6.16,
#: GB-BNAF -4.54); the seeds are ones whose untrained return (-13 to -22) lies below the floor, so
#: that a run that does not learn fails.
VAN_DER_POL_TARGETS = {RBBNAF: ((0, 6), -8.0, 5.0), GBBNAF: ((0, 1), -6.0, 5.0)}
THRESHOLDS = {
    **{
        f"{problem}/{algo.__name__}": f"after > {optimum - gap:g}, gain > {gain:g} (seeds 0, 1)"
        for problem, (optimum, gap, gain) in THEOREM3_TARGETS.items()
        for algo in (NAF, BNAF, RBBNAF, GBBNAF)
    },
    **{
        f"van_der_pol_40/{algo.__name__}": f"after > {floor:g}, gain > {gain:g} (seeds {seeds[0]}, {seeds[1]})"
        for algo, (seeds, floor, gain) in VAN_DER_POL_TARGETS.items()
    },
}


@pytest.mark.parametrize("algo", [NAF, BNAF, RBBNAF, GBBNAF])
@pytest.mark.parametrize("problem", list(THEOREM3_TARGETS))
def test_all_four_learn_theorem3_problem(problem, algo):
    optimum, gap, gain = THEOREM3_TARGETS[problem]
    for seed in (0, 1):
        before, after = CASES[f"{problem}/{algo.__name__}"](seed)
        assert after > before + gain, (seed, before, after)
        assert after > optimum - gap, (seed, before, after)


@pytest.mark.parametrize("algo", list(VAN_DER_POL_TARGETS))
def test_rb_and_gb_improve_van_der_pol_in_40_episodes(algo):
    seeds, floor, gain = VAN_DER_POL_TARGETS[algo]
    for seed in seeds:
        before, after = CASES[f"van_der_pol_40/{algo.__name__}"](seed)
        assert after > before + gain, (seed, before, after)
        assert after > floor, (seed, before, after)
