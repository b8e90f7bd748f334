"""Tune an analytic controller's gains on a kangaroo task: a cross-entropy search over named controller arguments.

    python -m evaluation.tune raibert --env kangaroo_gym/KangarooHop-v1 --target-speed 1.0 1.5 \
        --seeds 100-103 --seconds 10 --iterations 8 --population 12 --out tune_raibert_v1.json
    python -m evaluation.tune raibert ... --out tune_raibert_v1.json --resume   # continue an interrupted run

What is searched: ``--param NAME=LOW:HIGH`` (repeatable) boxes of the controller's keyword arguments (the names of
``RaibertHopper.parameter_names()``, or of the factory's signature); ``NAME*=LOW:HIGH`` searches a factor on the
argument's starting value instead (for a vector argument such as ``swing_kp``, every element scaled together),
``NAME[i]=LOW:HIGH`` one element of a vector argument (the others stay at their start values).
Without ``--param`` the controller's box of ``DEFAULT_SPACES`` is searched. The search starts from the controller's
own values for the (first) env, i.e. the preset of its version (``--init``: a JSON dict of search names, or a
previous output file, moves the start), clipped into the box; ``--fixed`` (JSON) holds other arguments fixed.

How a candidate is scored: every env (``--env``, repeatable) x target speed x seed runs one episode of at most
``--seconds`` s, and the candidate's score is the mean over them of the task's own figures:

    score = return / (seconds / dt) + success_weight * is_success
            - overload_weight * (any_wire_overload + min(1, overload_steps / OVERLOAD_STEPS_SCALE))

(``return``: the env's summed reward, so falling early loses the rest of the horizon; ``is_success``: the env's
``info["is_success"]`` on the episode's last step; the overload term, on -v1 only, is also part of success, but
scored separately it tells "fast and overloaded" from "fell", and its count term rewards fewer overloaded steps
before there are none: ``OVERLOAD_STEPS_SCALE`` = 20). Seeds: use seeds the harness does not (its
``--seed 0 --episodes 10`` are seeds 0-9): 100-1xx, say.

The search: a diagonal Gaussian over the box (coordinates scaled to [0, 1]), ``--population`` candidates per
iteration (the first iteration's first candidate is the start point itself), the mean and spread refitted to the
best ``--elite`` fraction (spread at least ``--min-sigma``); one process, no pool. After every candidate the whole
state (Gaussian, random generator, the iteration's candidates and their scores so far, best, history) is written
to ``--out`` (atomically), so ``--resume`` continues an interrupted run where it stopped: finished iterations and
scored candidates are not repeated; ``--iterations`` may be raised on resume to search further. When the last
iteration is done, the Gaussian's final mean is scored too. ``"params"`` in ``--out`` are the Gaussian's mean (the
final mean once complete) as the controller's keyword arguments: ``RaibertHopper(env, **params)``, or as a gain set,
``RaibertGains.load(out, base=PRESETS["v1"])`` (the searched values over a preset; ``RaibertHopper(env, gains=...)``),
and ``"gains"`` the whole set (the start preset with ``"params"``; ``RaibertGains.load(out)``), which is how a
shipped preset (``kangaroo_gym/controllers/raibert.py``, ``PRESETS``) is made;
``"best_params"`` the best-scoring single candidate. The
mean, not the best candidate, is the result: the best of a few hundred noisy scores on a few seeds is mostly
luck (the -v1 search: its best candidate succeeded on 5/10 held-out seeds at 1.0 m/s, its final mean on 10/10,
docs/baseline.md). Bad input (unknown argument or env, an empty or inverted
box, a vector argument searched as a scalar, a resume with other settings) raises ``TuneError`` with a message
(exit status 2 on the command line).
"""

from __future__ import annotations

import argparse
import inspect
import json
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import kangaroo_gym.envs  # noqa: F401  (registers the kangaroo_gym ids)
from kangaroo_gym.controllers import CONTROLLERS

#: Overloaded control steps of an episode at which the score's overload count term saturates (module docstring).
OVERLOAD_STEPS_SCALE = 20

#: The default search box per controller name: search name -> (low, high). ``name*`` is a factor on the start value.
DEFAULT_SPACES: dict[str, dict[str, tuple[float, float]]] = {
    "raibert": {
        # -v1: the wires go slack when the swing outruns the drums (10 N pretension on 4 kg of rotor per wire) and
        # snap taut later, the main source of overloads (docs/baseline.md, "The Raibert hopper"): the QP's least
        # tension.
        "min_tension": (10.0, 120.0),
        "max_tension": (350.0, 500.0),
        "flight_max_tension": (250.0, 500.0),
        "swing_kp*": (0.4, 1.5),
        "swing_kd*": (0.4, 2.0),
        "swing_torque_limit*": (0.5, 1.3),
        "stance_time": (0.08, 0.2),
        "rest_length": (0.47, 0.56),
        "touchdown_length": (0.40, 0.52),
        "damping": (0.0, 250.0),
        "apex_height": (0.0, 0.12),
        "energy_gain": (0.0, 100.0),
        "energy_force_max": (100.0, 450.0),
        "axial_force_max": (2.0, 5.0),
        "pitch_target": (0.4, 0.7),
        "pitch_kp": (0.0, 60.0),
        "pitch_kd": (0.0, 25.0),
        "speed_gain": (0.0, 0.12),
        "tail_kp": (0.0, 20.0),
        "tail_kd": (0.0, 2.0),
        "tail_cocontraction": (30.0, 200.0),
        "contact_along": (0.0, 0.06),
        "touchdown_foot_pitch": (-0.1, 0.2),
        "launch_force": (1.8, 2.8),
        "launch_time": (0.08, 0.2),
        "liftoff_pitch_rate": (0.0, 2.5),
        "liftoff_pitch_rate_speed": (0.0, 2.0),
        "speed_integral_gain": (0.0, 0.04),
        "speed_integral_limit": (0.0, 0.1),
        "placement_offset": (-0.06, 0.03),
        "touchdown_speed_matching": (0.0, 0.5),
        "touchdown_descent_matching": (0.0, 0.5),
        "matching_window": (0.02, 0.15),
        "touchdown_length_speed": (-0.08, 0.03),
        "apex_height_speed": (0.0, 0.06),
        "overload_guard": (550.0, 780.0),
        "guard_impedance": (0.0, 900.0),
        "landing_max_tension": (100.0, 450.0),
        "landing_time": (0.01, 0.05),
    },
}


class TuneError(ValueError):
    """Bad input to the tuning command (unknown names, bad boxes, a resume that does not match)."""


# -- input ----------------------------------------------------------------------------------------------------------


def parse_seeds(text: str) -> list[int]:
    """``"100-105"`` (inclusive), ``"100,102,107"`` or a mix (``"100-102,110"``) -> a list of distinct seeds."""
    seeds: list[int] = []
    try:
        for part in str(text).split(","):
            part = part.strip()
            if "-" in part[1:]:
                lo, hi = (
                    part.split("-", 1)
                    if not part.startswith("-")
                    else ("-" + part[1:].split("-", 1)[0], part[1:].split("-", 1)[1])
                )
                lo, hi = int(lo), int(hi)
                if hi < lo:
                    raise TuneError(f"seed range {part!r} runs backwards")
                seeds.extend(range(lo, hi + 1))
            else:
                seeds.append(int(part))
    except ValueError as err:
        if isinstance(err, TuneError):
            raise
        raise TuneError(f"seeds must look like 100-105 or 100,101,107; got {text!r}") from None
    if len(set(seeds)) != len(seeds) or not seeds:
        raise TuneError(f"seeds must be distinct and not empty; got {text!r}")
    return seeds


def parse_param(text: str) -> tuple[str, tuple[float, float]]:
    """``"stance_time=0.08:0.2"`` or ``"swing_kp*=0.5:1.5"`` -> (search name, (low, high))."""
    name, sep, box = text.partition("=")
    low, sep2, high = box.partition(":")
    try:
        if not (sep and sep2 and name.strip()):
            raise ValueError
        return name.strip(), (float(low), float(high))
    except ValueError:
        raise TuneError(f"--param must be NAME=LOW:HIGH or NAME*=LOW:HIGH; got {text!r}") from None


def controller_factory(name: str) -> Callable:
    try:
        return CONTROLLERS[name]
    except KeyError:
        raise TuneError(f"unknown controller {name!r}; built-in: {', '.join(sorted(CONTROLLERS))}") from None


def argument_defaults(factory: Callable, env: gym.Env) -> dict[str, Any]:
    """The controller's own argument values for ``env`` (its version's preset if it has presets)."""
    if hasattr(factory, "defaults") and hasattr(factory, "parameter_names"):
        return factory.defaults(getattr(env.unwrapped, "version", None))
    params = inspect.signature(factory).parameters
    return {
        n: p.default
        for n, p in params.items()
        if n != "env"
        and p.default is not inspect.Parameter.empty
        and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)
    }


def split_name(name: str) -> tuple[str, str, int | None]:
    """Search name -> (argument, kind, index): ``"stance_time"`` -> ("stance_time", "value", None),
    ``"swing_kp*"`` -> ("swing_kp", "factor", None), ``"swing_kp[2]"`` -> ("swing_kp", "element", 2)."""
    if name.endswith("*"):
        return name[:-1], "factor", None
    if name.endswith("]") and "[" in name:
        arg, _, index = name[:-1].partition("[")
        try:
            return arg, "element", int(index)
        except ValueError:
            raise TuneError(f"{name!r}: the index of a vector element must be an integer") from None
    return name, "value", None


def check_space(space: dict[str, tuple[float, float]], defaults: dict[str, Any]) -> None:
    """Every search name an argument of the controller, every box finite with low < high, vectors searched by a
    factor or by element, no argument searched two ways."""
    if not space:
        raise TuneError("nothing to search: give --param NAME=LOW:HIGH")
    kinds: dict[str, str] = {}
    for name, (low, high) in space.items():
        arg, kind, index = split_name(name)
        if arg not in defaults:
            raise TuneError(
                f"unknown controller argument {arg!r} (searched as {name!r}); known: {', '.join(sorted(defaults))}"
            )
        if not (math.isfinite(low) and math.isfinite(high) and low < high):
            raise TuneError(f"the box of {name!r} must be finite with low < high; got [{low}, {high}]")
        if kinds.setdefault(arg, kind) != kind:
            raise TuneError(f"{arg!r} is searched two ways (a factor, an element or its value): pick one")
        base = defaults[arg]
        if kind == "factor":
            if base is None or isinstance(base, (bool, str)):
                raise TuneError(f"{name!r}: {arg} is {base!r}, no value to scale")
        elif kind == "element":
            if np.ndim(base) != 1 or not 0 <= index < len(base):
                raise TuneError(f"{name!r}: {arg} is {base!r}, no element {index}")
        elif base is not None and (np.ndim(base) > 0 or isinstance(base, (bool, str))):
            raise TuneError(
                f"{arg!r} is not a scalar ({base!r}): search it as {arg}*=LOW:HIGH (a factor) or "
                f"{arg}[i]=LOW:HIGH (an element)"
            )


def to_kwargs(point: dict[str, float], defaults: dict[str, Any]) -> dict[str, Any]:
    """Search point -> controller keyword arguments (``name*`` factors applied to the start values, ``name[i]``
    elements set in a copy of them)."""
    out: dict[str, Any] = {}
    for name, value in point.items():
        arg, kind, index = split_name(name)
        base = defaults[arg]
        if kind == "factor":
            out[arg] = [float(value) * float(b) for b in base] if np.ndim(base) else float(value) * float(base)
        elif kind == "element":
            out.setdefault(arg, [float(b) for b in base])[index] = float(value)
        else:
            out[arg] = float(value)
    return out


def start_point(
    space: dict[str, tuple[float, float]], defaults: dict[str, Any], init: dict[str, float]
) -> dict[str, float]:
    """The start: ``init``'s values, else the controller's own (factors 1; an argument that is None: the box's
    centre), clipped into the box."""
    unknown = sorted(set(init) - set(space))
    if unknown:
        raise TuneError(f"--init names not searched: {unknown}; searched: {sorted(space)}")
    point = {}
    for name, (low, high) in space.items():
        arg, kind, index = split_name(name)
        base = defaults[arg]
        if name in init:
            value = float(init[name])
        elif kind == "factor":
            value = 1.0
        elif kind == "element":
            value = float(base[index])
        else:
            value = 0.5 * (low + high) if base is None else float(base)
        point[name] = min(max(value, low), high)
    return point


# -- scoring --------------------------------------------------------------------------------------------------------


def run_episode(env: gym.Env, controller, seed: int, target_speed: float | None, seconds: float) -> dict[str, Any]:
    """One episode of at most ``seconds``: the env's return, success on the last step, overload steps, the peak
    delivered wire tension (N, -v1; 0 on -v0), the mean forward speed of the centre of mass."""
    base = env.unwrapped
    options = {} if target_speed is None else {"target_speed": float(target_speed)}
    obs, _ = env.reset(seed=int(seed), options=options)
    x0, state, total, overloads, peak, info, steps = base.com_x, None, 0.0, 0, 0.0, {}, 0
    for steps in range(1, max(1, int(round(seconds / base.dt))) + 1):  # noqa: B007 (steps: the count afterwards)
        action, state = controller.predict(obs, state)
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        overloads += int(bool(info.get("wire_overload", False)))
        if "wire_tension_peak" in info:  # -v1
            peak = max(peak, float(np.max(info["wire_tension_peak"])))
        if terminated or truncated:
            break
    t = steps * base.dt
    return dict(
        seed=int(seed),
        target_speed=target_speed,
        return_=total,
        success=bool(info.get("is_success")),
        fell=bool(terminated),
        time=round(t, 4),
        speed=(base.com_x - x0) / max(t, 1e-9),
        overload_steps=overloads,
        peak_tension=peak,
    )


class Objective:
    """Scores a search point on every (env, target speed, seed): see the module docstring."""

    def __init__(
        self,
        factory: Callable,
        envs: dict[str, gym.Env],
        defaults: dict[str, dict[str, Any]],
        fixed: dict[str, Any],
        target_speeds: list[float | None],
        seeds: list[int],
        seconds: float,
        success_weight: float = 1.0,
        overload_weight: float = 0.5,
    ):
        self.factory, self.envs, self.defaults, self.fixed = factory, envs, defaults, fixed
        self.target_speeds, self.seeds, self.seconds = target_speeds, seeds, float(seconds)
        self.success_weight, self.overload_weight = float(success_weight), float(overload_weight)

    def episodes(self, point: dict[str, float]) -> list[dict[str, Any]]:
        runs = []
        for env_id, env in self.envs.items():
            controller = self.factory(env, **{**to_kwargs(point, self.defaults[env_id]), **self.fixed})
            for v in self.target_speeds:
                for seed in self.seeds:
                    runs.append(dict(env=env_id, **run_episode(env, controller, seed, v, self.seconds)))
        return runs

    def score(self, runs: list[dict[str, Any]]) -> float:
        total = 0.0
        for r in runs:
            horizon = self.seconds / self.envs[r["env"]].unwrapped.dt
            overload = (r["overload_steps"] > 0) + min(1.0, r["overload_steps"] / OVERLOAD_STEPS_SCALE)
            total += r["return_"] / horizon + self.success_weight * r["success"] - self.overload_weight * overload
        return total / len(runs)

    def __call__(self, point: dict[str, float]) -> tuple[float, list[dict[str, Any]]]:
        runs = self.episodes(point)
        return self.score(runs), runs


def summary(runs: list[dict[str, Any]]) -> str:
    n = len(runs)
    ok = sum(r["success"] for r in runs)
    up = sum(not r["fell"] for r in runs)
    over = sum(r["overload_steps"] > 0 for r in runs)
    return f"success {ok}/{n}, up {up}/{n}, overloaded {over}/{n}"


# -- the search -----------------------------------------------------------------------------------------------------


def _write(path: Path, data: dict[str, Any]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1))
    tmp.replace(path)


def _unit(point: dict[str, float], space) -> np.ndarray:
    return np.array([(point[n] - lo) / (hi - lo) for n, (lo, hi) in space.items()])


def _point(x: np.ndarray, space) -> dict[str, float]:
    return {n: float(lo + xi * (hi - lo)) for xi, (n, (lo, hi)) in zip(x, space.items())}


def cross_entropy(
    objective: Callable[[dict[str, float]], tuple[float, list]],
    space: dict[str, tuple[float, float]],
    start: dict[str, float],
    iterations: int,
    population: int,
    elite: float = 0.25,
    sigma: float = 0.1,
    min_sigma: float = 0.02,
    rng_seed: int = 0,
    out: Path | None = None,
    config: dict[str, Any] | None = None,
    resume: bool = False,
    log: Callable[[str], None] = print,
    to_params: Callable[[dict[str, float]], dict[str, Any]] = dict,
) -> dict[str, Any]:
    """Maximise ``objective(point) -> (score, runs)`` over the box ``space``; see the module docstring. Returns the
    final state (also written to ``out`` after every candidate). ``config`` is stored and, on ``resume``, must match
    the stored one (but for ``iterations``); ``to_params`` maps the best point to the written ``"params"``."""
    if population < 2:
        raise TuneError(f"population must be at least 2, got {population}")
    if iterations < 1:
        raise TuneError(f"iterations must be at least 1, got {iterations}")
    if not 0.0 < elite <= 1.0:
        raise TuneError(f"elite must be a fraction in (0, 1], got {elite}")
    names = list(space)
    n_elite = min(population, max(2, int(round(elite * population))))
    config = dict(config or {})
    if resume:
        if out is None or not out.exists():
            raise TuneError(f"--resume: no saved search at {out}")
        data = json.loads(out.read_text())
        saved = {k: v for k, v in data.get("config", {}).items() if k != "iterations"}
        mine = {k: v for k, v in json.loads(json.dumps(config)).items() if k != "iterations"}
        if saved != mine:
            diff = sorted(k for k in set(saved) | set(mine) if saved.get(k) != mine.get(k))
            raise TuneError(
                f"--resume: {out} was made with other settings ({', '.join(diff)}); "
                "rerun with the same ones (only --iterations may change)"
            )
        state = data["state"]
        rng = np.random.default_rng()
        rng.bit_generator.state = state["rng"]
    else:
        rng = np.random.default_rng(rng_seed)
        state = dict(
            iteration=0,
            mean=_unit(start, space).tolist(),
            std=[float(sigma)] * len(names),
            candidates=None,
            scores=[],
            best_score=-math.inf,
            best_point=None,
            best_runs=None,
            final_mean=None,
        )
        data = dict(history=[])
    data["config"] = config
    history = data["history"]

    def save(complete: bool) -> None:
        if out is None:
            return
        best, mean = state["best_point"], _point(np.array(state["mean"]), space)
        data.update(
            complete=complete,
            state={**state, "rng": rng.bit_generator.state},
            point=mean,
            params=to_params(mean),
            best_score=state["best_score"],
            best_point=best,
            best_params=None if best is None else to_params(best),
            final_mean_score=None if state["final_mean"] is None else state["final_mean"]["score"],
        )
        _write(out, data)

    t0 = time.time()
    while state["iteration"] < iterations:
        it = state["iteration"]
        if state["candidates"] is None:  # draw this iteration's candidates (once: saved before scoring)
            mean, std = np.array(state["mean"]), np.array(state["std"])
            xs = np.clip(mean + std * rng.standard_normal((population, len(names))), 0.0, 1.0)
            if it == 0:
                xs[0] = mean
            state["candidates"], state["scores"] = xs.tolist(), []
            save(False)
        xs = np.array(state["candidates"])
        while len(state["scores"]) < len(xs):
            k = len(state["scores"])
            point = _point(xs[k], space)
            score, runs = objective(point)
            state["scores"].append(float(score))
            if score > state["best_score"]:
                state.update(best_score=float(score), best_point=point, best_runs=runs)
            log(f"it {it} cand {k}: score {score:.3f} ({summary(runs)}) [{time.time() - t0:.0f} s]")
            save(False)
        scores = np.array(state["scores"])
        top = xs[np.argsort(scores)[-n_elite:]]
        history.append(dict(iteration=it, best=float(scores.max()), mean=float(scores.mean()), scores=state["scores"]))
        state.update(
            iteration=it + 1,
            mean=top.mean(axis=0).tolist(),
            std=np.maximum(top.std(axis=0), min_sigma).tolist(),
            candidates=None,
            scores=[],
            final_mean=None,
        )
        log(f"it {it} done: best {scores.max():.3f} mean {scores.mean():.3f}, overall {state['best_score']:.3f}")
        save(False)
    if state["final_mean"] is None:
        point = _point(np.array(state["mean"]), space)
        score, runs = objective(point)
        state["final_mean"] = dict(point=point, score=float(score), runs=runs)
        log(f"final mean: score {score:.3f} ({summary(runs)})")
    save(True)
    return data


# -- command line ---------------------------------------------------------------------------------------------------


def _load_json_arg(text: str, what: str) -> dict[str, Any]:
    """A JSON object given inline or as a file; a previous output file gives its point (the Gaussian's mean), or
    with ``FILE:best`` its best single candidate's."""
    best = text.endswith(":best") and Path(text[: -len(":best")]).exists()
    if best:
        text = text[: -len(":best")]
    path = Path(text)
    try:
        is_file = not text.lstrip().startswith("{") and path.exists()
        value = json.loads(path.read_text() if is_file else text)
    except json.JSONDecodeError as err:
        raise TuneError(f"{what}: not JSON ({err})") from None
    if not isinstance(value, dict):
        raise TuneError(f"{what}: must be a JSON object, got {type(value).__name__}")
    if "point" in value and "config" in value:  # a previous output file: its point (the Gaussian's mean)
        value = (value.get("best_point") if best else value["point"]) or {}
    elif best:
        raise TuneError(f"{what}: {text}:best needs an output file of evaluation.tune")
    return value


def tune(argv: list[str] | None = None, log: Callable[[str], None] = print) -> dict[str, Any]:
    """The command (``argv`` as on the command line); returns the written output (a dict)."""
    ap = argparse.ArgumentParser(
        prog="python -m evaluation.tune",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("controller", help=f"built-in controller: {', '.join(sorted(CONTROLLERS))}")
    ap.add_argument(
        "--env",
        action="append",
        required=True,
        help="env id (repeatable: the score is the mean over them), e.g. kangaroo_gym/KangarooHop-v1",
    )
    ap.add_argument("--target-speed", type=float, nargs="+", default=None, help="Hop: target speeds (m/s)")
    ap.add_argument("--seeds", default="100-103", help="episode seeds, e.g. 100-103 or 100,105")
    ap.add_argument("--seconds", type=float, default=10.0, help="episode horizon (s)")
    ap.add_argument(
        "--param",
        action="append",
        default=None,
        metavar="NAME=LOW:HIGH",
        help="a searched argument and its box (NAME*=LOW:HIGH: a factor on its start value)",
    )
    ap.add_argument(
        "--init",
        default=None,
        help="start point: JSON {search name: value}, a previous --out file (its mean) or FILE:best (its best candidate)",
    )
    ap.add_argument("--fixed", default=None, help="JSON {argument: value} held fixed")
    ap.add_argument("--env-kwargs", default=None, help="JSON gym.make keyword arguments")
    ap.add_argument("--iterations", type=int, default=8)
    ap.add_argument("--population", type=int, default=12)
    ap.add_argument("--elite", type=float, default=0.25)
    ap.add_argument("--sigma", type=float, default=0.1, help="initial spread (fraction of each box)")
    ap.add_argument("--min-sigma", type=float, default=0.02)
    ap.add_argument("--rng", type=int, default=0, help="seed of the search's own random generator")
    ap.add_argument("--success-weight", type=float, default=1.0)
    ap.add_argument("--overload-weight", type=float, default=0.5)
    ap.add_argument("--out", required=True, help="JSON: the state (after every candidate) and the result")
    ap.add_argument("--resume", action="store_true", help="continue the search saved in --out")
    a = ap.parse_args(argv)

    factory = controller_factory(a.controller)
    if a.seconds <= 0.0 or not math.isfinite(a.seconds):
        raise TuneError(f"--seconds must be positive, got {a.seconds}")
    seeds = parse_seeds(a.seeds)
    env_kwargs = _load_json_arg(a.env_kwargs, "--env-kwargs") if a.env_kwargs else {}
    envs: dict[str, gym.Env] = {}
    for env_id in a.env:
        try:
            envs[env_id] = gym.make(env_id, **env_kwargs)
        except gym.error.Error as err:
            raise TuneError(f"unknown env {env_id!r}: {err}") from None
    has_target = ["target_speed" in e.unwrapped.observation_layout for e in envs.values()]
    if a.target_speed is not None and not all(has_target):
        raise TuneError("--target-speed is for envs with a target speed (KangarooHop)")
    speeds: list[float | None] = list(a.target_speed) if a.target_speed else [None]
    defaults = {env_id: argument_defaults(factory, env) for env_id, env in envs.items()}
    first = defaults[a.env[0]]
    if a.param:
        space = dict(parse_param(p) for p in a.param)
    elif a.controller in DEFAULT_SPACES:
        space = dict(DEFAULT_SPACES[a.controller])
    else:
        raise TuneError(f"no default box for {a.controller!r}: give --param NAME=LOW:HIGH")
    check_space(space, first)
    fixed = _load_json_arg(a.fixed, "--fixed") if a.fixed else {}
    unknown = sorted(set(fixed) - set(first))
    if unknown:
        raise TuneError(f"--fixed: unknown controller arguments {unknown}")
    clash = sorted({split_name(n)[0] for n in space} & set(fixed))
    if clash:
        raise TuneError(f"--fixed and --param both name {clash}")
    init = _load_json_arg(a.init, "--init") if a.init else {}
    start = start_point(space, first, init)
    config = dict(
        controller=a.controller,
        env=a.env,
        env_kwargs=env_kwargs,
        target_speed=speeds,
        seeds=seeds,
        seconds=a.seconds,
        space={n: list(b) for n, b in space.items()},
        start=start,
        fixed=fixed,
        population=a.population,
        elite=a.elite,
        sigma=a.sigma,
        min_sigma=a.min_sigma,
        rng=a.rng,
        success_weight=a.success_weight,
        overload_weight=a.overload_weight,
        iterations=a.iterations,
    )
    objective = Objective(factory, envs, defaults, fixed, speeds, seeds, a.seconds, a.success_weight, a.overload_weight)
    out = Path(a.out)
    # The result: the Gaussian's mean as the controller's arguments (for the first env), with the fixed ones.
    data = cross_entropy(
        objective,
        space,
        start,
        a.iterations,
        a.population,
        a.elite,
        a.sigma,
        a.min_sigma,
        a.rng,
        out,
        config,
        a.resume,
        log,
        to_params=lambda p: {**to_kwargs(p, first), **fixed},
    )
    data["command"] = "python -m evaluation.tune " + " ".join(argv if argv is not None else sys.argv[1:])
    if hasattr(factory, "defaults"):  # a controller with presets: the whole gain set, the start's with "params"
        data["gains"] = {**first, **data["params"]}
    _write(out, data)
    for env in envs.values():
        env.close()
    log(
        f"final mean score {data['final_mean_score']:.3f} (best candidate {data['best_score']:.3f}): "
        f"{json.dumps(data['params'])}"
    )
    return data


def main(argv: list[str] | None = None) -> int:
    try:
        tune(argv)
    except TuneError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
