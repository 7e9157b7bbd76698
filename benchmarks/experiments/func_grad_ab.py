"""A/B: the compiled update with ``torch.func.grad`` against the compiled loss and ``backward()``.

    python benchmarks/experiments/func_grad_ab.py [--algo bnaf] [--updates 300] [--repeats 7]

Both variants compute the loss and its gradient for one fixed replay batch of a model on
``sb3_bnaf/Pendulum-v0`` (256-128 networks, batch 128, one torch thread, subnormals flushed):

* A: ``compiled_bellman_loss`` (``torch.compile(bellman_loss)``), then ``zero_grad`` and
  ``loss.backward()``: what ``train()`` did with ``torch_compile=True`` before;
* B: ``compiled_loss_and_gradients`` (``torch.compile`` of ``torch.func.grad`` of the same loss),
  the gradients then set as the parameters' ``.grad``: what ``train()`` does now.

The variants alternate (A B A B ...) and the median microseconds per gradient of each are printed,
after the largest difference between the two gradients. The optimizer step is the same in both and
not timed.
"""

from __future__ import annotations

import argparse
import statistics

import torch as th
from update_ab import alternating_microseconds, print_medians, trained_pendulum_model  # this folder

import sb3_bnaf
from sb3_bnaf.common.loss import compiled_bellman_loss, compiled_loss_and_gradients
from sb3_bnaf.common.numerics import flush_denormals

ALGOS = {"naf": sb3_bnaf.NAF, "bnaf": sb3_bnaf.BNAF, "rb_bnaf": sb3_bnaf.RBBNAF}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", default="bnaf", choices=sorted(ALGOS))
    parser.add_argument("--updates", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    model = trained_pendulum_model(ALGOS[args.algo])
    q_net, q_net_target, params = model.q_net, model.q_net_target, model._params
    batch = model.replay_buffer.sample(128)
    loss_function, loss_and_gradients = compiled_bellman_loss(), compiled_loss_and_gradients()

    def gradient_a() -> None:
        loss, _ = loss_function(q_net, q_net_target, batch, model.gamma, model.loss)
        model.policy.optimizer.zero_grad(set_to_none=True)
        loss.backward()

    def gradient_b() -> None:
        module = model._bellman_loss_module
        _, _, gradients = loss_and_gradients(module, tuple(p.detach() for p in params), batch, model.gamma, model.loss)
        for parameter, gradient in zip(params, gradients):
            parameter.grad = gradient

    with flush_denormals():
        gradient_a()  # compiles A (learn() compiled B)
        a_gradients = [p.grad.clone() for p in params]
        gradient_b()
        b_gradients = [p.grad.clone() for p in params]
        print(f"# {args.algo}, torch {th.__version__}, 1 torch thread, {args.updates} updates x {args.repeats} repeats")
        largest = max((a - b).abs().max().item() for a, b in zip(a_gradients, b_gradients))
        print(f"largest difference between the two gradients: {largest:.3g}")
        variants = {"A: compiled loss + backward()": gradient_a, "B: compiled torch.func.grad": gradient_b}
        timings = alternating_microseconds(variants, args.updates, args.repeats)
    print_medians(timings, "gradient")
    a, b = (statistics.median(values) for values in timings.values())
    print(f"B takes {b / a:.2f} of A's time")


if __name__ == "__main__":
    main()
