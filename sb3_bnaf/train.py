"""``python -m sb3_bnaf.train``: the RL Zoo's ``train`` script with NAF, BNAF, RB-BNAF and GB-BNAF.

Every flag of ``rl_zoo3 train`` works unchanged (``--algo``, ``--env``, ``-n``, ``-f``,
``--seed``, ``--eval-freq``, ``-P``, ``-optimize``, ``--storage``, ``-params``, ...); the
additions are the algorithms ``naf``, ``bnaf``, ``rb_bnaf``, ``gb_bnaf``, the project's
hyperparameter files, the decaying Ornstein-Uhlenbeck noise and the optimality gap in the
evaluation logs (see :mod:`sb3_bnaf.zoo` and ``docs/ZOO.md``). Flags added to the Zoo's:

``--objective-window K``
    With ``-optimize``: a trial's value (and each report to the pruner) is the mean greedy return
    of its last K evaluations (of ``--n-evaluations``), not the last one alone (default 1, the
    Zoo's objective).
``--search-options``
    With ``-optimize``: the samplers also search the options beyond the paper (``n_steps`` in
    {1, 3, 5}, ``n_value_networks`` in {1, 2}, ``centre_penalty`` in {0, 1e-3, 1e-2} for the bounded
    family (with ``centre_penalty_start`` in {0, 0.5} where it is not 0), ``hjb_weight`` in {0, 0.1, 1}
    where the environment has a problem); off by default.
``--heartbeat-interval S``, ``--grace-period S``, ``--trial-retries N``
    With ``-optimize`` and an RDB ``--storage`` (SQLite, PostgreSQL, ...): Optuna's heartbeat,
    on by default (60 s, 180 s, 3 retries). A trial whose worker died (no heartbeat for the grace
    period) is marked failed when another worker starts a trial, and run again with the same
    hyperparameters. ``--heartbeat-interval 0`` turns it off (the Zoo's behaviour).

Example::

    python -m sb3_bnaf.train --algo gb_bnaf --env sb3_bnaf/VanDerPol-v0 -n 20000 -P --num-threads 1
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Iterator, Sequence

from sb3_bnaf.zoo import TrialHeartbeat, experiment_manager_hook, register

__all__ = ["main", "patched_argv", "split_arguments"]

_OWN_HELP = """sb3_bnaf's additions to the Zoo's arguments below:
  --objective-window K  with -optimize: a trial's value is the mean greedy return of its last K
                        evaluations (1 <= K <= --n-evaluations; default 1, the Zoo's last evaluation)
  --search-options      with -optimize: also search the options beyond the paper (n_steps,
                        n_value_networks, centre_penalty, hjb_weight; docs/ZOO.md)
  --heartbeat-interval S, --grace-period S, --trial-retries N
                        with -optimize and an RDB --storage: trials write a heartbeat every S seconds
                        (default 60; 0: off); a running trial without one for the grace period (default
                        180) counts as dead and is retried with the same hyperparameters (default 3 times)
"""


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


def split_arguments(argv: Sequence[str], prog: str) -> tuple[argparse.Namespace, list[str]]:
    """This package's own flags (``--objective-window``, the heartbeat's), and the rest for the Zoo's parser.

    A bad value exits with status 2 and a message naming the flag, as argparse does.
    """
    # No abbreviations: a prefix of one of the Zoo's flags must reach the Zoo's parser untouched.
    parser = argparse.ArgumentParser(prog=prog, add_help=False, allow_abbrev=False)
    parser.add_argument("--objective-window", type=int, default=1, metavar="K")
    parser.add_argument("--search-options", action="store_true")
    parser.add_argument("--heartbeat-interval", type=int, default=TrialHeartbeat.interval, metavar="S")
    parser.add_argument("--grace-period", type=int, default=TrialHeartbeat.grace_period, metavar="S")
    parser.add_argument("--trial-retries", type=int, default=TrialHeartbeat.max_retry, metavar="N")
    own, rest = parser.parse_known_args(list(argv))
    if own.objective_window < 1:
        parser.error(f"argument --objective-window: must be an integer >= 1, got {own.objective_window}")
    if own.heartbeat_interval < 0:
        parser.error(f"argument --heartbeat-interval: must be >= 0 seconds (0: off), got {own.heartbeat_interval}")
    own.heartbeat = None
    if own.heartbeat_interval > 0:
        try:
            own.heartbeat = TrialHeartbeat(own.heartbeat_interval, own.grace_period, own.trial_retries)
        except ValueError as error:
            parser.error(f"arguments --heartbeat-interval/--grace-period/--trial-retries: {error}")
    # Whether it is a study (-optimize, or an abbreviation the Zoo accepts) is the experiment manager's check.
    return own, rest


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
    import multiprocessing

    import rl_zoo3.train

    # The Zoo's --vec-env subproc starts workers from a forkserver, which must import this package to
    # know its environment ids. A program-wide setting, so it is made here in the program's entry
    # point, not as a side effect of importing the package.
    multiprocessing.set_forkserver_preload(["__main__", "sb3_bnaf"])  # "__main__": Python's default
    own, zoo_argv = split_arguments(sys.argv[1:] if argv is None else argv, prog)
    if any(arg == "-h" or (arg.startswith("--he") and "--help".startswith(arg)) for arg in zoo_argv):
        print(_OWN_HELP)
    register()  # before the Zoo's parser reads ALGOS for its --algo choices
    hook = experiment_manager_hook(own.objective_window, own.heartbeat, own.search_options)
    with hook.installed(), patched_argv(prog, zoo_argv):
        rl_zoo3.train.train()
    hook.check_used("rl_zoo3.train.train()")  # an rl-zoo3 that built its own manager: loud, not silent
    return 0


if __name__ == "__main__":
    sys.exit(main())
