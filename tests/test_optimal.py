"""The optimal reference solver: replay exactness, quality, stored values, env settings, CLI."""

from __future__ import annotations

import math
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sb3_bnaf  # noqa: F401  (registers the environments)
from sb3_bnaf import optimal
from sb3_bnaf.optimal import NOTES_VALUES, OptimalSolution, plot_solution, reference_entry, reference_value, solve

PENDULUM = "sb3_bnaf/Pendulum-v0"
VAN_DER_POL = "sb3_bnaf/VanDerPol-v0"
TARGET = "sb3_bnaf/TargetProblem-v0"


def replay(env_id: str, controls: np.ndarray, **env_kwargs) -> tuple[float, np.ndarray]:
    """The return and the visited states of ``controls`` stepped through ``gym.make(env_id)``."""
    env = gym.make(env_id, **env_kwargs)
    obs, _ = env.reset(seed=0)
    total, states = 0.0, [obs[1:]]
    for i, u in enumerate(controls):
        obs, reward, terminated, truncated, _ = env.step(np.asarray(u, dtype=np.float64))
        total += reward
        states.append(obs[1:])
        assert not truncated
        assert terminated == (i == len(controls) - 1)
    env.close()
    return total, np.asarray(states)


@pytest.fixture(scope="module")
def pendulum() -> OptimalSolution:
    return solve(PENDULUM)


@pytest.fixture(scope="module")
def target() -> OptimalSolution:
    return solve(TARGET)


@pytest.fixture(scope="module")
def coarse_pendulum() -> OptimalSolution:
    # A short problem (k = 20, Euler): cheap, and not the default discretisation.
    return solve(PENDULUM, dt=0.25, integrator="euler", substeps=1)


def test_replay_returns_the_value(pendulum: OptimalSolution) -> None:
    value, states = replay(PENDULUM, pendulum.controls)
    assert value == pytest.approx(pendulum.value, abs=1e-6)
    # The observation is float32: the states agree to its precision.
    np.testing.assert_allclose(states, pendulum.states, rtol=1e-5, atol=1e-5)
    assert pendulum.controls.shape == (50, 1)
    assert pendulum.states.shape == (51, 2)
    np.testing.assert_allclose(pendulum.times, np.arange(51) * 0.1, atol=1e-12)
    assert np.all(pendulum.controls >= -2.0) and np.all(pendulum.controls <= 2.0)
    assert pendulum.env_id == PENDULUM and pendulum.env_kwargs == {}


def test_pendulum_reaches_the_notes_value(pendulum: OptimalSolution) -> None:
    assert pendulum.value >= NOTES_VALUES[PENDULUM] - 1e-3
    # It is the global stage that finds the basin: the DP rollout alone is already close.
    assert pendulum.history["dp_rollout"] >= NOTES_VALUES[PENDULUM] - 0.01


@pytest.mark.slow
def test_van_der_pol_reaches_the_notes_value() -> None:
    solution = solve(VAN_DER_POL)
    assert solution.value >= NOTES_VALUES[VAN_DER_POL] - 1e-3
    assert reference_value(VAN_DER_POL) - 1e-3 <= solution.value <= reference_value(VAN_DER_POL) + 1e-9
    value, _ = replay(VAN_DER_POL, solution.controls)
    assert value == pytest.approx(solution.value, abs=1e-6)


@pytest.mark.slow
def test_target_problem_multistart_reaches_the_notes_value(target: OptimalSolution) -> None:
    solution = target
    assert solution.controls.shape == (100, 2)
    assert solution.value >= NOTES_VALUES[TARGET] - 1e-3
    assert solution.value <= 0.0  # sigma <= 0 and the running cost is >= 0
    value, _ = replay(TARGET, solution.controls)
    assert value == pytest.approx(solution.value, abs=1e-6)


@pytest.mark.slow
def test_stored_value_agrees_with_a_fresh_solve(target: OptimalSolution) -> None:
    # The target problem is concave (linear dynamics, concave rewards): one optimum, which the
    # default solve and the stored thorough one both reach.
    assert reference_value(TARGET) == pytest.approx(target.value, abs=1e-6)


def test_stored_value_is_the_best_known(pendulum: OptimalSolution) -> None:
    # The stored value is the best found: a default solve may land in a worse basin, never in a
    # better one. Which basin the pendulum's DP rollouts reach depends on the machine's rounding:
    # on the 2-core AMD EPYC the defaults give the stored -0.032202 (benchmarks/results/optimal_speed.txt),
    # on the 2-core Intel Xeon with AVX-512 -0.037480, 5.3e-3 below it, also with torch's AVX2 kernels
    # (benchmarks/results/optimal_speed_intel_avx512.txt). So the bound is 6e-3 here; J* for a
    # report is the stored value, not a default solve.
    assert pendulum.value <= reference_value(PENDULUM) + 1e-9
    assert pendulum.value >= reference_value(PENDULUM) - 6e-3


@pytest.mark.parametrize("env_id", sorted(NOTES_VALUES))
def test_stored_values_are_complete(env_id: str) -> None:
    entry = reference_entry(env_id)
    assert entry["value"] == reference_value(env_id)
    assert entry["value"] >= NOTES_VALUES[env_id] - 1e-3
    assert entry["value"] <= 0.0
    assert entry["command"].startswith("python -m sb3_bnaf.optimal --env " + env_id)
    assert entry["method"] and entry["integrator"] == "rk4" and entry["substeps"] == 10
    env = gym.make(env_id).unwrapped
    assert entry["num_steps"] == env.num_steps and entry["dt"] == pytest.approx(env.dt_k)


def test_reference_value_of_an_unknown_id_names_the_known_ones() -> None:
    with pytest.raises(KeyError, match="sb3_bnaf/Pendulum-v0"):
        reference_value("sb3_bnaf/NoSuchProblem-v0")
    assert set(optimal.known_env_ids()) == set(NOTES_VALUES)


def test_env_kwargs_are_respected(coarse_pendulum: OptimalSolution) -> None:
    solution = coarse_pendulum
    assert solution.num_steps == 20 and solution.controls.shape == (20, 1) and solution.states.shape == (21, 2)
    assert solution.dt == pytest.approx(0.25) and solution.integrator == "euler" and solution.substeps == 1
    assert solution.env_kwargs == {"dt": 0.25, "integrator": "euler", "substeps": 1}
    value, _ = replay(PENDULUM, solution.controls, dt=0.25, integrator="euler", substeps=1)
    assert value == pytest.approx(solution.value, abs=1e-6)
    # The same controls give another return with RK4: the integrator setting matters.
    other, _ = replay(PENDULUM, solution.controls, dt=0.25)
    assert abs(other - solution.value) > 1e-6


def test_env_instance_and_initial_state() -> None:
    env = gym.make(PENDULUM, dt=0.5, initial_state=[0.0, 0.0])
    solution = solve(env)
    assert solution.num_steps == 10
    np.testing.assert_array_equal(solution.initial_state, [0.0, 0.0])
    # Upright at rest is an equilibrium whose return, 0, is the best possible (J <= 0 here).
    assert solution.value == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(TypeError, match="env kwargs"):
        solve(env, dt=0.1)


def test_value_bounds_simple_policies(coarse_pendulum: OptimalSolution) -> None:
    kwargs = {"dt": 0.25, "integrator": "euler", "substeps": 1}
    k = coarse_pendulum.num_steps
    rng = np.random.default_rng(1)
    candidates = [np.zeros((k, 1)), np.full((k, 1), 2.0), np.full((k, 1), -2.0)]
    candidates += [rng.uniform(-2.0, 2.0, size=(k, 1)) for _ in range(5)]
    # A bang-bang pumping sequence, in phase with the swing: a reasonable heuristic policy.
    candidates.append(np.where(np.sin(np.arange(k) * 0.25 * math.sqrt(14.7)) > 0, 2.0, -2.0)[:, None])
    for controls in candidates:
        value, _ = replay(PENDULUM, controls, **kwargs)
        assert value <= coarse_pendulum.value + 1e-12
    # The same bound holds for many random sequences, evaluated in a batch.
    disc = optimal.Discretised(gym.make(PENDULUM, **kwargs).unwrapped.problem, 0.25, k, "euler", 1, np.array([math.pi, 0]))
    values, _ = disc.batch_returns(rng.uniform(-2.0, 2.0, size=(2000, k, 1)))
    assert np.max(values) <= coarse_pendulum.value + 1e-9


@pytest.mark.parametrize("env_id", [VAN_DER_POL, "sb3_bnaf/DubinsCar-v0", TARGET])
def test_gradient_matches_finite_differences(env_id: str) -> None:
    env = gym.make(env_id).unwrapped
    disc = optimal.Discretised(env.problem, env.dt_k, env.num_steps, env.integrator, env.substeps, env.initial_state)
    rng = np.random.default_rng(0)
    controls = rng.uniform(disc.low, disc.high, size=(disc.k, disc.m)) * 0.9
    value, grad, _ = disc.value_and_grad(controls)
    assert value == disc.simulate(controls)[0]
    direction = rng.normal(size=controls.shape)
    h = 1e-6
    finite = (disc.simulate(controls + h * direction)[0] - disc.simulate(controls - h * direction)[0]) / (2 * h)
    assert np.sum(grad * direction) == pytest.approx(finite, rel=1e-5, abs=1e-8)


def test_invalid_arguments() -> None:
    with pytest.raises(ValueError, match="method"):
        solve(PENDULUM, method="magic", dt=1.0)
    with pytest.raises(gym.error.Error):
        solve("sb3_bnaf/NoSuchProblem-v0")


def test_plot_solution_with_an_overlay(coarse_pendulum: OptimalSolution, tmp_path: Path) -> None:
    k = coarse_pendulum.num_steps
    extra = {
        "label": "zero control",
        "times": coarse_pendulum.times,
        "states": np.repeat(coarse_pendulum.states[:1], k + 1, axis=0),
        "controls": np.zeros((k, 1)),
        "value": -math.pi,
    }
    path = plot_solution(coarse_pendulum, tmp_path / "pendulum.png", extra=extra)
    assert path.exists() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plot_solution(coarse_pendulum, tmp_path / "plain.png").exists()


def test_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "out.png"
    assert optimal.main(["--env", PENDULUM, "--dt", "0.5", "--quiet", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "J* = " in out and "Pendulum" in out
    assert png.exists()
    with pytest.raises(SystemExit):
        # Values are stored per step dt, at the default integrator and sub-steps only (refused before solving).
        optimal.main(["--env", PENDULUM, "--integrator", "euler", "--write"])
    assert "--write stores values for the default integrator" in capsys.readouterr().err


def test_cli_effort_flags(capsys: pytest.CaptureFixture[str]) -> None:
    assert optimal.main(["--env", PENDULUM, "--dt", "0.5", "--quiet", "--dp-points", "41,61", "--max-iter", "20"]) == 0
    assert "DP on 41^2, 61^2 grids" in capsys.readouterr().out
    for bad in (["--dp-points", "41,x"], ["--dp-points", "2"], ["--max-iter", "0"]):
        with pytest.raises(SystemExit):
            optimal.main(["--env", PENDULUM, "--dt", "0.5", "--quiet", *bad])
        assert bad[0] in capsys.readouterr().err


def test_resampled_controls_keep_the_times_and_a_start_is_refined():
    from sb3_bnaf.optimal.solver import resample_controls

    coarse = np.array([[1.0], [2.0], [3.0]])
    np.testing.assert_array_equal(resample_controls(coarse, 0.2, 6, 0.1)[:, 0], [1, 1, 2, 2, 3, 3])
    np.testing.assert_array_equal(resample_controls(np.repeat(coarse, 2, axis=0), 0.1, 3, 0.2)[:, 0], [1, 2, 3])
    # A given initial guess that is already the optimum (Theorem 3's problem from 1: u = -1/2) is kept.
    from theorem3 import THEOREM3

    from sb3_bnaf import register_problem

    register_problem("sb3_bnaf_tests/StartsTheorem3-v0", THEOREM3, initial_state=[1.0])
    solution = solve("sb3_bnaf_tests/StartsTheorem3-v0", initial_guesses=[np.full((10, 1), -0.5)], dp_points=21)
    assert solution.value == pytest.approx(-0.5, abs=1e-9) and "1 given initial guess(es)" in solution.method
    with pytest.raises(ValueError, match="initial_guesses: each must have shape"):
        solve("sb3_bnaf_tests/StartsTheorem3-v0", initial_guesses=[np.zeros((3, 1))], dp_points=21)


def test_stored_values_at_other_steps():
    # The Δt sweep's J*(Δt), stored beside the defaults (python -m sb3_bnaf.optimal --env ID --dt X --write).
    for env_id in ("sb3_bnaf/VanDerPol-v0", "sb3_bnaf/Pendulum-v0"):
        for dt in (0.2, 0.05):
            entry = optimal.reference_entry(env_id, dt)
            assert f"--dt {dt}" in entry["command"] and entry["value"] <= 0
            assert optimal.reference_value(env_id, dt) == entry["value"]
    assert all(" dt=" not in env_id for env_id in optimal.known_env_ids())
    with pytest.raises(KeyError, match=re.escape("no stored optimal value for 'sb3_bnaf/VanDerPol-v0 dt=0.3'")):
        optimal.reference_value("sb3_bnaf/VanDerPol-v0", 0.3)
