"""One benchmark run (algorithm, problem, seed): its model, its training with checkpoints, and the local worker pool."""

from __future__ import annotations

import argparse
import contextlib
import csv
import fcntl
import json
import multiprocessing
import os
import pickle
import random
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from sb3_bnaf.benchmark.results import append_row, csv_fields, csv_lock, format_row, read_rows
from sb3_bnaf.common.evaluation import greedy_episode, total_variation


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


# ============================================================================== one run
#: Each run's evaluations, one JSON line each, beside its checkpoints.
ROWS_FILE = "rows.jsonl"


def run_episodes(csv_path: Path, spec: RunSpec) -> list[int]:
    """The episodes of ``spec``'s run that the CSV holds, in order."""
    key = (spec.algo, spec.env_id, spec.seed)
    return sorted(r["episode"] for r in read_rows(csv_path) if (r["algo"], r["env"], r["seed"]) == key)


def drop_rows(csv_path: Path, spec: RunSpec) -> int:
    """Remove the rows of ``spec``'s run (it restarts from scratch); returns how many there were."""
    if not csv_path.exists():
        return 0
    with csv_lock(csv_path):
        rows = read_rows(csv_path)
        fields = csv_fields(csv_path)
        kept = [r for r in rows if (r["algo"], r["env"], r["seed"]) != (spec.algo, spec.env_id, spec.seed)]
        if len(kept) == len(rows):
            return 0
        tmp = csv_path.with_suffix(".tmp")
        with open(tmp, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=fields)
            writer.writeheader()
            writer.writerows(format_row(r, fields) for r in kept)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, csv_path)
    return len(rows) - len(kept)


# ================================================================================ report
def _build_model(spec: RunSpec, run_dir: Path) -> Any:
    """The model exactly as ``python -m sb3_bnaf.train`` builds it (the Zoo's experiment manager)."""
    from sb3_bnaf.zoo import ExperimentManager, episode_length, register

    register()
    probe = gym.make(spec.env_id, **dict(spec.env_kwargs))
    steps = spec.episodes * episode_length(probe)
    probe.close()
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
    with run_lock(lock_dir, spec):
        if needs_training(spec, csv_path, runs_root):
            train_run(spec, runs_root / spec.name, lambda row: append_row(csv_path, row), progress)
    return spec.name


@contextlib.contextmanager
def run_lock(lock_dir: Path, spec: RunSpec, wait: float = 0.0) -> Iterator[None]:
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
        # torch_compile is a speed setting, not part of the run: a checkpoint saved without it resumes
        # compiled when the run asks for it now (--torch-compile).
        compile_flag = dict(spec.overrides).get("torch_compile")
        custom_objects = None if compile_flag is None else {"torch_compile": compile_flag}
        model = algo_class.load(run_dir / "model.zip", env=model.get_env(), device="cpu", custom_objects=custom_objects)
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
        """The CSV row of the greedy episode after ``episode`` episodes: its return and its control's total variation."""
        value, controls = greedy_episode(model, spec.env_id, **dict(spec.env_kwargs))
        return dict(
            algo=spec.algo,
            env=spec.env_id,
            seed=spec.seed,
            episode=episode,
            greedy_return=value,
            total_variation=total_variation(controls),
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
    try:
        model.learn(remaining, callback=GreedyEvaluation(), reset_num_timesteps=meta is None)
    finally:  # also where a stop (Ctrl-C) or an error ends the run: its Monitor files are closed
        model.get_env().close()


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
