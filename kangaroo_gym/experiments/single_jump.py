"""The paper's single-jump experiment, replayed on the model ([P] §VI-A).

Protocol (hardware): the robot hangs by belts at the waist and the upper body, torso about 20 deg from horizontal,
only the hind legs on the ground, tail not driven. All leg wires hold 10 N; then constant joint torques
hip 9.6, knee 19.2, ankle 1.4 N m (extension) are converted to tensions by the QP with a 145 N cap and held for
0.3 s; then every wire returns to 10 N. Hardware result: the hip rose about 10 cm, the sole about 3 cm.
With a 190 N cap the hardware rose about 15 cm (the QP never needs more than 145 N for these torques, so on the
model the cap changes nothing unless a command delay or other limit is added).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .. import rendering
from ..allocation import TensionAllocator
from ..model import build_model, set_relay_friction, tighten_wires
from ..physics import KangarooPhysics
from ..robot import LEG_JOINTS, LEG_WIRES, SIDES, WIRE_NAMES

PAPER_TORQUES = (9.6, 19.2, 1.4)  # N m, hip / knee / ankle extension, [P] §VI-A
PAPER_CAP = 145.0  # N, [P] §VI-A
PAPER_DURATION = 0.3  # s, [P] §VI-A
PRETENSION = 10.0  # N on every leg wire before and after, [P] §VI-A


@dataclass
class SingleJumpConfig:
    variant: str = "planar"
    version: str = "v1"  # the robot: "v1" (pull-only wires on drums, hard stops and floor) or the frozen "v0"
    torques: tuple[float, float, float] = PAPER_TORQUES
    max_tension: float = PAPER_CAP
    push_duration: float = PAPER_DURATION
    pretension: float = PRETENSION
    # QP lower bound during the push. The pretension rather than the paper's 0 ([P] eq. 4): the hardware keeps every
    # wire at 10 N so that it stays on its spool, and with a strictly positive null vector the min-norm QP always
    # leaves one wire at its lower bound (at 0 that wire would go slack mid-push). Hip rise and sole lift differ by
    # under 2 mm between the two choices.
    qp_min_tension: float = PRETENSION
    # None: the paper's objective min ||f||^2. A tension (N): min ||f - f_ref||^2 instead, which can keep every wire
    # above its lower bound (allocation.py explains why min ||f||^2 cannot); not the paper's QP, off by default.
    qp_reference: float | None = None
    settle_time: float = 1.0  # s hanging at pretension before the push (the robot sinks into its belts)
    after_time: float = 1.2  # s recorded after the push
    control_rate: float = 500.0  # Hz at which the QP is re-solved (PROPOSED: a driver-side loop)
    belt_slack: float = 0.0  # m of slack in the belts at the home posture
    command_delay: float = 0.0  # s, transport delay of the tension commands
    # Re-solve the QP at every control step (constant joint torques whatever the posture), or solve it once at the
    # start of the push and hold those tensions (constant tensions; the torques then follow the moment arms).
    resolve_qp: bool = True
    record_video: bool = False
    video_fps: int = 50
    relay_friction: float | None = None  # N per leg wire; None keeps the model's value
    # Leg posture (hip, knee, ankle; rad) in which the robot hangs, soles on the floor, torso 20 deg nose-up.
    # PROPOSED: not given. [P] §VI-A: "the leap begins with the hip joints almost fully extended", so the hips are
    # 0.15 rad more extended than standing (robot.STANDING_POSTURE), knee and ankle inside the routing's working
    # range; this posture gives the hardware's hip rise (envs_assets/README.md step 7). None: standing posture.
    hang_posture: tuple[float, float, float] | None = (-0.50, -1.15, -0.30)


def run_single_jump(cfg: SingleJumpConfig = SingleJumpConfig()) -> dict:
    """Run the experiment; returns a dict of results and time series (``series``) and optional video frames."""
    model = build_model(
        cfg.variant,
        version=cfg.version,
        belts=cfg.belt_slack,
        command_delay=cfg.command_delay,
        start_posture=cfg.hang_posture,
    )
    if cfg.relay_friction is not None:
        set_relay_friction(model, cfg.relay_friction, WIRE_NAMES[:8])
    phys = KangarooPhysics(model)
    phys.reset("home")
    tighten_wires(model, phys.data, cfg.pretension)
    mujoco.mj_forward(model, phys.data)
    dt = phys.timestep
    substeps = max(1, int(round(1.0 / (cfg.control_rate * dt))))
    allocator = TensionAllocator(len(LEG_WIRES), cfg.qp_min_tension, cfg.max_tension, reference=cfg.qp_reference)
    tau = np.asarray(cfg.torques, dtype=float)
    wire_ids = {side: [WIRE_NAMES.index(f"{side}_{w}") for w in LEG_WIRES] for side in SIDES}
    joint_cols = {side: list(range(3 * k, 3 * k + 3)) for k, side in enumerate(SIDES)}  # LEG_JOINT_NAMES order
    hip_body, sole_geoms = phys.index.thigh_body, phys.index.sole_geom  # per side (robot.RobotIndex)

    renderer = None
    frames = []
    if cfg.record_video:
        renderer = mujoco.Renderer(model, 480, 640)
        scene_option, draw = rendering.scene_option(model), rendering.has_drums(model)
    next_frame = 0.0

    command = np.zeros(len(WIRE_NAMES))
    series = {k: [] for k in ("t", "hip_z", "sole_z", "commanded", "measured", "power")}
    t_push0 = cfg.settle_time
    t_push1 = cfg.settle_time + cfg.push_duration
    t_end = t_push1 + cfg.after_time
    infeasible_steps = 0
    while phys.data.time < t_end - 1e-9:
        t = phys.data.time
        command[8:] = 0.0  # tail not driven
        pushing = t_push0 - 1e-9 <= t < t_push1 - 1e-9  # (the time is a sum of physics steps: compare with slack)
        for side in SIDES:
            if pushing and (cfg.resolve_qp or t < t_push0 + 0.5 * dt * substeps):
                G = phys.leg_moment_arm_matrix()[np.ix_(wire_ids[side], joint_cols[side])]
                alloc = allocator.solve(G, tau)
                infeasible_steps += not alloc.feasible
                command[wire_ids[side]] = alloc.tensions
            elif not pushing:
                command[wire_ids[side]] = cfg.pretension
        phys.set_tension_command(command)
        for _ in range(substeps):
            phys.step()
            series["t"].append(phys.data.time)
            series["hip_z"].append(np.mean(phys.data.xpos[hip_body, 2]))
            series["sole_z"].append(min(_sole_bottom(model, phys.data, g) for g in sole_geoms))
            series["commanded"].append(phys.commanded_tension())
            series["measured"].append(phys.measured_tension())
            series["power"].append(phys.electrical_power().sum())
            if renderer is not None and phys.data.time >= next_frame:
                renderer.update_scene(phys.data, camera="track", scene_option=scene_option)
                if draw:  # -v1: the wires as capsules, not MuJoCo's turn-by-turn drums (kangaroo_gym.rendering)
                    rendering.draw_wires(renderer.scene, model, phys.data)
                frames.append(renderer.render().copy())
                next_frame += 1.0 / cfg.video_fps
        if phys.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number:
            raise RuntimeError("simulation diverged (bad qacc)")
    if renderer is not None:
        renderer.close()

    s = {k: np.asarray(v) for k, v in series.items()}
    t = s["t"]
    before = (t >= t_push0 - 0.05) & (t < t_push0)
    after = t >= t_push0
    hip0 = float(s["hip_z"][before].mean())
    sole0 = float(s["sole_z"][before].mean())
    leg_idx = [WIRE_NAMES.index(f"{side}_{w}") for side in SIDES for w in LEG_WIRES]
    push = (t >= t_push0) & (t < t_push1 + 1e-9)
    peak_cmd = s["commanded"][push][:, leg_idx].max(axis=0)
    peak_meas = s["measured"][push][:, leg_idx].max(axis=0)
    result = {
        "experiment": "single-jump",
        "variant": cfg.variant,
        "version": cfg.version,
        "torques_Nm": dict(zip(LEG_JOINTS, map(float, tau))),
        "max_tension_N": cfg.max_tension,
        "push_duration_s": cfg.push_duration,
        "command_delay_s": cfg.command_delay,
        "qp_reference_tension_N": cfg.qp_reference,
        "hip_rise_m": float(s["hip_z"][after].max() - hip0),
        "sole_lift_m": float(max(0.0, s["sole_z"][after].max() - sole0)),
        "apex_time_s": float(t[after][np.argmax(s["hip_z"][after])] - t_push0),
        "peak_tension_N": {WIRE_NAMES[i]: float(v) for i, v in zip(leg_idx, peak_cmd)},
        "peak_measured_tension_N": {WIRE_NAMES[i]: float(v) for i, v in zip(leg_idx, peak_meas)},
        "peak_electrical_power_W": float(s["power"].max()),
        "electrical_energy_J": float(np.sum(np.clip(s["power"][push], 0, None)) * dt),
        "qp_infeasible_solves": int(infeasible_steps),
        "paper_hardware": {"hip_rise_m": 0.10, "sole_lift_m": 0.03},
    }
    # A wire "contributes" when the QP raised it clearly above the pretension at some point of the push (1 N: far
    # above the solver's round-off, which leaves a wire held at its bound some 1e-8 N above it).
    result["wires_above_pretension"] = [WIRE_NAMES[i] for i, v in zip(leg_idx, peak_cmd) if v > cfg.pretension + 1.0]
    result["all_leg_wires_contribute"] = len(result["wires_above_pretension"]) == len(leg_idx)
    return {"result": result, "series": s, "frames": frames, "t_push": (t_push0, t_push1)}


def _sole_bottom(model: mujoco.MjModel, data: mujoco.MjData, gid: int) -> float:
    """Height (m) of the lowest point of a sole capsule."""
    half = model.geom_size[gid, 1]
    axis_z = data.geom_xmat[gid, 8]  # z component of the capsule axis
    return float(data.geom_xpos[gid, 2] - abs(axis_z) * half - model.geom_size[gid, 0])
