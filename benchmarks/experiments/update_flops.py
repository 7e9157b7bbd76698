"""The matrix products of one gradient step: the NAF family against SB3's DDPG, counted (issue #20).

THROUGHPUT.md argues that where the matrix products are most of an update, the ratio of the NAF
family's training rate to DDPG's tends to the ratio of their products, whatever the overhead around
them. This script counts them instead of reading them off the code: it builds each algorithm as
``benchmarks/throughput.py`` does (256-128 ReLU networks, batch 128, ``sb3_bnaf/Pendulum-v0``), fills
one batch, and runs one ``train()`` call under ``torch.profiler`` with the operands' shapes and FLOPs
recorded, keeping the matrix products (``aten::mm``, ``addmm``, ``bmm``, ``baddbmm``). Eager, so that
every product is an aten call it can see; ``torch_compile=True`` runs the same products inside one graph.

    python benchmarks/experiments/update_flops.py [--algos naf,bnaf,rb_bnaf,gb_bnaf,ddpg,td3] [--time 7]

Counting is exact and does not depend on the machine's load, so it can run beside other jobs.
``--time N`` also times each algorithm's products alone, replayed on fresh tensors of the recorded
shapes (contiguous, where the real backward passes some transposed), N repeats alternating between the
algorithms, one thread: the floor under an update's time on this machine, and the rate at which it runs
them. That part is a timing, so run it on an idle machine.
"""

from __future__ import annotations

import argparse
import collections
import importlib.util
import pathlib
import statistics
from collections.abc import Callable

import torch as th
from torch.profiler import ProfilerActivity, profile
from update_ab import alternating_microseconds  # this folder

# The product kernels themselves; aten::matmul and aten::linear dispatch to them, so counting these
# four names counts every product once.
PRODUCTS = {"aten::mm", "aten::addmm", "aten::bmm", "aten::baddbmm"}


def _throughput_module():
    # throughput.py is a script beside this folder, not a package module: load it by path, as tests do.
    path = pathlib.Path(__file__).resolve().parents[1] / "throughput.py"
    spec = importlib.util.spec_from_file_location("throughput", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def count(name: str, updates: int) -> tuple[float, collections.Counter]:
    """(matrix-product FLOPs per update, Counter of (op, operand shapes, FLOPs) over `updates` updates)."""
    model = _throughput_module().build(name, n_envs=1)
    model.learn(256)  # fills one batch; the first updates run here, outside the count
    with profile(activities=[ProfilerActivity.CPU], record_shapes=True, with_flops=True) as prof:
        model.train(gradient_steps=updates, batch_size=model.batch_size)
    products = [event for event in prof.events() if event.name in PRODUCTS]
    calls = collections.Counter(
        (e.name.removeprefix("aten::"), tuple(tuple(s) for s in e.input_shapes if s), e.flops) for e in products
    )
    return sum(e.flops for e in products) / updates, calls


def replay(calls: collections.Counter, updates: int) -> Callable[[], None]:
    """A function that runs `updates` updates' worth of the recorded products on fresh tensors."""
    ops = {"mm": th.mm, "addmm": th.addmm, "bmm": th.bmm, "baddbmm": th.baddbmm}
    work = [(ops[op], [th.randn(shape) for shape in shapes]) for (op, shapes, _), n in calls.items() for _ in range(n)]

    def run() -> None:
        for op, operands in work:
            op(*operands)

    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algos", default="naf,bnaf,rb_bnaf,gb_bnaf,ddpg,td3")
    parser.add_argument("--updates", type=int, default=2, help="updates counted (TD3 updates its actor every second)")
    parser.add_argument("--time", type=int, default=0, metavar="N", help="also time the products alone, N repeats")
    args = parser.parse_args()
    th.set_num_threads(1)
    print(f"torch {th.__version__}; one train() call of {args.updates} gradient steps, batch 128, 256-128 networks\n")
    totals, runs = {}, {}
    for name in args.algos.split(","):
        per_update, calls = count(name, args.updates)
        totals[name] = per_update
        runs[name] = replay(calls, args.updates)
        # The hidden 256-128 layer's products (forward, input and weight gradient) are batch x 256 x 128
        # multiply-adds each, per network in a stacked product; the rest are the thin first and last layers.
        layer = 2 * 128 * 256 * 128
        big = sum(n * flops / layer for (_, _, flops), n in calls.items() if flops >= layer)
        n_calls = sum(calls.values()) / args.updates
        print(f"## {name}: {per_update / 1e6:.2f} MFLOP of matrix products per update, {n_calls:g} calls")
        print(f"   the hidden 256x128 layer: {big / args.updates:g} products of {layer / 1e6:.2f} MFLOP per update")
        for (op, shapes, flops), n in sorted(calls.items(), key=lambda item: -item[0][2] * item[1]):
            print(f"   {n / args.updates:5g} x {op}{list(shapes)}, {flops / 1e6:.3f} MFLOP each")
        print()
    if "ddpg" in totals:
        print("MFLOP per update relative to DDPG:")
        for name, per_update in totals.items():
            print(f"  {name}: {per_update / totals['ddpg']:.3f}")
    if args.time:
        # One call of a replay is `updates` updates' worth of products.
        timings = alternating_microseconds(runs, updates=50, repeats=args.time)
        medians = {name: statistics.median(values) / args.updates for name, values in timings.items()}
        print(f"\nThe products alone, replayed (median of {args.time} repeats of 50 calls, one thread):")
        for name, micros in medians.items():
            relative = f", {micros / medians['ddpg']:.3f} of DDPG's" if "ddpg" in medians else ""
            print(f"  {name}: {micros:.0f} µs per update, {totals[name] / micros / 1e3:.1f} GFLOP/s{relative}")


if __name__ == "__main__":
    main()
