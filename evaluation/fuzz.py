"""Drive an env with adversarial action streams and report what the physics did.

    python -m evaluation.fuzz --env kangaroo_gym/KangarooHop-v1 --steps 3000 [--json fuzz.json] [--seed 0]
    python -m evaluation.fuzz --env all --steps 1000000 --json fuzz.json     # the six -v1 ids, the steps split evenly

Streams (each ``--episode-steps`` control steps from a seeded reset, stepping on past a fall, cycled until
``--steps`` control steps in all): ``bang-bang`` (every wire switches between -1 and +1 every 5 steps, neighbouring
wires in antiphase), ``all-max`` (every wire at +1), ``alternating`` (every wire flips between -1 and +1 at every
step), ``uniform`` (uniform in [-1, 1]), ``random-bang`` (each wire -1 or +1 at random, every step), ``sine``
(per wire a sine of random frequency 0.5-10 Hz and phase) and ``out-of-range`` (uniform in [-10, 10]: the env clips).

Measured at every physics step (a MuJoCo control callback, so nothing in the env is bypassed): the delivered wire
tension (-v1 cables; min and max), how far any joint passes its range, the deepest contact; per control step: the
overload steps (``info["wire_overload"]``), MuJoCo warnings, divergences (``info["physics_diverged"]``) and
exceptions (with their message; the episode is then reset). Prints a table; ``--json`` writes the same figures.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import traceback
from pathlib import Path

import gymnasium as gym
import numpy as np

import kangaroo_gym.envs  # noqa: F401  (registers the ids)
from kangaroo_gym.envs import ENV_IDS

from .probe import PhysicsProbe

STREAMS = ("bang-bang", "all-max", "alternating", "uniform", "random-bang", "sine", "out-of-range")


def stream_actions(name: str, steps: int, n: int, dt: float, rng: np.random.Generator) -> np.ndarray:
    """(steps, n) actions of stream ``name`` (see the module docstring)."""
    t = np.arange(steps)[:, None]
    wire = np.arange(n)[None, :]
    if name == "bang-bang":
        return np.where((t // 5 + wire) % 2 == 0, 1.0, -1.0)
    if name == "all-max":
        return np.ones((steps, n))
    if name == "alternating":
        return np.where(t % 2 == 0, 1.0, -1.0) * np.ones((1, n))
    if name == "uniform":
        return rng.uniform(-1.0, 1.0, (steps, n))
    if name == "random-bang":
        return np.where(rng.random((steps, n)) < 0.5, -1.0, 1.0)
    if name == "sine":
        freq, phase = rng.uniform(0.5, 10.0, n), rng.uniform(0.0, 2 * math.pi, n)
        return np.sin(2 * math.pi * freq * t * dt + phase)
    if name == "out-of-range":
        return rng.uniform(-10.0, 10.0, (steps, n))
    raise ValueError(f"unknown stream {name!r}; streams: {', '.join(STREAMS)}")


def fuzz(
    env_id: str, steps: int, seed: int = 0, episode_steps: int = 250, streams=STREAMS, env_kwargs: dict | None = None
) -> dict:
    """Run the streams on one env for ``steps`` control steps in all; returns the report (see the module docstring)."""
    for name in streams:
        if name not in STREAMS:
            raise ValueError(f"unknown stream {name!r}; streams: {', '.join(STREAMS)}")
    if steps < 1 or episode_steps < 1:
        raise ValueError(f"steps and episode_steps must be >= 1, got {steps} and {episode_steps}")
    env = gym.make(env_id, disable_env_checker=True, **(env_kwargs or {})).unwrapped  # steps on past a fall
    probe = PhysicsProbe(env.model)
    rng = np.random.default_rng(seed)
    report = {
        "env": env_id,
        "steps": 0,
        "episodes": 0,
        "exceptions": [],
        "warnings": 0,
        "divergences": 0,
        "overload_steps": 0,
        "falls": 0,
    }
    with probe:
        episode = 0
        while report["steps"] < steps:
            name = streams[episode % len(streams)]
            probe.stream = name
            n = min(episode_steps, steps - report["steps"])
            actions = stream_actions(name, n, env.action_space.shape[0], env.dt, rng)
            env.reset(seed=seed + episode)
            episode += 1
            fallen = False
            for a in actions:
                report["steps"] += 1
                try:
                    _, _, terminated, truncated, info = env.step(a.astype(np.float32))
                except Exception as exc:  # noqa: BLE001  (reported, then the next episode)
                    report["exceptions"].append(
                        {
                            "stream": name,
                            "error": f"{type(exc).__name__}: {exc}",
                            "where": traceback.format_exc(limit=3).splitlines()[-3:],
                        }
                    )
                    break
                report["warnings"] += int(np.sum(env.data.warning.number))
                env.data.warning.number[:] = 0
                report["overload_steps"] += bool(info.get("wire_overload", False))
                if info["physics_diverged"]:
                    report["divergences"] += 1
                    break
                if terminated and not fallen:
                    fallen = True
                    report["falls"] += 1
            report["episodes"] += 1
    env.close()
    report.update(
        {
            "physics_steps": probe.physics_steps,
            "wire_tension_min_N": probe.tension_min if probe.cables else None,
            "wire_tension_max_N": probe.tension_max if probe.cables else None,
            "joint_limit_overshoot_rad": probe.overshoot,
            "joint_limit_overshoot_at": probe.overshoot_at,
            "contact_depth_m": probe.depth,
            "contact_depth_at": probe.depth_at,
            "wire_rated_load_N": getattr(env, "wire_rated_load", None),
        }
    )
    return report


def _print(report: dict) -> None:
    t_min, t_max = report["wire_tension_min_N"], report["wire_tension_max_N"]
    tension = "n/a (no cables)" if t_min is None else f"{t_min:.1f} .. {t_max:.0f} N"
    print(
        f"{report['env']}: {report['steps']} steps ({report['physics_steps']} physics steps), "
        f"{report['episodes']} episodes, {report['falls']} falls"
    )
    print(
        f"  exceptions {len(report['exceptions'])}, MuJoCo warnings {report['warnings']}, "
        f"divergences {report['divergences']}"
    )
    print(
        f"  delivered wire tension {tension}; overload steps {report['overload_steps']} "
        f"(rated load {report['wire_rated_load_N']} N)"
    )
    print(
        f"  worst joint-limit overshoot {report['joint_limit_overshoot_rad']:.4f} rad "
        f"at {report['joint_limit_overshoot_at'] or '-'}"
    )
    print(f"  deepest contact {1000 * report['contact_depth_m']:.2f} mm at {report['contact_depth_at'] or '-'}")
    for exc in report["exceptions"][:5]:
        print(f"  exception in {exc['stream']}: {exc['error']}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--env", required=True, help="env id, or 'all' for the six -v1 ids")
    parser.add_argument("--steps", type=int, required=True, help="control steps in all (split evenly with 'all')")
    parser.add_argument("--episode-steps", type=int, default=250, help="control steps per stream episode")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--streams", nargs="+", default=list(STREAMS), choices=STREAMS)
    parser.add_argument("--env-kwargs", type=json.loads, default={}, help="JSON dict passed to gym.make")
    parser.add_argument("--json", type=Path, help="write the report(s) here")
    args = parser.parse_args(argv)
    ids = list(ENV_IDS) if args.env == "all" else [args.env]
    if args.env != "all" and args.env not in gym.registry:
        parser.error(f"unknown env id {args.env!r}; kangaroo ids: {', '.join(ENV_IDS)} (or 'all')")
    per_env = max(1, args.steps // len(ids))
    reports = []
    for env_id in ids:
        report = fuzz(env_id, per_env, args.seed, args.episode_steps, tuple(args.streams), args.env_kwargs)
        _print(report)
        reports.append(report)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(reports[0] if len(reports) == 1 else reports, indent=2, default=float))
    bad = sum(len(r["exceptions"]) + r["warnings"] + r["divergences"] for r in reports)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
