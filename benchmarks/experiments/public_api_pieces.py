"""The pieces of the training step on public torch APIs against the private calls they replaced (issue #20).

    python benchmarks/experiments/public_api_pieces.py [--calls 2000] [--repeats 7]

On NAF's default network (three stacked 256-128 MLPs: six parameter tensors), one thread, each
pair alternating within one process (median over the repeats of the mean time per call):

* ``Adam(fused=True).step()`` against the fused kernel ``torch._fused_adam_`` called directly
  (what the former ``LeanAdam`` did), and torch's public functional ``torch.optim.adam.adam``;
* Polyak averaging as one ``lerp_`` per tensor against ``torch._foreach_lerp_``;
* the stacked parameters read by iterating the ``ParameterList`` s against their ``._parameters`` dict.

The private calls are used here only, to measure what leaving them cost; ``sb3_bnaf/`` uses none.
Recorded output: ``benchmarks/results/public_api_pieces.txt`` (docs/benchmark/THROUGHPUT.md).
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from collections.abc import Callable

import torch as th
from torch.optim.adam import adam

from sb3_bnaf import NAF


def per_call_us(function: Callable[[], object], calls: int) -> float:
    start = time.perf_counter()
    for _ in range(calls):
        function()
    return (time.perf_counter() - start) / calls * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    th.set_num_threads(1)
    model = NAF("MlpPolicy", "sb3_bnaf/Pendulum-v0", device="cpu", seed=0)
    params = list(model.q_net.parameters())
    targets = [p.detach().clone() for p in model.q_net_target.parameters()]
    for p in params:
        p.grad = th.randn_like(p) * 1e-3
    optimizer = model.policy.optimizer
    optimizer.step()  # the state (exp_avg, exp_avg_sq, step) exists from here
    state = [optimizer.state[p] for p in params]
    group = optimizer.param_groups[0]
    beta1, beta2 = group["betas"]
    grads = [p.grad for p in params]
    exp_avgs = [s["exp_avg"] for s in state]
    exp_avg_sqs = [s["exp_avg_sq"] for s in state]
    steps = [s["step"] for s in state]
    data = [p.detach() for p in params]
    mlp = model.q_net.mlp
    lists = [module for module in mlp.modules() if isinstance(module, th.nn.ParameterList)]

    def fused_kernel() -> None:
        with th.no_grad():
            for step in steps:
                step += 1
            th._fused_adam_(
                data, grads, exp_avgs, exp_avg_sqs, [], steps, lr=group["lr"], beta1=beta1, beta2=beta2,
                weight_decay=0.0, eps=group["eps"], amsgrad=False, maximize=False,
            )  # fmt: skip

    def functional_adam() -> None:
        with th.no_grad():
            adam(
                data, grads, exp_avgs, exp_avg_sqs, [], steps, fused=True, lr=group["lr"], beta1=beta1, beta2=beta2,
                weight_decay=0.0, eps=group["eps"], amsgrad=False, maximize=False,
            )  # fmt: skip

    def lerp_per_tensor() -> None:
        with th.no_grad():
            for target, online in zip(targets, data):
                target.lerp_(online, 0.01)

    def foreach_lerp() -> None:
        with th.no_grad():
            th._foreach_lerp_(targets, data, 0.01)

    pairs = {
        "Adam(fused=True).step() [public]": optimizer.step,
        "torch._fused_adam_ [private]": fused_kernel,
        "torch.optim.adam.adam(fused=True) [public functional]": functional_adam,
        "lerp_ per tensor [public]": lerp_per_tensor,
        "torch._foreach_lerp_ [private]": foreach_lerp,
        "ParameterList iteration [public]": lambda: [list(parameters) for parameters in lists],
        "ParameterList._parameters [private]": lambda: [list(parameters._parameters.values()) for parameters in lists],
    }
    times: dict[str, list[float]] = {name: [] for name in pairs}
    for function in pairs.values():
        per_call_us(function, 100)  # warm-up
    for _ in range(args.repeats):
        for name, function in pairs.items():
            times[name].append(per_call_us(function, args.calls))
    print(f"# torch {th.__version__}, {platform.machine()} {platform.processor() or ''}, 1 thread, NAF's default network")
    print(f"# {args.calls} calls x {args.repeats} repeats, alternating; median of the per-call means")
    for name, values in times.items():
        print(f"{name:58s} {statistics.median(values):8.1f} us")


if __name__ == "__main__":
    main()
