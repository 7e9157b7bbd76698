"""The paper's experiment (section 5.4, Figure 1): five algorithms x four problems x seeds, resumable.

    python -m sb3_bnaf.benchmark [--workers 2] [--algos naf,ddpg] [--envs sb3_bnaf/VanDerPol-v0]
                                 [--seeds 0,1] [--episodes 1000] [--eval-every 20]
    python -m sb3_bnaf.benchmark report      # figures and RESULTS.md from the CSV

Each run (algorithm, problem, seed) is built by the RL Zoo's experiment manager from the
project's ``hyperparams/<algo>.yml`` (the same code path as ``python -m sb3_bnaf.train``) and
trained by SB3's ``learn``. Every ``--eval-every`` episodes (and before training) the greedy policy
plays one deterministic episode; the problems are deterministic, so one episode is its exact
return. Each evaluation is appended to ``benchmarks/results/paper.csv``
(``algo,env,seed,episode,greedy_return``) right after the run's checkpoint (model, replay buffer,
noise and random state, taken between two steps) is written, so an interrupted benchmark loses
at most the episodes since the last checkpoint of each run in progress; a rerun skips finished
runs and resumes the others, each as if it had not been interrupted. A run whose final row is in
the CSV counts as finished even where its checkpoints are not (another machine); an unfinished
one without its checkpoint restarts and its rows are replaced.

Variants for tuning go through the same path: ``--hyperparams learning_rate:"'lin_1e-3'"`` overrides
the files as the Zoo's flag does, ``--conf-file hyperparams/tuned/rb_bnaf.yml`` reads another file
(write both to their own ``--csv`` and ``--runs-dir``; their report goes beside that CSV), and
``--torch-compile`` compiles the NAF family's loss (faster; the same settings).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import fcntl
import itertools
import json
import multiprocessing
import os
import pickle
import random
import time
import uuid
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from rl_zoo3.utils import StoreDict

from sb3_bnaf.common.evaluation import greedy_return
from sb3_bnaf.common.plotting import save_figure

PAPER_ENVS = ("sb3_bnaf/VanDerPol-v0", "sb3_bnaf/Pendulum-v0", "sb3_bnaf/DubinsCar-v0", "sb3_bnaf/TargetProblem-v0")
PAPER_ALGOS = ("naf", "bnaf", "rb_bnaf", "gb_bnaf", "ddpg")
#: The Zoo's algorithms a user would pick instead (issue #17): hyperparams/td3.yml and sac.yml.
PEER_ALGOS = ("td3", "sac")
BENCHMARK_ALGOS = (*PAPER_ALGOS, *PEER_ALGOS)
CSV_FIELDS = ("algo", "env", "seed", "episode", "greedy_return")
DEFAULT_CSV = Path("benchmarks/results/paper.csv")
DEFAULT_RUNS = Path("benchmarks/runs")
DEFAULT_OUT_DIR = Path("docs/benchmark")
#: The authors' reported returns at episode 1000 (NOTES.md: their README figure, 10 seeds).
AUTHORS_RESULTS: dict[str, dict[str, float]] = {
    "sb3_bnaf/VanDerPol-v0": {"naf": -1.65, "bnaf": -0.30, "rb_bnaf": -0.20, "gb_bnaf": -0.57, "ddpg": -0.80},
    "sb3_bnaf/Pendulum-v0": {"naf": -1.70, "bnaf": -1.90, "rb_bnaf": -0.50, "gb_bnaf": -1.50, "ddpg": -0.30},
    "sb3_bnaf/DubinsCar-v0": {"naf": -6.8, "bnaf": -4.4, "rb_bnaf": -0.7, "gb_bnaf": -2.0, "ddpg": -2.6},
    "sb3_bnaf/TargetProblem-v0": {"naf": -140.0, "bnaf": -43.0, "rb_bnaf": -7.0, "gb_bnaf": -5.0, "ddpg": -77.0},
}


@dataclass(frozen=True)
class RunSpec:
    """One training run of the benchmark."""

    algo: str
    env_id: str
    seed: int
    episodes: int
    eval_every: int
    #: Hyperparameters that replace those of ``hyperparams/<algo>.yml`` (as the Zoo's ``--hyperparams``).
    overrides: tuple[tuple[str, Any], ...] = ()
    #: Another hyperparameter file instead of ``hyperparams/<algo>.yml`` (as the Zoo's ``--conf-file``).
    config: str | None = None
    #: Environment keywords (the Δt sweep's ``dt``); the episode stays the unit of the budget.
    env_kwargs: tuple[tuple[str, Any], ...] = ()

    @property
    def name(self) -> str:
        kwargs = "".join(
            f"_{key}{value:g}" if isinstance(value, float) else f"_{key}{value}" for key, value in self.env_kwargs
        )
        return f"{self.algo}/{self.env_id.replace('/', '-')}{kwargs}_seed{self.seed}"


# ================================================================================== the CSV
@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    """An exclusive lock beside ``path``, so that parallel workers append whole rows."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(path.suffix + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def read_rows(csv_path: Path) -> list[dict[str, Any]]:
    """The CSV's rows with typed values (an absent file has none)."""
    if not csv_path.exists():
        return []
    with open(csv_path, newline="") as f:
        return [
            dict(
                algo=r["algo"],
                env=r["env"],
                seed=int(r["seed"]),
                episode=int(r["episode"]),
                greedy_return=float(r["greedy_return"]),
            )
            for r in csv.DictReader(f)
        ]


def append_row(csv_path: Path, row: dict[str, Any]) -> None:
    """Append one evaluation, unless the CSV already holds it (a resumed run re-reaching a checkpoint)."""
    with _locked(csv_path):
        key = (row["algo"], row["env"], int(row["seed"]), int(row["episode"]))
        if any((r["algo"], r["env"], r["seed"], r["episode"]) == key for r in read_rows(csv_path)):
            return
        new = not csv_path.exists() or csv_path.stat().st_size == 0
        with open(csv_path, "a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=CSV_FIELDS)
            if new:
                writer.writeheader()
            writer.writerow({**row, "greedy_return": f"{row['greedy_return']:.6f}"})
            f.flush()
            os.fsync(f.fileno())


def run_episodes(csv_path: Path, spec: RunSpec) -> list[int]:
    """The episodes of ``spec``'s run that the CSV holds, in order."""
    key = (spec.algo, spec.env_id, spec.seed)
    return sorted(r["episode"] for r in read_rows(csv_path) if (r["algo"], r["env"], r["seed"]) == key)


def drop_rows(csv_path: Path, spec: RunSpec) -> int:
    """Remove the rows of ``spec``'s run (it restarts from scratch); returns how many there were."""
    if not csv_path.exists():
        return 0
    with _locked(csv_path):
        rows = read_rows(csv_path)
        kept = [r for r in rows if (r["algo"], r["env"], r["seed"]) != (spec.algo, spec.env_id, spec.seed)]
        if len(kept) == len(rows):
            return 0
        tmp = csv_path.with_suffix(".tmp")
        with open(tmp, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=CSV_FIELDS)
            writer.writeheader()
            writer.writerows({**r, "greedy_return": f"{r['greedy_return']:.6f}"} for r in kept)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, csv_path)
    return len(rows) - len(kept)


# ============================================================================== one run
#: Each run's evaluations, one JSON line each, beside its checkpoints.
ROWS_FILE = "rows.jsonl"


def _build_model(spec: RunSpec, run_dir: Path) -> Any:
    """The model exactly as ``python -m sb3_bnaf.train`` builds it (the Zoo's experiment manager)."""
    from sb3_bnaf.zoo import ExperimentManager, episode_length, register

    register()
    steps = spec.episodes * episode_length(gym.make(spec.env_id, **dict(spec.env_kwargs)))
    args = argparse.Namespace(algo=spec.algo, env=spec.env_id, seed=spec.seed, n_timesteps=steps, benchmark=True)
    manager = ExperimentManager(
        args,
        spec.algo,
        spec.env_id,
        str(run_dir / "zoo"),
        n_timesteps=steps,
        eval_freq=-1,
        hyperparams=dict(spec.overrides) or None,
        config=spec.config,
        env_kwargs=dict(spec.env_kwargs),
        seed=spec.seed,
        verbose=0,
        device="cpu",
    )
    model, _ = manager.setup_experiment()
    return model, steps


def run(spec: RunSpec, csv_path: Path, runs_root: Path, progress: Any = None) -> str:
    """Train one run to its end, resuming from its checkpoint; returns its name."""
    # One process per run: a second one would train on the same checkpoint and mix the rows.
    lock_dir = csv_path.parent / f".{csv_path.stem}.locks"  # beside the CSV that the run writes to
    with _run_lock(lock_dir, spec):
        if needs_training(spec, csv_path, runs_root):
            train_run(spec, runs_root / spec.name, lambda row: append_row(csv_path, row), progress)
    return spec.name


@contextlib.contextmanager
def _run_lock(lock_dir: Path, spec: RunSpec, wait: float = 0.0) -> Iterator[None]:
    """Hold the run's lock (waiting up to ``wait`` seconds for another process to release it)."""
    # Released explicitly: a frame kept alive by a stored traceback would otherwise hold it.
    lock_dir.mkdir(parents=True, exist_ok=True)
    deadline = time.monotonic() + wait
    with open(lock_dir / f"{spec.name.replace('/', '-')}.lock", "w") as lock:
        while True:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() >= deadline:
                    raise RuntimeError(f"the run {spec.name} is being trained by another process") from None
                time.sleep(2.0)
        yield


def needs_training(spec: RunSpec, csv_path: Path, runs_root: Path) -> bool:
    """Whether the run has episodes left; an unfinished run without its checkpoint gets its CSV rows dropped.

    The checks that read the CSV, made by whoever owns it (the local run, or a cluster's driver).
    """
    has_checkpoint = (runs_root / spec.name / "checkpoint.json").exists()
    if has_checkpoint:
        merge_run_rows(csv_path, runs_root / spec.name)
    if done_episodes(spec, runs_root, csv_path) >= spec.episodes:
        return False  # also where only the CSV's final row says so (finished on another machine)
    if not has_checkpoint:
        # Unfinished and its checkpoint is not here: it restarts, and its rows would mix two trainings.
        dropped = drop_rows(csv_path, spec)
        if dropped:
            print(f"{spec.name}: no checkpoint in {runs_root / spec.name}; restarting it and replacing its {dropped} rows")
    return True


def merge_run_rows(csv_path: Path, run_dir: Path) -> None:
    """Append the rows a run kept beside its checkpoints that the CSV lacks (the CSV takes each row once)."""
    rows_path = run_dir / ROWS_FILE
    if rows_path.exists():
        for line in rows_path.read_text().splitlines():
            if line.strip():
                append_row(csv_path, json.loads(line))


def train_run(spec: RunSpec, run_dir: Path, report_row: Callable[[dict[str, Any]], None], progress: Any = None) -> None:
    """Train the run from its checkpoint in ``run_dir`` (or from scratch) to its end.

    Every evaluation's row goes to ``report_row`` right after its checkpoint is on disk: appended
    to the CSV by a local run, sent to the driver by a cluster's worker. A resumed run reports its
    checkpoint's row again (it may have been lost by a stop just after the checkpoint): the CSV
    takes a row once.
    """
    import torch as th
    from stable_baselines3.common.callbacks import BaseCallback

    from sb3_bnaf.zoo import ALGO_CLASSES

    th.set_num_threads(1)  # small networks: more threads only contend (several workers run at once)
    run_dir.mkdir(parents=True, exist_ok=True)
    meta_path = run_dir / "checkpoint.json"
    meta = json.loads(meta_path.read_text()) if meta_path.exists() else None
    if meta is not None and meta["episode"] >= spec.episodes:
        return
    model, total_steps = _build_model(spec, run_dir)
    if meta is not None:
        import stable_baselines3 as sb3

        algo_class = ALGO_CLASSES.get(spec.algo) or getattr(sb3, spec.algo.upper())
        model = algo_class.load(run_dir / "model.zip", env=model.get_env(), device="cpu")
        model.load_replay_buffer(run_dir / "replay_buffer.pkl")
        if (run_dir / "random_state.pkl").exists():  # load() reseeded everything from the seed
            set_random_state(model, pickle.loads((run_dir / "random_state.pkl").read_bytes()))
        report_row(meta["row"])

    length = total_steps // spec.episodes
    frequency = model.train_freq
    if model.n_envs != 1 or (frequency.unit.value == "step" and length % frequency.frequency != 0):
        # A rollout would end inside an episode: a checkpoint there could not resume the episode.
        raise ValueError(
            f"{spec.name}: the benchmark checkpoints between episodes, so it needs n_envs = 1 and a train_freq that "
            f"divides the episode length ({length} steps), got n_envs = {model.n_envs}, train_freq = {frequency}"
        )

    def evaluation(model: Any, episode: int) -> dict[str, Any]:
        """The CSV row of the model's greedy return after ``episode`` episodes."""
        return dict(
            algo=spec.algo,
            env=spec.env_id,
            seed=spec.seed,
            episode=episode,
            greedy_return=greedy_return(model, spec.env_id, **dict(spec.env_kwargs)),
        )

    episode = 0 if meta is None else meta["episode"]
    if meta is None:
        (run_dir / ROWS_FILE).unlink(missing_ok=True)  # rows of an earlier training of this run
        report_row(evaluation(model, 0))

    def checkpoint(model: Any, episode: int) -> None:
        """Greedy return, checkpoint (model, replay buffer, random state), then the CSV row."""
        row = evaluation(model, episode)
        model.save(run_dir / "model.tmp.zip")
        model.save_replay_buffer(run_dir / "replay_buffer.tmp.pkl")
        (run_dir / "random_state.tmp.pkl").write_bytes(pickle.dumps(random_state(model)))
        for name in ("model.zip", "replay_buffer.pkl", "random_state.pkl"):
            stem, _, suffix = name.partition(".")
            os.replace(run_dir / f"{stem}.tmp.{suffix}", run_dir / name)
        meta_tmp = run_dir / "checkpoint.tmp.json"
        meta_tmp.write_text(json.dumps(dict(episode=episode, num_timesteps=model.num_timesteps, row=row)))
        os.replace(meta_tmp, meta_path)
        # Also kept beside the checkpoint: whoever owns the CSV merges them (a row whose report was
        # lost, e.g. by a driver stopped while its workers went on, is not lost with it).
        with open(run_dir / ROWS_FILE, "a") as rows_file:
            rows_file.write(json.dumps(row) + "\n")
        report_row(row)

    class GreedyEvaluation(BaseCallback):
        """Every ``eval_every`` episodes, once the episode is complete: evaluation, checkpoint, CSV row.

        SB3 calls ``_on_step`` before it stores the step's transition (at an episode's end the only
        one with sigma(x_k)), resets the noise and updates the networks. So the episode's end is noted
        there, and the checkpoint is written when the next rollout starts (or training ends), where
        the state is exactly that of an uninterrupted run between two steps: a resumed run continues
        with the same buffer, networks, optimiser, noise and random state.
        """

        pending: int | None = None
        finished = False

        def _on_step(self) -> bool:
            nonlocal episode
            if self.finished:
                # The last checkpoint is written: stop, also where diverged (shorter) episodes left steps over.
                return False
            for done in self.locals["dones"]:
                if not done:
                    continue
                episode += 1
                if progress is not None:
                    progress.put(1)
                if episode % spec.eval_every == 0 or episode == spec.episodes:
                    self.pending = episode
            return True  # the last transition is stored and trained on before the last checkpoint

        def _on_rollout_start(self) -> None:
            # At a rollout start every environment is between two episodes (train_freq is checked
            # against the episode length above), so the checkpoint resumes exactly.
            if self.pending is not None:
                checkpoint(self.model, self.pending)
                self.finished = self.pending >= spec.episodes
                self.pending = None

        def _on_training_end(self) -> None:
            self._on_rollout_start()

    remaining = total_steps - (0 if meta is None else int(meta["num_timesteps"]))
    model.learn(remaining, callback=GreedyEvaluation(), reset_num_timesteps=meta is None)


def random_state(model: Any) -> dict[str, Any]:
    """The generators a run draws from: numpy's global one (noise, replay sampling), torch's, Python's, the action space's."""
    import torch as th

    return dict(
        numpy=np.random.get_state(),
        torch=th.get_rng_state(),
        python=random.getstate(),
        action_space=model.action_space.np_random.bit_generator.state,
    )


def set_random_state(model: Any, state: dict[str, Any]) -> None:
    """Restore what :func:`random_state` saved."""
    import torch as th

    np.random.set_state(state["numpy"])
    th.set_rng_state(state["torch"])
    random.setstate(state["python"])
    model.action_space.np_random.bit_generator.state = state["action_space"]


def _exit_with_parent() -> None:
    """Stop this worker when the benchmark process that started it is gone (killed or stopped)."""
    import threading
    import time

    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)  # the last checkpoint of the run is on disk; the rest of the episode is lost

    threading.Thread(target=watch, daemon=True).start()


def _worker(spec: RunSpec, csv_path: str, runs_root: str, progress: Any) -> str:
    return run(spec, Path(csv_path), Path(runs_root), progress)


def done_episodes(spec: RunSpec, runs_root: Path, csv_path: Path) -> int:
    """Episodes trained so far: the checkpoint's, or all of them if the CSV holds the final row."""
    meta_path = runs_root / spec.name / "checkpoint.json"
    if meta_path.exists():
        return json.loads(meta_path.read_text())["episode"]
    return spec.episodes if spec.episodes in run_episodes(csv_path, spec) else 0


def run_all(specs: list[RunSpec], workers: int, csv_path: Path, runs_root: Path) -> None:
    """Run the specs in ``workers`` processes, with a progress bar over all their episodes."""
    from tqdm import tqdm

    done = {s.name: done_episodes(s, runs_root, csv_path) for s in specs}
    todo = [s for s in specs if done[s.name] < s.episodes]
    total = sum(s.episodes for s in specs)
    start = sum(min(done[s.name], s.episodes) for s in specs)
    print(f"{len(specs)} runs, {len(specs) - len(todo)} finished; {len(todo)} to run with {workers} worker(s)")
    context = multiprocessing.get_context("spawn")
    with context.Manager() as manager, tqdm(total=total, initial=start, unit="episode") as bar:
        progress = manager.Queue()
        # One process per run: torch.compile's graphs of one configuration do not pile up against
        # dynamo's per-process recompile limit across the 16 configurations (the compiled kernels
        # are cached on disk, so a new process does not compile from scratch).
        with ProcessPoolExecutor(
            max_workers=workers, mp_context=context, initializer=_exit_with_parent, max_tasks_per_child=1
        ) as pool:
            futures = {pool.submit(_worker, s, str(csv_path), str(runs_root), progress): s for s in todo}
            pending = set(futures)
            while pending:
                while not progress.empty():
                    bar.update(progress.get())
                finished = {f for f in pending if f.done()}
                for future in finished:
                    bar.write(f"finished {future.result()}")
                pending -= finished
                with contextlib.suppress(Exception):
                    bar.update(progress.get(timeout=1.0))


# ============================================================================ on a Dask cluster
CLUSTER_EXTRA = "pip install 'sb3-bnaf[cluster]'"
#: Seconds a cluster task waits for another process to release its run.
CLUSTER_LOCK_WAIT = 3600.0


class _QueueProgress:
    """A worker's progress and rows, sent to the driver through one Dask queue."""

    def __init__(self, queue_name: str) -> None:
        from distributed import Queue

        self.queue = Queue(queue_name)

    def put(self, episodes: int) -> None:
        self.queue.put(("episodes", episodes))

    def report_row(self, row: dict[str, Any]) -> None:
        self.queue.put(("row", row))


def _cluster_task(spec: RunSpec, runs_root: str, queue_name: str) -> str:
    """One run on a Dask worker: its checkpoints in the shared ``runs_root``, its rows to the driver."""
    channel = _QueueProgress(queue_name)
    # A task of an earlier driver (stopped while its workers went on) may still train this run: wait
    # for it to finish (its checkpoints then say how far it got).
    with _run_lock(Path(runs_root) / ".locks", spec, wait=CLUSTER_LOCK_WAIT):
        train_run(spec, Path(runs_root) / spec.name, channel.report_row, channel)
    return spec.name


def run_on_cluster(specs: list[RunSpec], scheduler: Any, csv_path: Path, runs_root: Path, max_resubmits: int = 3) -> None:
    """Run the specs on a running Dask cluster; only this process (the driver) writes the CSV.

    Each run is one task; its worker writes checkpoints to ``runs_root``, which every worker must
    see (a shared file system), and sends its rows here, where they are appended as they come. A
    run whose worker dies is run again by another worker from its last checkpoint (Dask retries a
    task whose worker was lost; a task that still fails is resubmitted up to ``max_resubmits``
    times). A rerun of the same command skips the finished runs, as the local path does.

    Parameters
    ----------
    scheduler:
        The scheduler's address (``tcp://host:8786``) or anything ``distributed.Client`` accepts.
    """
    try:
        from distributed import Client, Queue
    except ImportError:
        raise SystemExit(f"--scheduler needs Dask's distributed package: {CLUSTER_EXTRA}") from None
    from tqdm import tqdm

    runs_root = runs_root.resolve()
    todo = [s for s in specs if needs_training(s, csv_path, runs_root)]
    total = sum(s.episodes for s in specs)
    start = sum(min(done_episodes(s, runs_root, csv_path), s.episodes) for s in specs)
    with Client(scheduler) as client, tqdm(total=total, initial=start, unit="episode") as bar:
        print(f"{len(specs)} runs, {len(specs) - len(todo)} finished; {len(todo)} to run on {scheduler}")
        queue = Queue(f"sb3-bnaf-benchmark-{os.getpid()}-{id(client)}", client=client)

        def submit(spec: RunSpec) -> Any:
            # The run's name in the task's key, so that a dashboard (or a test) can tell which run a worker has.
            return client.submit(_cluster_task, spec, str(runs_root), queue.name, key=f"{spec.name}-{uuid.uuid4().hex}")

        def drain() -> None:
            while queue.qsize():
                kind, item = queue.get()
                if kind == "row":
                    append_row(csv_path, item)
                else:
                    bar.update(item)

        pending = {submit(spec): (spec, 0) for spec in todo}
        failed: list[str] = []
        while pending:
            drain()
            for future in [f for f in pending if f.done()]:
                spec, resubmits = pending.pop(future)
                drain()  # the task's last rows went out before it finished
                if future.status == "finished":
                    bar.write(f"finished {future.result()}")
                    continue
                error = future.exception() if future.status == "error" else future.status
                if resubmits < max_resubmits:
                    bar.write(f"{spec.name} failed ({error!r}); resubmitted from its last checkpoint")
                    pending[submit(spec)] = (spec, resubmits + 1)
                else:
                    failed.append(f"{spec.name}: {error!r}")  # the other runs go on
            time.sleep(0.2)
        drain()
        for spec in specs:  # rows whose report did not arrive (kept beside the checkpoints)
            merge_run_rows(csv_path, runs_root / spec.name)
        queue.close()
    if failed:
        raise RuntimeError(f"{len(failed)} run(s) failed {max_resubmits + 1} times: " + "; ".join(failed))


# ================================================================================ report
def furthest_runs(rows: list[dict[str, Any]]) -> tuple[list[dict[str, Any]], list[str]]:
    """The rows of the seeds that reached their (env, algo)'s furthest episode, and the others' names.

    A seed still in progress would hold the whole table and figure back at its episode; it is left
    out until it catches up, and named (``algo env seed N at episode E``).
    """
    reached: dict[tuple[str, str, int], int] = {}
    for r in rows:
        key = (r["env"], r["algo"], r["seed"])
        reached[key] = max(reached.get(key, 0), r["episode"])
    furthest: dict[tuple[str, str], int] = {}
    for (env, algo, _), episode in reached.items():
        furthest[env, algo] = max(furthest.get((env, algo), 0), episode)
    behind = {key for key, episode in reached.items() if episode < furthest[key[:2]]}
    names = [f"{algo} {env} seed {seed} at episode {reached[env, algo, seed]}" for env, algo, seed in sorted(behind)]
    return [r for r in rows if (r["env"], r["algo"], r["seed"]) not in behind], names


def final_returns(rows: list[dict[str, Any]]) -> dict[tuple[str, str], tuple[int, list[float]]]:
    """Per (env, algo): the last episode reached by all seeds and the seeds' greedy returns there."""
    by_run: dict[tuple[str, str, int], dict[int, float]] = {}
    for r in rows:
        by_run.setdefault((r["env"], r["algo"], r["seed"]), {})[r["episode"]] = r["greedy_return"]
    out: dict[tuple[str, str], tuple[int, list[float]]] = {}
    for (env, algo), group in itertools.groupby(sorted(by_run), key=lambda k: k[:2]):
        runs = [by_run[k] for k in group]
        last = min(max(r) for r in runs)
        out[env, algo] = (last, [r[max(e for e in r if e <= last)] for r in runs])
    return out


def report(csv_path: Path = DEFAULT_CSV, out_dir: Path = DEFAULT_OUT_DIR) -> str:
    """Figure-1-style plots per problem and ``RESULTS.md`` from the CSV; returns the markdown table."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sb3_bnaf.optimal import reference_value

    rows, in_progress = furthest_runs(read_rows(csv_path))
    out_dir.mkdir(parents=True, exist_ok=True)
    finals = final_returns(rows)
    colors = dict(ALGO_COLORS)
    lines = [
        "# The paper's experiment: greedy return at the last evaluated episode",
        "",
        f"Made by `python -m sb3_bnaf.benchmark report` from `{csv_path}`; median and [min, max] over the seeds "
        "run so far, the gap to the optimal value J* (`sb3_bnaf.optimal.reference_value`), and the authors' "
        "reported value at episode 1000 (their problems differ slightly: compare the gaps). "
        "Episodes < 1000 mean the runs are unfinished. A seed behind the others of its problem and algorithm "
        "is left out until it catches up" + (": " + "; ".join(in_progress) + "." if in_progress else " (none now)."),
        "",
        f"'late median' is the median over seeds of each seed's median over its last {LATE_EVALUATIONS} "
        "evaluations: the greedy return swings from one evaluation to the next, and it shows where a run has settled.",
        "",
        "Why the gaps are what they are, in short: the README's 'What we know about the gap to J*'; every experiment "
        "and its command: [TUNING.md](TUNING.md); the options beyond the paper: [OPTIONS.md](OPTIONS.md).",
        "",
        "| problem | J* | algorithm | episode | seeds | median return | [min, max] | median gap | late median | authors |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    summary = ["", "## Against the targets", "", *TARGETS_HEADER]
    for env_id in PAPER_ENVS:
        optimum = reference_value(env_id)
        env_rows = [r for r in rows if r["env"] == env_id]
        if env_rows:
            fig, ax = plt.subplots(figsize=(7, 4.2))
        for algo in BENCHMARK_ALGOS:
            algo_rows = [r for r in env_rows if r["algo"] == algo]
            if not algo_rows:
                continue
            seeds = sorted({r["seed"] for r in algo_rows})
            episodes = sorted({r["episode"] for r in algo_rows})
            table = np.full((len(seeds), len(episodes)), np.nan)
            for r in algo_rows:
                table[seeds.index(r["seed"]), episodes.index(r["episode"])] = r["greedy_return"]
            complete = ~np.isnan(table).any(axis=0)
            xs, ys = np.array(episodes)[complete], table[:, complete]
            ax.plot(xs, np.median(ys, axis=0), color=colors[algo], label=f"{algo} ({len(seeds)} seeds)")
            ax.fill_between(xs, ys.min(axis=0), ys.max(axis=0), color=colors[algo], alpha=0.15, linewidth=0)
            last, values = finals[env_id, algo]
            median = float(np.median(values))
            authors = AUTHORS_RESULTS[env_id].get(algo)
            lines.append(
                f"| {env_id} | {optimum:.4f} | {algo} | {last} | {len(values)} | {median:.4f} | "
                f"[{min(values):.4f}, {max(values):.4f}] | {optimum - median:.4f} | "
                f"{late_median(algo_rows):.4f} | {'–' if authors is None else f'{authors:g}'} |"
            )
        if env_rows:
            ax.axhline(optimum, color="black", linestyle="--", linewidth=1, label=f"J* = {optimum:.4f}")
            low = min(optimum - 1.0, np.percentile([r["greedy_return"] for r in env_rows], 5))
            ax.set_ylim(low, optimum + 0.1 * (optimum - low) + 1e-3)
            save_figure(
                fig,
                ax,
                out_dir / f"{env_id.split('/')[-1]}.png",
                xlabel="episode",
                ylabel="greedy return",
                title=f"{env_id}: median and min-max over seeds",
                loc="lower right",
            )
        summary.extend(target_lines(env_id, optimum, finals))
    text = "\n".join(lines + summary) + "\n"
    (out_dir / "RESULTS.md").write_text(text)
    return text


#: One colour per algorithm in every figure.
ALGO_COLORS = dict(
    naf="tab:gray",
    bnaf="tab:blue",
    rb_bnaf="tab:green",
    gb_bnaf="tab:red",
    ddpg="tab:orange",
    td3="tab:purple",
    sac="tab:brown",
)
#: The issue's goals: the best BNAF variant's median final return within these of J*.
TARGET_GAPS = {
    "sb3_bnaf/VanDerPol-v0": 0.05,
    "sb3_bnaf/Pendulum-v0": 0.10,
    "sb3_bnaf/DubinsCar-v0": 0.20,
    "sb3_bnaf/TargetProblem-v0": 0.50,
}
LATE_EVALUATIONS = 10
TARGETS_HEADER = [
    "| problem | episode | best BNAF variant | its median gap | target gap | met | RB-BNAF ≥ DDPG | GB-BNAF ≥ DDPG |",
    "|---|---|---|---|---|---|---|---|",
]


def evaluations_by_run(rows: list[dict[str, Any]]) -> dict[tuple[str, str, int], list[tuple[int, float]]]:
    """Per run (algo, env, seed): its (episode, greedy return) evaluations, in episode order."""
    runs: dict[tuple[str, str, int], list[tuple[int, float]]] = {}
    for r in rows:
        runs.setdefault((r["algo"], r["env"], r["seed"]), []).append((r["episode"], r["greedy_return"]))
    return {key: sorted(evaluations) for key, evaluations in runs.items()}


def run_late_median(evaluations: list[tuple[int, float]], last: int = LATE_EVALUATIONS) -> float:
    """One run's median greedy return over its last ``last`` evaluations (in episode order)."""
    return float(np.median([value for _, value in evaluations[-last:]]))


def late_median(algo_rows: list[dict[str, Any]], last: int = LATE_EVALUATIONS) -> float:
    """Median over seeds of each seed's median greedy return over its last ``last`` evaluations."""
    return float(np.median([run_late_median(evals, last) for evals in evaluations_by_run(algo_rows).values()]))


def target_lines(env_id: str, optimum: float, finals: dict[tuple[str, str], tuple[int, list[float]]]) -> list[str]:
    """One row of the targets table: is the best BNAF variant close enough, and do RB/GB match DDPG?"""
    medians = {algo: float(np.median(finals[env_id, algo][1])) for algo in PAPER_ALGOS if (env_id, algo) in finals}
    variants = [a for a in ("bnaf", "rb_bnaf", "gb_bnaf") if a in medians]
    if not variants:
        return []
    # The best variant among those that reached the furthest episode: no comparison across episodes.
    furthest = max(finals[env_id, a][0] for a in variants)
    best = max((a for a in variants if finals[env_id, a][0] == furthest), key=medians.__getitem__)
    gap = optimum - medians[best]

    def against_ddpg(algo: str) -> str:
        if algo not in medians or "ddpg" not in medians or finals[env_id, algo][0] != finals[env_id, "ddpg"][0]:
            return "–"  # compared only at the same episode
        return "yes" if medians[algo] >= medians["ddpg"] else "no"

    return [
        f"| {env_id} | {furthest} | {best} | {gap:.4f} | {TARGET_GAPS[env_id]:.2f} | "
        f"{'yes' if gap <= TARGET_GAPS[env_id] else 'no'} | "
        f"{against_ddpg('rb_bnaf')} | {against_ddpg('gb_bnaf')} |"
    ]


README_START, README_END = "<!-- benchmark-results:start -->", "<!-- benchmark-results:end -->"


def update_readme(readme: Path, report_text: str) -> None:
    """Replace what lies between the README's results markers with the report's tables."""
    content = readme.read_text()
    if README_START not in content or README_END not in content:
        raise ValueError(f"{readme} has no {README_START} ... {README_END} block to fill in")
    tables = report_text[report_text.index("| problem |") :].replace("## Against the targets", "Against the targets:")
    head, rest = content.split(README_START, 1)
    _, tail = rest.split(README_END, 1)
    readme.write_text(f"{head}{README_START}\n{tables}{README_END}{tail}")


# =================================================================================== CLI
def _check_conf_file(parser: argparse.ArgumentParser, conf: Path, algos: list[str], envs: list[str]) -> None:
    """A hyperparameter file is one algorithm's (as the Zoo's --conf-file): one --algos, an entry per --envs."""
    from sb3_bnaf.zoo import _file_entries

    if not conf.is_file():
        parser.error(f"--conf-file: no such file {str(conf)!r}")
    if len(algos) != 1:
        parser.error(f"--conf-file holds one algorithm's settings: select one with --algos (got {','.join(algos)})")
    entries = _file_entries(conf)
    missing = [env_id for env_id in envs if env_id not in entries]
    if missing:
        parser.error(f"--conf-file: {conf} has no entry for {', '.join(missing)}; select its environments with --envs")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("command", nargs="?", default="run", choices=("run", "report"))
    parser.add_argument("--workers", type=int, default=2, help="local worker processes (without --scheduler)")
    parser.add_argument(
        "--scheduler",
        default=None,
        help=f"a running Dask scheduler (tcp://HOST:8786): each run becomes a task of its workers, which must all see "
        f"--runs-dir; this process alone writes the CSV ({CLUSTER_EXTRA})",
    )
    parser.add_argument("--algos", default=",".join(PAPER_ALGOS))
    parser.add_argument("--envs", default=",".join(PAPER_ENVS))
    parser.add_argument("--seeds", default="0,1,2,3,4")
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--eval-every", type=int, default=20)
    parser.add_argument(
        "--hyperparams",
        nargs="+",
        action=StoreDict,
        default={},
        help="override hyperparameters of every selected algorithm, as the Zoo's (e.g. learning_rate:'lin_1e-3'); "
        "give such runs their own --csv and --runs-dir",
    )
    parser.add_argument(
        "--conf-file",
        default=None,
        help="read the hyperparameters of the (one) selected algorithm from this file instead of hyperparams/<algo>.yml "
        "(e.g. hyperparams/tuned/rb_bnaf.yml); give such runs their own --csv and --runs-dir",
    )
    parser.add_argument(
        "--torch-compile",
        action="store_true",
        help="train NAF, BNAF and RB-BNAF with torch_compile=True (GB-BNAF and the Zoo's DDPG, TD3, SAC are unchanged)",
    )
    parser.add_argument(
        "--dt",
        default=None,
        help="a Δt sweep: the environments' dt keyword, comma-separated (e.g. 0.2,0.05); each Δt's rows go to "
        "<csv stem>_dt<Δt>.csv; episodes stay the unit of the budget (and of the noise decay)",
    )
    parser.add_argument("--csv", type=Path, default=DEFAULT_CSV)
    parser.add_argument("--runs-dir", type=Path, default=DEFAULT_RUNS)
    parser.add_argument(
        "--out-dir",
        type=Path,
        default=None,
        help="where the report goes: docs/benchmark for the paper CSV, else <csv dir>/<csv name>_report",
    )
    parser.add_argument(
        "--readme", type=Path, default=None, help="report: also put the tables into this file between its results markers"
    )
    args = parser.parse_args(argv)
    is_paper_csv = args.csv.resolve() == DEFAULT_CSV.resolve()
    if args.out_dir is None:
        # Another experiment's report must not replace the paper's figures and RESULTS.md.
        args.out_dir = DEFAULT_OUT_DIR if is_paper_csv else args.csv.parent / f"{args.csv.stem}_report"
    if args.command == "report":
        text = report(args.csv, args.out_dir)
        if args.readme is not None:
            update_readme(args.readme, text)
        print(text)
        return
    algos, envs = args.algos.split(","), args.envs.split(",")
    for algo in algos:
        if algo not in BENCHMARK_ALGOS:
            parser.error(f"--algos: unknown algorithm {algo!r}; choose from {', '.join(BENCHMARK_ALGOS)}")
    for env_id in envs:
        if env_id not in PAPER_ENVS:
            parser.error(f"--envs: unknown environment {env_id!r}; choose from {', '.join(PAPER_ENVS)}")
    if args.workers < 1 or args.episodes < 1 or args.eval_every < 1:
        parser.error("--workers, --episodes and --eval-every must be >= 1")
    dts: list[float | None] = [None]
    if args.dt is not None:
        try:
            dts = [float(value) for value in args.dt.split(",")]
        except ValueError:
            parser.error(f"--dt: comma-separated numbers expected, got {args.dt!r}")
        if not all(0 < dt <= 1 for dt in dts):
            parser.error(f"--dt: each step must be in (0, 1], got {args.dt}")
    another_experiment = args.hyperparams or args.conf_file or args.dt
    if another_experiment and (is_paper_csv or args.runs_dir.resolve() == DEFAULT_RUNS.resolve()):
        parser.error(
            "--hyperparams, --conf-file and --dt runs are another experiment: give them their own --csv and --runs-dir"
        )
    if another_experiment and args.out_dir.resolve() == DEFAULT_OUT_DIR.resolve():
        parser.error(f"--out-dir: {DEFAULT_OUT_DIR} holds the paper's report; give another experiment its own")
    if args.conf_file is not None:
        _check_conf_file(parser, Path(args.conf_file), algos, envs)
    seeds = [int(s) for s in args.seeds.split(",")]

    # Seed-major order: a partial benchmark has every (algorithm, problem) pair at the lower seeds.
    def overrides(algo: str) -> tuple[tuple[str, Any], ...]:
        # GB-BNAF trains with the eager loss whatever the flag says (it warns): the flag is not passed.
        compile_flag = {"torch_compile": True} if args.torch_compile and algo in ("naf", "bnaf", "rb_bnaf") else {}
        return tuple(sorted({**args.hyperparams, **compile_flag}.items()))

    for dt in dts:
        env_kwargs = () if dt is None else (("dt", dt),)
        csv_path = args.csv if dt is None else dt_csv(args.csv, dt)
        specs = [
            RunSpec(a, e, s, args.episodes, args.eval_every, overrides(a), args.conf_file, env_kwargs)
            for s in seeds
            for e in envs
            for a in algos
        ]
        if args.scheduler is not None:
            run_on_cluster(specs, args.scheduler, csv_path, args.runs_dir)
        else:
            run_all(specs, args.workers, csv_path, args.runs_dir)
        if dt is None:
            print(report(csv_path, args.out_dir))
    if args.dt is not None:
        print(f"Δt sweep rows in {', '.join(str(dt_csv(args.csv, dt)) for dt in dts)}; report: python -m sb3_bnaf.dt_sweep")


def dt_csv(csv_path: Path, dt: float) -> Path:
    """The CSV of a Δt sweep's runs at step ``dt``: ``<stem>_dt<dt>.csv`` beside ``csv_path``."""
    return csv_path.with_name(f"{csv_path.stem}_dt{dt:g}{csv_path.suffix}")


if __name__ == "__main__":
    main()
