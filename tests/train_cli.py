"""Running ``python -m training.train`` as a user would, for the training tests (test_training.py and
test_training_recovery.py): in a subprocess from the repository root, quiet, with the checkout on PYTHONPATH."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
QUIET = ["--no-progress-bar", "--verbose", "0"]


def env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": f"{ROOT}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}


def start(args: list[str]) -> subprocess.Popen:
    """``training.train ARGS`` in the background, in its own session (so that a signal reaches only it)."""
    return subprocess.Popen(
        [sys.executable, "-m", "training.train", *args, *QUIET],
        cwd=ROOT,
        env=env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )


def resume(run_dir: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    """``training.train --resume RUN_DIR`` to the end; asserts that it succeeded."""
    done = subprocess.run(
        [sys.executable, "-m", "training.train", "--resume", str(run_dir), *QUIET],
        cwd=ROOT,
        env=env(),
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    return done
