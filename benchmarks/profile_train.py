"""cProfile of training steps: where the time of one environment step goes.

    python benchmarks/profile_train.py [--algo bnaf] [--steps 2000] [--threads N] [--compile] [--sort tottime]

Used for docs/benchmark/THROUGHPUT.md (the breakdown of a BNAF step on sb3_bnaf/Pendulum-v0).
"""

from __future__ import annotations

import argparse
import cProfile
import pstats

import torch as th

import sb3_bnaf
from sb3_bnaf import DecayingOrnsteinUhlenbeckNoise


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", default="bnaf", choices=("naf", "bnaf", "rb_bnaf", "gb_bnaf"))
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--compile", action="store_true", help="torch_compile=True (compiled in the untimed warm-up)")
    parser.add_argument("--sort", default="cumulative", choices=("cumulative", "tottime"))
    args = parser.parse_args()
    if args.threads:
        th.set_num_threads(args.threads)
    algo = {"naf": sb3_bnaf.NAF, "bnaf": sb3_bnaf.BNAF, "rb_bnaf": sb3_bnaf.RBBNAF, "gb_bnaf": sb3_bnaf.GBBNAF}[args.algo]
    model = algo(
        "MlpPolicy",
        "sb3_bnaf/Pendulum-v0",
        action_noise=DecayingOrnsteinUhlenbeckNoise(action_dim=1),
        seed=0,
        torch_compile=args.compile,
    )
    model.learn(300)  # past learning_starts: every profiled step trains
    profile = cProfile.Profile()
    profile.enable()
    model.learn(args.steps, reset_num_timesteps=False)
    profile.disable()
    pstats.Stats(profile).sort_stats(args.sort).print_stats(35)


if __name__ == "__main__":
    main()
