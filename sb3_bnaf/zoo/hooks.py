"""The few names of the RL Zoo that this package replaces for one call, each checked to have been used.

``rl_zoo3.train.train()`` and ``rl_zoo3.enjoy.enjoy()`` parse the command line and build their
``ExperimentManager``, test environment and Optuna study inside one function each, with no
parameter to pass another class in. Copying those functions (150 lines of the Zoo's parser
among them) would drift from the Zoo with every release; so the entry points run the Zoo's own
functions, and the one name each addition needs is replaced for the call only.

What must not happen is a quiet failure: an rl-zoo3 release that renames or stops calling one of
these names would otherwise run the Zoo's plain behaviour (no decaying noise, no optimality
gap, the last evaluation as the objective) without a word. :class:`ZooHook` makes that loud: it
refuses to install when the name is missing or is not what the Zoo is known to use there, and
:meth:`ZooHook.check_used` raises when a call that must have gone through the replacement did
not.
"""

from __future__ import annotations

import contextlib
import importlib.metadata
from collections.abc import Callable, Iterator
from types import ModuleType
from typing import Any

__all__ = ["UnsupportedZooError", "ZooHook"]


class UnsupportedZooError(RuntimeError):
    """The installed rl-zoo3 no longer has, or no longer calls, a name this package replaces."""


def zoo_version() -> str:
    """The installed rl-zoo3's version (for messages)."""
    try:
        return importlib.metadata.version("rl_zoo3")
    except importlib.metadata.PackageNotFoundError:  # a source checkout without metadata
        return "unknown"


class ZooHook:
    """``module.name`` replaced by ``replacement`` within :meth:`installed`, with a count of its uses.

    Parameters
    ----------
    module:
        The Zoo module whose global the Zoo's function looks up at call time.
    name:
        The global's name (``"ExperimentManager"``, ``"create_test_env"``, ...).
    replacement:
        What the Zoo gets instead; it is called through a counting wrapper.
    expected:
        What the name must be before the replacement (the object the Zoo is known to use there),
        or None to accept whatever it is. A different object means the Zoo changed: refused.
    counts:
        Which calls count as a use (a predicate of the call's arguments; default: every call).
    """

    def __init__(
        self,
        module: ModuleType,
        name: str,
        replacement: Callable[..., Any],
        expected: Any = None,
        counts: Callable[..., bool] | None = None,
    ) -> None:
        self.module = module
        self.name = name
        self.replacement = replacement
        self.expected = expected
        self.counts = counts
        #: How often the Zoo called the replacement within the last :meth:`installed` block.
        self.calls = 0

    @property
    def where(self) -> str:
        return f"{self.module.__name__}.{self.name}"

    def _unsupported(self, what: str) -> UnsupportedZooError:
        return UnsupportedZooError(
            f"rl-zoo3 {zoo_version()}: {what}. sb3_bnaf's Zoo integration replaces {self.where} for one call "
            "(sb3_bnaf/zoo/hooks.py); install a release the tests pass with (setup.cfg's range; CI runs the newest "
            "one it allows) or report this version"
        )

    @contextlib.contextmanager
    def installed(self) -> Iterator[ZooHook]:
        """Within the block, the Zoo sees the replacement (restored afterwards, also on an error)."""
        if not hasattr(self.module, self.name):
            raise self._unsupported(f"{self.where} does not exist")
        original = getattr(self.module, self.name)
        if self.expected is not None and original is not self.expected:
            raise self._unsupported(f"{self.where} is {original!r}, not {self.expected!r}")

        def counted(*args: Any, **kwargs: Any) -> Any:
            if self.counts is None or self.counts(*args, **kwargs):
                self.calls += 1
            return self.replacement(*args, **kwargs)

        self.calls = 0
        setattr(self.module, self.name, counted)
        try:
            yield self
        finally:
            setattr(self.module, self.name, original)

    def check_used(self, call: str, since: int = 0) -> None:
        """Raise :class:`UnsupportedZooError` unless the Zoo called the replacement during ``call``.

        :param call: What ran (for the message).
        :param since: The count of calls before it (for a block that spans several calls).
        """
        if self.calls <= since:
            raise self._unsupported(f"{call} finished without calling {self.where}")
