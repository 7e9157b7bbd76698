"""The paper benchmark: incremental CSV, resume from checkpoints, report."""

from __future__ import annotations

import csv
import importlib.util
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from sb3_bnaf import ControlAffineProblem, register_problem
from sb3_bnaf.benchmark import (
    RunSpec,
    append_row,
    final_returns,
    furthest_runs,
    late_median,
    read_rows,
    report,
    run,
    run_all,
    target_lines,
    update_readme,
)
from sb3_bnaf.benchmark.runs import drop_rows
from sb3_bnaf.optimal import reference_value, solve


def _load_script(name: str):
    """A script of benchmarks/ (not a package) as a module."""
    path = Path(__file__).resolve().parents[1] / "benchmarks" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name.replace("/", "_"), path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_runs_resume_and_report(tmp_path):
    csv_path, runs = tmp_path / "paper.csv", tmp_path / "runs"
    # A run of 2 episodes, then the same run extended to 4: it resumes from its checkpoint.
    run(RunSpec("rb_bnaf", "sb3_bnaf/Pendulum-v0", 0, episodes=2, eval_every=2), csv_path, runs)
    first = read_rows(csv_path)
    assert [r["episode"] for r in first] == [0, 2]
    run(RunSpec("rb_bnaf", "sb3_bnaf/Pendulum-v0", 0, episodes=4, eval_every=2), csv_path, runs)
    rows = read_rows(csv_path)
    assert [r["episode"] for r in rows] == [0, 2, 4] and rows[:2] == first
    # A finished run is skipped: nothing is appended, also where its checkpoints are gone (another machine).
    run(RunSpec("rb_bnaf", "sb3_bnaf/Pendulum-v0", 0, episodes=4, eval_every=2), csv_path, runs)
    assert read_rows(csv_path) == rows
    shutil.rmtree(runs / "rb_bnaf")
    run(RunSpec("rb_bnaf", "sb3_bnaf/Pendulum-v0", 0, episodes=4, eval_every=2), csv_path, runs)
    assert read_rows(csv_path) == rows and not any((runs / "rb_bnaf").rglob("model.zip"))  # not retrained
    # An unfinished run without its checkpoint restarts, and its old rows are replaced, not mixed in.
    run(RunSpec("naf", "sb3_bnaf/Pendulum-v0", 0, episodes=2, eval_every=2), csv_path, runs)
    shutil.rmtree(runs / "naf")
    text = csv_path.read_text().splitlines()
    stale = next(i for i, line in enumerate(text) if line.startswith("naf,") and ",2," in line)
    text[stale] = "naf,sb3_bnaf/Pendulum-v0,0,2,123.000000,"  # a marker: the restart must drop this row
    csv_path.write_text("\n".join(text) + "\n")
    run(RunSpec("naf", "sb3_bnaf/Pendulum-v0", 0, episodes=4, eval_every=2), csv_path, runs)
    naf_rows = [r for r in read_rows(csv_path) if r["algo"] == "naf"]
    assert [r["episode"] for r in naf_rows] == [0, 2, 4] and 123.0 not in [r["greedy_return"] for r in naf_rows]
    assert [r for r in read_rows(csv_path) if r["algo"] == "rb_bnaf"] == rows
    # The pool path (one worker process) with DDPG from the Zoo's path and the project's ddpg.yml.
    run_all([RunSpec("ddpg", "sb3_bnaf/Pendulum-v0", 0, episodes=2, eval_every=2)], 1, csv_path, runs)
    with open(csv_path) as f:
        header = next(csv.reader(f))
    assert header == ["algo", "env", "seed", "episode", "greedy_return", "total_variation"]
    assert {(r["algo"], r["episode"]) for r in read_rows(csv_path)} >= {("ddpg", 0), ("ddpg", 2)}
    # benchmarks/inspect_run.py replays a final checkpoint's greedy episode: it must return the CSV's last row.
    inspect_run = _load_script("inspect_run")
    for algo in ("naf", "ddpg"):
        last = [r for r in read_rows(csv_path) if r["algo"] == algo][-1]
        steps: list = []
        inspected = inspect_run.inspect(runs / RunSpec(algo, "sb3_bnaf/Pendulum-v0", 0, 4, 2).name, steps)
        # --trajectory's steps: the whole episode, its rewards add up to the return, its first V is V(z).
        assert len(steps) == 50 and sum(step["reward"] for step in steps) == pytest.approx(inspected["greedy_return"])
        assert steps[0]["value"] == inspected["initial_value"] and (steps[0]["centre"] is None) == (algo == "ddpg")
        assert inspected["episode"] == last["episode"]
        assert inspected["greedy_return"] == pytest.approx(last["greedy_return"], abs=1e-6)
        # The CSV's total variation is that of the greedy controls inspect_run plays (its own rollout).
        assert inspected["total_variation"] == pytest.approx(last["total_variation"], abs=1e-5)
        assert 0.0 <= inspected["saturated_fraction"] <= 1.0 and 0.0 <= inspected["deployed_saturated_fraction"] <= 1.0
        # The deployed return's split (no kept copy here: the deployed policy is the greedy one) adds up to it.
        deployed = inspected["deployed_terminal_reward"] - inspected["deployed_running_cost"]
        assert inspected["deployed_running_cost"] > 0 and deployed == pytest.approx(inspected["greedy_return"], abs=1e-6)
    text = report(csv_path, tmp_path / "docs")
    assert "| sb3_bnaf/Pendulum-v0 |" in text and "rb_bnaf" in text and "ddpg" in text
    assert (tmp_path / "docs" / "Pendulum-v0.png").stat().st_size > 10_000
    assert (tmp_path / "docs" / "RESULTS.md").read_text() == text


def test_a_csv_from_before_the_total_variation_keeps_its_five_columns(tmp_path):
    """Rows appended to an old CSV (and one rewritten by a restart) keep its layout; a new CSV gets the sixth column."""
    old, new = tmp_path / "old.csv", tmp_path / "new.csv"
    old.write_text("algo,env,seed,episode,greedy_return\nbnaf,sb3_bnaf/VanDerPol-v0,0,0,-3.970407\n")
    row = dict(algo="bnaf", env="sb3_bnaf/VanDerPol-v0", seed=0, episode=20, greedy_return=-0.5, total_variation=1.25)
    for path in (old, new):
        append_row(path, row)
    assert old.read_text().splitlines()[1:] == [
        "bnaf,sb3_bnaf/VanDerPol-v0,0,0,-3.970407",
        "bnaf,sb3_bnaf/VanDerPol-v0,0,20,-0.500000",
    ]
    assert [r["total_variation"] for r in read_rows(old)] == [None, None]
    assert new.read_text().splitlines() == [
        "algo,env,seed,episode,greedy_return,total_variation",
        "bnaf,sb3_bnaf/VanDerPol-v0,0,20,-0.500000,1.250000",
    ]
    assert read_rows(new)[0]["total_variation"] == 1.25
    # A restart from scratch rewrites the file without the run's rows, in the file's own layout.
    assert drop_rows(old, RunSpec("bnaf", "sb3_bnaf/VanDerPol-v0", 0, 1000, 20)) == 2
    assert old.read_text() == "algo,env,seed,episode,greedy_return\n"
    (tmp_path / "odd.csv").write_text("algo,env,seed,episode,return\n")
    with pytest.raises(ValueError, match="unknown columns"):
        append_row(tmp_path / "odd.csv", row)


class InterruptAt:
    """A progress queue that interrupts the run at the end of episode ``episode`` (as Ctrl-C would)."""

    def __init__(self, episode: int) -> None:
        self.episode, self.seen = episode, 0

    def put(self, _: int) -> None:
        self.seen += 1
        if self.seen == self.episode:
            raise KeyboardInterrupt


@pytest.mark.parametrize("algo", ["gb_bnaf", "ddpg"])
def test_an_interrupted_and_resumed_run_equals_an_uninterrupted_one(tmp_path, algo):
    """Same rows, replay buffer, networks and noise: the checkpoint is taken between two steps, with the random state."""
    import pickle

    from stable_baselines3.common.buffers import ReplayBuffer

    spec = RunSpec(algo, "sb3_bnaf/Pendulum-v0", 0, episodes=5, eval_every=2)
    whole = tmp_path / "whole"
    run(spec, whole / "paper.csv", whole / "runs")
    parts = tmp_path / "parts"
    with pytest.raises(KeyboardInterrupt):
        run(spec, parts / "paper.csv", parts / "runs", progress=InterruptAt(3))  # the checkpoint of episode 2 is kept
    assert [r["episode"] for r in read_rows(parts / "paper.csv")] == [0, 2]
    run(spec, parts / "paper.csv", parts / "runs")
    assert read_rows(parts / "paper.csv") == read_rows(whole / "paper.csv")
    buffers = []
    for root in (whole, parts):
        with open(root / "runs" / spec.name / "replay_buffer.pkl", "rb") as f:
            buffers.append(pickle.load(f))
    a, b = buffers
    assert isinstance(a, ReplayBuffer) and a.pos == b.pos == 5 * 50  # every transition, the terminal ones too
    for field in ("observations", "next_observations", "actions", "rewards", "dones"):
        np.testing.assert_array_equal(getattr(a, field)[: a.pos], getattr(b, field)[: b.pos], err_msg=field)
    assert np.count_nonzero(a.dones[: a.pos]) == 5


def test_late_median_and_targets_table():
    rows = [
        dict(algo="rb_bnaf", env="sb3_bnaf/VanDerPol-v0", seed=s, episode=e, greedy_return=-float(e + s))
        for s in (0, 1)
        for e in range(0, 60, 20)
    ]
    # Seed 0: last two evaluations -20, -40 (median -30); seed 1: -21, -41 (median -31); median of those: -30.5.
    assert late_median(rows, last=2) == -30.5
    finals = {("sb3_bnaf/VanDerPol-v0", "rb_bnaf"): (40, [-0.06, -0.08]), ("sb3_bnaf/VanDerPol-v0", "ddpg"): (40, [-0.1])}
    (line,) = target_lines("sb3_bnaf/VanDerPol-v0", -0.03, finals)
    # Median -0.07: gap 0.04 <= 0.05, met; RB (-0.07) >= DDPG (-0.1); no GB-BNAF rows.
    assert line == "| sb3_bnaf/VanDerPol-v0 | 40 | rb_bnaf | 0.0400 | 0.05 | yes | yes | – |"
    finals["sb3_bnaf/VanDerPol-v0", "ddpg"] = (20, [-0.1])  # DDPG not as far yet: no comparison
    assert target_lines("sb3_bnaf/VanDerPol-v0", -0.03, finals)[0].endswith("| yes | – | – |")


def test_a_seed_in_progress_is_left_out_until_it_catches_up():
    rows = [
        dict(algo="bnaf", env="sb3_bnaf/VanDerPol-v0", seed=s, episode=e, greedy_return=-float(s + 1))
        for s, last in ((0, 40), (1, 40), (2, 20))
        for e in range(0, last + 1, 20)
    ]
    kept, in_progress = furthest_runs(rows)
    assert in_progress == ["bnaf sb3_bnaf/VanDerPol-v0 seed 2 at episode 20"]
    assert {r["seed"] for r in kept} == {0, 1}
    # The final table is at episode 40 over the two seeds there, not held back at seed 2's episode 20.
    assert final_returns(kept) == {("sb3_bnaf/VanDerPol-v0", "bnaf"): (40, [-1.0, -2.0])}
    assert final_returns(rows)[("sb3_bnaf/VanDerPol-v0", "bnaf")][0] == 20
    assert furthest_runs(kept) == (kept, [])


def test_report_fills_the_readme_between_its_markers(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("intro\n<!-- benchmark-results:start -->\nold\n<!-- benchmark-results:end -->\nrest\n")
    update_readme(readme, "# title\n\ntext\n\n| problem | x |\n|---|---|\n| a | 1 |\n\n## Against the targets\n\n| t |\n")
    assert readme.read_text() == (
        "intro\n<!-- benchmark-results:start -->\n| problem | x |\n|---|---|\n| a | 1 |\n\nAgainst the targets:\n\n| t |\n"
        "<!-- benchmark-results:end -->\nrest\n"
    )
    (tmp_path / "bare.md").write_text("no markers")
    with pytest.raises(ValueError, match="no <!-- benchmark-results:start -->"):
        update_readme(tmp_path / "bare.md", "| problem |")


def test_conf_file_replaces_the_project_hyperparameters(tmp_path, monkeypatch, capsys):
    from sb3_bnaf.benchmark import main
    from sb3_bnaf.benchmark.runs import _build_model

    conf = tmp_path / "tuned.yml"
    conf.write_text(
        "sb3_bnaf/Pendulum-v0:\n  n_timesteps: 100\n  policy: 'MlpPolicy'\n  learning_rate: 0.000123\n"
        "  batch_size: 16\n  learning_starts: 16\n  policy_kwargs: 'dict(net_arch=[8])'\n"
    )
    model, _ = _build_model(RunSpec("bnaf", "sb3_bnaf/Pendulum-v0", 0, 1, 1, config=str(conf)), tmp_path / "run")
    assert (model.lr_schedule(1.0), model.batch_size, model.policy.net_arch) == (0.000123, 16, [8])
    default, _ = _build_model(RunSpec("bnaf", "sb3_bnaf/Pendulum-v0", 0, 1, 1), tmp_path / "default")
    assert (default.lr_schedule(1.0), default.batch_size, default.policy.net_arch) == (1e-3, 128, [256, 128])
    # Another file is another experiment: not into the paper's CSV, runs or report; one algorithm; entries for the envs.
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr("sb3_bnaf.benchmark.cli.run_all", lambda *args: pytest.fail("a refused command started training"))
    own = ["--csv", "t.csv", "--runs-dir", "runs"]
    refusals = {
        "give them their own --csv and --runs-dir": [
            "--conf-file",
            str(conf),
            "--algos",
            "bnaf",
            "--envs",
            "sb3_bnaf/Pendulum-v0",
        ],
        "holds the paper's report": [*own, "--out-dir", "docs/benchmark", "--conf-file", str(conf), "--algos", "bnaf"],
        "no such file": [*own, "--conf-file", str(tmp_path / "missing.yml"), "--algos", "bnaf"],
        "select one with --algos": [*own, "--conf-file", str(conf), "--envs", "sb3_bnaf/Pendulum-v0"],
        "has no entry for sb3_bnaf/VanDerPol-v0": [*own, "--conf-file", str(conf), "--algos", "bnaf"],
    }
    for message, argv in refusals.items():
        with pytest.raises(SystemExit):
            main(argv)
        assert message in capsys.readouterr().err, message
    # Accepted: the runs carry the file, and the report goes beside the experiment's CSV.
    calls = {}
    monkeypatch.setattr("sb3_bnaf.benchmark.cli.run_all", lambda specs, *args: calls.setdefault("specs", specs))
    monkeypatch.setattr("sb3_bnaf.benchmark.cli.report", lambda csv_path, out_dir: calls.setdefault("out_dir", out_dir) and "")
    main([*own, "--conf-file", str(conf), "--algos", "bnaf", "--envs", "sb3_bnaf/Pendulum-v0", "--seeds", "0,1"])
    assert [(spec.algo, spec.seed, spec.config) for spec in calls["specs"]] == [("bnaf", 0, str(conf)), ("bnaf", 1, str(conf))]
    assert calls["out_dir"].resolve() == (tmp_path / "t_report").resolve()


def test_compare_runs_keeps_finished_runs_with_their_final_and_late_median(tmp_path):
    compare_runs = _load_script("compare_runs")
    csv_path = tmp_path / "experiment.csv"
    lines = ["algo,env,seed,episode,greedy_return"]
    lines += [f"bnaf,sb3_bnaf/Pendulum-v0,0,{20 * i},{-float(i)}" for i in range(51)]  # finished at 1000
    lines += ["bnaf,sb3_bnaf/Pendulum-v0,1,0,-1.0", "bnaf,sb3_bnaf/Pendulum-v0,1,20,-2.0"]  # unfinished
    csv_path.write_text("\n".join(lines) + "\n")
    finished = compare_runs.finished_runs(csv_path, episodes=1000)
    # The last 10 evaluations are episodes 820..1000, returns -41..-50: median -45.5.
    assert finished == {("bnaf", "sb3_bnaf/Pendulum-v0", 0): (-50.0, -45.5)}


def test_best_settings_takes_the_best_complete_experiment_per_algorithm_and_problem(tmp_path):
    best_settings = _load_script("best_settings")
    env = "sb3_bnaf/VanDerPol-v0"

    def write(name, finals, seeds=range(5), algo="bnaf"):
        lines = ["algo,env,seed,episode,greedy_return"]
        for seed in seeds:
            lines += [f"{algo},{env},{seed},{20 * i},-9.0" for i in range(50)]
            lines.append(f"{algo},{env},{seed},1000,{finals[seed]}")
        (tmp_path / name).write_text("\n".join(lines) + "\n")

    write("a.csv", [-0.5, -0.4, -0.3, -0.2, -0.1])  # median -0.3
    write("b.csv", [-0.09, -0.08, -0.07, -0.06, -0.05])  # median -0.07: the best
    write("c.csv", [-0.01] * 5, seeds=range(4))  # better, but seed 4 is missing: not a candidate
    write("d.csv", [-0.2] * 5, algo="ddpg")
    write("e.csv", [-0.07] * 5)  # ties with b.csv, listed after it: b.csv stays the choice
    with (tmp_path / "e.csv").open("a") as longer:  # ... and its runs going on past 1000 episodes change nothing
        longer.writelines(f"bnaf,{env},{seed},1020,0.0\n" for seed in range(5))
    names = ("a.csv", "b.csv", "c.csv", "d.csv", "e.csv")
    experiments = {name: {"settings": name[0], "doc": "here"} for name in names}
    choices = best_settings.best_choices(experiments, tmp_path)
    assert set(choices) == {("bnaf", env), ("ddpg", env)}
    assert choices["bnaf", env]["experiment"] == "b.csv"
    assert choices["bnaf", env]["median"] == pytest.approx(-0.07)
    assert choices["bnaf", env]["late"] == pytest.approx(-9.0)  # each seed's last 10: nine -9.0 and its final
    (tmp_path / "experiments.yml").write_text(yaml.safe_dump(experiments))
    text = best_settings.report(tmp_path / "experiments.yml")
    optimum = reference_value(env)
    assert f"| {env} | bnaf | b | -0.0700 | [-0.0900, -0.0500] | {optimum + 0.07:.4f} | -9.0000 | here |" in text
    assert f"| {env} | 1000 | bnaf | {optimum + 0.07:.4f} | 0.05 | " in text  # the targets table, RESULTS.md's
    with pytest.raises(FileNotFoundError, match=r"missing\.csv"):
        best_settings.best_choices({"missing.csv": {"settings": "x", "doc": "y"}}, tmp_path)
    assert best_settings.complete_runs(tmp_path / "e.csv")["bnaf", env][0][-1] == (1000, -0.07)


def _linear_quadratic_problem(control_matrix=None) -> ControlAffineProblem:
    """x' = u, r = 1, sigma = -x^2, z = 1 on [0, 1]: the discrete problem has a closed-form Q*."""
    return ControlAffineProblem(
        name="Linear-quadratic",
        horizon=1.0,
        low=[-1.0],
        high=[1.0],
        initial_state=[1.0],
        drift=lambda t, x, ops: ops.stack([0.0 * x[0]]),
        control_matrix=control_matrix or (lambda t, x, ops: ops.matrix([[1.0]])),
        control_cost=1.0,
        terminal_reward=lambda x, ops: -(x[0] ** 2),
    )


def test_action_gap_matches_the_closed_form_q_function_of_a_linear_quadratic_problem():
    # With N steps of dt left, x_k = x + dt * sum(u) exactly and V_N(x) = -x^2 / (1 + N dt), so
    # Q_N(x, u) = -dt u^2 + V_{N-1}(x + dt u); the optimal action -x / (1 + N dt) is inside U.
    action_gap = _load_script("action_gap")
    register_problem("sb3_bnaf_tests/LinearQuadratic-v0", _linear_quadratic_problem())
    solution = solve("sb3_bnaf_tests/LinearQuadratic-v0")
    dt, k = solution.dt, solution.num_steps
    assert (dt, k) == (pytest.approx(0.1), 10)
    action_gap.check_autonomous(solution)
    for step in (0, 4, k - 1):
        x, left = solution.states[step, 0], k - step
        assert action_gap.free_return(solution, step, 300) == pytest.approx(-(x**2) / (1 + left * dt), abs=1e-9)
        u_star = -x / (1 + left * dt)
        assert solution.controls[step, 0] == pytest.approx(u_star, abs=1e-6)
        for u in (-1.0, 1.0):
            q = -dt * u**2 - (x + dt * u) ** 2 / (1 + (left - 1) * dt)
            assert action_gap.action_return(solution, step, np.array([u]), 300) == pytest.approx(q, abs=1e-9)
            # Theorem 1's dt (u - u*)^2 r is the exact gap without its O(dt^2) term.
            assert action_gap.predicted_gap(solution, step, np.array([u])) == pytest.approx(dt * (u - u_star) ** 2, rel=1e-6)
            exact_gap = (u - u_star) ** 2 * (dt + dt**2 / (1 + (left - 1) * dt))
            assert -(x**2) / (1 + left * dt) - q == pytest.approx(exact_gap, abs=1e-12)
    # The tails' own dynamic-programming solve (--global-tails) gives the same V*.
    x, left = solution.states[4, 0], k - 4
    assert action_gap.global_return(solution, solution.states[4], left) == pytest.approx(-(x**2) / (1 + left * dt), abs=1e-9)


def test_update_flops_counts_every_matrix_product_of_one_update(monkeypatch):
    # THROUGHPUT.md's bound rests on these counts. Independently, for 256-128 networks, batch 128, on the
    # pendulum (n = 3, m = 1: V, the centre and L each have one output): a forward pass of a network with
    # input i and output o costs 2B(i*256 + 256*128 + 128*o), its weight gradients the same, and its input
    # gradients below the first layer 2B(256*128 + 128*o).
    monkeypatch.syspath_prepend(Path(__file__).resolve().parents[1] / "benchmarks" / "experiments")  # its update_ab
    update_flops = _load_script("experiments/update_flops")
    batch = 128

    def forward(inputs: int, outputs: int = 1) -> int:
        return 2 * batch * (inputs * 256 + 256 * 128 + 128 * outputs)

    def hidden_input_gradients(outputs: int = 1) -> int:
        return 2 * batch * (256 * 128 + 128 * outputs)

    # NAF: V, centre and L forward, the target V forward, then the three networks' weight and input gradients.
    naf_flops, naf_calls = update_flops.count("naf", 1)
    assert naf_flops == 4 * forward(3) + 3 * forward(3) + 3 * hidden_input_gradients()
    # DDPG: the critic (input obs + action) on the batch, the target actor and critic; the critic's backward;
    # the actor, the critic on its action, and their backward down to the action (the critic's first layer too).
    ddpg_flops, _ = update_flops.count("ddpg", 1)
    # (SB3 does not freeze the critic for the actor's loss, so its weight gradients are computed there too.)
    critic, actor = forward(4), forward(3)
    critic_update = 2 * critic + actor + critic + hidden_input_gradients()
    actor_update = actor + critic + critic + hidden_input_gradients() + 2 * batch * 256 * 4 + actor + hidden_input_gradients()
    assert ddpg_flops == critic_update + actor_update
    # The three online networks run as one stacked product per layer and pass.
    assert sum(n for (op, _, _), n in naf_calls.items() if op in ("bmm", "baddbmm")) == sum(naf_calls.values()) == 11


def test_action_gap_refuses_a_time_dependent_problem():
    action_gap = _load_script("action_gap")
    problem = _linear_quadratic_problem(control_matrix=lambda t, x, ops: ops.matrix([[1.0 + t + 0.0 * x[0]]]))
    register_problem("sb3_bnaf_tests/TimeDependent-v0", problem)
    with pytest.raises(ValueError, match="autonomous"):
        action_gap.check_autonomous(solve("sb3_bnaf_tests/TimeDependent-v0"))
    target = solve("sb3_bnaf/TargetProblem-v0", num_starts=64, num_refine=2, max_iter=5)
    with pytest.raises(ValueError, match=r"--global-tails needs n <= 2.*n = 6"):
        action_gap.global_return(target, target.states[0], 10)


# ============================================================================= on a Dask cluster
needs_distributed = pytest.mark.skipif(
    importlib.util.find_spec("distributed") is None, reason="the cluster extra (distributed) is not installed"
)


@pytest.fixture
def cluster():
    """A local Dask cluster of two worker processes (each under a nanny that restarts it if it dies)."""
    import distributed

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as local:
        yield local


def _sorted_rows(csv_path):
    return sorted(read_rows(csv_path), key=lambda r: (r["algo"], r["seed"], r["episode"]))


@needs_distributed
def test_the_benchmark_on_a_dask_cluster_writes_the_csv_of_the_local_pool(tmp_path, cluster, capsys):
    from sb3_bnaf.benchmark import run_on_cluster

    specs = [RunSpec("rb_bnaf", "sb3_bnaf/Pendulum-v0", seed, episodes=2, eval_every=1) for seed in (0, 1)]
    run_on_cluster(specs, cluster.scheduler_address, tmp_path / "cluster.csv", tmp_path / "cluster_runs")
    run_all(specs, 1, tmp_path / "local.csv", tmp_path / "local_runs")
    rows = _sorted_rows(tmp_path / "cluster.csv")
    assert [(r["seed"], r["episode"]) for r in rows] == [(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2)]
    assert rows == _sorted_rows(tmp_path / "local.csv")
    assert not (tmp_path / ".cluster.locks").exists()  # the driver took no CSV lock for the workers
    # A rerun of the same command skips the finished runs: nothing is trained or appended.
    before = (tmp_path / "cluster.csv").read_text()
    capsys.readouterr()
    run_on_cluster(specs, cluster.scheduler_address, tmp_path / "cluster.csv", tmp_path / "cluster_runs")
    assert "2 runs, 2 finished; 0 to run" in capsys.readouterr().out
    assert (tmp_path / "cluster.csv").read_text() == before
    # A row whose report never reached the driver (it stopped) is merged from the run's rows file.
    lines = (tmp_path / "cluster.csv").read_text().splitlines()
    (tmp_path / "cluster.csv").write_text(
        "\n".join(line for line in lines if not line.startswith("rb_bnaf,sb3_bnaf/Pendulum-v0,1,2,")) + "\n"
    )
    run_on_cluster(specs, cluster.scheduler_address, tmp_path / "cluster.csv", tmp_path / "cluster_runs")
    assert _sorted_rows(tmp_path / "cluster.csv") == rows


@needs_distributed
def test_a_run_whose_worker_is_killed_is_finished_by_a_worker_with_nothing_lost_or_doubled(tmp_path, cluster):
    import os
    import signal
    import threading
    import time

    import distributed

    from sb3_bnaf.benchmark import run_on_cluster

    specs = [RunSpec(algo, "sb3_bnaf/Pendulum-v0", 0, episodes=8, eval_every=2) for algo in ("gb_bnaf", "ddpg")]
    csv_path, runs = tmp_path / "cluster.csv", tmp_path / "runs"
    killed, stop = [], threading.Event()

    def kill_the_worker_of_a_run_past_its_first_checkpoint():
        with distributed.Client(cluster.scheduler_address) as client:
            while not stop.is_set() and not killed:
                started = {spec.name for spec in specs if (runs / spec.name / "checkpoint.json").exists()}
                for address, keys in client.processing().items():
                    # A task's key starts with its run's name: kill a worker whose run will resume.
                    if any(str(key).startswith(name) for key in keys for name in started):
                        pid = client.run(os.getpid, workers=[address])[address]
                        os.kill(pid, signal.SIGKILL)
                        killed.append(pid)
                        break
                time.sleep(0.1)

    killer = threading.Thread(target=kill_the_worker_of_a_run_past_its_first_checkpoint, daemon=True)
    killer.start()
    try:
        run_on_cluster(specs, cluster.scheduler_address, csv_path, runs)
    finally:
        stop.set()
        killer.join(timeout=30)
    assert killed, "no worker was killed during a run"
    rows = _sorted_rows(csv_path)
    # Every evaluation of both runs, once each.
    assert [(r["algo"], r["episode"]) for r in rows] == [(a, e) for a in ("ddpg", "gb_bnaf") for e in (0, 2, 4, 6, 8)]
    # The resumed run equals an uninterrupted one (same checkpoints, same random state).
    run_all(specs, 1, tmp_path / "local.csv", tmp_path / "local_runs")
    assert rows == _sorted_rows(tmp_path / "local.csv")


def test_a_train_freq_that_ends_rollouts_inside_episodes_is_refused(tmp_path):
    spec = RunSpec("bnaf", "sb3_bnaf/Pendulum-v0", 0, episodes=1, eval_every=1, overrides=(("train_freq", 3),))
    with pytest.raises(ValueError, match=r"train_freq that divides the episode length \(50 steps\)"):
        run(spec, tmp_path / "paper.csv", tmp_path / "runs")


def test_scheduler_without_distributed_names_the_extra(tmp_path, monkeypatch):
    import sys

    from sb3_bnaf.benchmark import main

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if it were not installed
    with pytest.raises(SystemExit, match=r"sb3-bnaf\[cluster\]"):
        main(
            [
                "--scheduler",
                "tcp://127.0.0.1:8786",
                "--algos",
                "naf",
                "--envs",
                "sb3_bnaf/Pendulum-v0",
                "--seeds",
                "0",
                "--episodes",
                "1",
                "--csv",
                str(tmp_path / "x.csv"),
                "--runs-dir",
                str(tmp_path / "runs"),
            ]
        )


def test_dt_sweep_of_two_steps(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """--dt runs each step's runs into its own CSV, with the episode as the unit of the budget; the report reads them."""
    from sb3_bnaf import dt_sweep
    from sb3_bnaf.benchmark import main

    csv_path, runs = tmp_path / "sweep.csv", tmp_path / "runs"
    args = ["--algos", "rb_bnaf", "--envs", "sb3_bnaf/Pendulum-v0", "--seeds", "0", "--episodes", "2", "--eval-every", "2"]
    main([*args, "--workers", "1", "--dt", "0.2,0.1", "--csv", str(csv_path), "--runs-dir", str(runs)])
    for dt, steps in ((0.2, 25), (0.1, 50)):  # T = 5: 25 and 50 steps per episode
        rows = read_rows(tmp_path / f"sweep_dt{dt:g}.csv")
        assert [r["episode"] for r in rows] == [0, 2]
        meta = json.loads((runs / f"rb_bnaf/sb3_bnaf-Pendulum-v0_dt{dt:g}_seed0/checkpoint.json").read_text())
        assert meta["num_timesteps"] == 2 * steps
    assert not csv_path.exists()  # each step's rows are in its own file
    monkeypatch.setattr(dt_sweep, "optimum", lambda env_id, dt: (-0.03, "test"))
    out = tmp_path / "DT_SWEEP.md"
    dt_sweep.main(["--csv", str(csv_path), "--dts", "0.2,0.1", "--out", str(out), "--paper-csv", str(tmp_path / "none.csv")])
    text = out.read_text()
    assert "| sb3_bnaf/Pendulum-v0 | 0.2 | -0.0300 | test | rb_bnaf | 2 | 1 |" in text
    assert "| sb3_bnaf/Pendulum-v0 | 0.1 | -0.0300 | test | rb_bnaf | 2 | 1 |" in text
    assert (tmp_path / "dt_sweep_Pendulum-v0.png").stat().st_size > 10_000
    # Without the sweep's own Δt = 0.1 file, the paper CSV's runs count, for the swept problems and seeds only.
    (tmp_path / "sweep_dt0.1.csv").unlink()
    paper = tmp_path / "paper.csv"
    paper.write_text(
        "algo,env,seed,episode,greedy_return\n"
        "rb_bnaf,sb3_bnaf/Pendulum-v0,0,2,-1.0\n"
        "rb_bnaf,sb3_bnaf/Pendulum-v0,1,2,-9.0\n"  # seed 1 was not swept
        "rb_bnaf,sb3_bnaf/VanDerPol-v0,0,2,-2.0\n"  # nor this problem
    )
    dt_sweep.main(["--csv", str(csv_path), "--dts", "0.2,0.1", "--out", str(out), "--paper-csv", str(paper)])
    text = out.read_text()
    assert "| sb3_bnaf/Pendulum-v0 | 0.1 | -0.0300 | test | rb_bnaf | 2 | 1 | -1.0000 |" in text
    assert "VanDerPol" not in text


def test_a_run_resumes_compiled_when_asked_though_its_checkpoint_was_not(tmp_path):
    """torch_compile is a speed setting: --torch-compile applies to a run resumed from an eager checkpoint."""
    from sb3_bnaf import BNAF

    eager = RunSpec("bnaf", "sb3_bnaf/Pendulum-v0", 0, episodes=4, eval_every=2)
    with pytest.raises(KeyboardInterrupt):
        run(eager, tmp_path / "paper.csv", tmp_path / "runs", progress=InterruptAt(3))  # checkpoint of episode 2
    assert BNAF.load(tmp_path / "runs" / eager.name / "model.zip").torch_compile is False
    compiled = RunSpec("bnaf", "sb3_bnaf/Pendulum-v0", 0, episodes=4, eval_every=2, overrides=(("torch_compile", True),))
    assert compiled.name == eager.name  # the same run
    run(compiled, tmp_path / "paper.csv", tmp_path / "runs")
    assert [r["episode"] for r in read_rows(tmp_path / "paper.csv")] == [0, 2, 4]
    assert BNAF.load(tmp_path / "runs" / eager.name / "model.zip").torch_compile is True
