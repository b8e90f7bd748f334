"""The examples of examples/ (issue 23, item 4): each one's ``--smoke`` run, in a subprocess as a user runs it, where
its library is installed (``pip install -e ".[examples]"``; RLlib: ``.[rllib]``); skipped otherwise."""

import json
import os
import secrets
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: example file -> the library it needs (``pytest.importorskip``).
EXAMPLES = {
    "cleanrl_ppo.py": "torch",
    "torchrl_ppo.py": "torchrl",
    "skrl_ppo.py": "skrl",
    "tianshou_ppo.py": "tianshou.highlevel.experiment",
    "rllib_ppo.py": "ray.rllib",
}


def run_smoke(script: str, tmp_path: Path, *extra: str) -> dict:
    # RLlib's private Ray keeps token authentication on: a token of the test's own, nothing written to ~/.ray.
    env = {
        **os.environ,
        "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"),
        "RAY_AUTH_TOKEN": os.environ.get("RAY_AUTH_TOKEN") or secrets.token_hex(32),
    }
    proc = subprocess.run(
        [sys.executable, str(ROOT / "examples" / script), "--smoke", *extra],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-5000:]
    last = [line for line in proc.stdout.splitlines() if line.startswith("{")][-1]
    return json.loads(last)


@pytest.mark.parametrize("script", sorted(EXAMPLES))
def test_example_smoke_run(script, tmp_path):
    pytest.importorskip(EXAMPLES[script])
    extra = (
        ("--experiment-dir", str(tmp_path / "skrl"))
        if script == "skrl_ppo.py"
        else (("--log-dir", str(tmp_path / "tianshou")) if script == "tianshou_ppo.py" else ())
    )
    out = run_smoke(script, tmp_path, *extra)
    assert out["example"] == script.removesuffix(".py")
    assert out["env"].endswith("-v1")
    assert out["env_steps"] >= 256
    if script == "skrl_ppo.py":  # same-step autoreset: every transition skrl learnt from is a real env step
        assert out["autoreset_mode"] == "same-step"
        assert out["episode_ends"] > 0 and out["fake_transitions"] == 0
        assert out["env_steps"] == out["sub_env_steps"]


def test_examples_are_all_tested():
    assert sorted(p.name for p in (ROOT / "examples").glob("*.py")) == sorted(EXAMPLES)
