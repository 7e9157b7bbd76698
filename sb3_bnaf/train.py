"""``python -m sb3_bnaf.train``: the RL Zoo's ``train`` script with NAF, BNAF, RB-BNAF and GB-BNAF.

Every flag of ``rl_zoo3 train`` works unchanged (``--algo``, ``--env``, ``-n``, ``-f``,
``--seed``, ``--eval-freq``, ``-P``, ``-optimize``, ``--storage``, ``-params``, ...); the
additions are the algorithms ``naf``, ``bnaf``, ``rb_bnaf``, ``gb_bnaf``, the project's
hyperparameter files, the decaying Ornstein-Uhlenbeck noise and the optimality gap in the
evaluation logs (see :mod:`sb3_bnaf.zoo` and ``docs/ZOO.md``). Example::

    python -m sb3_bnaf.train --algo gb_bnaf --env sb3_bnaf/VanDerPol-v0 -n 20000 -P --num-threads 1
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator, Sequence

from sb3_bnaf.zoo import patched_experiment_manager, register

__all__ = ["main", "patched_argv"]


@contextlib.contextmanager
def patched_argv(prog: str, argv: Sequence[str] | None) -> Iterator[None]:
    """Within the block ``sys.argv`` is ``[prog, *argv]`` (unchanged when ``argv`` is None).

    The Zoo's scripts parse ``sys.argv`` themselves; this lets them run in-process (tests, the
    ``sb3-bnaf`` command) with an explicit argument list.
    """
    if argv is None:
        yield
        return
    saved = sys.argv
    sys.argv = [prog, *argv]
    try:
        yield
    finally:
        sys.argv = saved


def main(argv: Sequence[str] | None = None, prog: str = "python -m sb3_bnaf.train") -> int:
    """Run the Zoo's ``train`` with this package's algorithms registered.

    Parameters
    ----------
    argv:
        The command-line arguments (default: ``sys.argv[1:]``).
    prog:
        The program name shown in usage and error messages.

    Returns
    -------
    int
        0 (errors raise, as in the Zoo; argparse exits with status 2 on bad arguments).
    """
    import rl_zoo3.train

    register()  # before the Zoo's parser reads ALGOS for its --algo choices
    with patched_experiment_manager(), patched_argv(prog, argv):
        rl_zoo3.train.train()
    return 0


if __name__ == "__main__":
    sys.exit(main())
