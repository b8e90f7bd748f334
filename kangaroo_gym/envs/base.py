"""The machinery shared by every kangaroo task: wire-tension actions, sensor observations, info, divergence, render.

A task subclass (``jump.py``, ``hop.py``, ``tail_sit.py``) adds only its reward terms, termination and success
rule (``_task_reset`` and ``_task_step``) and its keyword arguments; everything a user reads the same way in every
task lives here. The data path of one ``step`` reads top to bottom:

    action (10,) in [-1, 1] -> commanded tension (N) -> dcmotor control (N m) -> ``mj_step`` x frame_skip
    -> sensor buffers (``_read_sensors``) -> observation, task reward terms and termination, info

Why not ``gymnasium.envs.mujoco.MujocoEnv``: its ``step`` path adds ``mj_rnePostConstraint`` (about 9 us, 2 % of the
physics here) and a shape check per call, and its ``set_state`` skips ``data.act``; we need neither,
and TailSit needs its own stepping (the contact-force peak of every physics step), so this is a plain
``gymnasium.Env`` that borrows only Gymnasium's ``MujocoRenderer``. Reset goes through ``mj_resetDataKeyframe``,
which resets ``act`` and the command-delay history too.

Timing: quantities MuJoCo computes inside ``mj_step`` (touch sensors, wire lengths and velocities, motor current,
contacts, centre of mass) are those of the start of the last physics step, 1 ms before the joint angles and
velocities, which are the integrated state. That is what a sensor sampled at the last physics tick reads, and it
avoids an extra ``mj_forward`` per control step (which would cost about a tenth of the physics time).
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces, utils

try:  # the clip ufunc itself: np.clip's Python wrapper costs more than the clipping of ten numbers
    from numpy._core.umath import clip as _clip
except ImportError:  # numpy < 2
    from numpy.core.umath import clip as _clip

from .. import rendering, robot, wire_module
from . import checks
from .randomization import Randomizer, resolve_ranges
from ..model import (SPOOL_STORE, build_model, is_cable, module_gear, rope_tension, spool_arm, spool_indices,
                     tighten_wires, wire_free_length)

#: Default control period (s): 100 Hz ([P] does not give the controller rate; an RL policy at about 100 Hz is the
#: usual choice for legged robots). frame_skip = control period / physics step: 20 on -v1 (0.5 ms), 10 on -v0 (1 ms).
DEFAULT_CONTROL_PERIOD = 0.01
DEFAULT_FRAME_SKIP = 10  # -v0
DEFAULT_MIN_TENSION = 10.0  # N, the paper's pretension on every leg wire ([P] §VI-A)
DEFAULT_MAX_TENSION = 500.0  # N, the wire module's maximum ([P] §V-A)
#: -v1: the least tension (N) of any wire at action 0 (the standing tensions, ``neutral_tension="standing"``): a
#: pretension above the paper's 10 N ([P] §VI-A), so that actions below 0 still lower every wire. CHOSEN.
STANDING_PRETENSION = 30.0
#: -v1 reward terms of every task: chatter costs ACTION_RATE_COST_WEIGHT x sum over wires of (change of the commanded
#: tension since the last control step / 500 N)^2 per step; an overload OVERLOAD_COST_WEIGHT x sum over wires of
#: max(0, peak delivered tension / rated load - 1) per step. CHOSEN: a full-range bang-bang flip of every wire costs
#: 0.4 per step (about the healthy reward), a wire at twice its rated load 1.0 per step.
ACTION_RATE_COST_WEIGHT = 0.1
OVERLOAD_COST_WEIGHT = 1.0
DEFAULT_CAMERA = "track"  # envs_assets/parts/torso.xml: follows the robot's centre of mass, side view
_TENDON_FRICTION = int(mujoco.mjtConstraint.mjCNSTR_FRICTION_TENDON)
#: Sensors (the torso IMU, the touch sensors) are read once per control step, after its last physics step; the
#: others run with them off (bit-identical physics: sensors only read the state). The accelerometer needs a second
#: RNE pass (mj_rnePostConstraint) on every step it is computed: 7 % of a -v1 mj_step (envs_assets/README.md, step 9).
_SENSORS_OFF = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)


def _check_display() -> None:
    """render_mode="human" opens a window: refuse it, with a Python error, where there is no display (GLFW would
    abort the process in a C assertion)."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise RuntimeError("render_mode='human' needs a display, and this machine has none (DISPLAY and "
                           "WAYLAND_DISPLAY are unset); use render_mode='rgb_array' (headless: MUJOCO_GL=egl)")


def _is_mujoco_memory(value: Any) -> bool:
    """A numpy array that views MuJoCo's memory (its base chain ends in the bindings' capsule), or a MuJoCo object."""
    if isinstance(value, (mujoco.MjModel, mujoco.MjData)):
        return True
    if not isinstance(value, np.ndarray):
        return False
    while isinstance(value.base, np.ndarray):
        value = value.base
    return value.base is not None


class KangarooEnv(gym.Env):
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
        render_mode: None, ``"human"``, ``"rgb_array"`` or ``"depth_array"`` (``"human"`` needs a display).
        width, height: render size (pixels).
        camera_name: MJCF camera to render from (``"track"`` follows the robot), or None for a free camera.
        default_camera_config: free-camera settings passed to Gymnasium's ``MujocoRenderer``.
    """

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"], "render_fps": 100}

    #: Names of the task command entries of the observation (the Hop task's target speed), set by a subclass.
    _command_names: tuple[str, ...] = ()
    #: Names of the reward terms of each version, in the order they are summed; set by a subclass.
    _reward_names_by_version: dict[str, tuple[str, ...]] = {}
    #: Track the largest ground contact force of every physics step (costs a Python loop over the substeps).
    _track_substep_contact_peak = False
    #: s of physics under the reset command before an episode starts (a task sets it; 0: start at the keyframe)
    _settle_time = 0.0

    def __init__(self, *, variant: str = "planar", version: str = "v1", frame_skip: int | None = None,
                 physics_timestep: float | None = None, min_tension: float = DEFAULT_MIN_TENSION,
                 max_tension: float = DEFAULT_MAX_TENSION, reset_noise_scale: float = 0.01,
                 command_delay: float = 0.0, tension_noise_std: float = 0.0, contact_threshold: float = 5.0,
                 slack_wires: bool = False, neutral_tension: str = "standing",
                 action_rate_cost_weight: float = ACTION_RATE_COST_WEIGHT,
                 overload_cost_weight: float = OVERLOAD_COST_WEIGHT, randomize: bool | dict = False,
                 render_mode: str | None = None,
                 width: int = 640, height: int = 480,
                 camera_name: str | None = DEFAULT_CAMERA, default_camera_config: dict | None = None):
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
            _check_display()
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
        self.model = build_model(variant, version=version, command_delay=built_delay, timestep=physics_timestep,
                                 slack_wires=slack_wires)
        if camera_name is not None and mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera_name) < 0:
            cameras = [self.model.camera(i).name for i in range(self.model.ncam)]
            raise ValueError(f"camera_name {camera_name!r} is not a camera of the model; cameras: {cameras} (or None "
                             f"for the free camera)")
        if frame_skip is None:
            frame_skip = (DEFAULT_FRAME_SKIP if version == "v0"
                          else max(1, round(DEFAULT_CONTROL_PERIOD / self.model.opt.timestep)))
        self.model.vis.global_.offwidth = max(self.model.vis.global_.offwidth, int(width))
        self.model.vis.global_.offheight = max(self.model.vis.global_.offheight, int(height))
        self.data = mujoco.MjData(self.model)
        m = self.model

        module_max = float(m.actuator_ctrlrange[:, 1].min() * module_gear(m).min())
        if not (0.0 <= min_tension < max_tension <= module_max + 1e-6):
            raise ValueError(f"need 0 <= min_tension < max_tension <= {module_max:.1f} N (the wire module's limit), "
                             f"got min_tension={min_tension}, max_tension={max_tension}")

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
        self._randomizer = Randomizer(m, ranges, self._cable, self._spool[1] if self._spool else None,
                                      getattr(self, "_spool_arm", None), tension_noise_std, command_delay)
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

    # -- model indices, resolved once by name ----------------------------------------------------------------------

    def _resolve_indices(self) -> None:
        m = self.model
        self._torso = m.body("torso").id
        self._leg_qpos = np.array([m.jnt_qposadr[m.joint(n).id] for n in robot.LEG_JOINT_NAMES])
        self._leg_dof = np.array([m.jnt_dofadr[m.joint(n).id] for n in robot.LEG_JOINT_NAMES])
        self._tail_qpos = np.array([m.jnt_qposadr[m.joint(n).id] for n in robot.TAIL_JOINTS])
        self._tail_dof = np.array([m.jnt_dofadr[m.joint(n).id] for n in robot.TAIL_JOINTS])
        self._tendon = np.array([m.tendon(n).id for n in self.wire_names])
        actuators = np.array([m.actuator(f"{n}_module").id for n in self.wire_names])
        if not np.array_equal(actuators, np.arange(m.nu)):
            raise ValueError("the model's actuators are not the 10 wire modules in robot.WIRE_NAMES order")
        self._foot_touch = np.array([m.sensor_adr[m.sensor(f"{s}_foot_touch").id] for s in robot.SIDES])
        self._tail_touch = np.array([m.sensor_adr[m.sensor(f"tail_link{i}_touch").id]
                                     for i in range(1, robot.N_TAIL_JOINTS + 1)])
        # Weights that sum the ground-contact touch sensors with one dot product (feet, then the whole tail).
        self._touch_weight = np.zeros(m.nsensordata)
        self._touch_weight[self._foot_touch] = 1.0
        self._touch_weight[self._tail_touch] = 1.0
        # Geoms allowed to touch the floor (feet and tail); any other robot geom on the floor is a fall.
        allowed_bodies = {m.body(f"{s}_foot").id for s in robot.SIDES}
        allowed_bodies |= {m.body(f"tail_link{i}").id for i in range(1, robot.N_TAIL_JOINTS + 1)}
        self._forbidden_geom = np.array([m.geom_bodyid[g] not in allowed_bodies and m.geom_bodyid[g] != 0
                                         for g in range(m.ngeom)])
        self._foot_geoms = np.array([m.geom(f"{s}_{g}").id for s in robot.SIDES for g in ("sole", "toe", "heel")])
        self._home_key = m.key("home").id
        self._delayed_actuators = np.flatnonzero(m.actuator_history[:, 0] > 0)
        self._z_qpos = 1 if self.is_planar else 2  # root height coordinate in qpos
        self._gear = module_gear(m)  # tension per motor torque, 1 / spool radius (1/m)
        self._kt = m.actuator_gainprm[:, 1].copy()  # dcmotor gainprm = (R, K, ...)
        self._resistance = m.actuator_gainprm[:, 0].copy()
        self._reflected_mass = m.actuator_armature * self._gear ** 2  # kg, rotor inertia felt along each wire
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
        # envs_assets/parts/modules.xml, model._add_spools) and what the encoder reads: wire paid out = the wire's
        # unstretched (cable) or limit (rope) length - store - spool position.
        self._spool = None
        self._cable = False  # -v1: the wires are cables, whose tension is the spool dofs' passive force
        spools = spool_indices(m)
        if spools is not None:
            qadr, dadr = spools
            if not (np.array_equal(np.diff(qadr), np.ones(len(qadr) - 1))
                    and np.array_equal(np.diff(dadr), np.ones(len(dadr) - 1))):
                raise ValueError("the spool joints must be contiguous in qpos and qvel")
            self._spool = (slice(int(qadr[0]), int(qadr[-1]) + 1), slice(int(dadr[0]), int(dadr[-1]) + 1))
            self._cable = is_cable(m, int(self._tendon[0]))
            self._spool_arm = spool_arm(m)  # wire wound in per unit of spool coordinate: drum radius (m/rad) or 1
            if self._cable:  # -v1 drums: at home (coordinate 0) each wire is just taut along its free path
                self._paid_out_at_zero = wire_free_length(m, home)
            else:  # -v0 slack-wire slides: the rope's limit length less the store
                self._paid_out_at_zero = m.tendon_range[self._tendon, 1] - SPOOL_STORE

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

    # -- observation layout ------------------------------------------------------------------------------------------

    def _observation_parts(self) -> list[tuple[str, tuple[str, ...]]]:
        """(name, element labels) of every observation part, in order."""
        wires = self.wire_names
        # Angles, then velocities, each legs then tail, and torso height, pitch, velocity, pitch rate: the planar
        # root's qpos[1:3] and qvel[0:3] in that order, so that each group is one copy in the hot path.
        parts = [
            ("leg_joint_angle", robot.LEG_JOINT_NAMES),
            ("tail_joint_angle", robot.TAIL_JOINTS),
            ("leg_joint_velocity", robot.LEG_JOINT_NAMES),
            ("tail_joint_velocity", robot.TAIL_JOINTS),
            ("torso_height", ("z",)),
            ("torso_pitch", ("pitch",)),
            ("torso_velocity", ("forward", "up") if self.is_planar else ("forward", "left", "up")),
            ("torso_pitch_rate", ("pitch_rate",)),
        ]
        if not self.is_planar:
            parts += [("torso_orientation", ("w", "x", "y", "z")), ("torso_angular_velocity", ("x", "y", "z"))]
        parts += [
            ("wire_length", wires),
            ("wire_velocity", wires),
            ("wire_tension_measured", wires),
            ("foot_contact", robot.SIDES),
            ("tail_contact", ("total",)),
        ]
        parts += [(name, ("value",)) for name in self._command_names]
        parts.append(("previous_action", wires))
        return parts

    def _allocate_buffers(self) -> None:
        m, d = self.model, self.data
        layout, labels, start = {}, [], 0
        for name, elements in self._observation_parts():
            layout[name] = slice(start, start + len(elements))
            labels += [f"{name}[{e}]" for e in elements]
            start += len(elements)
        self._obs_layout = layout
        self.observation_labels = tuple(labels)
        self._obs_size = start
        self._obs = np.zeros(start)  # float64 work buffer; every call returns a float32 copy
        self._obs_prev = np.zeros(start)  # the last finite observation, returned if the physics diverges
        L = layout
        self._s_angles = slice(L["leg_joint_angle"].start, L["tail_joint_angle"].stop)
        self._s_rates = slice(L["leg_joint_velocity"].start, L["tail_joint_velocity"].stop)
        self._angle_qpos = np.concatenate([self._leg_qpos, self._tail_qpos])
        self._rate_dof = np.concatenate([self._leg_dof, self._tail_dof])
        self._i_height, self._i_pitch = L["torso_height"].start, L["torso_pitch"].start
        self._i_pitch_rate = L["torso_pitch_rate"].start
        self._s_vel = L["torso_velocity"]
        self._s_planar_q = slice(self._i_height, self._i_pitch + 1)  # <- qpos[1:3] (root_z, root_pitch)
        self._s_planar_v = slice(self._s_vel.start, self._i_pitch_rate + 1)  # <- qvel[0:3] (x, z, pitch rates)
        self._s_len, self._s_wvel = L["wire_length"], L["wire_velocity"]
        self._s_meas = L["wire_tension_measured"]
        self._s_foot, self._i_tail = L["foot_contact"], L["tail_contact"].start
        self._s_prev = L["previous_action"]
        self._s_command = [L[name] for name in self._command_names]
        if not self.is_planar:
            self._s_quat, self._s_gyro = L["torso_orientation"], L["torso_angular_velocity"]

        # Views into MjData's fixed-size arrays (they never move for the life of self.data).
        self._qpos, self._qvel, self._ctrl = d.qpos, d.qvel, d.ctrl
        self._sensordata = d.sensordata
        self._act_force, self._act_velocity = d.actuator_force, d.actuator_velocity
        self._qacc, self._ten_J = d.qacc, d.ten_J
        self._ten_J_layout = (m.ten_J_rownnz.copy(), m.ten_J_rowadr.copy(), m.ten_J_colind.copy())  # fixed
        self._n_wires = m.ntendon
        self._com_view = d.subtree_com[self._torso]
        self._linvel_view = d.subtree_linvel[self._torso]
        self._warning_count = d.warning.number  # live view: MuJoCo counts a warning here when it resets bad state
        if self._cable:  # -v1: each cable's tension is -(its drum dof's spring + damper force) / radius (model.py)
            self._spool_spring = d.qfrc_spring[self._spool[1]]
            self._spool_damper = d.qfrc_damper[self._spool[1]]
            # The drum dofs have no joint spring, damping, gravity compensation or fluid force: their passive force
            # is the cable's spring + damper alone (checked here), one view for the per-physics-step peak.
            self._spool_passive = d.qfrc_passive[self._spool[1]]
            if m.dof_damping[self._spool[1]].any() or m.jnt_stiffness[m.dof_jntid[self._spool[1]]].any() or \
                    m.body_gravcomp[m.dof_bodyid[self._spool[1]]].any():
                raise ValueError("the spool drums must carry no joint spring, damping or gravity compensation")
            self._spool_force_low = np.zeros(m.nu)  # its minimum over the physics steps of a control step
            self._neg_spool_arm = -self._spool_arm
            self._neg_inv_spool_arm = -1.0 / self._spool_arm  # spring + damper force -> tension
        # Wires in tendon order 0..9 (true for the shipped models) read tendon arrays without fancy indexing.
        identity = np.array_equal(self._tendon, np.arange(m.ntendon))
        self._ten_length = d.ten_length if identity else None
        self._ten_velocity = d.ten_velocity
        self._wire_tendon = None if identity else self._tendon
        self._inv_kt = 1.0 / self._kt
        self._r_over_kt2 = self._resistance / self._kt ** 2
        self._ctrl_cost_scale = float((self._gear[0] / wire_module.MAX_TENSION) ** 2)
        self._tail_weight = np.zeros(m.nsensordata)
        self._tail_weight[self._tail_touch] = 1.0
        # Relay friction: with no equality constraints, no dof friction and frictionloss on every wire, MuJoCo's
        # first constraint rows are always the wires' friction rows, in tendon order (checked on the home pose;
        # frictionloss rows are instantiated at every step, moving or not).
        mujoco.mj_forward(m, d)
        rows = slice(d.ne, d.ne + d.nf)
        self._friction_rows_are_wires = bool(
            identity and m.neq == 0 and not np.any(m.dof_frictionloss > 0) and np.all(m.tendon_frictionloss > 0)
            and d.ne == 0 and d.nf == m.ntendon and np.all(d.efc_type[rows] == _TENDON_FRICTION)
            and np.array_equal(d.efc_id[rows], np.arange(m.ntendon)))

        # Per-step state, written by _read_sensors and read by the observation, the task and info. The arrays are
        # new every step (they go into info as they are; allocation costs what an in-place copy would).
        # The clipped action of the last step lives in the observation's previous_action slot (a view): clipping
        # into it is the copy.
        self._action = self._obs[self._s_prev]
        self._G = np.zeros((m.ntendon, m.nv))  # dense wire-length Jacobian, for the rotor term of the tension
        self._measured = np.zeros(m.nu)  # N
        self._current = np.zeros(m.nu)  # A
        self._com_velocity = np.zeros(3)  # m/s
        self._foot_force = np.zeros(2)  # N
        self.com_x = 0.0  # m, forward position of the centre of mass
        self.torso_height = 0.0
        self.torso_pitch = 0.0  # rad, + = nose up
        self.torso_roll = 0.0  # rad, 3D only (z-y-x Euler angles of the torso)
        self.torso_yaw = 0.0  # rad, 3D only
        self._sin_roll = 0.0
        self.tail_force = 0.0
        self.electrical_power = 0.0
        self.fallen = False
        self.fallen_contact = False
        self.ncon = 0
        self.step_contact_peak = 0.0  # N, total ground force of the last control step (-v1 mean, -v0 largest)

    @property
    def observation_layout(self) -> dict[str, slice]:
        """Name -> slice of the observation vector (a copy); see the class docstring for units."""
        return dict(self._obs_layout)

    def obs_index(self, name: str) -> slice:
        """Slice of observation part ``name`` (e.g. ``"torso_pitch"``) in the observation vector."""
        try:
            return self._obs_layout[name]
        except KeyError:
            raise KeyError(f"no observation part {name!r}; parts: {list(self._obs_layout)}") from None

    @property
    def dt(self) -> float:
        """Control period (s): frame_skip x the physics timestep."""
        return self._dt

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
        self._r_over_kt2 = self._resistance / self._kt ** 2
        self._reflected_mass = m.actuator_armature * self._gear ** 2
        self.mass = float(m.body_subtreemass[self._torso])
        self.body_weight = self.mass * float(np.linalg.norm(m.opt.gravity))
        self._tension_noise_std = self._randomizer.tension_noise_std()

    # -- copies and pickles carry the episode ---------------------------------------------------------------------

    #: Attributes a copy does not take from the original: the model and data (rebuilt from the constructor arguments;
    #: the data's contents are copied), the renderer (a copy opens its own when it renders).
    _NOT_COPIED = frozenset({"model", "data", "mujoco_renderer", "_ezpickle_args", "_ezpickle_kwargs"})

    def __getstate__(self) -> dict[str, Any]:
        """The constructor arguments (``utils.EzPickle``) and, once reset, the episode: the whole ``MjData`` and
        every attribute that is not a view into MuJoCo's memory. ``copy.deepcopy`` and ``pickle`` both go through
        here, so a copy made mid-episode steps on exactly as the original does. (Edits made to ``env.model`` at run
        time are not carried: the copy's model is built from the constructor arguments.)"""
        state = utils.EzPickle.__getstate__(self)
        if getattr(self, "_last_info", None) is not None:
            attrs = {k: v for k, v in self.__dict__.items()
                     if k not in self._NOT_COPIED and not _is_mujoco_memory(v)}
            state["_episode"] = {"data": self.data, "attrs": attrs}
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        state = dict(state)
        episode = state.pop("_episode", None)
        utils.EzPickle.__setstate__(self, state)  # a fresh env from the constructor arguments
        if episode is None:
            return
        randomizer = episode["attrs"].get("_randomizer")
        if randomizer is not None and randomizer.last_draw is not None:
            # The copy's model was rebuilt nominal: this episode's robot again (before the data: mj_setConst
            # computes in it).
            self._randomizer = randomizer
            randomizer.apply(self.model, randomizer.last_draw)
            self._model_changed()
        mujoco.mj_copyData(self.data, self.model, episode["data"])
        for name, value in episode["attrs"].items():
            current = self.__dict__.get(name)
            if (isinstance(current, np.ndarray) and isinstance(value, np.ndarray) and current.shape == value.shape
                    and current.dtype == value.dtype):
                current[...] = value  # in place: other attributes may hold views of it
            else:
                setattr(self, name, value)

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
            raise ValueError(f"unknown reset option(s) {sorted(options)}; {type(self).__name__} takes "
                             f"{sorted(self._reset_option_names) or 'none'}")
        super().reset(seed=seed)
        m, d = self.model, self.data
        if self._randomizer.ranges:  # a new robot for this episode, from the env's seed, before anything moves
            self._randomizer.apply(m, self._randomizer.sample(self.np_random))
            self._model_changed()
        # mj_resetDataKeyframe resets everything, including act and the delay history.
        mujoco.mj_resetDataKeyframe(m, d, self._home_key)
        s = self._reset_noise_scale
        if s > 0.0:
            rng = self.np_random
            d.qpos[self._leg_qpos] += rng.uniform(-s, s, self._leg_qpos.size)
            d.qpos[self._tail_qpos] += rng.uniform(-s, s, self._tail_qpos.size)
            d.qvel[:] += rng.uniform(-s, s, m.nv)
            # Keep the soles on the floor as in the home pose: shift the root height by the change of the lowest
            # foot point that the joint noise caused.
            mujoco.mj_kinematics(m, d)
            d.qpos[self._z_qpos] += self._home_foot_bottom - self._lowest_foot_point(d)
        # The robot starts with every wire commanded at its neutral tension (-v1: action 0, standing) or at
        # min_tension (-v0: action -1), each wire wound in to hold it (spools; no-op on the -v0 default).
        self._action[:] = self.reset_action
        self._set_ctrl(self._action)
        self._ctrl_prev[:] = self._ctrl
        tighten_wires(m, d, self.action_to_tension(self._action) if self._piecewise else self.min_tension)
        for i in self._delayed_actuators:  # with a command delay, the robot has held that command for a while
            mujoco.mj_initCtrlHistory(m, d, i, None, np.full((m.actuator_history[i, 0], 1), d.ctrl[i]))
        mujoco.mj_forward(m, d)
        if self._settle_time > 0.0:  # the robot settles onto the floor under that command before the episode starts
            mujoco.mj_step(m, d, max(1, round(self._settle_time / m.opt.timestep)))
            mujoco.mj_forward(m, d)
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

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' to gym.make")
            return None
        if self.mujoco_renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer  # imports OpenGL: only when rendering

            # -v1: MuJoCo's tendons hidden and the wires drawn as straight capsules (kangaroo_gym.rendering: the
            # 60 turns on each drum made a frame 40x slower).
            self._draw_wires = rendering.has_drums(self.model)
            self.mujoco_renderer = MujocoRenderer(
                self.model, self.data, self._default_camera_config, self._width, self._height,
                camera_name=self._camera_name, visual_options=dict(rendering.HIDE_TENDONS) if self._draw_wires else {})
        if self._draw_wires:
            viewer = self.mujoco_renderer._get_viewer(self.render_mode)  # markers are drawn once, then cleared
            for pos, mat, size, rgba in rendering.wire_segments(self.model, self.data):
                viewer.add_marker(type=mujoco.mjtGeom.mjGEOM_CAPSULE, pos=pos, mat=mat, size=size, rgba=rgba)
        return self.mujoco_renderer.render(self.render_mode)

    def close(self):
        if self.mujoco_renderer is not None:
            self.mujoco_renderer.close()
            self.mujoco_renderer = None

    # -- actions and tensions -------------------------------------------------------------------------------------

    def _neutral_tensions(self, choice: str) -> np.ndarray:
        """(10,) N commanded at action 0: on -v0 the midpoint of [min_tension, max_tension]; on -v1 ``"standing"``
        (the default) the tensions that hold the home posture, each foot carrying half the weight under the
        centre of mass (the paper's QP, min ||f||^2, every wire at least ``STANDING_PRETENSION`` so that action 0
        lies inside each wire's range; the tail wires at that pretension), or ``"midpoint"``."""
        if choice not in ("standing", "midpoint"):
            raise ValueError(f"neutral_tension must be 'standing' or 'midpoint', got {choice!r}")
        midpoint = np.full(self.model.nu, 0.5 * (self.min_tension + self.max_tension))
        if self.version == "v0" or choice == "midpoint":
            return midpoint
        from ..physics import KangarooPhysics  # the robot layer's named readings and its QP

        phys = KangarooPhysics(self.model)
        phys.reset("home")
        floor = min(max(self.min_tension, STANDING_PRETENSION), self.max_tension)
        return phys.standing_tensions(floor, self.max_tension)

    def _set_ctrl(self, action: np.ndarray) -> None:
        """ctrl (motor torque, N m) of a clipped action (the env's mapping, see ``action_to_tension``)."""
        ctrl = self._ctrl
        if self._piecewise:
            up, down = self._action_up, self._action_down
            np.maximum(action, 0.0, out=up)
            np.minimum(action, 0.0, out=down)
            np.multiply(up, self._ctrl_up, out=ctrl)
            ctrl += self._ctrl_mid
            np.multiply(down, self._ctrl_down, out=up)
            ctrl += up
        else:
            np.multiply(action, self._ctrl_scale, out=ctrl)
            ctrl += self._ctrl_offset

    def action_to_tension(self, action) -> np.ndarray:
        """(10,) commanded tensions (N) of an action: -1 -> min_tension, 0 -> ``neutral_tension``, +1 ->
        max_tension, linear in between (values outside [-1, 1] clipped)."""
        a = np.clip(np.asarray(action, float), -1.0, 1.0)
        f0 = self.neutral_tension
        return f0 + np.maximum(a, 0.0) * (self.max_tension - f0) + np.minimum(a, 0.0) * (f0 - self.min_tension)

    def tension_to_action(self, tension) -> np.ndarray:
        """The action (in [-1, 1]) that commands ``tension`` (N, clipped to [min_tension, max_tension]): the inverse
        of ``action_to_tension``."""
        f = np.clip(np.asarray(tension, float), self.min_tension, self.max_tension)
        f0 = self.neutral_tension
        up = np.where(self.max_tension > f0, (f - f0) / np.maximum(self.max_tension - f0, 1e-12), 0.0)
        down = np.where(f0 > self.min_tension, (f - f0) / np.maximum(f0 - self.min_tension, 1e-12), 0.0)
        return np.clip(np.where(f >= f0, up, down), -1.0, 1.0)

    # -- the hot path ---------------------------------------------------------------------------------------------

    def _check_action(self, action) -> np.ndarray:
        if self._last_info is None:  # a fresh env (or one unpickled before its first reset)
            raise RuntimeError(f"{type(self).__name__}: call reset() before step()")
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise TypeError(f"action must be {self._action.size} numbers (one per wire, env.unwrapped.wire_names), "
                            f"got {action!r}") from exc
        if a.shape != self._action.shape:
            raise ValueError(f"action must have shape {self._action.shape} (one entry per wire, "
                             f"env.unwrapped.wire_names), got " + ("None" if action is None else f"shape {a.shape}"))
        if not math.isfinite(a.sum()):  # cheap test first; the sum of huge finite values may overflow too
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                names = ", ".join(f"{self.wire_names[i]}={a[i]}" for i in bad)
                raise ValueError(f"action contains NaN or inf: {names}")
        return a

    def _simulate(self) -> None:
        """frame_skip physics steps; on -v1 with each wire's largest delivered tension over them."""
        m, d, n = self.model, self.data, self.frame_skip
        cable = self._cable
        if cable:
            # A snap-taut wire's tension peaks within a few physics steps: the overload check needs every one.
            passive, low = self._spool_passive, self._spool_force_low
            low.fill(0.0)
        if self._track_substep_contact_peak:  # TailSit: every physics step's contact force, sensors on throughout
            sensordata, weight = self._sensordata, self._touch_weight
            total = peak = 0.0
            for _ in range(n):
                mujoco.mj_step(m, d)
                force = sensordata @ weight
                total += force
                if force > peak:
                    peak = force
                if cable:
                    np.minimum(low, passive, out=low)
            # -v1: the control step's contact force is the mean over its physics steps, what a force sensor read at
            # the control rate (with its anti-alias filter) reports. On the hard -v1 floor a light link that taps it
            # peaks for one 0.5 ms step at several hundred N with 0.1-0.3 N s: that peak measures the contact's time
            # constant, not how hard the robot sat (-v0: the per-step maximum).
            self.step_contact_peak = float(total) / n if cable else float(peak)
            return
        # Sensors off on every physics step but the last, whose readings are the ones observed (_SENSORS_OFF).
        opt = m.opt
        flags = opt.disableflags
        opt.disableflags = flags | _SENSORS_OFF
        try:
            if cable:
                step, minimum = mujoco.mj_step, np.minimum
                for _ in range(n - 1):
                    step(m, d)
                    minimum(low, passive, out=low)
            elif n > 1:
                mujoco.mj_step(m, d, n - 1)
        finally:
            opt.disableflags = flags
        mujoco.mj_step(m, d)
        if cable:
            np.minimum(low, passive, out=low)

    def _read_sensors(self) -> None:
        """Read the robot's sensors and the state the tasks need from MjData (see the module docstring: timing)."""
        m, d = self.model, self.data
        force = self._act_force  # dcmotor force = motor torque (N m)
        measured = force * self._gear  # Kt I / r: what the robot measures ([P] §V-A)
        if self._tension_noise_std > 0.0:
            measured += self.np_random.normal(0.0, self._tension_noise_std, m.nu)
        self._measured = measured
        self._current = force * self._inv_kt
        if self._cable:  # -v1: each wire's largest delivered tension over the physics steps just simulated
            peak = self._spool_force_low * self._neg_inv_spool_arm  # a new array, safe to hand to info
            self.wire_tension_peak = peak
            self._peak_over_rated = float(peak.max()) / self.wire_rated_load
            self.wire_overload = self._peak_over_rated > 1.0
            self.wire_overloaded |= self.wire_overload
        # Electrical power of all modules (W): sum of I^2 R + Ke I w = F (F R / Kt^2 + w), F the motor torque.
        self.electrical_power = float(force @ (force * self._r_over_kt2 + self._act_velocity))
        self.com_x = float(self._com_view[0])
        mujoco.mj_subtreeVel(m, d)
        self._com_velocity = self._linvel_view.copy()
        sensordata = self._sensordata
        self._foot_force = sensordata[self._foot_touch]  # fancy indexing: a new array, safe to hand to info
        self.tail_force = float(sensordata @ self._tail_weight)
        self.torso_height = float(self._qpos[self._z_qpos])
        # Fall: any robot geom other than feet and tail on the floor (the robot has no self-collision, so every
        # contact is robot-floor).
        ncon = d.ncon
        self.ncon = ncon
        self.fallen_contact = bool(ncon and self._forbidden_geom[d.contact.geom[:ncon]].any())

    def _write_observation(self) -> None:
        """Fill self._obs (float64) from MjData and the sensor buffers."""
        o, qpos, qvel = self._obs, self._qpos, self._qvel
        o[self._s_angles] = qpos[self._angle_qpos]
        o[self._s_rates] = qvel[self._rate_dof]
        if self.is_planar:
            # root_z, root_pitch (+ = nose up: the hinge turns about -y); root x, z, pitch velocities (world).
            o[self._s_planar_q] = qpos[1:3]
            o[self._s_planar_v] = qvel[0:3]
            self.torso_pitch = float(qpos[2])
        else:
            o[self._i_height] = self.torso_height
            # Python floats: scalar arithmetic on numpy scalars costs several times more.
            w, x, y, z = qpos[3:7].tolist()
            # Rotation matrix of the torso quaternion (w, x, y, z): columns are the torso axes in the world.
            r00, r10, r20 = 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)
            r01, r11 = 2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z)
            r02, r12 = 2.0 * (x * z + w * y), 2.0 * (y * z - w * x)
            r21, r22 = 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)
            horizontal = math.hypot(r00, r10)  # the forward (x) axis (r00, r10, r20), projected on the floor
            pitch = math.atan2(r20, horizontal)
            self.torso_pitch = pitch
            self.torso_roll = math.atan2(r21, r22)
            self.torso_yaw = math.atan2(r10, r00)
            self._sin_roll = r21  # z of the torso's left axis
            o[self._i_pitch] = pitch
            # Linear velocity in the heading frame (world frame turned by the torso's yaw).
            c, s = (r00 / horizontal, r10 / horizontal) if horizontal > 1e-9 else (1.0, 0.0)
            vx, vy, vz = qvel[0:3].tolist()
            i = self._s_vel.start
            o[i] = c * vx + s * vy
            o[i + 1] = -s * vx + c * vy
            o[i + 2] = vz
            # The free joint's angular velocity qvel[3:6] is in the torso frame: what the IMU gyro reads. The
            # pitch rate is d/dt asin(a_z) = (w_world x a)_z / cos(pitch), a the forward axis, w_world = R w.
            wx, wy, wz = qvel[3:6].tolist()
            wwx = r00 * wx + r01 * wy + r02 * wz
            wwy = r10 * wx + r11 * wy + r12 * wz
            o[self._i_pitch_rate] = (wwx * r10 - wwy * r00) / max(horizontal, 1e-9)
            o[self._s_quat] = qpos[3:7]
            o[self._s_gyro] = qvel[3:6]
        if self._spool is not None:  # spools: the module encoder's paid-out length and its rate
            if self._cable:  # drums: radius x angle
                np.multiply(qpos[self._spool[0]], self._spool_arm, out=o[self._s_len])
                np.subtract(self._paid_out_at_zero, o[self._s_len], out=o[self._s_len])
                np.multiply(qvel[self._spool[1]], self._neg_spool_arm, out=o[self._s_wvel])
            else:
                np.subtract(self._paid_out_at_zero, qpos[self._spool[0]], out=o[self._s_len])
                np.negative(qvel[self._spool[1]], out=o[self._s_wvel])
        elif self._wire_tendon is None:
            o[self._s_len] = self._ten_length
            o[self._s_wvel] = self._ten_velocity
        else:
            o[self._s_len] = self.data.ten_length[self._wire_tendon]
            o[self._s_wvel] = self._ten_velocity[self._wire_tendon]
        o[self._s_meas] = self._measured
        o[self._s_foot] = self._foot_force
        o[self._i_tail] = self.tail_force

    def _actual_tension(self) -> np.ndarray:
        """(10,) N delivered to the leg or tail: measured, less the force that accelerates the rotor, less the
        relay friction (the definition of ``KangarooPhysics.actual_tension``, without its allocations)."""
        d = self.data
        if self._cable:  # -v1: the cable's pull-only spring-damper tension (>= 0), at the last step's start
            return (self._spool_spring + self._spool_damper) * self._neg_inv_spool_arm
        if self._spool is not None:
            # Slack wires: the rope's force is the tendon-limit constraint force, present only while taut (the
            # relay friction acts between spool and rope, on the spool joint, so it is already taken off).
            tension = rope_tension(self.model, d)
            return tension if self._wire_tendon is None else tension[self._wire_tendon]
        # Rotor term as in MuJoCo's dynamics (the actuator armature adds m_r G^T G to the mass matrix): the rotor
        # takes m_r (G qacc) along the wire, G and qacc of the last physics step.
        G = self._G
        mujoco.mju_sparse2dense(G, self._ten_J, *self._ten_J_layout)
        acceleration = G @ self._qacc
        if self._wire_tendon is not None:
            acceleration = acceleration[self._wire_tendon]
        tension = self._measured + self._reflected_mass * acceleration
        if self._friction_rows_are_wires:  # rows 0..9 of the constraint forces, always (checked at construction)
            tension -= d.efc_force[:self._n_wires]
            return tension
        ne, nf = d.ne, d.nf
        if nf:
            friction = np.zeros(self.model.ntendon)
            rows = slice(ne, ne + nf)
            select = d.efc_type[rows] == _TENDON_FRICTION
            friction[d.efc_id[rows][select]] = d.efc_force[rows][select]
            tension -= friction[self._tendon]
        return tension

    def _info(self, terms: dict[str, float], success: bool) -> dict[str, Any]:
        # The arrays below are new every step (see _read_sensors): no copy needed, none shared across calls.
        info = {
            "wire_tension": self._actual_tension(),
            "wire_tension_measured": self._measured,
            "motor_current": self._current,
            "electrical_power": self.electrical_power,
            "torso_height": self.torso_height,
            "torso_pitch": self.torso_pitch,
            "com_velocity": self._com_velocity,
            "foot_contact": self._foot_force,
            "tail_contact": self.tail_force,
            "is_success": bool(success),
            "physics_diverged": False,
        }
        if self._cable:
            info["wire_tension_peak"] = self.wire_tension_peak
            info["wire_overload"] = self.wire_overload
        info.update(zip(self._reward_keys, terms.values()))
        self._task_info(info)
        return info

    def _diverged_step(self):
        """The physics blew up (MuJoCo warning or non-finite state): end the episode with the last good values."""
        self._diverged = True
        last = self._last_info
        info = {k: (last[k].copy() if isinstance(last[k], np.ndarray) else last[k]) for k in self._info_keys}
        for key in self._reward_keys:
            info[key] = 0.0
        info["is_success"] = False
        info["physics_diverged"] = True
        return self._obs.astype(np.float32), 0.0, False, True, info

    # -- helpers for the tasks ------------------------------------------------------------------------------------

    def _feet_in_contact(self) -> int:
        """Number of feet (0-2) whose touch sensor reads above contact_threshold."""
        f, t = self._foot_force, self._contact_threshold
        return int(f[0] > t) + int(f[1] > t)

    def _action_rate_cost(self) -> float:
        """Sum over wires of (change of the commanded tension since the last control step / module maximum)^2."""
        change = self._ctrl - self._ctrl_prev
        return float(change @ change) * self._ctrl_cost_scale

    def _v1_costs(self, terms: dict[str, float]) -> dict[str, float]:
        """Add the -v1 terms every task pays (``action_rate``, ``overload``) to ``terms``; -v0 has neither."""
        if self.version != "v0":
            terms["action_rate"] = -self._action_rate_cost_weight * self._action_rate_cost()
            terms["overload"] = -self._overload_cost_weight * self._overload_excess()
        return terms

    def _overload_excess(self) -> float:
        """Sum over wires of max(0, peak delivered tension of this control step / rated load - 1) (-v1; 0 on -v0)."""
        if not self._cable or self._peak_over_rated <= 1.0:  # the common case: no wire above its rating
            return 0.0
        excess = self.wire_tension_peak / self.wire_rated_load - 1.0
        return float(np.sum(excess[excess > 0.0]))

    def _ctrl_cost(self) -> float:
        """Sum over wires of (commanded tension / module maximum)^2 (dimensionless, 0..10)."""
        ctrl = self._ctrl
        return float(ctrl @ ctrl) * self._ctrl_cost_scale

    def _upright_fail(self, pitch_range: tuple[float, float], max_roll: float) -> bool:
        """Torso pitch outside ``pitch_range`` (rad) or, in 3D, |roll| above ``max_roll`` (rad)."""
        pitch = self.torso_pitch
        if not (pitch_range[0] <= pitch <= pitch_range[1]):
            return True
        if self.is_planar:
            return False
        return abs(self._sin_roll) > math.sin(max_roll)  # z of the torso's left axis: sin(roll) at level heading

    # -- task interface -------------------------------------------------------------------------------------------

    #: The reset options a task understands (``_task_options`` checks them).
    _reset_option_names: tuple[str, ...] = ()

    def _task_options(self, options: dict[str, Any]) -> dict[str, Any]:
        """Pop the reset options the task understands from ``options`` and return them checked, raising on a bad
        value: called before the reset changes anything."""
        return {}

    def _task_reset(self, options: dict[str, Any]) -> None:
        """Reset the task state, with the options ``_task_options`` returned."""
        raise NotImplementedError

    def _task_step(self, com_x_before: float) -> tuple[dict[str, float], bool]:
        """The reward terms (name -> signed value, in ``_reward_names`` order) and terminated."""
        raise NotImplementedError

    def _task_success(self) -> bool:
        raise NotImplementedError

    def _command(self) -> tuple[float, ...]:
        """Values of the task command entries of the observation (``_command_names``), fixed for an episode."""
        return ()

    def _task_info(self, info: dict[str, Any]) -> None:
        """Add the task's own entries to ``info``."""
