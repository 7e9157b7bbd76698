"""Where the compiled loss and gradient of one update spends its time, and what dynamo's guard check costs.

    python benchmarks/experiments/compiled_loss_profile.py [--algo bnaf] [--calls 300] [--repeats 5]

A model of ``--algo`` on ``sb3_bnaf/Pendulum-v0`` (256-128 networks, batch 128, one torch thread,
``torch_compile=True``) trains 400 steps; then its compiled ``loss_and_gradients`` runs on one fixed
replay batch: alternately with dynamo's guard check and with it skipped
(``torch.compiler.set_stance(skip_guard_eval_unsafe=True)``, safe here: one model, one batch), the
median microseconds per call of each; then ``torch.profiler``'s table of 100 calls (self CPU time).
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import torch as th
from torch.profiler import ProfilerActivity, profile

from sb3_bnaf import BNAF, NAF, RBBNAF

ALGOS = {"naf": NAF, "bnaf": BNAF, "rb_bnaf": RBBNAF}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", default="bnaf", choices=sorted(ALGOS))
    parser.add_argument("--calls", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    th.set_num_threads(1)
    env = gym.make("sb3_bnaf/Pendulum-v0")
    model = ALGOS[args.algo]("MlpPolicy", env, torch_compile=True, learning_starts=128, seed=0)
    model.learn(400)
    batch = model.replay_buffer.sample(128)
    loss_and_gradients = model._loss_and_gradients

    def call() -> None:
        parameters = tuple(p.detach() for p in model._params)
        loss_and_gradients(model._bellman_loss_module, parameters, batch, model.gamma, model.loss, model.centre_penalty)

    def microseconds() -> float:
        start = time.perf_counter()
        for _ in range(args.calls):
            call()
        return (time.perf_counter() - start) / args.calls * 1e6

    for _ in range(20):
        call()
    guarded, skipped = [], []
    for _ in range(args.repeats):
        guarded.append(microseconds())
        with th.compiler.set_stance(skip_guard_eval_unsafe=True):
            skipped.append(microseconds())
    print(f"# {args.algo}, torch {th.__version__}, 1 thread, {args.calls} calls x {args.repeats} repeats, alternating")
    for name, values in (("guards checked", guarded), ("guards skipped", skipped)):
        print(f"{name}: median {statistics.median(values):.0f} us per call  {[round(v) for v in values]}")
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        for _ in range(100):
            call()
    print(prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=12))


if __name__ == "__main__":
    main()
