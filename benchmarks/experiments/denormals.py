"""The cost of subnormal numbers in Adam's moments, and what flushing them saves.

    python benchmarks/experiments/denormals.py [--algo bnaf] [--train-steps 2000] [--repeats 5]

Trains a model on ``sb3_bnaf/Pendulum-v0`` (one torch thread), counts the subnormal entries of
Adam's first moments (dead ReLU units: their gradient is exactly zero, so their moment decays
into the subnormal range and sticks there), then times the optimizer step with and without
flush-to-zero, alternating, on the same parameters and gradients.
"""

from __future__ import annotations

import argparse
import contextlib
import platform
import statistics
import time
from unittest import mock

import torch as th

import sb3_bnaf
from sb3_bnaf import BNAF, GBBNAF, NAF, RBBNAF, DecayingOrnsteinUhlenbeckNoise
from sb3_bnaf.common.numerics import flush_denormals

ALGOS = {"naf": NAF, "bnaf": BNAF, "rb_bnaf": RBBNAF, "gb_bnaf": GBBNAF}


def step_time(optimizer: th.optim.Optimizer, flush: bool, steps: int = 200) -> float:
    """Microseconds per optimizer step (state copied back afterwards, so both variants see the same)."""
    saved = {p: {k: v.clone() if th.is_tensor(v) else v for k, v in s.items()} for p, s in optimizer.state.items()}
    params = [p for group in optimizer.param_groups for p in group["params"]]
    values = [p.detach().clone() for p in params]
    start = time.perf_counter()
    if flush:
        with flush_denormals():
            for _ in range(steps):
                optimizer.step()
    else:
        for _ in range(steps):
            optimizer.step()
    elapsed = (time.perf_counter() - start) / steps * 1e6
    with th.no_grad():
        for p, v in zip(params, values):
            p.copy_(v)
    for p, s in saved.items():
        optimizer.state[p].update(s)
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", default="bnaf", choices=tuple(ALGOS))
    parser.add_argument("--train-steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    th.set_num_threads(1)
    model = ALGOS[args.algo](
        "MlpPolicy", "sb3_bnaf/Pendulum-v0", action_noise=DecayingOrnsteinUhlenbeckNoise(action_dim=1), seed=0
    )
    # Trained as plain IEEE (without the flush that train() does), so that subnormals build up.
    with mock.patch("sb3_bnaf.naf.naf.flush_denormals", contextlib.nullcontext):
        model.learn(args.train_steps)
    optimizer = model.policy.optimizer
    tiny = th.finfo(th.float32).tiny
    moments = [state["exp_avg"] for state in optimizer.state.values()]
    subnormal = sum(int(((m != 0) & (m.abs() < tiny)).sum()) for m in moments)
    total = sum(m.numel() for m in moments)
    print(f"# sb3-bnaf {sb3_bnaf.__version__}, torch {th.__version__}, {platform.processor() or platform.machine()}, 1 thread")
    print(f"{args.algo} after {args.train_steps} steps: {subnormal} of {total} Adam first-moment entries are subnormal")
    times: dict[bool, list[float]] = {False: [], True: []}
    for _ in range(args.repeats):
        for flush in (False, True):
            times[flush].append(step_time(optimizer, flush))
    plain, flushed = statistics.median(times[False]), statistics.median(times[True])
    print(f"fused Adam step: {plain:.0f} us as IEEE, {flushed:.0f} us flushing subnormals ({plain / flushed:.2f}x)")


if __name__ == "__main__":
    main()
