"""One compute thread per test process, and per process that a test starts.

``make test`` runs one pytest-xdist process per core, and some tests start processes of their own
(Zoo workers, benchmark workers, subprocess VecEnvs). torch's and OpenBLAS's threads spin while they
wait for each other, so with more threads than cores the small networks here get 5-9 times
slower: measured on the 2-core AMD EPYC VM, two copies of
``test_learn_predict_save_load_continue[BNAF]`` at once took 25-26 s each with torch's default
2 threads and 2.9-4.6 s each with 1. The variables are set before torch and numpy are imported, so
processes started by tests inherit them; a value already in the environment is kept (run
``OMP_NUM_THREADS=2 pytest ...`` to test with two threads).
"""

from __future__ import annotations

import os

for _variable in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import torch as th  # noqa: E402  (after the variables, which torch reads when it is imported)

# Where a plugin imported torch before this file, its thread count was fixed then: set it here too.
th.set_num_threads(int(os.environ["OMP_NUM_THREADS"]))
