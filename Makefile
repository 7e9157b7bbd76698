# The README's two commands are `make train` and `make test`; both install what they need first.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
# Pinned here (not in setup.cfg) so that pip takes the CPU build and no multi-GB CUDA wheel.
TORCH_PIN ?= torch==2.13.0
# pytest-xdist processes for the tests (auto: one per core; 0: all in this one process). Each test process
# and the processes tests start use one compute thread (tests/conftest.py): with torch's default two
# threads per process the main suite took 16:24 in a fresh-clone CI run on the 2-core Intel Xeon VM; with
# one, a fresh-clone `bash .ci/run` on the 2-core AMD EPYC VM took 8:50 in all (2026-12-18): main suite
# 6:58 (409 passed, 1 skipped), the oldest-torch tests 32 s (188 passed, 1 skipped).
TEST_WORKERS ?= auto
# The oldest torch the package supports (setup.cfg's floor, stable-baselines3 2.9's own): its tests run in
# a second venv. No CPU-only build of it is on PyPI, so this is a CUDA build (run on the CPU; its size below).
OLDEST_TORCH ?= torch==2.8.0
OLDEST_VENV ?= .venv-oldest-torch
# Measured: the installed venv is 6.6 GB and pip holds the 3.5 GB of wheels while it unpacks them
# (--no-cache-dir keeps no second copy). With less free space the job is skipped, saying so, rather
# than failing half-way with "No space left on device".
OLDEST_TORCH_NEED_MB ?= 11000
# The tests of the code that touches torch (the head, the training step and its compiled paths, the
# options, the problems' torch arithmetic); the learning tests' thresholds were measured on TORCH_PIN.
OLDEST_TORCH_TESTS ?= tests/test_head.py tests/test_fast_path.py tests/test_algorithms.py tests/test_options.py \
	tests/test_problems.py tests/test_noise.py

.PHONY: install test lint train benchmark benchmark-report clean install-oldest-torch test-oldest-torch

install: $(VENV)/.installed

$(VENV)/.installed: setup.cfg pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet "$(TORCH_PIN)"
	$(PY) -m pip install --quiet -e ".[tests]"
	touch $@

install-oldest-torch: $(OLDEST_VENV)/.installed

$(OLDEST_VENV)/.installed: setup.cfg pyproject.toml
	@avail=$$(df -Pm . | awk 'NR==2 {print $$4}'); \
	if [ "$$avail" -lt "$(OLDEST_TORCH_NEED_MB)" ]; then \
		echo "SKIPPED: the $(OLDEST_TORCH) venv needs $(OLDEST_TORCH_NEED_MB) MB free here, $$avail MB are;" \
			"free space or set OLDEST_TORCH_NEED_MB to run it"; \
		mkdir -p $(OLDEST_VENV) && touch $(OLDEST_VENV)/.skipped; \
		exit 0; \
	fi; \
	rm -f $(OLDEST_VENV)/.skipped; \
	$(PYTHON) -m venv $(OLDEST_VENV) && \
	$(OLDEST_VENV)/bin/python -m pip install --quiet --no-cache-dir --upgrade pip && \
	$(OLDEST_VENV)/bin/python -m pip install --quiet --no-cache-dir "$(OLDEST_TORCH)" && \
	$(OLDEST_VENV)/bin/python -m pip install --quiet --no-cache-dir -e ".[tests]" "$(OLDEST_TORCH)" && \
	touch $@

# The oldest supported torch: the torch-facing tests in a second venv.
test-oldest-torch: install-oldest-torch
	@if [ -e $(OLDEST_VENV)/.skipped ]; then echo "SKIPPED: tests on $(OLDEST_TORCH) (not enough disk, see above)"; exit 0; fi; \
	$(OLDEST_VENV)/bin/python -c "import torch; print('oldest supported torch:', torch.__version__)" && \
	$(OLDEST_VENV)/bin/python -m pytest -q -p no:cacheprovider -n $(TEST_WORKERS) $(OLDEST_TORCH_TESTS)

lint: install
	$(PY) -m ruff check sb3_bnaf tests benchmarks examples

# --durations: the slowest tests of each run are in CI's output, for the 15-minute budget.
test: lint
	$(PY) -m pytest -q -n $(TEST_WORKERS) --durations=15

train: install
	$(PY) -m sb3_bnaf.main_job

benchmark: install
	$(PY) -m sb3_bnaf.benchmark --workers 2 --torch-compile

benchmark-report: install
	$(PY) -m sb3_bnaf.benchmark report --readme README.md

clean:
	rm -rf $(VENV) $(OLDEST_VENV) build dist *.egg-info .pytest_cache .ruff_cache logs
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
