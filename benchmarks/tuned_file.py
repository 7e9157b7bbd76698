"""Print an Optuna trial's settings as a hyperparameter-file entry (for ``hyperparams/tuned/``).

    python benchmarks/tuned_file.py --storage hyperparams/tuned/studies/gb_bnaf_pendulum.log \\
        --study-name gb_bnaf_pendulum --algo gb_bnaf --env sb3_bnaf/Pendulum-v0 --episodes 1000 [--trial-id N]

See :func:`sb3_bnaf.zoo.trial_entry` (the study's best trial by default).
"""

from __future__ import annotations

import argparse

from sb3_bnaf.zoo import ALGO_CLASSES, load_study, register, trial_entry


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--storage", required=True, help="a journal file (*.log) or an SQLAlchemy URL")
    parser.add_argument("--study-name", required=True)
    parser.add_argument("--algo", required=True, choices=sorted(ALGO_CLASSES))
    parser.add_argument("--env", required=True)
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--trial-id", type=int, default=None, help="default: the study's best trial")
    args = parser.parse_args()
    register()
    print(trial_entry(load_study(args.storage, args.study_name), args.algo, args.env, args.episodes, args.trial_id), end="")


if __name__ == "__main__":
    main()
