"""Where the compiled loss and gradient of one update spends its time, and what dynamo's guard check costs.

    python benchmarks/experiments/compiled_loss_profile.py [--algo bnaf] [--calls 300] [--repeats 5]

A model of ``--algo`` on ``sb3_bnaf/Pendulum-v0`` as the update A/Bs train it (``update_ab.py``:
256-128 networks, batch 128, one torch thread, ``torch_compile=True``, 1000 steps); then its compiled
``loss_and_gradients`` runs on one fixed replay batch: alternately with dynamo's guard check and with
it skipped (``torch.compiler.set_stance(skip_guard_eval_unsafe=True)``, safe here: one model, one
batch), the median microseconds per call of each; then the guard check alone, timed directly (the
compiled entry's guard manager run on the call's arguments: dynamo's debugging API, private, so here
and not in the package); then ``torch.profiler``'s table of 100 calls (self CPU time), whose "TorchDynamo
Cache Lookup" row also holds the profiler's own cost.
"""

from __future__ import annotations

import argparse
import statistics
import time

import torch as th
from torch._dynamo.eval_frame import _debug_get_cache_entry_list
from torch.profiler import ProfilerActivity, profile
from update_ab import alternating_microseconds, print_medians, trained_pendulum_model  # this folder

from sb3_bnaf import BNAF, NAF, RBBNAF
from sb3_bnaf.common.loss import loss_and_gradients as eager_loss_and_gradients

ALGOS = {"naf": NAF, "bnaf": BNAF, "rb_bnaf": RBBNAF}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", default="bnaf", choices=sorted(ALGOS))
    parser.add_argument("--calls", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    model = trained_pendulum_model(ALGOS[args.algo])
    batch = model.replay_buffer.sample(128)
    loss_and_gradients = model._loss_and_gradients

    def call() -> None:
        parameters = tuple(p.detach() for p in model._params)
        loss_and_gradients(model._bellman_loss_module, parameters, batch, model.gamma, model.loss, model.centre_penalty)

    def call_skipping_guards() -> None:
        with th.compiler.set_stance(skip_guard_eval_unsafe=True):
            call()

    timings = alternating_microseconds(
        {"guards checked": call, "guards skipped": call_skipping_guards}, args.calls, args.repeats
    )
    print(f"# {args.algo}, torch {th.__version__}, 1 thread, {args.calls} calls x {args.repeats} repeats, alternating")
    print_medians(timings, "call")
    entries = _debug_get_cache_entry_list(eager_loss_and_gradients.__code__)  # torch.compile's entries are on the code
    frame_locals = dict(
        loss_module=model._bellman_loss_module,
        parameters=tuple(p.detach() for p in model._params),
        replay_data=batch,
        gamma=model.gamma,
        loss=model.loss,
        centre_penalty=model.centre_penalty,
    )
    guard_manager = entries[0].guard_manager
    assert guard_manager.check(frame_locals), "the compiled entry's guards should pass on the call's arguments"
    checks = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        for _ in range(1000):
            guard_manager.check(frame_locals)
        checks.append((time.perf_counter() - start) / 1000 * 1e6)
    print(
        f"guard check alone ({len(entries)} compiled entry): median {statistics.median(checks):.1f} us per call  "
        f"{[round(c, 1) for c in checks]}"
    )
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        for _ in range(100):
            call()
    print(prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=12))


if __name__ == "__main__":
    main()
