"""Where one ``mj_step`` of each -v1 model spends its time, and what the physics options would save.

    python -m evaluation.profile_physics            # tables: stages, options, against Hopper-v5
    python -m evaluation.profile_physics --json
    python -m evaluation.profile_physics --before /tmp/before/envs_assets   # and an earlier checkout's model

**Stepping.** The kangaroo models are stepped as the env steps them: sensors off on every physics step of a
control step but the last (their values are read once per control step; the physics is bit-identical), Hopper-v5
as Gymnasium steps it. ``--before`` times another checkout's model files as the env stepped before 2026-12-21
(sensors on every step), on the same states.

**States.** Each model is timed on the states a task really visits: the env is driven for ``--steps`` control steps
by its baseline controller (the Raibert hopper on KangarooHop-v1 / KangarooHop3D-v1: flight, touchdown, stance) and,
for as many steps again, by uniform random actions (the fuzz's stream: wires snapping taut, joints on their stops,
falls). Every control step's integration state and controls are recorded; a measurement replays them, one control
step (``frame_skip`` mj_steps) from each recorded state. Gymnasium's Hopper-v5 is replayed the same way on random
actions, as the reference.

**Stages.** MuJoCo's own timers (``mjData.timer``), which run only when a timer callback is installed: here a C
clock (``omp_get_wtime`` of the OpenMP runtime, through ctypes; Python's ``time.perf_counter`` as a fallback, whose
call overhead then inflates the small stages). The tendon share is measured apart (``mj_tendon`` on the recorded
states), since MuJoCo counts it inside position kinematics.

**Options.** The same replay on copies of the compiled model with one option changed (solver, tolerance,
iterations, cone, integrator, warm start, midphase, Jacobian layout), in interleaved rounds so that all see the same
load (the machine is shared; the median of ``--rounds`` is printed). Next to each: how far one control step from
the recorded states moves from the model as shipped (largest |delta qpos|, rad or m) and how many steps end with a
joint more than 0.05 rad past its stop or a contact deeper than 10 mm (issue 19's bounds, counted on the same
replay). An option is worth taking only if it is faster *and* leaves those as they are.
"""

from __future__ import annotations

import argparse
import copy
import ctypes
import ctypes.util
import json
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

import kangaroo_gym.envs  # noqa: F401  (registers the ids)
from kangaroo_gym.controllers import make_controller

KANGAROO_IDS = ("kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooHop3D-v1")
REFERENCE_ID = "Hopper-v5"
MODEL_FILES = {"kangaroo_gym/KangarooHop-v1": "kangaroo_planar.xml", "kangaroo_gym/KangarooHop3D-v1": "kangaroo_3d.xml"}
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION
#: The timers of mj_step in the order of its pipeline (mjtTimer names without the prefix).
STAGES = (
    "POS_KINEMATICS",
    "POS_INERTIA",
    "POS_COLLISION",
    "POS_MAKE",
    "POS_PROJECT",
    "VELOCITY",
    "ACTUATION",
    "CONSTRAINT",
    "ADVANCE",
)
#: issue 19's bounds on the replay: joint past its stop (rad), contact depth (m)
LIMIT_BOUND, CONTACT_BOUND = 0.05, 0.010

S = mujoco.mjtSolver
OPTION_VARIANTS: dict[str, dict] = {
    "as shipped": {},
    "solver CG": {"solver": S.mjSOL_CG},
    "solver PGS": {"solver": S.mjSOL_PGS},
    "tolerance 1e-6": {"tolerance": 1e-6},
    "tolerance 1e-4": {"tolerance": 1e-4},
    "iterations 10": {"iterations": 10},
    "iterations 4": {"iterations": 4},
    "ls_iterations 10": {"ls_iterations": 10},
    "cone pyramidal": {"cone": mujoco.mjtCone.mjCONE_PYRAMIDAL},
    "jacobian sparse": {"jacobian": mujoco.mjtJacobian.mjJAC_SPARSE},
    "no warmstart": {"disableflags": mujoco.mjtDisableBit.mjDSBL_WARMSTART},
    "no midphase": {"disableflags": mujoco.mjtDisableBit.mjDSBL_MIDPHASE},
    "integrator implicitfast": {"integrator": mujoco.mjtIntegrator.mjINT_IMPLICITFAST},
}


def install_timer() -> str:
    """Install MuJoCo's timer callback; returns which clock it uses."""
    for name in ("gomp", "omp", "iomp5"):
        path = ctypes.util.find_library(name)
        if path:
            clock = ctypes.CDLL(path).omp_get_wtime
            clock.restype = ctypes.c_double
            clock.argtypes = []
            mujoco.set_mjcb_time(clock)
            return f"omp_get_wtime ({path})"
    mujoco.set_mjcb_time(time.perf_counter)
    return "time.perf_counter (Python callback: small stages inflated)"


def record(env_id: str, steps: int, seed: int = 0) -> tuple[mujoco.MjModel, int, list[np.ndarray], np.ndarray]:
    """(model, frame_skip, states, ctrls) of ``steps`` controller-driven and ``steps`` random control steps."""
    env = gym.make(env_id)
    base = env.unwrapped
    model, data = base.model, base.data
    rng = np.random.default_rng(seed)
    controller = None if env_id == REFERENCE_ID else make_controller("raibert", env)
    states, ctrls = [], []
    buf = np.empty(mujoco.mj_stateSize(model, _STATE))
    for driven in (True, False) if controller is not None else (False,):
        obs, _ = env.reset(seed=seed)
        state = None
        for _ in range(steps):
            if driven:
                action, state = controller.predict(obs, state)
            else:
                action = rng.uniform(env.action_space.low, env.action_space.high)
            mujoco.mj_getState(model, data, buf, _STATE)
            states.append(buf.copy())
            obs, _, terminated, truncated, _ = env.step(action)
            ctrls.append(data.ctrl.copy())
            if terminated or truncated:
                obs, _ = env.reset()
                state = None
    frame_skip = base.frame_skip
    env.close()
    return model, frame_skip, states, np.array(ctrls)


def replay(
    model: mujoco.MjModel,
    frame_skip: int,
    states,
    ctrls,
    data: mujoco.MjData | None = None,
    after: Callable[[mujoco.MjData, int], None] | None = None,
    sensors_every_step: bool = False,
) -> float:
    """Seconds per mj_step over one control step from every recorded state, stepped as the env steps: sensors
    off but on the last physics step (``sensors_every_step``: on every step, as the env stepped before issue 25);
    ``after(data, k)`` (untimed) sees the data after control step k."""
    data = data or mujoco.MjData(model)
    total = 0.0
    for k, state in enumerate(states):
        total += _control_step(model, data, frame_skip, state, ctrls[k], sensors_every_step)
        if after is not None:
            after(data, k)
    return total / (len(states) * frame_skip)


def _control_step(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    frame_skip: int,
    state: np.ndarray,
    ctrl: np.ndarray,
    sensors_every_step: bool,
) -> float:
    """Seconds of one control step from ``state`` with ``ctrl``, stepped as ``replay`` describes (untimed set-up)."""
    mujoco.mj_setState(model, data, state, _STATE)
    data.ctrl[:] = ctrl
    opt = model.opt
    flags = opt.disableflags
    t0 = time.perf_counter()
    opt.disableflags = flags if sensors_every_step else flags | int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
    mujoco.mj_step(model, data, frame_skip - 1)
    opt.disableflags = flags
    mujoco.mj_step(model, data)
    return time.perf_counter() - t0


def alternated(cases: dict[str, tuple[tuple, bool]], rounds: int) -> dict[str, float]:
    """Seconds per mj_step of each case ``name: ((model, frame_skip, states, ctrls), sensors_every_step)``, the
    cases taking turns control step by control step (in a rotating order) rather than replay by replay: on a shared
    host the speed drifts within seconds, and only turns this fine give every case the same conditions."""
    data = {name: mujoco.MjData(rec[0]) for name, (rec, _) in cases.items()}
    total = dict.fromkeys(cases, 0.0)
    count = dict.fromkeys(cases, 0)
    names = list(cases)
    longest = max(len(rec[2]) for rec, _ in cases.values())
    for r in range(rounds):
        for k in range(longest):
            for i in range(len(names)):
                name = names[(i + k + r) % len(names)]
                (model, frame_skip, states, ctrls), every = cases[name]
                j = k % len(states)
                total[name] += _control_step(model, data[name], frame_skip, states[j], ctrls[j], every)
                count[name] += frame_skip
    return {name: total[name] / count[name] for name in names}


def stages(model, frame_skip, states, ctrls) -> dict[str, float]:
    """Microseconds per mj_step in each of MuJoCo's timed stages, the tendons apart, and the total."""
    data = mujoco.MjData(model)
    replay(model, frame_skip, states, ctrls, data)  # warm-up
    mujoco.mj_resetData(model, data)  # clears the timers
    install_timer()
    try:
        replay(model, frame_skip, states, ctrls, data)
    finally:
        mujoco.set_mjcb_time(None)  # the timers cost a clock call per stage: only here
    steps = max(1, data.timer[mujoco.mjtTimer.mjTIMER_STEP].number)
    out = {
        name.lower(): 1e6 * data.timer[getattr(mujoco.mjtTimer, f"mjTIMER_{name}")].duration / steps
        for name in ("STEP", *STAGES)
    }
    # mj_tendon is inside POS_KINEMATICS: time it on the recorded states (minus the empty loop)
    tendon = 0.0
    for state in states:
        mujoco.mj_setState(model, data, state, _STATE)
        mujoco.mj_kinematics(model, data)
        t0 = time.perf_counter()
        for _ in range(10):
            mujoco.mj_tendon(model, data)
        t1 = time.perf_counter()
        for _ in range(10):
            pass
        tendon += (t1 - t0) - (time.perf_counter() - t1)
    out["of which tendons"] = 1e6 * tendon / (10 * len(states))
    out["other"] = out["step"] - sum(out[s.lower()] for s in STAGES)
    return out


def variant(model: mujoco.MjModel, options: dict) -> mujoco.MjModel:
    """A copy of ``model`` with the given ``mjOption`` fields changed (``disableflags`` is or-ed in)."""
    m = copy.copy(model)
    for key, value in options.items():
        if key == "disableflags":
            m.opt.disableflags |= int(value)
        else:
            setattr(m.opt, key, value)
    return m


def bounds_checker(model: mujoco.MjModel):
    """A callback for ``replay`` that counts control steps ending past issue 19's bounds, and the records."""
    limited = np.flatnonzero(model.jnt_limited & (model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE))
    adr = model.jnt_qposadr[limited]
    low, high = model.jnt_range[limited, 0], model.jnt_range[limited, 1]
    tally = {"past_stop": 0, "deep_contact": 0, "qpos": []}

    def after(data: mujoco.MjData, k: int) -> None:
        q = data.qpos[adr]
        if np.any(q < low - LIMIT_BOUND) or np.any(q > high + LIMIT_BOUND):
            tally["past_stop"] += 1
        if data.ncon and np.min(data.contact.dist[: data.ncon]) < -CONTACT_BOUND:
            tally["deep_contact"] += 1
        tally["qpos"].append(data.qpos.copy())

    return after, tally


def compare_options(model, frame_skip, states, ctrls, rounds: int) -> dict[str, dict]:
    models = {name: variant(model, opts) for name, opts in OPTION_VARIANTS.items()}
    times: dict[str, list[float]] = {name: [] for name in models}
    for _ in range(rounds):
        for name, m in models.items():
            times[name].append(replay(m, frame_skip, states, ctrls))
    out = {}
    reference = None
    for name, m in models.items():
        after, tally = bounds_checker(m)
        replay(m, frame_skip, states, ctrls, after=after)
        q = np.array(tally["qpos"])
        if reference is None:
            reference = q
        out[name] = {
            "us_per_mj_step": 1e6 * statistics.median(times[name]),
            "max_dqpos": float(np.max(np.abs(q - reference))),
            "steps_past_stop": tally["past_stop"],
            "steps_deep_contact": tally["deep_contact"],
        }
    base = out["as shipped"]["us_per_mj_step"]
    for r in out.values():
        r["ratio"] = r["us_per_mj_step"] / base
    return out


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=300, help="control steps per trajectory (driven, random)")
    parser.add_argument("--rounds", type=int, default=5, help="interleaved timing rounds (the median is shown)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--before",
        metavar="ASSETS_DIR",
        help="also time the model files of an earlier checkout (its envs_assets/), e.g. "
        "`git worktree add /tmp/before v0.3.0` then --before /tmp/before/envs_assets",
    )
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    clock = install_timer()  # which clock the stages will use
    mujoco.set_mjcb_time(None)
    results: dict = {"clock": clock}
    recorded = {env_id: record(env_id, args.steps, args.seed) for env_id in (*KANGAROO_IDS, REFERENCE_ID)}
    for env_id, rec in recorded.items():
        results[env_id] = {"stages_us": stages(*rec), "nv": rec[0].nv, "frame_skip": rec[1]}
    for env_id in KANGAROO_IDS:
        results[env_id]["options"] = compare_options(*recorded[env_id], args.rounds)
    # -v1 against Hopper-v5 (stepped as Gymnasium steps it: mj_step(frame_skip), sensors on) and against the
    # earlier model files of --before (stepped as the env then did), in one run, interleaved
    cases = {env_id: (recorded[env_id], env_id == REFERENCE_ID) for env_id in (*KANGAROO_IDS, REFERENCE_ID)}
    if args.before:
        for env_id in KANGAROO_IDS:
            model, frame_skip, states, ctrls = recorded[env_id]
            old = mujoco.MjModel.from_xml_path(str(Path(args.before) / MODEL_FILES[env_id]))
            if mujoco.mj_stateSize(old, _STATE) != mujoco.mj_stateSize(model, _STATE) or old.nu != model.nu:
                raise SystemExit(f"--before {args.before}: {MODEL_FILES[env_id]} has another state layout")
            cases[f"{env_id} before"] = ((old, frame_skip, states, ctrls), True)
    timing = alternated(cases, args.rounds)
    hopper = timing[REFERENCE_ID]
    results["mj_step_us"] = {name: 1e6 * t for name, t in timing.items()}
    results["over_hopper_v5"] = {name: t / hopper for name, t in timing.items()}
    if args.json:
        print(json.dumps(results, indent=1))
        return results
    print(f"timer clock: {clock}; {args.steps} driven + {args.steps} random control steps per kangaroo model")
    names = ("step", *[s.lower() for s in STAGES], "of which tendons", "other")
    print("\nus per mj_step by stage     " + "".join(f"{e.split('/')[-1]:>22s}" for e in recorded))
    for name in names:
        print(f"{name:28s}" + "".join(f"{results[e]['stages_us'][name]:22.1f}" for e in recorded))
    for env_id in KANGAROO_IDS:
        print(f"\n{env_id}: options (median of {args.rounds} interleaved rounds)")
        print(
            f"{'option':26s} {'us/mj_step':>10s} {'ratio':>6s} {'max |dq| 1 ctrl step':>21s} "
            f"{'> stop+0.05':>11s} {'> 10 mm':>8s}"
        )
        for name, r in results[env_id]["options"].items():
            print(
                f"{name:26s} {r['us_per_mj_step']:10.1f} {r['ratio']:6.2f} {r['max_dqpos']:21.2e} "
                f"{r['steps_past_stop']:11d} {r['steps_deep_contact']:8d}"
            )
    print(f"\nmj_step ({args.rounds} rounds, the cases taking turns control step by control step, same run):")
    for name, us in results["mj_step_us"].items():
        rec = recorded[name.removesuffix(" before")]
        print(
            f"  {name:40s} {us:6.1f} us  ({results['over_hopper_v5'][name]:.2f} x Hopper-v5; nv {rec[0].nv}, "
            f"frame_skip {rec[1]})"
        )
    return results


if __name__ == "__main__":
    main()
