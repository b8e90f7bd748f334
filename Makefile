# kangaroo_gym: set-up, main job and tests. Everything installs into ./.venv from the project's own files.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export MUJOCO_GL ?= egl

.PHONY: setup demo test lint test-lowest lowest-setup bench

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

setup: $(BIN)/python
	$(BIN)/python -m pip install -c constraints.txt -e ".[dev,train]"

# The main job on defaults: the paper's single jump replayed on the model (table, plot and video in outputs/), then
# on KangarooJump-v1 the shipped learned policy (results/ppo-actionfilter/KangarooJump-v1/best, the best learned
# Jump entry of the leaderboard) against the scripted jumps through the evaluation harness: one comparison table,
# JSON, a time plot and a video of each policy.
demo: setup
	$(BIN)/python -m kangaroo_gym.experiments single-jump
	$(BIN)/python -m evaluation.evaluate --env kangaroo_gym/KangarooJump-v1 --episodes 10 --seed 0 \
		--policy results/ppo-actionfilter/KangarooJump-v1/best/final_model.zip jump-land jump-max \
		--json outputs/jump/compare.json --plot outputs/jump --video outputs/jump

test: setup
	$(BIN)/python -m pytest

# Lint and format check (ruff, configured in pyproject.toml); `ruff format . && ruff check --fix .` repairs.
lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

# The envs at the low end of their gymnasium range (1.2.2, the release Ray RLlib pins): a second venv with the same
# constraints but that gymnasium and every extra (rllib, examples, video: the proof that they install together),
# and the tests of the envs, wrappers, controllers and harness, the examples' smoke runs and RLlib's training.
# The install is a stamp file, so .ci/run can build it while `make test` runs (`make lowest-setup`).
LOWEST := .venv-lowest
LOWEST_EXTRAS := dev,train,rllib,examples,video
lowest-setup: $(LOWEST)/.installed

$(LOWEST)/.installed: pyproject.toml constraints.txt
	$(PYTHON) -m venv $(LOWEST)
	grep -v '^gymnasium==' constraints.txt > $(LOWEST)/constraints.txt
	echo 'gymnasium==1.2.2' >> $(LOWEST)/constraints.txt
	$(LOWEST)/bin/python -m pip install -q -c $(LOWEST)/constraints.txt -e ".[$(LOWEST_EXTRAS)]"
	$(LOWEST)/bin/python -c "import gymnasium; assert gymnasium.__version__ == '1.2.2', gymnasium.__version__"
	touch $@

test-lowest: $(LOWEST)/.installed
	$(LOWEST)/bin/python -m pytest tests/test_envs.py tests/test_versions.py tests/test_env_state.py \
		tests/test_make_env.py tests/test_randomization.py tests/test_v1_tasks.py tests/test_controllers.py \
		tests/test_fuzz.py tests/test_evaluate.py tests/test_examples.py tests/test_rllib.py

bench: setup
	$(BIN)/python -m evaluation.benchmark_qp
	$(BIN)/python -m evaluation.benchmark_env
