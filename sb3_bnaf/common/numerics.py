"""Floating-point settings for the training step."""

from __future__ import annotations

import contextlib
import struct
from collections.abc import Iterator

import torch as th

# The smallest positive float32 subnormal, built from its bit pattern (no conversion that the
# current flush mode could change).
_SMALLEST_SUBNORMAL = th.frombuffer(bytearray(struct.pack("<I", 1)), dtype=th.float32)


def flushing_denormals() -> bool:
    """Whether this thread now treats subnormal float32 numbers as zero (FTZ/DAZ)."""
    return float(_SMALLEST_SUBNORMAL * 2) == 0.0


@contextlib.contextmanager
def flush_denormals() -> Iterator[None]:
    """Treat subnormal floats as zero on this thread's CPU while the block runs; restore after.

    Why: Adam's first moment of a parameter whose gradient is exactly zero (e.g. the weights of a
    dead ReLU unit) decays by beta1 each step into the subnormal range, and there it sticks: with
    round-to-nearest, 0.9 times a subnormal of fewer than 5 ulps rounds back to itself.
    Arithmetic on subnormals is slow on x86, and after a few thousand updates many of Adam's first
    moments are subnormal (measured by ``benchmarks/experiments/denormals.py``, recorded in
    ``benchmarks/results/denormals.txt`` and docs/benchmark/THROUGHPUT.md). Values below 1.2e-38
    carry no information for these networks; flushing them to zero changes nothing else. The mode is per thread: with several
    torch threads only the calling thread's share of a kernel is covered.
    """
    was_on = flushing_denormals()
    if not was_on:
        th.set_flush_denormal(True)
    try:
        yield
    finally:
        if not was_on:
            th.set_flush_denormal(False)
