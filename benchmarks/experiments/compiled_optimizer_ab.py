"""A/B: does compiling Adam's step and the Polyak update pay, on top of the compiled loss?

    python benchmarks/experiments/compiled_optimizer_ab.py [--updates 300] [--repeats 5]

Both variants run the update of ``NAF.train`` on one fixed replay batch of a BNAF model on
``sb3_bnaf/Pendulum-v0`` (256-128 networks, batch 128, one torch thread, subnormals flushed), with
the loss compiled (``torch_compile=True``):

* A: what ``train()`` does: fused Adam (``fused=True``), then ``torch._foreach_lerp_`` for Polyak;
* B: Adam (foreach, the form ``torch.compile`` handles) and the Polyak update, both inside one
  ``torch.compile``'d function (PyTorch's "compiled optimizer" recipe).

The variants alternate (A B A B ...); the median microseconds per update of each are printed.
"""

from __future__ import annotations

import argparse
import time

import torch as th
from update_ab import alternating_microseconds, print_medians, trained_pendulum_model  # this folder

from sb3_bnaf import BNAF
from sb3_bnaf.common.loss import compiled_bellman_loss
from sb3_bnaf.common.numerics import flush_denormals


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--updates", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    model = trained_pendulum_model(BNAF)
    q_net, q_net_target = model.q_net, model.q_net_target
    params, target_params = list(q_net.parameters()), list(q_net_target.parameters())
    fused_adam = model.policy.optimizer
    foreach_adam = th.optim.Adam(params, lr=1e-3)
    foreach_adam.load_state_dict(fused_adam.state_dict())
    loss_function = compiled_bellman_loss()
    batch = model.replay_buffer.sample(128)

    @th.compile
    def step_and_polyak() -> None:
        foreach_adam.step()
        th._foreach_lerp_(target_params, params, model.tau)

    def update_a() -> None:
        loss, _ = loss_function(q_net, q_net_target, batch, model.gamma, model.loss)
        fused_adam.zero_grad(set_to_none=True)
        loss.backward()
        fused_adam.step()
        with th.no_grad():
            th._foreach_lerp_(target_params, params, model.tau)

    def update_b() -> None:
        loss, _ = loss_function(q_net, q_net_target, batch, model.gamma, model.loss)
        foreach_adam.zero_grad(set_to_none=True)
        loss.backward()
        step_and_polyak()

    with flush_denormals():
        start = time.perf_counter()
        update_b()
        print(f"# first call of B (compiles the optimizer step): {time.perf_counter() - start:.1f} s")
        variants = {"A fused Adam + foreach lerp": update_a, "B compiled Adam + lerp": update_b}
        results = alternating_microseconds(variants, args.updates, args.repeats)
    print(f"# {args.updates} updates x {args.repeats} repeats, alternating; 1 torch thread; loss compiled in both")
    print_medians(results, "update")


if __name__ == "__main__":
    main()
