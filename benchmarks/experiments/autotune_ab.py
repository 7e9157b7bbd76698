"""A/B: does ``torch.compile(mode="max-autotune-no-cudagraphs")`` make the compiled loss and gradient faster on the CPU?

    python benchmarks/experiments/autotune_ab.py [--algo naf] [--calls 300] [--repeats 7] [--pause PATTERN]

Both variants compute ``loss_and_gradients`` (the ``torch.func.grad`` update of ``NAF.train``) on one
fixed replay batch of a model on ``sb3_bnaf/Pendulum-v0`` (256-128 networks, batch 128, one torch
thread, subnormals flushed): A compiled as ``train()`` compiles it (the default mode), B with
max-autotune, where inductor benchmarks its C++ GEMM templates against ATen's products and keeps
the faster. The variants alternate (A B A B ...) after both compiled; the median microseconds per
call are printed, with the largest difference of their losses and gradients. ``--pause PATTERN``
stops the processes whose command line matches it (``pgrep -f``) while the timings run, and
continues them after (a benchmark that shares the machine).
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import time

import torch as th
from update_ab import alternating_microseconds, print_medians, trained_pendulum_model  # this folder

from sb3_bnaf import BNAF, NAF, RBBNAF
from sb3_bnaf.common.loss import loss_and_gradients
from sb3_bnaf.common.numerics import flush_denormals


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", default="naf", choices=("naf", "bnaf", "rb_bnaf"))
    parser.add_argument("--calls", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--pause", default=None, help="pgrep -f pattern of processes to stop during the timings")
    args = parser.parse_args()
    model = trained_pendulum_model({"naf": NAF, "bnaf": BNAF, "rb_bnaf": RBBNAF}[args.algo])
    batch = model.replay_buffer.sample(128)
    autotuned = th.compile(loss_and_gradients, mode="max-autotune-no-cudagraphs")

    def call(function):
        return lambda: function(
            model._bellman_loss_module, tuple(p.detach() for p in model._params), batch, model.gamma, model.loss
        )

    variants = {"A default mode": call(model._loss_and_gradients), "B max-autotune-no-cudagraphs": call(autotuned)}
    with flush_denormals():
        start = time.perf_counter()
        loss_b, _, gradients_b = variants["B max-autotune-no-cudagraphs"]()
        loss_a, _, gradients_a = variants["A default mode"]()
        print(f"# first call of B (compiles and autotunes): {time.perf_counter() - start:.1f} s")
        difference = max(
            [(loss_a - loss_b).abs().item()] + [(a - b).abs().max().item() for a, b in zip(gradients_a, gradients_b)]
        )
        print(f"# largest difference of the loss and gradients between A and B: {difference:.3g}")
        pattern = ["pgrep", "-f", args.pause] if args.pause else None
        found = subprocess.run(pattern, capture_output=True, text=True).stdout.split() if pattern else []
        paused = [pid for pid in found if int(pid) not in (os.getpid(), os.getppid())]  # not this script (its own pattern)
        for pid in paused:
            os.kill(int(pid), signal.SIGSTOP)
        try:
            results = alternating_microseconds(variants, args.calls, args.repeats)
        finally:
            for pid in paused:
                os.kill(int(pid), signal.SIGCONT)
    print(f"# {args.calls} calls x {args.repeats} repeats, alternating; 1 torch thread; {len(paused)} processes paused")
    print_medians(results, "loss and gradient")


if __name__ == "__main__":
    main()
