"""A normal (non-editable) install ships the models: pip install . into a fresh venv, then use it elsewhere."""

import os
import site
import subprocess
import venv
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

CHECK = r"""
import pathlib, sys
import gymnasium as gym
import kangaroo_gym
# registered with string entry points: no env module (nor MuJoCo) until an env is made (issue 20)
assert not {"mujoco", "kangaroo_gym.envs.base"} & set(sys.modules), sorted(sys.modules)
import mujoco
from kangaroo_gym.assets import model_path
import kangaroo_gym.analysis, kangaroo_gym.experiments, kangaroo_gym.envs, kangaroo_gym.controllers  # every subpackage ships
pkg = pathlib.Path(kangaroo_gym.__file__).resolve()
assert "site-packages" in str(pkg) and not str(pkg).startswith(sys.argv[1]), pkg
for variant in ("planar", "3d"):
    for version in ("v1", "v0"):
        path = pathlib.Path(model_path(variant, version))
        assert "site-packages" in str(path), path
        model = mujoco.MjModel.from_xml_path(str(path))
        assert model.nu == 10
ids = sorted(i for i in gym.registry if i.startswith("kangaroo_gym/"))
assert len(ids) == 12, ids  # six tasks x (-v1, the superseded -v0)
for env_id in ids:
    env = gym.make(env_id)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    env.close()
env = gym.make("kangaroo_gym:kangaroo_gym/KangarooHop-v1")
print("OK", len(ids))
"""


@pytest.mark.timeout(900)
def test_non_editable_install_in_a_fresh_venv(tmp_path):
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True).create(env_dir)
    python = env_dir / "bin" / "python"
    # The dependencies come from this environment (a .pth file), so that the test needs no download; the project
    # itself is built into a wheel and installed for real.
    purelib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    Path(purelib, "parent_env.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    subprocess.run(
        [str(python), "-m", "pip", "install", "--quiet", "--no-deps", str(REPO)], check=True, timeout=600, cwd=tmp_path
    )
    workdir = tmp_path / "elsewhere"
    workdir.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run(
        [str(python), "-c", CHECK, str(REPO)], capture_output=True, text=True, cwd=workdir, env=env, timeout=600
    )
    assert out.returncode == 0, out.stderr[-3000:]
    assert "OK 12" in out.stdout
