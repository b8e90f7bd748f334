"""Worst cases of the physics at every physics step (not only at control steps), through a MuJoCo control callback.

    with PhysicsProbe(env.unwrapped.model) as probe:
        ...step the env...
    probe.overshoot, probe.depth, probe.tension_min, probe.tension_max

MuJoCo calls the callback inside every ``mj_step``, after the positions, contacts and passive (cable) forces of the
step's starting state are computed, so nothing in the env is bypassed. It is process-wide: one probe at a time, and
it costs a few us per physics step (a diagnostic, not the hot path).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from kangaroo_gym.robot import RobotIndex


class PhysicsProbe:
    """Worst joint-limit overshoot (rad or m), deepest contact (m) and -v1 delivered wire tension range (N).

    ``index``: the model's ``kangaroo_gym.robot.RobotIndex`` (an env's ``robot_index``); looked up when None.
    """

    def __init__(self, model: mujoco.MjModel, index: RobotIndex | None = None):
        self.model = model
        self.stream = ""  # a label the caller sets (what drives the robot now), reported with the worst cases
        self.physics_steps = 0
        self.tension_min, self.tension_max = math.inf, -math.inf
        self.overshoot, self.overshoot_at = 0.0, ""
        self.depth, self.depth_at = 0.0, ""
        m = model
        # int(): a numpy integer never equals a mujoco enum member, so `jnt_type[j] in (enum, ...)` is always False
        kinds = (int(mujoco.mjtJoint.mjJNT_SLIDE), int(mujoco.mjtJoint.mjJNT_HINGE))
        joints = [j for j in range(m.njnt) if m.jnt_limited[j] and int(m.jnt_type[j]) in kinds]
        self._limited = np.array(joints, dtype=int)
        qadr = m.jnt_qposadr[self._limited]
        contiguous = qadr.size and np.array_equal(qadr, np.arange(qadr[0], qadr[0] + qadr.size))
        self._qpos_index = slice(int(qadr[0]), int(qadr[-1]) + 1) if contiguous else qadr  # a view when it can
        self._lo, self._hi = m.jnt_range[self._limited, 0].copy(), m.jnt_range[self._limited, 1].copy()
        self._below, self._above = np.empty(qadr.size), np.empty(qadr.size)
        index = index if index is not None else RobotIndex(m)
        self.cables = index.cables
        if self.cables:
            # cable tension = -(drum dof passive force) / drum radius (kangaroo_gym.model.cable_tension)
            if index.spool_dof_slice is None:  # the callback reads the drums through a view of qfrc_passive
                raise ValueError("the model's spool dofs are not contiguous")
            self._spool_dof = index.spool_dof_slice
            self._inv_arm = 1.0 / index.spool_arm
        self._data_id, self._views = None, None
        self._previous = None

    def __enter__(self) -> PhysicsProbe:
        self._previous = mujoco.get_mjcb_control()
        mujoco.set_mjcb_control(self)
        return self

    def __exit__(self, *exc) -> None:
        mujoco.set_mjcb_control(self._previous)

    def __call__(self, m: mujoco.MjModel, d: mujoco.MjData) -> None:
        if m is not self.model:
            return
        self.physics_steps += 1
        if self._data_id != id(d):  # views into this data's arrays, made once per data
            self._data_id = id(d)
            self._views = (
                d.qpos[self._qpos_index] if isinstance(self._qpos_index, slice) else None,
                d.qfrc_passive[self._spool_dof] if self.cables else None,
            )
        qpos_view, passive = self._views
        if self.cables:
            tension = passive * self._inv_arm  # minus the tension
            low, high = -float(tension.max()), -float(tension.min())
            if low < self.tension_min:
                self.tension_min = low
            if high > self.tension_max:
                self.tension_max = high
        if self._limited.size:
            q = qpos_view if qpos_view is not None else d.qpos[self._qpos_index]
            below, above = self._below, self._above
            np.subtract(self._lo, q, out=below)
            np.subtract(q, self._hi, out=above)
            np.maximum(below, above, out=below)
            worst = float(below.max())
            if worst > self.overshoot:
                k = int(np.argmax(below))
                self.overshoot = worst
                self.overshoot_at = f"{m.joint(int(self._limited[k])).name} ({self.stream})"
        if d.ncon:
            dist = d.contact.dist[: d.ncon]
            k = int(np.argmin(dist))
            if -dist[k] > self.depth:
                self.depth = float(-dist[k])
                g = d.contact.geom[k]
                self.depth_at = f"{m.geom(int(g[0])).name}-{m.geom(int(g[1])).name} ({self.stream})"
