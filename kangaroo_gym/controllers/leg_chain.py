"""The legs' kinematic chains: a model of them alone for fast forward kinematics, and the damped Newton steps of
the controllers' inverse kinematics on it (``Kinematics.foot_ik`` / ``legs_ik`` call ``chain_ik``)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from .. import robot
from ..model import build_spec
from ..robot import SOLE_DEPTH


def leg_chain_model(variant: str, version: str, model: mujoco.MjModel) -> tuple[mujoco.MjModel, np.ndarray]:
    """The model of the legs' kinematic chains alone (world, torso, each leg's bodies down to the foot; no geoms,
    sites, tendons, actuators or sensors; unit inertias) and where its qpos sits in ``model``'s: its forward
    kinematics gives the feet's frames bit for bit as the whole model's (the same bodies, joints and operations;
    tests/test_controllers.py) at a fraction of the cost (no tail, spools, geoms or sites)."""
    spec = build_spec(variant, version=version)
    keep = set()
    for side in robot.SIDES:
        body = spec.body(f"{side}_foot")
        while body is not None and body.name != "world":
            keep.add(body.name)
            body = body.parent
    for group in (spec.sensors, spec.actuators, spec.tendons, spec.equalities, spec.excludes, spec.pairs, spec.keys):
        for element in list(group):
            spec.delete(element)
    for element in list(spec.sites) + list(spec.geoms):
        spec.delete(element)
    for body in reversed(list(spec.bodies)):  # children first
        if body.name != "world" and body.name not in keep:
            spec.delete(body)
    for body in spec.bodies:
        if body.name != "world":
            body.explicitinertial, body.mass, body.inertia = True, 1.0, [1.0, 1.0, 1.0]
    chain = spec.compile()
    size = {mujoco.mjtJoint.mjJNT_FREE: 7, mujoco.mjtJoint.mjJNT_BALL: 4}
    qpos = []
    for j in range(chain.njnt):
        adr = int(model.jnt_qposadr[model.joint(chain.joint(j).name).id])
        qpos += range(adr, adr + size.get(int(chain.jnt_type[j]), 1))
    return chain, as_slice(np.array(qpos))


def as_slice(indices: np.ndarray) -> slice | np.ndarray:
    """Consecutive indices as a slice (indexing with it is a view, several times cheaper than with an array)."""
    if len(indices) and np.all(np.diff(indices) == 1):
        return slice(int(indices[0]), int(indices[-1]) + 1)
    return indices


def damped_step(a, b, e0: float, e1: float, e2: float, damping: float) -> tuple[float, float, float]:
    """dq = (A^T A + damping I)^-1 A^T e for A = [a; b; (-1, 1, -1)] (the x and z rows of a sole point's Jacobian
    on hip, knee, ankle, then the foot pitch's: foot pitch = torso pitch - hip + knee - ankle by the joint axes of
    leg.xml). Written out in floats (Cramer's rule: the matrix is symmetric positive definite, well conditioned by
    the damping), several times cheaper than np.linalg.solve on 3 x 3."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    n00, n11, n22 = (
        a0 * a0 + b0 * b0 + 1.0 + damping,
        a1 * a1 + b1 * b1 + 1.0 + damping,
        a2 * a2 + b2 * b2 + 1.0 + damping,
    )
    n01, n02, n12 = a0 * a1 + b0 * b1 - 1.0, a0 * a2 + b0 * b2 + 1.0, a1 * a2 + b1 * b2 - 1.0
    r0, r1, r2 = a0 * e0 + b0 * e1 - e2, a1 * e0 + b1 * e1 + e2, a2 * e0 + b2 * e1 - e2
    c00, c01, c02 = n11 * n22 - n12 * n12, n02 * n12 - n01 * n22, n01 * n12 - n02 * n11  # adjugate, symmetric
    c11, c12, c22 = n00 * n22 - n02 * n02, n01 * n02 - n00 * n12, n00 * n11 - n01 * n01
    det = n00 * c00 + n01 * c01 + n02 * c02
    return (
        (c00 * r0 + c01 * r1 + c02 * r2) / det,
        (c01 * r0 + c11 * r1 + c12 * r2) / det,
        (c02 * r0 + c12 * r1 + c22 * r2) / det,
    )


def chain_ik(
    kin,
    sides: tuple[int, ...],
    target,
    along: float,
    foot_pitch: float,
    iterations: int,
    damping: float,
    pitched: bool = False,
) -> list[float]:
    """``Kinematics.foot_ik``'s damped Newton steps (``kin``: the ``Kinematics``), from the posed state (or with ``pitched`` the scratch one), the
    forward kinematics between them on the leg chains' MjData (``leg_chain_model``): the posed state is never
    changed, so it needs no restoring (mj_kinematics, mj_comPos and mj_tendon, ~15 us per call).

    Each step, per leg: the residual (x, z of the sole point; foot pitch = torso pitch - hip + knee - ankle by
    the joint axes of leg.xml, so that row of the Jacobian is (-1, 1, -1)), then dq = (A^T A + damping I)^-1
    A^T err with A the 3 x 3 Jacobian (``damped_step``, written out here), q clipped to the joint ranges,
    then forward kinematics. The Jacobian is mj_jac's (``point_jacobian``) with the starting state's cdof and
    subtree COM throughout: mj_kinematics alone does not update them, so the Newton steps always were those.
    For a dof mj_jac's column is ``cdof_lin + cdof_ang x (point - subtree_com[root])``, written out here for
    the leg's three hinges. The 3 x 3 algebra is in floats too: numpy's per-call cost on 3-vectors is larger
    than the arithmetic (this was the flight's hot path, ~0.2 ms a step)."""
    cm, c = kin._chain_model, kin._chain
    d = kin._scratch if pitched else kin.data  # pitch_scratch posed the scratch data, cdof and COM included
    c.qpos[:] = d.qpos[kin._chain_qpos]
    qpos = memoryview(c.qpos)  # item writes ~3x cheaper than numpy's (made per call: controllers pickle)
    tx, tz, h = float(target[0]), float(target[-1]), SOLE_DEPTH
    legs = []  # per leg: its views and ranges, its hinges' cdof and the root's subtree COM, its angles (updated)
    for side in sides:
        leg = kin._legs[side]
        legs.append(
            [
                *leg.start[pitched],
                *leg.qpos_adr,
                *leg.lower,
                *leg.upper,  # the first step at d's feet
                *d.cdof[leg.dofs].ravel().tolist(),
                *d.subtree_com[leg.root].tolist(),
                *d.qpos[leg.angles].tolist(),
            ]
        )
    last = iterations - 1
    for step in range(iterations):
        for state in legs:
            (
                xmat,
                xpos,
                i0,
                i1,
                i2,
                l0,
                l1,
                l2,
                h0,
                h1,
                h2,
                u0,
                u1,
                u2,
                u3,
                _,
                u5,
                k0,
                k1,
                k2,
                k3,
                _,
                k5,
                w0,
                w1,
                w2,
                w3,
                _,
                w5,
                cx,
                cy,
                cz,
                q0,
                q1,
                q2,
            ) = state  # u, k, w: the hip's, knee's, ankle's cdof
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = xmat.tolist()
            x, y, z = xpos.tolist()
            # the sole point (foot_point): xpos + xmat @ (along, 0, -SOLE_DEPTH)
            x, y, z = x + r00 * along - h * r02, y + r10 * along - h * r12, z + r20 * along - h * r22
            # the x and z rows of the Jacobian at it: a (hip, knee, ankle), b
            ox, oy, oz = x - cx, y - cy, z - cz
            a0, b0 = u3 + (u1 * oz - u2 * oy), u5 + (u0 * oy - u1 * ox)
            a1, b1 = k3 + (k1 * oz - k2 * oy), k5 + (k0 * oy - k1 * ox)
            a2, b2 = w3 + (w1 * oz - w2 * oy), w5 + (w0 * oy - w1 * ox)
            e0, e1, e2 = tx - x, tz - z, foot_pitch - math.atan2(r20, math.hypot(r00, r10))  # foot_pitch()
            # damped_step(a, b, e0, e1, e2, damping), the same operations
            n00, n11, n22 = (
                a0 * a0 + b0 * b0 + 1.0 + damping,
                a1 * a1 + b1 * b1 + 1.0 + damping,
                a2 * a2 + b2 * b2 + 1.0 + damping,
            )
            n01, n02, n12 = a0 * a1 + b0 * b1 - 1.0, a0 * a2 + b0 * b2 + 1.0, a1 * a2 + b1 * b2 - 1.0
            r0, r1, r2 = a0 * e0 + b0 * e1 - e2, a1 * e0 + b1 * e1 + e2, a2 * e0 + b2 * e1 - e2
            c00, c01, c02 = n11 * n22 - n12 * n12, n02 * n12 - n01 * n22, n01 * n12 - n02 * n11
            c11, c12, c22 = n00 * n22 - n02 * n02, n01 * n02 - n00 * n12, n00 * n11 - n01 * n01
            det = n00 * c00 + n01 * c01 + n02 * c02
            q0 += (c00 * r0 + c01 * r1 + c02 * r2) / det
            q1 += (c01 * r0 + c11 * r1 + c12 * r2) / det
            q2 += (c02 * r0 + c12 * r1 + c22 * r2) / det
            # np.clip's answer, on floats
            q0 = l0 if q0 < l0 else h0 if q0 > h0 else q0
            q1 = l1 if q1 < l1 else h1 if q1 > h1 else q1
            q2 = l2 if q2 < l2 else h2 if q2 > h2 else q2
            state[32:] = qpos[i0], qpos[i1], qpos[i2] = q0, q1, q2
        if step < last:  # the last step's posture is the answer: no kinematics needed after it
            mujoco.mj_kinematics(cm, c)
            if step == 0:  # the next steps read the chain's feet
                for state, side in zip(legs, sides):
                    state[0:2] = kin._legs[side].xmat, kin._legs[side].xpos
    return [angle for state in legs for angle in state[32:]]
