"""The benchmark's runs as tasks of a Dask cluster (``--scheduler``); this process alone writes the CSV."""

from __future__ import annotations

import os
import time
import uuid
from pathlib import Path
from typing import Any

from sb3_bnaf.benchmark.results import append_row
from sb3_bnaf.benchmark.runs import RunSpec, done_episodes, merge_run_rows, needs_training, run_lock, train_run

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
    with run_lock(Path(runs_root) / ".locks", spec, wait=CLUSTER_LOCK_WAIT):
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
