#!/bin/bash
# Run training jobs one after another (one training at a time: this machine has 2 cores), from a queue file of
# lines "ALGO ENV SEED [more training.train arguments]" (e.g. "sac KangarooJump-v0 1", or "sac KangarooTailSit-v0 1
# --hyperparams env_wrapper:kangaroo_gym.envs.wrappers.JointTorqueAction"). The first line is popped before each
# run, so the file can be edited while a run is going; each run's output goes to runs/log_ALGO_ENV_SEED[_N].txt
# and a line per start/end to runs/queue.log. Survives the shell that started it:
#   setsid nohup training/run_queue.sh runs/queue.txt > /dev/null 2>&1 &
# Runs stopped by the end of a session continue with `python -m training.train --resume RUN_DIR`
# (docs/training.md, "Producing the results of issue 6").
set -u
queue=${1:?usage: training/run_queue.sh QUEUE_FILE}
cd "$(dirname "$0")/.."
python=${PYTHON:-.venv/bin/python}
mkdir -p runs
while pgrep -f "python -m training.train" > /dev/null; do sleep 10; done  # a run started elsewhere goes first
while true; do
  line=$(head -n 1 "$queue"); [ -z "$line" ] && break
  sed -i 1d "$queue"
  read -r algo env seed extra <<< "$line"
  log="runs/log_${algo}_${env}_${seed}.txt"
  n=1; while [ -e "$log" ]; do n=$((n + 1)); log="runs/log_${algo}_${env}_${seed}_${n}.txt"; done
  echo "$(date -u +%FT%TZ) start $line" >> runs/queue.log
  # $extra unquoted on purpose: it holds further arguments, split on spaces.
  # shellcheck disable=SC2086
  "$python" -m training.train --algo "$algo" --env "kangaroo_gym/$env" --seed "$seed" --no-progress-bar --verbose 0 \
    $extra > "$log" 2>&1
  rc=$?  # before the $(date) below, which would reset $?
  echo "$(date -u +%FT%TZ) end $line rc=$rc" >> runs/queue.log
done
