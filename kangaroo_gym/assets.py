"""Where the MJCF models are, in a source checkout and in an installed wheel alike.

The models live in the top-level ``envs_assets/`` folder of the repository; pyproject.toml maps that folder to
the package ``kangaroo_gym.envs_assets`` so that a normal (non-editable) install ships them too.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

MODELS = {"planar": "kangaroo_planar.xml", "3d": "kangaroo_3d.xml"}


def assets_dir() -> Path:
    """Absolute path of the folder holding the MJCF files."""
    return Path(str(resources.files("kangaroo_gym.envs_assets")))


def model_path(variant: str = "planar") -> str:
    """Absolute path of the top-level MJCF of a model variant: ``"planar"`` or ``"3d"``.

    Absolute, because MuJoCo 4.0 resolves the ``<model file=...>`` assets of a relative top-level path against
    the current directory twice.
    """
    try:
        name = MODELS[variant]
    except KeyError:
        raise ValueError(f"unknown model variant {variant!r}; choose one of {sorted(MODELS)}") from None
    return str(assets_dir() / name)
