"""Record a bank of start states from a controller's episodes (``kangaroo_gym.envs.start_states``).

    python -m training.start_states --env kangaroo_gym/KangarooHop-v1 --policy raibert \\
        --target-speed 1.0 1.5 --episodes 10 --seed 500 --stride 5 --out runs/start_states/hop-v1-raibert.npz

Each target speed gets ``--episodes`` episodes (episode ``k`` reset with seed ``seed + k``, the target given as
the reset option ``target_speed``; without ``--target-speed`` the env's own). Only the episodes that end without a
fall, a physics divergence or a wire overload are kept (the bank holds states of a clean run only), and of those
every ``--stride``-th control step from ``--from-time`` on (the states after it; the start-up included by default).
A training run then starts some of its episodes there:

    python -m training.train --algo sac --env kangaroo_gym/KangarooHop-v1 \\
        --env-kwargs start_states:runs/start_states/hop-v1-raibert.npz --eval-env-kwargs start_states:None

Prints what it kept. The bank is deterministic for a given command, MuJoCo build and kangaroo_gym version.
"""

from __future__ import annotations

import argparse
import sys

import gymnasium as gym
import mujoco
import numpy as np

import kangaroo_gym.envs  # noqa: F401  (registers the kangaroo_gym ids)
from kangaroo_gym.controllers import CONTROLLERS, make_controller
from kangaroo_gym.envs.start_states import STATE_SPEC, StartStates, describe


def record(
    env_id: str,
    policy: str,
    *,
    episodes: int,
    seed: int,
    target_speeds: list[float | None],
    stride: int = 5,
    from_time: float = 0.0,
    env_kwargs: dict | None = None,
    command: str | None = None,
    log=print,
) -> StartStates:
    """Run ``policy`` (a built-in controller name) and return the bank of its clean episodes' states."""
    if episodes < 1 or stride < 1 or not np.isfinite(from_time) or from_time < 0.0:
        raise ValueError(f"need episodes >= 1, stride >= 1 and from_time >= 0, got {episodes}, {stride}, {from_time}")
    env = gym.make(env_id, **(env_kwargs or {}))
    base = env.unwrapped
    m, d = base.model, base.data
    nstate = mujoco.mj_stateSize(m, STATE_SPEC)
    controller = make_controller(policy, env)
    states, actions = [], []
    kept = 0
    for speed in target_speeds:
        options = None if speed is None else {"target_speed": float(speed)}
        for k in range(episodes):
            obs, _ = env.reset(seed=seed + k, options=options)
            state = controller.initial_state()
            ep_states, ep_actions = [], []
            clean, t, step = True, 0.0, 0
            while True:
                action, state = controller.predict(obs, state)
                obs, _, terminated, truncated, info = env.step(action)
                t += base.dt
                step += 1
                if info.get("physics_diverged") or info.get("wire_overload"):
                    clean = False
                    break
                if terminated:
                    clean = False
                    break
                if t >= from_time - 1e-9 and step % stride == 0:
                    buf = np.empty(nstate)
                    mujoco.mj_getState(m, d, buf, STATE_SPEC)
                    ep_states.append(buf)
                    ep_actions.append(base.last_action)
                if truncated:
                    break
            what = f"target {speed} m/s, " if speed is not None else ""
            log(f"{what}seed {seed + k}: {'kept' if clean else 'dropped'} ({t:.2f} s, {len(ep_states)} states)")
            if clean:
                kept += 1
                states += ep_states
                actions += ep_actions
    env.close()
    if not states:
        raise RuntimeError(f"no clean episode of {policy!r} on {env_id}: nothing to record")
    meta = describe(base) | {
        "env_id": env_id,
        "policy": policy,
        "episodes_kept": kept,
        "command": command,
    }
    return StartStates(np.array(states), np.array(actions), meta)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--env", required=True, help="env id, e.g. kangaroo_gym/KangarooHop-v1")
    p.add_argument("--policy", required=True, choices=sorted(CONTROLLERS), help="built-in controller")
    p.add_argument("--episodes", type=int, default=10, help="episodes per target speed")
    p.add_argument("--seed", type=int, default=500, help="seed of the first episode")
    p.add_argument("--target-speed", type=float, nargs="+", default=None, help="Hop target speed(s), m/s")
    p.add_argument("--stride", type=int, default=5, help="keep every N-th control step")
    p.add_argument("--from-time", type=float, default=0.0, help="keep the steps from this episode time on (s)")
    p.add_argument("--out", required=True, help="the bank to write (.npz)")
    args = p.parse_args(argv)
    bank = record(
        args.env,
        args.policy,
        episodes=args.episodes,
        seed=args.seed,
        target_speeds=args.target_speed or [None],
        stride=args.stride,
        from_time=args.from_time,
        command="python -m training.start_states " + " ".join(sys.argv[1:] if argv is None else argv),
    )
    bank.save(args.out)
    print(f"wrote {args.out}: {len(bank)} states of {bank.meta['episodes_kept']} clean episodes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
