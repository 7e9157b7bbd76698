# The README's two commands are `make train` and `make test`; both install what they need first.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
# Pinned here (not in setup.cfg) so that pip takes the CPU build and no multi-GB CUDA wheel.
TORCH_PIN ?= torch==2.13.0

.PHONY: install test lint train benchmark benchmark-report clean

install: $(VENV)/.installed

$(VENV)/.installed: setup.cfg pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet "$(TORCH_PIN)"
	$(PY) -m pip install --quiet -e ".[tests]"
	touch $@

lint: install
	$(PY) -m ruff check sb3_bnaf tests benchmarks examples

test: lint
	$(PY) -m pytest -q

train: install
	$(PY) -m sb3_bnaf.main_job

benchmark: install
	$(PY) -m sb3_bnaf.benchmark --workers 2 --torch-compile

benchmark-report: install
	$(PY) -m sb3_bnaf.benchmark report --readme README.md

clean:
	rm -rf $(VENV) build dist *.egg-info .pytest_cache .ruff_cache logs
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
