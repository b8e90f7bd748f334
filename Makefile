# kangaroo_gym: set-up, main job and tests. Everything installs into ./.venv from the project's own files.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export MUJOCO_GL ?= egl

.PHONY: setup demo test bench

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

setup: $(BIN)/python
	$(BIN)/python -m pip install -e ".[dev,train]"

# The main job on defaults: the paper's single jump replayed on the model (table, plot and video in outputs/).
demo: setup
	$(BIN)/python -m kangaroo_gym.experiments single-jump

test: setup
	$(BIN)/python -m pytest

bench: setup
	$(BIN)/python -m evaluation.benchmark_qp
	$(BIN)/python -m evaluation.benchmark_env
