"""The tension each wire delivers to the leg or tail (``info["wire_tension"]``), estimated without allocations
beyond its answer, and the overload of a -v1 wire above its rated load.

    -v1 cables:        the cable's pull-only spring + damper tension (>= 0), from its drum dof's passive force
    -v0 slack wires:   the rope's tendon-limit constraint force (``model.rope_tension``)
    -v0 (rigid):       measured tension + reflected rotor mass x wire acceleration - relay friction

The definitions are ``KangarooPhysics.actual_tension``'s (``kangaroo_gym/physics.py``); the per-physics-step peak
of a cable's tension is tracked by ``SteppingMixin._simulate``.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..model import rope_tension

_TENDON_FRICTION = int(mujoco.mjtConstraint.mjCNSTR_FRICTION_TENDON)


class TensionMixin:
    """Delivered tension and overload of ``KangarooEnv``."""

    def _init_tension_estimate(self) -> None:
        """What ``_actual_tension`` reads: the sparse wire Jacobian's layout, a dense buffer and whether the first
        constraint rows are always the wires' friction rows (runs ``mj_forward`` on the env's data)."""
        m, d = self.model, self.data
        self._qacc, self._ten_J = d.qacc, d.ten_J
        self._ten_J_layout = (m.ten_J_rownnz.copy(), m.ten_J_rowadr.copy(), m.ten_J_colind.copy())  # fixed
        self._n_wires = m.ntendon
        self._G = np.zeros((m.ntendon, m.nv))  # dense wire-length Jacobian, for the rotor term of the tension
        # Relay friction: with no equality constraints, no dof friction and frictionloss on every wire, MuJoCo's
        # first constraint rows are always the wires' friction rows, in tendon order (checked on the home pose;
        # frictionloss rows are instantiated at every step, moving or not).
        mujoco.mj_forward(m, d)
        rows = slice(d.ne, d.ne + d.nf)
        self._friction_rows_are_wires = bool(
            self._wire_tendon is None
            and m.neq == 0
            and not np.any(m.dof_frictionloss > 0)
            and np.all(m.tendon_frictionloss > 0)
            and d.ne == 0
            and d.nf == m.ntendon
            and np.all(d.efc_type[rows] == _TENDON_FRICTION)
            and np.array_equal(d.efc_id[rows], np.arange(m.ntendon))
        )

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
            tension -= d.efc_force[: self._n_wires]
            return tension
        ne, nf = d.ne, d.nf
        if nf:
            friction = np.zeros(self.model.ntendon)
            rows = slice(ne, ne + nf)
            select = d.efc_type[rows] == _TENDON_FRICTION
            friction[d.efc_id[rows][select]] = d.efc_force[rows][select]
            tension -= friction[self._tendon]
        return tension

    def _overload_excess(self) -> float:
        """Sum over wires of max(0, peak delivered tension of this control step / rated load - 1) (-v1; 0 on -v0)."""
        if not self._cable or self._peak_over_rated <= 1.0:  # the common case: no wire above its rating
            return 0.0
        excess = self.wire_tension_peak / self.wire_rated_load - 1.0
        return float(np.sum(excess[excess > 0.0]))
