"""The environment: the MDP (14)-(17), its spaces, its errors, rendering and registration."""

from __future__ import annotations

import gc
import math
import runpy
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import sb3_bnaf  # noqa: F401  (registers the paper's environment ids)
from sb3_bnaf.problems import PAPER_PROBLEMS, PENDULUM, TARGET_PROBLEM, VAN_DER_POL, ControlAffineProblem, ControlProblemEnv
from sb3_bnaf.problems.registration import register_problem, registered_problem
from sb3_bnaf.problems.render import render_state

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ENV_IDS = list(PAPER_PROBLEMS)
STEPS = {
    "sb3_bnaf/VanDerPol-v0": 110,
    "sb3_bnaf/Pendulum-v0": 50,
    "sb3_bnaf/DubinsCar-v0": 63,
    "sb3_bnaf/TargetProblem-v0": 100,
}
HORIZONS = {
    "sb3_bnaf/VanDerPol-v0": 11.0,
    "sb3_bnaf/Pendulum-v0": 5.0,
    "sb3_bnaf/DubinsCar-v0": 2 * math.pi,
    "sb3_bnaf/TargetProblem-v0": 10.0,
}


def run_episode(env: gym.Env, actions: np.ndarray) -> list[tuple]:
    env.reset(seed=0)
    return [env.step(a) for a in actions]


# ----------------------------------------------------------------------------- the MDP itself
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_episode_structure(env_id: str) -> None:
    env = gym.make(env_id)
    inner = env.unwrapped
    k = STEPS[env_id]
    assert inner.num_steps == k
    assert inner.dt_k == pytest.approx(HORIZONS[env_id] / k, rel=1e-15)
    if env_id == "sb3_bnaf/DubinsCar-v0":
        assert inner.dt_k == pytest.approx(2 * math.pi / 63, rel=1e-15)
    n, m = inner.problem.n, inner.problem.m
    assert env.observation_space.shape == (n + 1,) and env.observation_space.dtype == np.float32
    assert env.action_space.shape == (m,) and env.action_space.dtype == np.float32
    np.testing.assert_array_equal(env.action_space.low, inner.problem.low.astype(np.float32))
    np.testing.assert_array_equal(env.action_space.high, inner.problem.high.astype(np.float32))

    obs, info = env.reset(seed=1)
    assert obs.dtype == np.float32 and obs.shape == (n + 1,)
    np.testing.assert_array_equal(obs, np.array([0.0, *inner.problem.initial_state], dtype=np.float32))
    assert info == {}
    actions = np.random.default_rng(0).uniform(inner.problem.low, inner.problem.high, size=(k, m)).astype(np.float32)
    total = 0.0
    for i, action in enumerate(actions):
        t_before, x_before = inner.time, inner.state
        assert t_before == pytest.approx(i * inner.dt_k, rel=1e-12, abs=1e-15)
        obs, reward, terminated, truncated, info = env.step(action)
        assert obs.dtype == np.float32
        assert obs[0] == np.float32((i + 1) * inner.dt_k)
        np.testing.assert_array_equal(obs[1:], inner.state.astype(np.float32))
        assert truncated is False
        assert terminated is (i == k - 1)
        u = action.astype(np.float64)
        running = (
            float(inner.problem.q(t_before, x_before)) + float(u @ inner.problem.r(t_before, x_before) @ u)
        ) * inner.dt_k
        assert info["running_cost"] == pytest.approx(running, rel=1e-12)
        expected = -running
        if terminated:
            sigma = float(inner.problem.sigma(inner.state))
            assert info["terminal_reward"] == pytest.approx(sigma, rel=1e-12)
            expected += sigma
        else:
            assert "terminal_reward" not in info
        assert isinstance(reward, float) and reward == pytest.approx(expected, rel=1e-12, abs=1e-15)
        total += reward
    assert inner.time == pytest.approx(HORIZONS[env_id], rel=1e-12)
    # After termination the episode is over: stepping again is an error, reset starts a new one.
    with pytest.raises(RuntimeError, match="reset"):
        env.step(actions[0])
    obs, _ = env.reset()
    assert obs[0] == 0.0
    # A second episode with the same actions returns exactly the same (the MDP is deterministic).
    assert sum(step[1] for step in run_episode(env, actions)) == total


def test_stepping_before_reset_raises() -> None:
    env = ControlProblemEnv(VAN_DER_POL)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(1, dtype=np.float32))


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_actions_outside_u_are_clipped(env_id: str) -> None:
    problem = PAPER_PROBLEMS[env_id]
    rng = np.random.default_rng(1)
    wild = rng.uniform(-5, 5, size=(8, problem.m)).astype(np.float32)
    wild[0] = problem.high + 3.0  # surely above
    wild[1] = problem.low - 3.0  # surely below
    clipped = np.clip(wild, problem.low, problem.high).astype(np.float32)
    assert not np.array_equal(wild, clipped)
    a, b = ControlProblemEnv(problem), ControlProblemEnv(problem)
    for step_a, step_b in zip(run_episode(a, wild), run_episode(b, clipped)):
        np.testing.assert_array_equal(step_a[0], step_b[0])
        assert step_a[1:4] == step_b[1:4]
        assert step_a[4]["running_cost"] == step_b[4]["running_cost"]


def test_action_forms_for_one_control() -> None:
    """m = 1 accepts a float, a 0-d array, lists and float64 arrays, all the same as float32 (1,)."""
    results = []
    for action in (0.5, np.float64(0.5), np.array(0.5), [0.5], np.array([0.5]), np.array([0.5], dtype=np.float32)):
        env = ControlProblemEnv(PENDULUM)
        env.reset()
        results.append(env.step(action)[:2])
    for obs, reward in results[1:]:
        np.testing.assert_array_equal(obs, results[0][0])
        assert reward == results[0][1]


@pytest.mark.parametrize(
    "action",
    [
        np.array([np.nan], dtype=np.float32),
        np.array([np.inf], dtype=np.float32),
        np.array([-np.inf]),
        [math.nan],
        None,
    ],
)
def test_non_finite_actions_raise(action) -> None:
    env = ControlProblemEnv(VAN_DER_POL)
    env.reset()
    with pytest.raises(ValueError, match="action"):
        env.step(action)


@pytest.mark.parametrize(
    ("problem", "action"),
    [
        (VAN_DER_POL, np.zeros(2, dtype=np.float32)),
        (VAN_DER_POL, np.zeros((1, 1), dtype=np.float32)),
        (VAN_DER_POL, np.zeros(0, dtype=np.float32)),
        (VAN_DER_POL, "a"),
        (TARGET_PROBLEM, np.zeros(1, dtype=np.float32)),
        (TARGET_PROBLEM, 0.0),
        (TARGET_PROBLEM, np.zeros(3)),
    ],
)
def test_actions_of_wrong_shape_raise(problem: ControlAffineProblem, action) -> None:
    env = ControlProblemEnv(problem)
    env.reset()
    with pytest.raises(ValueError, match="action"):
        env.step(action)
    # A rejected action does not advance the episode.
    assert env.time == 0.0
    np.testing.assert_array_equal(env.state, problem.initial_state)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(dt=0.0), "dt"),
        (dict(dt=-0.1), "dt"),
        (dict(dt=5.01), "dt"),
        (dict(dt=math.nan), "dt"),
        (dict(dt="0.1"), "dt"),
        (dict(substeps=0), "substeps"),
        (dict(substeps=-3), "substeps"),
        (dict(substeps=2.5), "substeps"),
        (dict(substeps=2.0), "substeps"),
        (dict(substeps=True), "substeps"),
        (dict(integrator="rk45"), "integrator"),
        (dict(integrator=None), "integrator"),
        (dict(initial_state=[0.0]), "initial_state"),
        (dict(initial_state=[0.0, 0.0, 0.0]), "initial_state"),
        (dict(initial_state=[math.inf, 0.0]), "initial_state"),
        (dict(initial_state=["x", 0.0]), "initial_state"),
        (dict(render_mode="human"), "render_mode"),
        (dict(render_mode="ansi"), "render_mode"),
    ],
)
def test_bad_constructor_arguments_raise(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        ControlProblemEnv(PENDULUM, **kwargs)


def test_problem_must_be_a_control_affine_problem() -> None:
    with pytest.raises(TypeError, match="problem"):
        ControlProblemEnv("Pendulum")  # type: ignore[arg-type]


def test_dt_is_adjusted_so_the_horizon_is_exact() -> None:
    env = ControlProblemEnv(PENDULUM, dt=0.3)  # 5 / 0.3 = 16.7 -> 17 steps of 5/17
    assert env.num_steps == 17 and env.dt_k == pytest.approx(5 / 17, rel=1e-15)
    assert ControlProblemEnv(PENDULUM, dt=5.0).num_steps == 1
    assert ControlProblemEnv(PENDULUM, dt=np.float32(0.1)).num_steps == 50


def test_gym_make_passes_arguments() -> None:
    env = gym.make("sb3_bnaf/Pendulum-v0", dt=0.05, integrator="euler", substeps=2, initial_state=[0.5, 0.0])
    inner = env.unwrapped
    assert (inner.num_steps, inner.integrator, inner.substeps) == (100, "euler", 2)
    obs, _ = env.reset()
    np.testing.assert_array_equal(obs, np.array([0.0, 0.5, 0.0], dtype=np.float32))


def test_custom_initial_state_and_reset() -> None:
    env = ControlProblemEnv(VAN_DER_POL, initial_state=(0.5, -0.5))
    env.reset()
    env.step(np.ones(1, dtype=np.float32))
    assert not np.array_equal(env.state, [0.5, -0.5])
    env.reset()
    np.testing.assert_array_equal(env.state, [0.5, -0.5])
    assert env.time == 0.0
    np.testing.assert_array_equal(env.initial_state, [0.5, -0.5])


BLOW_UP = ControlAffineProblem(
    name="blow-up",
    horizon=10.0,
    low=[-1.0],
    high=[1.0],
    initial_state=[1e100],
    drift=lambda t, x, ops: ops.stack([x[0] * x[0]]),  # x' = x^2: 1e100 -> 1e200 -> inf
    control_matrix=lambda t, x, ops: ops.matrix([[1.0]]),
    control_cost=1.0,
    terminal_reward=lambda x, ops: -x[0],
)


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_diverging_state_raises_on_request_and_ends_the_episode() -> None:
    env = ControlProblemEnv(BLOW_UP, dt=1.0, integrator="euler", substeps=1, on_divergence="raise")
    env.reset()
    with pytest.raises(FloatingPointError, match="diverged"):
        for _ in range(10):
            env.step(np.zeros(1, dtype=np.float32))
    with pytest.raises(RuntimeError):
        env.step(np.zeros(1, dtype=np.float32))


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_diverging_state_terminates_the_episode_with_the_penalty_by_default() -> None:
    env = ControlProblemEnv(BLOW_UP, dt=1.0, integrator="euler", substeps=1, initial_state=[1e30], divergence_penalty=250.0)
    env.reset()
    # 1e30 -> 1e60 is finite in float64 but not in float32 (the observation's type): that step diverges.
    obs, reward, terminated, truncated, info = env.step(np.zeros(1, dtype=np.float32))
    assert (reward, terminated, truncated, info) == (-250.0, True, False, {"diverged": True, "divergence_penalty": 250.0})
    np.testing.assert_array_equal(obs, np.array([1.0, 1e30], dtype=np.float32))  # the last finite state
    with pytest.raises(RuntimeError):
        env.step(np.zeros(1, dtype=np.float32))
    env.reset()
    assert env.state[0] == 1e30


def test_van_der_pol_from_a_huge_state_overflows_into_a_terminated_episode() -> None:
    # The scalar integrator raised a bare OverflowError here before (x**2 of a huge float).
    env = gym.make("sb3_bnaf/VanDerPol-v0", initial_state=[50.0, 50.0])
    env.reset()
    obs, reward, terminated, _, info = env.step(np.ones(1, dtype=np.float32))
    assert terminated and info["diverged"] and reward == -1000.0 and np.all(np.isfinite(obs))
    raising = gym.make("sb3_bnaf/VanDerPol-v0", initial_state=[50.0, 50.0], on_divergence="raise")
    raising.reset()
    with pytest.raises(FloatingPointError, match="diverged"):
        raising.step(np.ones(1, dtype=np.float32))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(on_divergence="ignore"), "on_divergence"),
        (dict(divergence_penalty=-1.0), "divergence_penalty"),
        (dict(divergence_penalty=float("nan")), "divergence_penalty"),
    ],
)
def test_bad_divergence_settings(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        ControlProblemEnv(BLOW_UP, **kwargs)


# ------------------------------------------------------------------------------ env checkers
# The observation is unbounded (-inf, inf) and U is the paper's box: gymnasium's advice on both
# is expected and not a failure.
@pytest.mark.filterwarnings("ignore:.*Box observation space m:UserWarning")
@pytest.mark.filterwarnings("ignore:.*symmetric and normalized:UserWarning")
@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("render_mode", [None, "rgb_array"])
def test_gymnasium_env_checker(env_id: str, render_mode: str | None) -> None:
    env = gym.make(env_id, render_mode=render_mode)
    gym_check_env(env.unwrapped, skip_render_check=False)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_env_checker(env_id: str) -> None:
    gc.collect()  # an earlier test's garbage (an unclosed file's ResourceWarning) is not this test's warning
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sb3_check_env(ControlProblemEnv(PAPER_PROBLEMS[env_id]), warn=True)
    # SB3 warns (rather than fails) about spaces it cannot handle well. The only expected one is
    # its advice to normalise U to [-1, 1] for the pendulum and the car (the paper's U; SB3's
    # algorithms rescale actions themselves).
    messages = [str(w.message) for w in caught if "symmetric and normalized Box action space" not in str(w.message)]
    assert messages == []


# ----------------------------------------------------------------------------------- render
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_render_rgb_array(env_id: str) -> None:
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset()
    first = env.render()
    assert isinstance(first, np.ndarray) and first.dtype == np.uint8
    assert first.ndim == 3 and first.shape[2] == 3 and first.shape[0] >= 100 and first.shape[1] >= 100
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 2  # not a blank picture
    np.testing.assert_array_equal(env.render(), first)  # deterministic
    high = env.action_space.high
    for _ in range(5):
        env.step(high)
    moved = env.render()
    assert moved.shape == first.shape and not np.array_equal(moved, first)


@pytest.mark.parametrize("problem", list(PAPER_PROBLEMS.values()))
def test_render_state_shows_the_state_and_the_time(problem: ControlAffineProblem) -> None:
    x = np.array(problem.initial_state, dtype=np.float64)
    base = render_state(problem, 0.0, x)
    for j in range(min(problem.n, 4) if problem.render_kind != "pendulum" else 1):
        other = x.copy()
        other[j] += 0.7
        assert not np.array_equal(render_state(problem, 0.0, other), base), f"component {j} does not show"
    later = render_state(problem, 1.5, x)
    assert not np.array_equal(later, base)
    # Only the time label (top-left corner) changed.
    diff = np.argwhere(np.any(later != base, axis=-1))
    assert diff[:, 0].max() < 60 and diff[:, 1].max() < 200
    # Far outside the view: still a valid frame.
    far = render_state(problem, 0.0, x + 1e6)
    assert far.shape == base.shape and far.dtype == np.uint8
    # The state must have length n.
    with pytest.raises(ValueError, match="length"):
        render_state(problem, 0.0, np.zeros(problem.n + 1))


@pytest.mark.parametrize("n", [1, 2, 3])
def test_render_other_kinds(n: int) -> None:
    problem = ControlAffineProblem(
        name="other",
        horizon=1.0,
        low=[-1.0],
        high=[1.0],
        initial_state=[0.5] * n,
        drift=lambda t, x, ops: ops.stack([0.0] * len(x)),
        control_matrix=lambda t, x, ops: ops.matrix([[1.0]] + [[0.0]] * (len(x) - 1)),
        control_cost=1.0,
        terminal_reward=lambda x, ops: -(x[0] ** 2),
        render_kind="unknown kind",
    )
    frame = render_state(problem, 0.0, [0.5] * n)
    assert frame.dtype == np.uint8 and frame.shape[2] == 3
    assert not np.array_equal(render_state(problem, 0.0, [-0.5] * n), frame)


def test_render_without_render_mode_returns_none() -> None:
    env = ControlProblemEnv(PENDULUM)
    env.reset()
    assert env.render() is None


# ------------------------------------------------------------------- user-defined problems
def test_example_double_integrator(capsys: pytest.CaptureFixture[str]) -> None:
    namespace = runpy.run_path(str(EXAMPLES / "double_integrator.py"), run_name="__main__")
    out = capsys.readouterr().out
    # Zero control from z = (1, 0): the state stays at rest, J = sigma(z) = -1 - 0.
    assert float(out.strip().rsplit(" ", 1)[-1]) == pytest.approx(-1.0, abs=1e-6)
    env_id = "my_project/DoubleIntegrator-v0"
    assert env_id in gym.registry and registered_problem(env_id) is namespace["problem"]
    env = gym.make(env_id, dt=0.1)
    assert env.unwrapped.num_steps == 20 and env.observation_space.shape == (3,)
    # With u = 1 throughout: x2 = t, x1 = 1 + t^2 / 2 (RK4 is exact on polynomials of degree 2),
    # so x(2) = (3, 2), sigma = -13, and the control cost is 0.1 * 1^2 * T = 0.2: J = -13.2.
    steps = run_episode(env, np.ones((20, 1), dtype=np.float32))
    assert sum(s[1] for s in steps) == pytest.approx(-13.2, rel=1e-12)
    assert steps[-1][2] is True
    np.testing.assert_allclose(env.unwrapped.state, [3.0, 2.0], rtol=1e-12)


def test_register_problem_replaces_and_is_idempotent() -> None:
    register_problem("test_only/Pendulum-v0", PENDULUM)
    register_problem("test_only/Pendulum-v0", PENDULUM)  # no-op, no warning
    assert gym.make("test_only/Pendulum-v0").unwrapped.problem is PENDULUM
    register_problem("test_only/Pendulum-v0", VAN_DER_POL)
    assert gym.make("test_only/Pendulum-v0").unwrapped.problem is VAN_DER_POL
    del gym.registry["test_only/Pendulum-v0"]
