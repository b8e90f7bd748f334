"""Figures like the paper's (matplotlib, Agg backend): the stance-phase stick figure of the leg, and muscle tension
and speed versus time; plus the joint angles and torques, and a sweep's peaks against its parameter."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import robot, wire_module  # noqa: E402
from .model import TORSO_SIZE  # noqa: E402

WIRE_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red")


def plot_stick_figure(analysis, path: Path, frames: int = 9) -> Path:
    """The leg and torso at ``frames`` instants of the stance (toe fixed at the origin), and the COG path."""
    kin, model = analysis.kinematics, analysis.model
    fig, ax = plt.subplots(figsize=(7, 6))
    cmap = plt.get_cmap("viridis")
    picks = np.linspace(0, len(kin.time) - 1, frames).round().astype(int)
    half = TORSO_SIZE[0] / 2.0
    for n, i in enumerate(picks):
        model.set_state(kin.chain[i])
        p = model.points()
        c = cmap(n / max(1, frames - 1))
        chain = np.array([p["toe"], p["ankle"], p["knee"], p["hip"], p["torso_centre"]])
        ax.plot(chain[:, 0], chain[:, 1], "--", color=c, lw=1.2, marker="o", ms=3)
        ax.plot([p["ankle"][0], p["heel"][0]], [p["ankle"][1], p["heel"][1]], "-", color=c, lw=0.8)
        axis = np.array([np.cos(kin.pitch), np.sin(kin.pitch)])
        body = np.array([p["torso_centre"] - half * axis, p["torso_centre"] + half * axis])
        ax.plot(body[:, 0], body[:, 1], "-", color=c, lw=2.0, alpha=0.6)
        ax.plot(*kin.cog_pos[i], "x", color=c, ms=6)
    ax.plot(kin.cog_pos[:, 0], kin.cog_pos[:, 1], "k-", lw=0.8, label="planned COG")
    ax.plot(0, 0, "k^", ms=9, label="toe (fixed)")
    ax.axhline(0.0, color="0.6", lw=0.8)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(kin.time[0], kin.time[-1]))
    fig.colorbar(sm, ax=ax, label="time from touchdown (s)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), forward")
    ax.set_ylabel("z (m), up")
    ax.set_title("Stance phase: torso, thigh, shank, foot (toe at the origin)")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_muscles(analysis, path: Path) -> Path:
    """Tension (required; and with the cap, dotted) and speed of every muscle vs time, one column per arrangement."""
    results = analysis.arrangements
    fig, axes = plt.subplots(2, len(results), figsize=(6 * len(results), 7), sharex=True, squeeze=False)
    for col, res in enumerate(results):
        ax_f, ax_v = axes[0, col], axes[1, col]
        required = np.where(res.reachable[:, None], res.required_tension, np.nan)
        for j, name in enumerate(res.wire_names):
            c = WIRE_COLORS[j % len(WIRE_COLORS)]
            ax_f.plot(res.time, required[:, j], color=c, lw=1.5, label=name)
            ax_f.plot(res.time, res.tension[:, j], color=c, lw=0.9, ls=":")
            ax_v.plot(res.time, res.velocity[:, j], color=c, lw=1.5, label=name)
        ax_f.axhline(res.f_max, color="k", lw=0.8, ls="--", label=f"cap {res.f_max:.0f} N")
        bad = ~res.qp_feasible
        if bad.any():
            ax_f.fill_between(
                res.time,
                0,
                1,
                where=bad,
                transform=ax_f.get_xaxis_transform(),
                color="red",
                alpha=0.07,
                label="QP infeasible at the cap",
            )
        ax_f.set_title(f"{res.arrangement}")
        ax_f.set_ylabel("tension (N): solid required, dotted capped")
        ax_f.legend(fontsize=7)
        ax_v.axhline(0.0, color="0.6", lw=0.6)
        ax_v.set_ylabel("muscle speed dL/dt (m/s), + = lengthening")
        ax_v.set_xlabel("time from touchdown (s)")
    fig.suptitle("Muscle tension and speed during the stance phase")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_joints(analysis, path: Path) -> Path:
    """Joint angles, velocities and torques (and the tail's pitch moment) over the stance."""
    kin, dyn = analysis.kinematics, analysis.dynamics
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for j, name in enumerate(robot.LEG_JOINTS):
        axes[0].plot(kin.time, kin.leg[:, j], label=name)
        axes[1].plot(kin.time, kin.leg_vel[:, j], label=name)
        axes[2].plot(kin.time, dyn.torque[:, j], label=name)
    axes[2].plot(kin.time, dyn.tail_pitch_moment, "k--", label="tail (nose-up moment)")
    axes[0].set_ylabel("angle (rad), + = extension")
    axes[1].set_ylabel("velocity (rad/s)")
    axes[2].set_ylabel("torque (N m)")
    axes[2].set_xlabel("time from touchdown (s)")
    for ax in axes:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_sweep(parameter: str, rows: list[dict], path: Path) -> Path:
    """Required peak tension and peak speed per wire against the swept parameter, one column per arrangement."""
    ok = [r for r in rows if "error" not in r]
    if not ok:
        raise ValueError("no value of the sweep could be analysed")
    names = list(ok[0]["arrangements"])
    fig, axes = plt.subplots(2, len(names), figsize=(6 * len(names), 7), sharex=True, squeeze=False)
    x = [r["value"] for r in ok]
    for col, arr in enumerate(names):
        wires = [mu["name"] for mu in ok[0]["arrangements"][arr]["muscles"]]
        for j, w in enumerate(wires):
            c = WIRE_COLORS[j % len(WIRE_COLORS)]
            f = [r["arrangements"][arr]["muscles"][j]["required_peak_tension_N"] for r in ok]
            v = [r["arrangements"][arr]["muscles"][j]["peak_speed_m_s"] for r in ok]
            axes[0, col].plot(x, [np.nan if y is None else y for y in f], "o-", color=c, label=w)
            axes[1, col].plot(x, v, "o-", color=c, label=w)
        axes[0, col].axhline(wire_module.MAX_TENSION, color="k", ls="--", lw=0.8, label="module 500 N")
        axes[0, col].set_title(arr)
        axes[0, col].set_ylabel("required peak tension (N)")
        axes[1, col].set_ylabel("peak speed (m/s)")
        axes[1, col].set_xlabel(parameter)
        axes[0, col].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
