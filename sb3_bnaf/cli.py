"""The ``sb3-bnaf`` command: ``sb3-bnaf train|enjoy|optimal|plot-trajectory [ARGS ...]``.

* ``train``: the RL Zoo's ``train`` with NAF, BNAF, RB-BNAF, GB-BNAF (:mod:`sb3_bnaf.train`);
* ``enjoy``: the Zoo's ``enjoy``, with the optimality gap (:mod:`sb3_bnaf.enjoy`);
* ``optimal``: solve a problem for J* and its optimal controls (:mod:`sb3_bnaf.optimal`);
* ``plot-trajectory``: a trained agent's greedy trajectory beside the optimum (:mod:`sb3_bnaf.plot_trajectory`).

``sb3-bnaf COMMAND --help`` shows each command's flags.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

__all__ = ["COMMANDS", "main"]


def _train(argv: Sequence[str], prog: str) -> int:
    from sb3_bnaf.train import main

    return main(argv, prog=prog)


def _enjoy(argv: Sequence[str], prog: str) -> int:
    from sb3_bnaf.enjoy import main

    return main(argv, prog=prog)


def _optimal(argv: Sequence[str], prog: str) -> int:
    from sb3_bnaf.optimal import main

    return main(list(argv))


def _plot_trajectory(argv: Sequence[str], prog: str) -> int:
    from sb3_bnaf.plot_trajectory import main

    return main(argv, prog=prog)


#: Command name -> (runner, one-line help). Imports are deferred: each command loads only what it needs.
COMMANDS: dict[str, tuple[Callable[[Sequence[str], str], int], str]] = {
    "train": (_train, "train an agent (the RL Zoo's train, with naf, bnaf, rb_bnaf, gb_bnaf)"),
    "enjoy": (_enjoy, "run a trained agent (the RL Zoo's enjoy) and print the optimality gap"),
    "optimal": (_optimal, "solve a problem for its optimal value J* and controls"),
    "plot-trajectory": (_plot_trajectory, "plot a trained agent's greedy trajectory beside the optimum"),
}


def main(argv: Sequence[str] | None = None) -> int:
    """Dispatch ``sb3-bnaf COMMAND ARGS ...`` to the command's own parser.

    Parameters
    ----------
    argv:
        The arguments after ``sb3-bnaf`` (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The command's exit status.
    """
    parser = argparse.ArgumentParser(
        prog="sb3-bnaf",
        description="NAF, BNAF, RB-BNAF and GB-BNAF in the RL Baselines3 Zoo.",
        epilog="Run 'sb3-bnaf COMMAND --help' for a command's flags.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "command",
        choices=list(COMMANDS),
        metavar="COMMAND",
        help="; ".join(f"{name}: {text}" for name, (_, text) in COMMANDS.items()),
    )
    parser.add_argument("args", nargs=argparse.REMAINDER, help="the command's arguments")
    args = parser.parse_args(sys.argv[1:] if argv is None else list(argv))
    runner, _ = COMMANDS[args.command]
    return int(runner(args.args, f"sb3-bnaf {args.command}") or 0)


if __name__ == "__main__":
    sys.exit(main())
