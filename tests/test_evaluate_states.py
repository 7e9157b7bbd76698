"""python -m sb3_bnaf.evaluate_states on Theorem 3's problem from x(0) = 1, whose optima are known in closed form.

From x(0) = z' with |z'| <= 2 the optimum is u = -z'/2 throughout (x' = u is integrated exactly),
J*(z') = -z'^2 / 2. The optimal open-loop control from z = 1 (u = -1/2) replayed from z' returns
-1/4 - (z' - 1/2)^2.
"""

from __future__ import annotations

import csv

import gymnasium as gym
import numpy as np
import pytest
from theorem3 import THEOREM3

from sb3_bnaf import BNAF, register_problem
from sb3_bnaf.evaluate_states import heatmap, main, state_set
from sb3_bnaf.optimal.states import optimal_values

ENV_ID = "sb3_bnaf_tests/StatesTheorem3-v0"
register_problem(ENV_ID, THEOREM3, initial_state=[1.0])


def test_optimal_values_of_many_states_from_one_dynamic_programme():
    states = np.linspace(-1.5, 1.5, 7)[:, None]
    optima = optimal_values(ENV_ID, states)
    np.testing.assert_allclose(optima.values, -(states[:, 0] ** 2) / 2, atol=1e-7)
    np.testing.assert_allclose(optima.controls[:, :, 0], np.repeat(-states / 2, 10, axis=1), atol=1e-3)
    assert "one DP" in optima.method
    each = optimal_values(ENV_ID, states[::3], per_state=True)  # a full solve per state
    np.testing.assert_allclose(each.values, -(states[::3, 0] ** 2) / 2, atol=1e-7)
    assert "a solve() per state" in each.method


def test_state_set_box_grid_and_random():
    z, path = np.array([1.0, 0.0]), np.array([[1.0, 0.0], [0.0, 0.1], [-1.0, 0.0]])
    grid = state_set(z, path, 0.5, grid=3, random=None, seed=0)
    # span = (2, 0.25): the second component moves less than the floor.
    np.testing.assert_allclose(sorted(set(grid[:, 0])), [0.0, 1.0, 2.0])
    np.testing.assert_allclose(sorted(set(grid[:, 1])), [-0.125, 0.0, 0.125])
    drawn = state_set(z, path, 0.5, grid=None, random=20, seed=3)
    assert drawn.shape == (20, 2) and np.all(np.abs(drawn - z) <= [1.0, 0.125])
    np.testing.assert_array_equal(drawn, state_set(z, path, 0.5, grid=None, random=20, seed=3))
    with pytest.raises(ValueError, match="--grid must be >= 2"):
        state_set(z, path, 0.5, grid=1, random=None, seed=0)


def greedy_return_from(model: BNAF, x: float, **env_kwargs) -> float:
    env = gym.make(ENV_ID, initial_state=[x], **env_kwargs)
    obs, _ = env.reset()
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(model.predict(obs, deterministic=True)[0])
        total, done = total + float(reward), terminated or truncated
    env.close()
    return total


def test_command_against_closed_form_optima(tmp_path):
    model = BNAF("MlpPolicy", ENV_ID, seed=0, learning_starts=32, batch_size=32)
    model.learn(200)
    model.save(tmp_path / "model.zip")
    out = tmp_path / "out"
    assert (
        main(["--algo", "bnaf", "--env", ENV_ID, "--model", str(tmp_path / "model.zip"), "--grid", "5", "--out", str(out)])
        == 0
    )
    rows = list(csv.DictReader(open(out / "states.csv")))
    assert len(rows) == 5
    for row in rows:
        x = float(row["x1"])
        assert float(row["optimum"]) == pytest.approx(-(x**2) / 2, abs=1e-6)
        assert float(row["open_loop"]) == pytest.approx(-0.25 - (x - 0.5) ** 2, abs=1e-9)
        # The policy's return is its own greedy episode from x, and nothing beats the closed-form optimum.
        assert float(row["policy"]) == pytest.approx(greedy_return_from(model, x), abs=1e-6)
        assert float(row["policy"]) <= -(x**2) / 2 + 1e-9
    summary = (out / "summary.md").read_text()
    assert "| open loop (the optimal controls from z) | " in summary and "share within the target" in summary
    # Another step (the Δt sweep's models): 5 steps of 0.2, the same closed-form optimum.
    args = ["--algo", "bnaf", "--env", ENV_ID, "--model", str(tmp_path / "model.zip"), "--grid", "3", "--out", str(out)]
    assert main([*args, "--dt", "0.2"]) == 0
    assert "(Δt = 0.2)" in (out / "summary.md").read_text()
    for row in csv.DictReader(open(out / "states.csv")):
        x = float(row["x1"])
        assert float(row["optimum"]) == pytest.approx(-(x**2) / 2, abs=1e-6)
        assert float(row["policy"]) == pytest.approx(greedy_return_from(model, x, dt=0.2), abs=1e-6)
    with pytest.raises(SystemExit):
        main([*args, "--dt", "0"])


def test_optima_file_is_reused_for_the_same_states_only(tmp_path, monkeypatch, capsys):
    """--optima: the first run writes J*(z'), a second on the same env, Δt and states reads it, others recompute."""
    import sb3_bnaf.optimal.states

    model = BNAF("MlpPolicy", ENV_ID, seed=0, learning_starts=32, batch_size=32)
    model.save(tmp_path / "model.zip")
    optima = tmp_path / "optima.npz"
    args = ["--algo", "bnaf", "--env", ENV_ID, "--model", str(tmp_path / "model.zip"), "--out", str(tmp_path / "out")]
    assert main([*args, "--grid", "3", "--optima", str(optima)]) == 0
    first = list(csv.DictReader(open(tmp_path / "out" / "states.csv")))
    solves = []
    real = sb3_bnaf.optimal.states.optimal_values
    monkeypatch.setattr(sb3_bnaf.optimal.states, "optimal_values", lambda *a, **k: solves.append(1) or real(*a, **k))
    capsys.readouterr()
    assert main([*args, "--grid", "3", "--optima", str(optima)]) == 0
    assert solves == [] and "read from" in capsys.readouterr().out
    assert list(csv.DictReader(open(tmp_path / "out" / "states.csv"))) == first
    for other in (["--grid", "5"], ["--grid", "3", "--dt", "0.2"]):  # other states, another step: solved again
        assert main([*args, *other, "--optima", str(optima)]) == 0
    assert solves == [1, 1]
    for row in csv.DictReader(open(tmp_path / "out" / "states.csv")):  # the last run (Δt = 0.2) wrote its own
        assert float(row["optimum"]) == pytest.approx(-(float(row["x1"]) ** 2) / 2, abs=1e-6)


def test_heatmap_is_drawn(tmp_path):
    states = np.stack(np.meshgrid(np.linspace(0, 1, 4), np.linspace(-1, 1, 4)), -1).reshape(-1, 2)
    gaps = {"policy": np.linspace(0.001, 1, 16), "open loop": np.linspace(0.01, 2, 16)}
    heatmap(states, gaps, np.array([0.5, 0.0]), ["x1", "x2"], tmp_path / "h.png")
    assert (tmp_path / "h.png").stat().st_size > 10_000
