"""Time plots of one evaluated episode (used by ``evaluation.evaluate --plot``)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def plot_episode(series: dict, path: Path, title: str = "") -> Path:
    """Wire tensions, torso height, forward speed and pitch, controller phase and contacts, against time."""
    t = series["t"]
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    tension = np.atleast_2d(series["wire_tension"])
    for i, name in enumerate(series.get("wire_names", range(tension.shape[1]))):
        axes[0].plot(t, tension[:, i], lw=0.8, label=str(name))
    axes[0].set_ylabel("wire tension (N)")
    axes[0].legend(fontsize=6, ncol=5, loc="upper right")
    axes[1].plot(t, series["torso_height"], label="torso height (m)")
    axes[1].plot(t, series["torso_pitch"], label="torso pitch (rad)")
    axes[1].legend(fontsize=8)
    axes[1].set_ylabel("m, rad")
    axes[2].plot(t, series["forward_speed"])
    axes[2].set_ylabel("forward speed (m/s)")
    axes[3].step(t, series["phase_id"], where="post", label="phase")
    phases = series.get("phases", ())
    if phases:
        axes[3].set_yticks(range(len(phases)), phases)
    ax = axes[3].twinx()
    ax.plot(t, series["foot_contact"], "g", lw=0.6, label="feet")
    ax.plot(t, series["tail_contact"], "r", lw=0.6, label="tail")
    ax.set_ylabel("contact force (N)")
    ax.legend(fontsize=8, loc="upper right")
    axes[3].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
