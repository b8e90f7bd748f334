"""Plots and videos of the experiments (matplotlib with the Agg backend, imageio's ffmpeg)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..robot import WIRE_NAMES  # noqa: E402


def plot_single_jump(run: dict, path: Path) -> Path:
    """Wire tensions (commanded and measured) and electrical power over time, like the paper's figure."""
    s = run["series"]
    t = s["t"]
    t0, t1 = run["t_push"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for i, name in enumerate(WIRE_NAMES[:8]):
        (line,) = axes[0].plot(t, s["measured"][:, i], label=name, lw=1.2)
        axes[0].plot(t, s["commanded"][:, i], ls=":", color=line.get_color(), lw=0.8)
    axes[0].set_ylabel("tension (N)\nsolid measured, dotted commanded")
    axes[0].legend(fontsize=7, ncol=2)
    axes[1].plot(t, s["power"], color="k")
    axes[1].set_ylabel("electrical power (W)")
    axes[2].plot(t, (s["hip_z"] - s["hip_z"][t < t0][-1]) * 100, label="hip rise")
    axes[2].plot(t, (s["sole_z"] - s["sole_z"][t < t0][-1]) * 100, label="sole lift")
    axes[2].set_ylabel("height change (cm)")
    axes[2].set_xlabel("time (s)")
    axes[2].legend()
    for ax in axes:
        ax.axvspan(t0, t1, color="0.9", zorder=0)
        ax.grid(alpha=0.3)
    r = run["result"]
    fig.suptitle(
        f"single jump, cap {r['max_tension_N']:g} N: hip rise {r['hip_rise_m'] * 100:.1f} cm, "
        f"sole lift {r['sole_lift_m'] * 100:.1f} cm"
    )
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_tail_bend(run: dict, path: Path) -> Path:
    res = run["result"]
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name, case in res["constant"].items():
        xz = np.asarray(case["points_xz_m"])
        ax0.plot(xz[:, 0], xz[:, 1], marker=".", label=f"{name} ({case['upper_N']:.0f}/{case['lower_N']:.0f} N)")
    ax0.set_aspect("equal")
    ax0.set_xlabel("x (m, from the tail base; the robot faces +x)")
    ax0.set_ylabel("z (m)")
    ax0.legend(fontsize=7)
    ax0.set_title("tail shape at constant tensions (upper/lower)")
    s = run["series"]
    ax1.plot(s["t"], s["tip_z"] * 100, color="k", label="tip height (cm)")
    ax1b = ax1.twinx()
    ax1b.plot(s["t"], s["tension"][:, 0], lw=0.8, label="upper (N)")
    ax1b.plot(s["t"], s["tension"][:, 1], lw=0.8, label="lower (N)")
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("tip height rel. base (cm)")
    ax1b.set_ylabel("tension (N)")
    ax1b.legend(fontsize=7, loc="upper right")
    ax1.set_title("anti-phase sinusoidal tensions")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_video(frames: list[np.ndarray], path: Path, fps: int = 50) -> Path:
    import imageio.v2 as imageio

    path.parent.mkdir(parents=True, exist_ok=True)
    with imageio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=8) as writer:
        for frame in frames:
            writer.append_data(frame)
    return path
