"""``python -m training.rllib`` (issue 23, item 3): a short local PPO run with 2 env runners writes its JSON, its
TensorBoard events and an RLlib checkpoint; ``--resume`` continues from it (iteration and step counters); the
harness evaluates the checkpoint (``--policy rllib:...``); the same command trains on a cluster that ``ray start
--head`` started, with Ray's token authentication on, and that cluster refuses a client with another token. Needs the
``rllib`` extra (skipped without it)."""

import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

pytest.importorskip("ray.rllib")

from training import rllib  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
KEYS = {
    "iterations",
    "env_steps",
    "env_steps_per_s",
    "sample_env_steps_per_s",
    "episode_return_mean",
    "checkpoint",
    "history",
    "sessions",
    "versions",
    "env",
    "algo",
    "num_env_runners",
}


COMMON = ("--train-batch-size", "256", "--minibatch-size", "64", "--num-epochs", "1", "--quiet")


def _run(*args: str, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    if env is None:
        env = {
            **os.environ,
            "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"),
            "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
            # The private Ray of --address local keeps token authentication on; a token of the test's own (Ray
            # reads RAY_AUTH_TOKEN first), so that nothing is written to ~/.ray.
            "RAY_AUTH_TOKEN": os.environ.get("RAY_AUTH_TOKEN") or secrets.token_hex(32),
        }
    proc = subprocess.run(
        [sys.executable, "-m", "training.rllib", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=400
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-6000:]
    return proc


def test_train_checkpoint_resume_and_evaluate(tmp_path):
    run_dir = tmp_path / "run"
    _run(
        "--env",
        "kangaroo_gym/KangarooHop-v1",
        "--address",
        "local",
        "--num-env-runners",
        "2",
        "--iterations",
        "1",
        "--checkpoint-dir",
        str(run_dir),
        "--json",
        str(tmp_path / "first.json"),
        *COMMON,
        cwd=tmp_path,
    )
    first = json.loads((tmp_path / "first.json").read_text())
    assert KEYS <= set(first)
    assert first["iterations"] == 1 and first["env_steps"] >= 256 and first["env_steps_per_s"] > 0
    assert first["num_env_runners"] == 2 and first["algo"] == "ppo" and first["env"] == "kangaroo_gym/KangarooHop-v1"
    ckpt = run_dir / "checkpoint"
    assert (ckpt / "rllib_checkpoint.json").exists() and Path(first["checkpoint"]).resolve() == ckpt.resolve()
    assert list((run_dir / "tb").glob("events.out.tfevents.*"))

    _run(
        "--resume", str(run_dir), "--iterations", "2", "--json", str(tmp_path / "second.json"), "--quiet", cwd=tmp_path
    )
    second = json.loads((tmp_path / "second.json").read_text())
    assert second["iterations"] == 2 and len(second["history"]) == 2 and len(second["sessions"]) == 2
    assert second["sessions"][1]["start_iteration"] == 1  # Algorithm.from_checkpoint restored the counter
    assert second["env_steps"] > first["env_steps"]  # and the env step counter, continued
    assert second["history"][1]["num_env_steps_sampled_lifetime"] == second["env_steps"]

    from evaluation.evaluate import evaluate

    results = evaluate("kangaroo_gym/KangarooHop-v1", [f"rllib:{run_dir}"], episodes=1, seed=0, progress=False)
    assert list(results["summary"]) == ["rllib:run"]
    assert len(results["episodes"]) == 1 and results["episodes"][0]["length"] > 0


def _free_ports(n: int) -> list[int]:
    socks = [socket.socket() for _ in range(n)]
    try:
        for s in socks:
            s.bind(("127.0.0.1", 0))
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


@pytest.fixture
def ray_head():
    """A one-node Ray cluster as a user starts it, ``ray start --head`` (the CLI of the venv running the tests), 2 CPUs,
    token authentication on (Ray's default; ``RAY_AUTH_MODE`` removed from the environment). The token is a file of
    the test's own that ``RAY_AUTH_TOKEN_PATH`` names (as on a machine given the head's token), so that nothing is
    written to ~/.ray. Yields the head's address and the environment a driver of that machine has. Stopped by pid at
    the end: ``ray stop`` would end every Ray process of this user on the machine, other clusters' too, so the head runs
    with ``--block`` in a session of its own and is sent SIGTERM (it drains and stops the processes it started); what
    is left of its process group is then killed."""
    ray_cli = Path(sys.executable).parent / "ray"
    if not ray_cli.exists():
        pytest.skip(f"no ray CLI beside {sys.executable}")
    # Ray's socket paths (temp dir/session_<date>_<pid>/sockets/plasma_store) must stay under 107 bytes: pytest's
    # tmp_path is too long, so a short directory under /tmp.
    root = Path(tempfile.mkdtemp(prefix="kgray", dir="/tmp"))
    token = root / "auth_token"
    token.write_text(secrets.token_hex(32))
    token.chmod(0o600)
    env = {k: v for k, v in os.environ.items() if k not in ("RAY_AUTH_TOKEN", "RAY_AUTH_MODE", "RAY_ADDRESS")}
    env.update(
        RAY_AUTH_TOKEN_PATH=str(token),
        MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"),
        # The env runners are the head's workers: they import this checkout's packages.
        PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    )
    port, client_port, dashboard_port, agent_port = _free_ports(4)
    with open(root / "head.log", "w") as log:
        head = subprocess.Popen(
            [
                str(ray_cli),
                "start",
                "--head",
                "--block",
                "--port",
                str(port),
                "--ray-client-server-port",
                str(client_port),
                "--dashboard-port",
                str(dashboard_port),
                "--dashboard-agent-listen-port",
                str(agent_port),
                "--include-dashboard",
                "false",
                "--num-cpus",
                "2",
                "--object-store-memory",
                str(200 * 2**20),
                "--temp-dir",
                str(root / "t"),
                "--disable-usage-stats",
            ],
            env=env,
            cwd=root,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    try:
        deadline = time.monotonic() + 90
        while "Ray runtime started" not in (root / "head.log").read_text():
            if head.poll() is not None or time.monotonic() > deadline:
                pytest.fail("ray start --head did not start:\n" + (root / "head.log").read_text()[-4000:])
            time.sleep(0.5)
        yield f"127.0.0.1:{port}", f"ray://127.0.0.1:{client_port}", env
    finally:
        if head.poll() is None:
            head.send_signal(signal.SIGTERM)
            try:
                head.wait(timeout=45)  # Ray drains for up to 30 s
            except subprocess.TimeoutExpired:
                pass
        try:
            os.killpg(head.pid, signal.SIGKILL)  # the head's process group (its session): anything left of it
        except ProcessLookupError:
            pass
        head.wait(timeout=10)
        shutil.rmtree(root, ignore_errors=True)


def test_train_on_a_cluster_started_with_ray_start(ray_head, tmp_path):
    address, client_address, env = ray_head
    # Token authentication on: a client with another token is refused by the cluster (the GCS, and the Ray client
    # server), before any training.
    stranger_env = {k: v for k, v in env.items() if k != "RAY_AUTH_TOKEN_PATH"}
    stranger_env["RAY_AUTH_TOKEN"] = secrets.token_hex(32)
    for addr, error in ((address, "InvalidAuthToken"), (client_address, "AuthenticationError")):
        stranger = subprocess.run(
            [sys.executable, "-c", f"import ray; ray.init(address={addr!r})"],
            cwd=tmp_path,
            env=stranger_env,
            capture_output=True,
            text=True,
            timeout=60,
            check=False,
        )
        assert stranger.returncode != 0 and error in stranger.stdout + stranger.stderr, (addr, stranger.stderr[-3000:])

    _run(
        "--env",
        "kangaroo_gym/KangarooHop-v1",
        "--address",
        address,
        "--num-env-runners",
        "2",
        "--iterations",
        "2",
        "--checkpoint-dir",
        str(tmp_path / "run"),
        "--json",
        str(tmp_path / "head.json"),
        *COMMON,
        cwd=tmp_path,
        env=env,
    )
    out = json.loads((tmp_path / "head.json").read_text())
    assert out["iterations"] == 2 and out["env_steps"] >= 512 and out["env_steps_per_s"] > 0
    assert out["num_env_runners"] == 2 and out["address"] == address
    assert out["sessions"][0]["num_env_runners"] == 2 and len(out["history"]) == 2
    assert (tmp_path / "run" / "checkpoint" / "rllib_checkpoint.json").exists()


def test_checkpoint_path_and_scalars(tmp_path):
    (tmp_path / "checkpoint").mkdir()
    (tmp_path / "checkpoint" / "rllib_checkpoint.json").write_text("{}")
    assert rllib.checkpoint_path(tmp_path) == (tmp_path / "checkpoint").resolve()
    assert rllib.checkpoint_path(tmp_path / "checkpoint") == (tmp_path / "checkpoint").resolve()
    with pytest.raises(SystemExit, match="no RLlib checkpoint"):
        rllib.checkpoint_path(tmp_path / "nothing")
    killed = tmp_path / "killed"  # a kill between the two renames of save_checkpoint leaves checkpoint.old only
    (killed / "checkpoint.old").mkdir(parents=True)
    (killed / "checkpoint.old" / "rllib_checkpoint.json").write_text("{}")
    assert rllib.checkpoint_path(killed) == (killed / "checkpoint.old").resolve()
    assert rllib._scalars({"a": {"b": 1, "c": float("nan"), "d": "x"}, "e": 2.5}) == {"a/b": 1.0, "e": 2.5}


def test_env_registered_after_ray_init(monkeypatch, tmp_path):
    """``register_env`` after ``ray.init``: a Ray client (``ray://``) connection runs none of ray.init's post-init
    hooks, which would write an earlier registration to the cluster (its env runners then found no env)."""
    calls = []
    monkeypatch.setattr(rllib, "init_ray", lambda address: calls.append(("init_ray", address)))

    def register():
        calls.append(("register",))
        raise RuntimeError("stop here")

    monkeypatch.setattr(rllib, "register", register)
    with pytest.raises(RuntimeError, match="stop here"):
        rllib.main(["--address", "ray://127.0.0.1:10001", "--checkpoint-dir", str(tmp_path / "run")])
    assert calls == [("init_ray", "ray://127.0.0.1:10001"), ("register",)]


def test_arguments():
    args = rllib.parse_args(["--address", "auto", "--num-env-runners", "1", "--iterations", "3", "--algo", "sac"])
    assert (args.address, args.num_env_runners, args.iterations, args.algo) == ("auto", 1, 3, "sac")
    with pytest.raises(SystemExit):
        rllib.parse_args(["--iterations", "0"])
