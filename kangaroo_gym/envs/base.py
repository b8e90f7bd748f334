"""The kangaroo env: the Gymnasium API shared by every task (arguments, spaces, reset, step, render, close).

A task subclass (``jump.py``, ``hop.py``, ``tail_sit.py``) adds only its reward terms, termination and success
rule (``_task_reset`` and ``_task_step``) and its keyword arguments; everything a user reads the same way in every
task lives in this package, one concern a module:

    base.py          ``KangarooEnv``: argument checks, the robot's indices (``robot.RobotIndex``), spaces, reset,
                     step
    observation.py   the observation layout (``observation_layout``, ``obs_index``) and how a step writes it
    stepping.py      the hot path: action -> wire-module control -> ``mj_step`` x frame_skip -> sensor buffers
    tension.py       the tension each wire delivers (``info["wire_tension"]``) and the -v1 overload
    info.py          the info dict, and the step that ends an episode whose physics diverged
    task_api.py      the task interface and the reward helpers every task calls
    start_states.py  how an episode starts: standing (the task's start) or in a recorded state (an option)
    state.py         copies and pickles that carry the episode
    render.py        render and close (MuJoCo's renderer, the -v1 wires drawn as capsules)

The data path of one ``step`` reads top to bottom:

    action (10,) in [-1, 1] -> commanded tension (N) -> dcmotor control (N m) -> ``mj_step`` x frame_skip
    -> sensor buffers (``_read_sensors``) -> observation, task reward terms and termination, info

Why not ``gymnasium.envs.mujoco.MujocoEnv``: its ``step`` path adds ``mj_rnePostConstraint`` (about 9 us, 2 % of the
physics here) and a shape check per call, and its ``set_state`` skips ``data.act``; we need neither,
and TailSit needs its own stepping (the contact-force peak of every physics step), so this is a plain
``gymnasium.Env`` that borrows only Gymnasium's ``MujocoRenderer``. Reset goes through ``mj_resetDataKeyframe``,
which resets ``act`` and the command-delay history too.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from .. import robot, wire_module
from ..model import SPOOL_STORE, build_model
from . import checks
from .info import InfoMixin
from .observation import ObservationMixin
from .randomization import Randomizer, resolve_ranges
from .render import RenderMixin, check_display
from .start_states import StartMixin
from .state import EpisodeStateMixin
from .stepping import STANDING_PRETENSION, SteppingMixin  # noqa: F401 (STANDING_PRETENSION: its old home)
from .task_api import TaskMixin
from .tension import TensionMixin

try:  # the clip ufunc itself: np.clip's Python wrapper costs more than the clipping of ten numbers
    from numpy._core.umath import clip as _clip
except ImportError:  # numpy < 2
    from numpy.core.umath import clip as _clip

#: Default control period (s): 100 Hz ([P] does not give the controller rate; an RL policy at about 100 Hz is the
#: usual choice for legged robots). frame_skip = control period / physics step: 20 on -v1 (0.5 ms), 10 on -v0 (1 ms).
DEFAULT_CONTROL_PERIOD = 0.01
DEFAULT_FRAME_SKIP = 10  # -v0
DEFAULT_MIN_TENSION = wire_module.PRETENSION  # N, the paper's pretension on every leg wire ([P] §VI-A)
DEFAULT_MAX_TENSION = wire_module.PAPER_MAX_TENSION  # N, the wire module's maximum ([P] §V-A)
#: -v1 reward terms of every task: chatter costs ACTION_RATE_COST_WEIGHT x sum over wires of (change of the commanded
#: tension since the last control step / 500 N)^2 per step; an overload OVERLOAD_COST_WEIGHT x sum over wires of
#: max(0, peak delivered tension / rated load - 1) per step. CHOSEN: a full-range bang-bang flip of every wire (10 ->
#: 500 N) costs 0.96 per step (about twice Hop's and TailSit's healthy reward), a wire at twice its rated load 1.0.
ACTION_RATE_COST_WEIGHT = 0.1
OVERLOAD_COST_WEIGHT = 1.0
DEFAULT_CAMERA = "track"  # envs_assets/parts/torso.xml: follows the robot's centre of mass, side view


class KangarooEnv(
    TaskMixin,
    ObservationMixin,
    SteppingMixin,
    StartMixin,
    TensionMixin,
    InfoMixin,
    EpisodeStateMixin,
    RenderMixin,
    gym.Env,
):
    """Base class of the kangaroo tasks; not registered itself. See a task's docstring for the documentation.

    Keyword arguments shared by every task (each task documents them in its Arguments table):

    Args:
        variant: ``"planar"`` (sagittal plane: root slide x, slide z, pitch hinge) or ``"3d"`` (free-floating).
        version: ``"v1"`` (the faithful robot, every ``-v1`` id) or ``"v0"`` (the robot of kangaroo_gym 0.1, every
            ``-v0`` id; superseded): see ``kangaroo_gym.model.build_spec``.
        frame_skip: physics steps per control step; control period = frame_skip x physics_timestep. None: the
            step count of a 10 ms control period (100 Hz: 20 on -v1, 10 on -v0).
        physics_timestep: MuJoCo step (s), None keeps the model's (-v1 0.5 ms, -v0 1 ms).
        min_tension, max_tension: commanded tension (N) of action -1 and +1 for every wire.
        neutral_tension: -v1: what action 0 commands: ``"standing"`` (the tensions that hold the home posture, the
            default) or ``"midpoint"`` (of min_tension and max_tension, as on -v0). See ``action_to_tension``.
        reset_noise_scale: half-width of the uniform noise added at reset to every leg and tail joint angle (rad)
            and to every joint velocity (rad/s or m/s); 0 gives exactly the ``home`` keyframe.
        command_delay: transport delay (s) of the tension commands (MuJoCo's native actuator delay); 0 = none.
        tension_noise_std: standard deviation (N) of Gaussian noise on the measured tensions (observation and
            ``info["wire_tension_measured"]``), drawn from ``self.np_random``; 0 = none.
        contact_threshold: touch-sensor force (N) above which a foot or the tail counts as touching the ground.
        slack_wires: -v0 only (-v1 wires never push). Model each rotor as its own degree of freedom tied to its
            wire as a rope, so that a wire goes slack instead of pushing (``kangaroo_gym.model.build_spec``). Off
            by default (the -v0 dynamics, where the rotor inertia is rigidly coupled to the wire and pushes it in
            hard landings; info["wire_tension"] shows it as negative delivered tension). With spools (-v1, or this
            option) ``wire_length`` / ``wire_velocity`` are the module encoder's (wire paid out), equal to the path
            length while the wire is taut and unstretched.
        randomize: domain randomization (``kangaroo_gym.envs.randomization``): False (the nominal robot), True
            (every physical parameter drawn at each reset from its default range, from the env's seed), or a dict
            of ranges by parameter name overriding the defaults (None leaves one nominal); ``model_params()``
            gives the episode's values.
        start_states: a training option (``kangaroo_gym.envs.start_states``): the path of a bank of recorded
            states (``python -m training.start_states``); None (the default) starts every episode standing.
        start_state_probability: with ``start_states``, the share of resets that start in a state drawn from the
            bank (from the env's seed); the others start standing as usual.
        render_mode: None, ``"human"``, ``"rgb_array"`` or ``"depth_array"`` (``"human"`` needs a display).
        width, height: render size (pixels).
        camera_name: MJCF camera to render from (``"track"`` follows the robot), or None for a free camera.
        default_camera_config: free-camera settings passed to Gymnasium's ``MujocoRenderer``.
    """

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"], "render_fps": 100}

    def __init__(
        self,
        *,
        variant: str = "planar",
        version: str = "v1",
        frame_skip: int | None = None,
        physics_timestep: float | None = None,
        min_tension: float = DEFAULT_MIN_TENSION,
        max_tension: float = DEFAULT_MAX_TENSION,
        reset_noise_scale: float = 0.01,
        command_delay: float = 0.0,
        tension_noise_std: float = 0.0,
        contact_threshold: float = 5.0,
        slack_wires: bool = False,
        neutral_tension: str = "standing",
        action_rate_cost_weight: float = ACTION_RATE_COST_WEIGHT,
        overload_cost_weight: float = OVERLOAD_COST_WEIGHT,
        randomize: bool | dict = False,
        start_states: str | os.PathLike | None = None,
        start_state_probability: float = 0.5,
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
        camera_name: str | None = DEFAULT_CAMERA,
        default_camera_config: dict | None = None,
    ):
        checks.choice("variant", variant, ("planar", "3d"))
        checks.choice("version", version, ("v0", "v1"))
        slack_wires = checks.boolean("slack_wires", slack_wires)
        if slack_wires and version != "v0":
            raise ValueError("slack_wires is a -v0 option: -v1 wires are always pull-only cables that go slack")
        if frame_skip is not None:
            frame_skip = checks.integer("frame_skip", frame_skip, 1, 1000)
        if physics_timestep is not None:
            physics_timestep = checks.number("physics_timestep", physics_timestep, 0.0, 0.002, lo_open=True)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        if render_mode == "human":
            check_display()
        min_tension = checks.number("min_tension", min_tension, 0.0)
        max_tension = checks.number("max_tension", max_tension, 0.0)
        reset_noise_scale = checks.number("reset_noise_scale", reset_noise_scale, 0.0, 0.5)  # rad, rad/s
        tension_noise_std = checks.number("tension_noise_std", tension_noise_std, 0.0, 500.0)  # N
        contact_threshold = checks.number("contact_threshold", contact_threshold, 0.0, 1000.0)  # N
        # s: a delay of more than 20 control steps is no transport delay (the hardware's is tens of ms, [P] §VI-A)
        command_delay = checks.number("command_delay", command_delay, 0.0, 0.2)
        checks.choice("neutral_tension", neutral_tension, ("standing", "midpoint"))
        action_rate_cost_weight = checks.number("action_rate_cost_weight", action_rate_cost_weight, 0.0)
        overload_cost_weight = checks.number("overload_cost_weight", overload_cost_weight, 0.0)
        width = checks.integer("width", width, 1, 16384)
        height = checks.integer("height", height, 1, 16384)
        if default_camera_config is not None and not isinstance(default_camera_config, Mapping):
            raise TypeError(f"default_camera_config must be a dict or None, got {default_camera_config!r}")

        if isinstance(randomize, (np.bool_,)):
            randomize = bool(randomize)
        ranges = resolve_ranges(randomize, cables=version == "v1")
        # A randomized command delay needs the actuators' history buffers, sized for the longest delay drawn.
        built_delay = max(command_delay, ranges.get("command_delay", (0.0, 0.0))[1])
        self.model = build_model(
            variant, version=version, command_delay=built_delay, timestep=physics_timestep, slack_wires=slack_wires
        )
        if camera_name is not None and mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera_name) < 0:
            cameras = [self.model.camera(i).name for i in range(self.model.ncam)]
            raise ValueError(
                f"camera_name {camera_name!r} is not a camera of the model; cameras: {cameras} (or None "
                f"for the free camera)"
            )
        if frame_skip is None:
            frame_skip = (
                DEFAULT_FRAME_SKIP
                if version == "v0"
                else max(1, round(DEFAULT_CONTROL_PERIOD / self.model.opt.timestep))
            )
        self.model.vis.global_.offwidth = max(self.model.vis.global_.offwidth, int(width))
        self.model.vis.global_.offheight = max(self.model.vis.global_.offheight, int(height))
        self.data = mujoco.MjData(self.model)
        m = self.model
        #: Every index of the robot's parts in ``self.model``, looked up once by name.
        self.robot_index = robot.RobotIndex(m)

        module_max = float(m.actuator_ctrlrange[:, 1].min() * self.robot_index.gear.min())
        if not (0.0 <= min_tension < max_tension <= module_max + 1e-6):
            raise ValueError(
                f"need 0 <= min_tension < max_tension <= {module_max:.1f} N (the wire module's limit), "
                f"got min_tension={min_tension}, max_tension={max_tension}"
            )

        self.variant = variant
        self.version = version
        self._action_rate_cost_weight = float(action_rate_cost_weight)
        self._overload_cost_weight = float(overload_cost_weight)
        self.is_planar = variant == "planar"
        self.frame_skip = int(frame_skip)
        self._dt = float(m.opt.timestep) * self.frame_skip  # cached: model attribute reads cost ~1 us each
        self.min_tension = float(min_tension)
        self.max_tension = float(max_tension)
        self._reset_noise_scale = float(reset_noise_scale)
        self._tension_noise_std = float(tension_noise_std)
        self._contact_threshold = float(contact_threshold)
        self.command_delay = float(command_delay)
        self.slack_wires = bool(slack_wires)
        self.wire_names = robot.WIRE_NAMES
        #: Rated load of every wire (N): a delivered tension above it is an overload (``info["wire_overload"]``).
        #: -v1 only (None on -v0, whose wires have no line model).
        self.wire_rated_load = wire_module.WIRE_RATED_LOAD if version == "v1" else None
        self._peak_over_rated = 0.0  # largest delivered tension of the last control step / rated load (-v1)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt))}

        self._resolve_indices()
        self._allocate_buffers()
        self._randomizer = Randomizer(m, ranges, self.robot_index, tension_noise_std, command_delay)
        self._init_start_states(start_states, start_state_probability)  # start_states.py
        if "command_delay" in ranges or built_delay != command_delay:
            m.actuator_delay[:] = command_delay  # until the first draw: the buffers are sized for the range

        # Action: one entry per wire (robot.WIRE_NAMES), -1 -> min_tension, 0 -> the neutral tension, +1 ->
        # max_tension, linear in between (two pieces on -v1, one on -v0, whose neutral is the midpoint). Normalized
        # rather than the model's ctrlrange (0..4.02 N m of motor torque) because RL libraries expect [-1, 1]; the
        # tension range is checked against that ctrlrange above, and ctrl = tension / gear of each module.
        self.action_space = spaces.Box(-1.0, 1.0, (m.nu,), np.float32)
        self.neutral_tension = self._neutral_tensions(neutral_tension)
        self._ctrl_scale = 0.5 * (self.max_tension - self.min_tension) / self._gear  # -v0: one linear piece
        self._ctrl_offset = 0.5 * (self.max_tension + self.min_tension) / self._gear
        self._ctrl_mid = self.neutral_tension / self._gear  # -v1: action 0
        self._ctrl_up = (self.max_tension - self.neutral_tension) / self._gear  # per unit of action above 0
        self._ctrl_down = (self.neutral_tension - self.min_tension) / self._gear  # per unit of action below 0
        self._piecewise = version != "v0"
        #: The action every wire holds at reset: 0 (the neutral, standing tensions) on -v1, -1 (min_tension) on -v0.
        self.reset_action = 0.0 if self._piecewise else -1.0
        self._action_up, self._action_down = np.zeros(m.nu), np.zeros(m.nu)
        self._ctrl_prev = np.zeros(m.nu)  # the previous control step's ctrl, for the action-rate cost
        self.observation_space = spaces.Box(-np.inf, np.inf, (self._obs_size,), np.float32)

        self._width, self._height = int(width), int(height)
        self._camera_name = camera_name
        self._default_camera_config = default_camera_config
        self.mujoco_renderer = None
        self._draw_wires = False  # set with the renderer (render)
        self._diverged = False
        self._last_info: dict[str, Any] | None = None  # the last step's (or reset's) info; None before any reset
        self._reward_names = self._reward_names_by_version[version]
        self._reward_keys = tuple(f"reward_{name}" for name in self._reward_names)

    # -- model indices, resolved once by name (robot.RobotIndex) ---------------------------------------------------

    def _resolve_indices(self) -> None:
        m, idx = self.model, self.robot_index
        self._torso = idx.torso
        self._leg_qpos, self._leg_dof = idx.leg_qpos, idx.leg_dof
        self._tail_qpos, self._tail_dof = idx.tail_qpos, idx.tail_dof
        self._tendon = idx.tendon
        self._foot_touch, self._tail_touch = idx.foot_touch, idx.tail_touch
        # Weights that sum the ground-contact touch sensors with one dot product (feet, then the whole tail).
        self._touch_weight = np.zeros(m.nsensordata)
        self._touch_weight[self._foot_touch] = 1.0
        self._touch_weight[self._tail_touch] = 1.0
        self._forbidden_geom = np.array(
            [m.geom_bodyid[g] not in idx.floor_bodies and m.geom_bodyid[g] != 0 for g in range(m.ngeom)]
        )
        self._foot_geoms = idx.foot_geoms
        self._home_key = idx.home_key
        self._delayed_actuators = np.flatnonzero(m.actuator_history[:, 0] > 0)
        self._z_qpos = 1 if self.is_planar else 2  # root height coordinate in qpos
        self._gear = idx.gear  # tension per motor torque, 1 / spool radius (1/m)
        self._kt = m.actuator_gainprm[:, 1].copy()  # dcmotor gainprm = (R, K, ...)
        self._resistance = m.actuator_gainprm[:, 0].copy()
        self._reflected_mass = m.actuator_armature * self._gear**2  # kg, rotor inertia felt along each wire
        self.mass = float(m.body_subtreemass[self._torso])  # kg, the whole robot
        self.body_weight = self.mass * float(np.linalg.norm(m.opt.gravity))  # N
        # Standing reference, from the home keyframe.
        home = mujoco.MjData(m)
        mujoco.mj_resetDataKeyframe(m, home, self._home_key)
        mujoco.mj_forward(m, home)
        self.standing_torso_height = float(home.xpos[self._torso, 2])  # m
        self.standing_com_height = float(home.subtree_com[self._torso, 2])  # m
        x_axis = home.xmat[self._torso].reshape(3, 3)[:, 0]
        self.standing_pitch = float(math.atan2(x_axis[2], math.hypot(x_axis[0], x_axis[1])))  # rad
        self._home_foot_bottom = self._lowest_foot_point(home)
        # Spools (-v1, and -v0 with slack wires): their qpos / dof slices (contiguous, after every other joint:
        # envs_assets/parts/modules.xml, model._add_spools) and what the encoder reads at spool coordinate 0.
        self._spool = None
        self._cable = False  # -v1: the wires are cables, whose tension is the spool dofs' passive force
        if idx.spools:
            if idx.spool_qpos_slice is None or idx.spool_dof_slice is None:
                raise ValueError("the spool joints must be contiguous in qpos and qvel")
            self._spool = (idx.spool_qpos_slice, idx.spool_dof_slice)
            self._cable = idx.cables
            self._spool_arm = idx.spool_arm  # wire wound in per unit of spool coordinate: drum radius (m/rad) or 1
            self._paid_out_at_zero = idx.encoder_zero(m, SPOOL_STORE)

    def _lowest_foot_point(self, data: mujoco.MjData) -> float:
        """Height (m) of the lowest point of the foot geoms (capsule end caps and toe spheres)."""
        m = self.model
        lowest = np.inf
        for g in self._foot_geoms:
            radius = m.geom_size[g, 0]
            z = data.geom_xpos[g, 2]
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE:
                half_z = m.geom_size[g, 1] * data.geom_xmat[g].reshape(3, 3)[2, 2]
                z = min(z - half_z, z + half_z)
            lowest = min(lowest, z - radius)
        return float(lowest)

    def _allocate_buffers(self) -> None:
        self._build_observation_layout()  # observation.py
        self._bind_data_views()  # stepping.py
        self._init_tension_estimate()  # tension.py
        self._init_step_state()  # stepping.py

    @property
    def dt(self) -> float:
        """Control period (s): frame_skip x the physics timestep."""
        return self._dt

    @property
    def last_action(self) -> np.ndarray:
        """The (clipped) action the wires hold now, a copy: ``reset_action`` after a standing reset, the recorded
        step's action after a start from ``start_states``, else the last step's (the observation's
        ``previous_action``)."""
        return self._action.copy()

    # -- domain randomization ------------------------------------------------------------------------------------

    def model_params(self) -> dict[str, Any]:
        """The robot's physical parameters of this episode by name (the names ``randomize`` takes;
        ``kangaroo_gym.envs.randomization``): drawn at reset with ``randomize``, else the nominal robot's."""
        return self._randomizer.read(self.model)

    def _model_changed(self) -> None:
        """Re-derive what depends on model parameters a draw changed: MuJoCo's mass-dependent constants
        (``mj_setConst``: subtree masses, inverse weights) and the env's own cached values."""
        m = self.model
        mujoco.mj_setConst(m, self.data)
        self._kt = m.actuator_gainprm[:, 1].copy()
        self._resistance = m.actuator_gainprm[:, 0].copy()
        self._inv_kt = 1.0 / self._kt
        self._r_over_kt2 = self._resistance / self._kt**2
        self._reflected_mass = m.actuator_armature * self._gear**2
        self.mass = float(m.body_subtreemass[self._torso])
        self.body_weight = self.mass * float(np.linalg.norm(m.opt.gravity))
        self._tension_noise_std = self._randomizer.tension_noise_std()

    # -- Gymnasium API ------------------------------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        # Every option is checked before anything changes: a refused reset leaves the env as it was.
        if options is not None and not isinstance(options, Mapping):
            raise TypeError(f"options must be a dict (or None), got {type(options).__name__}: {options!r}")
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
            raise TypeError(f"seed must be None or an integer >= 0, got {seed!r}")
        options = dict(options or {})
        task_options = self._task_options(options)  # pops and checks the options the task understands
        if options:
            raise ValueError(
                f"unknown reset option(s) {sorted(options)}; {type(self).__name__} takes "
                f"{sorted(self._reset_option_names) or 'none'}"
            )
        super().reset(seed=seed)
        m = self.model
        if self._randomizer.ranges:  # a new robot for this episode, from the env's seed, before anything moves
            self._randomizer.apply(m, self._randomizer.sample(self.np_random))
            self._model_changed()
        bank, p = self._start_states, self._start_state_probability
        # (no draw at probability 0 or 1: with 0, the episodes are exactly those of the env without a bank)
        self.started_from_bank = bank is not None and (p >= 1.0 or (p > 0.0 and self.np_random.random() < p))
        if self.started_from_bank:
            self._reset_from_bank(bank)
        else:
            self._reset_standing()
        self._diverged = False
        self.wire_overloaded = False  # an overload happened in this episode (-v1)
        if self._cable:
            np.add(self._spool_spring, self._spool_damper, out=self._spool_force_low)
        self._read_sensors()
        self.step_contact_peak = float(self._sensordata @ self._touch_weight)
        self._task_reset(task_options)
        self._write_observation()
        for part, value in zip(self._s_command, self._command()):
            self._obs[part] = value  # constant over the episode: written once
        self._obs_prev[:] = self._obs
        info = self._info(dict.fromkeys(self._reward_names, 0.0), self._task_success())
        self._info_keys = tuple(info)
        self._last_info = info
        if self.render_mode == "human":
            self.render()
        return self._obs.astype(np.float32), dict(info)

    def step(self, action):
        a = self._check_action(action)
        if self._diverged:  # stepping on after a divergence without reset: the episode stays ended
            return self._diverged_step()
        act = self._action
        self._ctrl_prev[:] = self._ctrl
        _clip(a, -1.0, 1.0, out=act)
        self._set_ctrl(act)
        com_x_before = self.com_x

        self._simulate()
        if self._warning_count.any():  # MuJoCo found NaN/inf/huge values and reset the data itself
            self._obs[:] = self._obs_prev
            return self._diverged_step()
        self._read_sensors()
        self._write_observation()
        obs = self._obs
        if not math.isfinite(obs.sum()):  # a NaN or inf anywhere makes the sum non-finite
            obs[:] = self._obs_prev
            return self._diverged_step()
        self._obs_prev[:] = obs

        terms, terminated = self._task_step(com_x_before)
        reward = sum(terms.values())  # left to right from 0, as sum(info[f"reward_{t}"] for t in terms) is
        info = self._info(terms, self._task_success())
        self._last_info = info  # read back (own keys only) if the next step diverges
        if self.render_mode == "human":
            self.render()
        return obs.astype(np.float32), reward, terminated, False, info
