# Two commands for a fresh machine: `make run` (the main job) and `make test` (the suite).
# Both create .venv if missing. TORCH pins the CPU wheel; a GPU user passes the CUDA build
# (TORCH="torch==2.13.0 <index option from PyTorch's install selector>") or installs torch into .venv first.
PYTHON ?= python3
VENV ?= .venv
TORCH ?= torch==2.13.0
PY := $(VENV)/bin/python
# This machine kind keeps the CPU wheel of torch on disk; say so even where PIP_FIND_LINKS is unset.
WHEELS := $(if $(wildcard /opt/wheels),--find-links /opt/wheels,)

.PHONY: venv run test test-browser evaluate bench dashboard clean figures
venv: $(VENV)/.installed
$(VENV)/.installed: pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q $(WHEELS) $(TORCH)
	$(PY) -m pip install -q -e ".[test]"
	touch $@

run: venv
	$(PY) run.py $(ARGS)

# Lint, format and the import layers first (seconds), then the suite. Two workers of one thread each:
# the suite takes about half the time on 2 cores (5:07 against 9:44, 9a422da, 2026-12-18).
test: venv
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/lint-imports
	OMP_NUM_THREADS=1 $(PY) -m pytest -n 2 $(ARGS)

# The headless browser check of the dashboard (`make test` leaves it out).
test-browser: venv
	command -v chromium >/dev/null || (apt-get update && apt-get install -y chromium)
	OMP_NUM_THREADS=1 $(PY) -m pytest -m browser $(ARGS)

# TensorBoard over every run and sweep, offline, at http://localhost:6006 (PORT=... to change).
PORT ?= 6006
dashboard: venv
	mkdir -p outputs multirun
	$(VENV)/bin/tensorboard --logdir_spec outputs:outputs,multirun:multirun --load_fast=false --port $(PORT)

evaluate: venv
	$(PY) run.py stage=evaluate $(ARGS)

bench: venv
	$(PY) benchmarks/env_throughput.py

clean:
	rm -rf $(VENV) outputs multirun

# Every figure of docs/figures, rebuilt from the shipped checkpoints (checkpoints/cpu), so none is stale.
FIG_ENVS ?= 1000
FIG := outputs/figures
figures: venv
	mkdir -p docs/figures
	$(PY) -c "from obelisk.plots import plot_training_curve as p; p('checkpoints/cpu/training/csv', 'docs/figures/figure4.png')"
	$(PY) run.py experiment=figure5 logger=none eval.n_envs=$(FIG_ENVS) hydra.run.dir=$(FIG)/figure5
	cp $(FIG)/figure5/trials.png docs/figures/figure5.png
	$(PY) run.py stage=watch thinking=worldmodel logger=none hydra.run.dir=$(FIG)/watch > /dev/null
	cp $(FIG)/watch/watch.gif docs/figures/watch_worldmodel.gif
	$(PY) run.py stage=benchmark logger=none eval.n_envs=$(FIG_ENVS) hydra.run.dir=$(FIG)/benchmark > /dev/null
	cp $(FIG)/benchmark/benchmark.png docs/figures/benchmark.png
