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

# The main job on defaults: the paper's single jump replayed on the model (table, plot and video in outputs/), then
# the analytic baseline hopper on KangarooHop-v0 through the evaluation harness (table, JSON, plot, video).
demo: setup
	$(BIN)/python -m kangaroo_gym.experiments single-jump
	$(BIN)/python -m evaluation.evaluate --env kangaroo_gym/KangarooHop-v0 --policy raibert --episodes 10 --seed 0 \
		--json outputs/baseline/hop.json --plot outputs/baseline --video outputs/baseline

test: setup
	$(BIN)/python -m pytest

bench: setup
	$(BIN)/python -m evaluation.benchmark_qp
	$(BIN)/python -m evaluation.benchmark_env
