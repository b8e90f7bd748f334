"""evaluation.tune (the maintained gain-tuning command) and the RaibertHopper's -v1 preset it produced.

Fast: the searches here are 2 candidates x 1-2 iterations on episodes of a fraction of a second, or a synthetic
objective without any simulation; the preset check is one 2 s episode."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

import kangaroo_gym.envs  # noqa: F401  (registers the ids)
from evaluation import tune as tune_mod
from evaluation.tune import TuneError, cross_entropy, main, parse_seeds, tune
from kangaroo_gym.controllers import RaibertHopper
from kangaroo_gym.controllers.raibert import PRESETS, RaibertGains

ENV = "kangaroo_gym/KangarooHop-v1"


def _tiny(out, *extra):
    return [
        "raibert",
        "--env",
        ENV,
        "--target-speed",
        "1.0",
        "--seeds",
        "100",
        "--seconds",
        "0.15",
        "--population",
        "2",
        "--param",
        "stance_time=0.1:0.12",
        "--param",
        "swing_kp*=0.8:1.2",
        "--param",
        "min_tension=20:60",
        "--param",
        "swing_torque_limit[2]=4:8",
        "--out",
        str(out),
        *extra,
    ]


def test_tiny_search_writes_params_within_the_box(tmp_path):
    out = tmp_path / "tune.json"
    lines = []
    data = tune(_tiny(out, "--iterations", "2"), log=lines.append)
    saved = json.loads(out.read_text())
    assert saved["complete"] and saved["state"]["iteration"] == 2 and len(saved["history"]) == 2
    assert sum(line.startswith("it ") and " cand " in line for line in lines) == 4  # 2 iterations x 2 candidates
    assert sum(line.startswith("final mean:") for line in lines) == 1  # then the final mean, once
    params = saved["params"]
    assert params == data["params"]
    assert 0.1 <= params["stance_time"] <= 0.12 and 20.0 <= params["min_tension"] <= 60.0
    base = np.asarray(RaibertHopper.defaults("v1")["swing_kp"], float)
    ratio = np.asarray(params["swing_kp"]) / base
    assert np.all(ratio >= 0.8 - 1e-12) and np.all(ratio <= 1.2 + 1e-12)
    assert np.allclose(ratio, ratio[0])  # one factor on the whole vector
    limit, start = params["swing_torque_limit"], RaibertHopper.defaults("v1")["swing_torque_limit"]
    assert 4.0 <= limit[2] <= 8.0 and list(limit[:2]) == list(start[:2])  # one element, the others kept
    assert set(params) == {"stance_time", "swing_kp", "min_tension", "swing_torque_limit"}
    # The written params build the controller, as keyword arguments or as a preset read from the file.
    env = gym.make(ENV)
    RaibertHopper(env, **params)
    gains = RaibertGains.load(out, base=PRESETS["v1"])
    assert gains.stance_time == params["stance_time"] and gains.swing_kp == tuple(params["swing_kp"])
    assert gains.launch_force == PRESETS["v1"].launch_force  # not searched: the base preset's
    assert RaibertGains.load(out) == gains  # the whole set it wrote ("gains": the -v1 start with the params)
    c = RaibertHopper(env, gains=gains)
    assert c.gains == gains and c.preset is None and c.stance_time == params["stance_time"]
    env.close()


def test_init_from_a_previous_output_its_mean_or_its_best_candidate(tmp_path):
    out = tmp_path / "tune.json"
    tune(_tiny(out, "--iterations", "1"), log=lambda line: None)
    saved = json.loads(out.read_text())
    assert tune_mod._load_json_arg(str(out), "--init") == saved["point"]
    assert tune_mod._load_json_arg(f"{out}:best", "--init") == saved["best_point"] != saved["point"]
    plain = tmp_path / "plain.json"
    plain.write_text('{"stance_time": 0.11}')
    with pytest.raises(TuneError, match="needs an output file"):
        tune_mod._load_json_arg(f"{plain}:best", "--init")


def test_resume_continues_without_repeating_finished_iterations(tmp_path):
    out = tmp_path / "tune.json"
    first = []
    tune(_tiny(out, "--iterations", "1"), log=first.append)
    assert json.loads(out.read_text())["state"]["iteration"] == 1
    more = []
    tune(_tiny(out, "--iterations", "2", "--resume"), log=more.append)
    saved = json.loads(out.read_text())
    assert [h["iteration"] for h in saved["history"]] == [0, 1]
    assert not any(line.startswith("it 0") for line in more)  # iteration 0 was not scored again
    assert sum(line.startswith("it 1 cand") for line in more) == 2
    # A finished search resumed with the same settings scores nothing new.
    again = []
    tune(_tiny(out, "--iterations", "2", "--resume"), log=again.append)
    assert not any(line.startswith(("it ", "final mean:")) for line in again)
    # ... and one with other settings is refused.
    with pytest.raises(TuneError, match="other settings"):
        tune(_tiny(out, "--iterations", "2", "--resume", "--sigma", "0.3"), log=lambda s: None)


def test_an_interrupted_search_resumes_mid_iteration_to_the_same_result(tmp_path):
    """Synthetic objective, no simulation: a run killed after its 5th candidate and resumed ends exactly as an
    uninterrupted one, and no candidate is scored twice."""
    space = {"a": (-1.0, 1.0), "b": (0.0, 10.0)}
    start = {"a": 0.5, "b": 2.0}

    def objective(calls):
        def f(point):
            calls.append(point)
            if len(calls) == stop_after[0]:
                raise KeyboardInterrupt
            return -((point["a"] - 0.2) ** 2) - (point["b"] - 7.0) ** 2 / 10.0, []

        return f

    kwargs = dict(iterations=3, population=4, sigma=0.2, rng_seed=5, config={"x": 1}, log=lambda s: None)
    stop_after = [0]
    whole_calls: list = []
    whole = cross_entropy(objective(whole_calls), space, start, out=tmp_path / "whole.json", **kwargs)

    path = tmp_path / "cut.json"
    stop_after[0] = 6  # the 6th call raises: 5 candidates scored and saved
    calls: list = []
    with pytest.raises(KeyboardInterrupt):
        cross_entropy(objective(calls), space, start, out=path, **kwargs)
    assert len(json.loads(path.read_text())["history"]) == 1  # iteration 0 (4 candidates) + 1 of iteration 1
    stop_after[0] = 0
    rest: list = []
    resumed = cross_entropy(objective(rest), space, start, out=path, resume=True, **kwargs)
    assert len(calls) - 1 + len(rest) == len(whole_calls) == 3 * 4 + 1
    assert resumed["point"] == whole["point"] and resumed["best_score"] == whole["best_score"]
    assert rest == whole_calls[5:]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--param", "stiffnes=1:2"], "unknown controller argument 'stiffnes'"),
        (["--param", "stance_time=0.2:0.1"], "low < high"),
        (["--param", "stance_time=0.1"], "NAME=LOW:HIGH"),
        (["--param", "swing_kp=1:2"], "not a scalar"),
        (["--param", "swing_kp[3]=1:2"], "no element 3"),
        (["--param", "swing_kp*=1:2", "--param", "swing_kp[0]=1:2"], "two ways"),
        (["--fixed", '{"nope": 1}'], "unknown controller arguments"),
        (["--seeds", "5-1"], "backwards"),
        (["--seeds", "a-b"], "seeds must look like"),
        (["--init", '{"damping": 3}', "--param", "stance_time=0.1:0.2"], "not searched"),
    ],
)
def test_bad_input_raises_a_clear_error(tmp_path, argv, message):
    base = ["raibert", "--env", ENV, "--iterations", "1", "--population", "2", "--out", str(tmp_path / "o.json")]
    with pytest.raises(TuneError, match=message):
        tune(base + argv, log=lambda s: None)


def test_unknown_env_or_controller_and_the_exit_status(tmp_path, capsys):
    with pytest.raises(TuneError, match="unknown env"):
        tune(["raibert", "--env", "kangaroo_gym/KangarooHop-v9", "--out", str(tmp_path / "o.json")])
    with pytest.raises(TuneError, match="unknown controller"):
        tune(["raibrt", "--env", ENV, "--out", str(tmp_path / "o.json")])
    with pytest.raises(TuneError, match="no saved search"):
        tune(["raibert", "--env", ENV, "--resume", "--out", str(tmp_path / "missing.json")])
    assert main(["raibert", "--env", ENV, "--param", "x=1:2", "--out", str(tmp_path / "o.json")]) == 2
    assert "unknown controller argument 'x'" in capsys.readouterr().err


def test_parse_seeds():
    assert parse_seeds("100-103") == [100, 101, 102, 103]
    assert parse_seeds("1,5-6") == [1, 5, 6]
    with pytest.raises(TuneError):
        parse_seeds("1,1")


def test_every_default_box_names_a_controller_argument():
    names = set(RaibertHopper.parameter_names())
    assert {n.rstrip("*") for n in tune_mod.DEFAULT_SPACES["raibert"]} <= names
    assert set(PRESETS["v1"].as_dict()) == names and PRESETS["v0"] == RaibertGains()
    with pytest.raises(TypeError, match="unknown RaibertHopper arguments"):
        PRESETS["v1"].replace(stance_tim=0.1)


def test_preset_follows_the_env_version():
    v0, v1 = gym.make("kangaroo_gym/KangarooHop-v0"), gym.make(ENV)
    assert RaibertHopper(v0).preset == "v0" and RaibertHopper(v1).preset == "v1"
    for name, value in PRESETS["v1"].as_dict().items():
        got = getattr(RaibertHopper(v1), name, None)
        if isinstance(got, (int, float)) and not isinstance(value, (list, tuple)):
            assert got == pytest.approx(value)
    assert RaibertHopper(v1, preset=None).stance_time == RaibertHopper(v0).stance_time
    with pytest.raises(ValueError, match="unknown preset"):
        RaibertHopper(v1, preset="v7")
    v0.close()
    v1.close()


def test_v1_preset_hops_without_overload():
    """Behaviour: the shipped -v1 gains hop on KangarooHop-v1 for 2 s at 1.0 m/s: up, hopping, no wire overload."""
    env = gym.make(ENV)
    c = RaibertHopper(env)
    obs, _ = env.reset(seed=0, options={"target_speed": 1.0})
    state, overloads, info = None, 0, {}
    for _ in range(200):
        action, state = c.predict(obs, state)
        obs, _, terminated, truncated, info = env.step(action)
        overloads += int(info["wire_overload"])
        assert not terminated
    env.close()
    assert info["hop_count"] >= 3 and overloads == 0
