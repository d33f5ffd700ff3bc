"""Planar multibody kinematics in CasADi SX: body poses, markers, T, V, Phi, joint forces.

Notation: for body b, theta_b its orientation, R(theta) the rotation matrix, and a reference
point r_b (body frame) with world position P_b: a point r of the body is at
P_b + R(theta_b)(r - r_b). The reference is the joint point through which the body's pose was
found (tree bodies) or its centre of mass (free bodies), which keeps expressions small and
makes M exactly constant in absolute coordinates. q, qd coordinates and velocities (relative or
absolute, see :mod:`ocp.frontend.multibody_spec`), lam the holonomic-constraint multipliers.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..frontend.multibody_spec import GROUND, JointSpec, MultibodySpec, PointRef, constraint_names


def rot(theta) -> ca.SX:
    """R(theta): rotation of the plane by theta."""
    c, s = ca.cos(theta), ca.sin(theta)
    return ca.vertcat(ca.horzcat(c, -s), ca.horzcat(s, c))


@dataclass
class Kinematics:
    """Poses of every body as SX of q, with the mechanical quantities built from them."""
    spec: MultibodySpec
    q: ca.SX
    qd: ca.SX
    number: object                                 # Expr -> float
    pose: dict = field(default_factory=dict)       # body -> (P_b (2x1 SX), theta_b, r_b)
    local: dict = field(default_factory=dict)      # (body, marker) -> np.array(2)
    mass: dict = field(default_factory=dict)
    inertia: dict = field(default_factory=dict)

    # points ---------------------------------------------------------------------------------
    def local_point(self, body: str, ref: PointRef) -> np.ndarray:
        if ref.marker is not None:
            return self.local[(body, ref.marker)]
        return np.array([self.number(ref.xy[0]), self.number(ref.xy[1])])

    def world(self, body: str, r) -> ca.SX:
        P, th, ref = self.pose[body]
        d = np.asarray(r, dtype=float) - ref
        if not d.any():
            return P
        return P + ca.mtimes(rot(th), ca.DM(d))

    def marker(self, body: str, name: str) -> ca.SX:
        return self.world(body, self.local[(body, name)])

    def velocity(self, e: ca.SX) -> ca.SX:
        return ca.jtimes(e, self.q, self.qd)

    def angle(self, body: str) -> ca.SX:
        return self.pose[body][1]

    # energies and constraints -------------------------------------------------------------
    def kinetic_energy(self) -> ca.SX:
        T = ca.SX(0)
        for b in self.spec.bodies:
            v = self.velocity(self.marker(b.name, "com"))
            w = self.velocity(self.angle(b.name))
            T += 0.5 * self.mass[b.name] * ca.dot(v, v) + 0.5 * self.inertia[b.name] * w ** 2
        return T

    def gravity(self) -> np.ndarray:
        g = self.spec.gravity
        return np.zeros(2) if g is None else np.array([self.number(g[0]), self.number(g[1])])

    def potential_energy(self) -> ca.SX:
        g = ca.DM(self.gravity())
        return -sum((self.mass[b.name] * ca.dot(g, self.marker(b.name, "com"))
                     for b in self.spec.bodies), ca.SX(0))

    def _axis(self, j: JointSpec) -> np.ndarray:
        a = np.array([self.number(j.axis[0]), self.number(j.axis[1])])
        n = np.linalg.norm(a)
        if n == 0:
            raise j.where.error("the joint axis must be a non-zero direction")
        return a / n

    def joint_points(self, j: JointSpec):
        return (self.world(j.parent, self.local_point(j.parent, j.parent_point)),
                self.world(j.child, self.local_point(j.child, j.child_point)))

    def joint_normal(self, j: JointSpec) -> ca.SX:
        """World normal of a prismatic / point_on_line axis (the axis turned by +90 deg)."""
        a = ca.mtimes(rot(self.angle(j.parent)), ca.DM(self._axis(j)))
        return ca.vertcat(-a[1], a[0])

    def joint_constraints(self, j: JointSpec) -> list[ca.SX]:
        """Phi rows of a joint used as a constraint (names from ``constraint_names``)."""
        Pp, Pc = self.joint_points(j)
        d = Pc - Pp
        rel = self.angle(j.child) - self.angle(j.parent)
        offset = self.number(j.angle) if j.angle is not None else 0.0
        if j.type == "revolute":
            return [d[0], d[1]]
        if j.type == "prismatic":
            return [ca.dot(self.joint_normal(j), d), rel - offset]
        if j.type == "weld":
            return [d[0], d[1], rel - offset]
        return [ca.dot(self.joint_normal(j), d)]

    def joint_coordinate(self, j: JointSpec) -> ca.SX:
        """The joint's own coordinate: theta_child - theta_parent (revolute) or the slide."""
        if j.type == "revolute":
            return self.angle(j.child) - self.angle(j.parent)
        Pp, Pc = self.joint_points(j)
        a = ca.mtimes(rot(self.angle(j.parent)), ca.DM(self._axis(j)))
        return ca.dot(a, Pc - Pp)

    def constraint_force(self, j: JointSpec, lam: ca.SX) -> ca.SX:
        """World force on the child body at its joint point from the joint's multipliers."""
        if j.type in ("revolute", "weld"):
            return lam[0:2]
        return lam[0] * self.joint_normal(j)

    # reaction forces --------------------------------------------------------------------
    def reaction_forces(self, qdd: ca.SX, lam: ca.SX) -> dict:
        """Force (world axes) exerted by each joint's parent on its child. Constraint joints
        read it from lam; tree joints from Newton's law on the subtree they carry:
        F = sum_b m_b (a_b - g) - (constraint forces from outside acting on the subtree)."""
        spec, g = self.spec, ca.DM(self.gravity())
        offsets, k = {}, 0
        for j in spec.constraint_joints:
            offsets[j.name] = k
            k += len(constraint_names(j))
        cforce = {j.name: self.constraint_force(j, lam[offsets[j.name]:offsets[j.name]
                                                          + len(constraint_names(j))])
                  for j in spec.constraint_joints}
        accel = {}
        for b in spec.bodies:
            v = self.velocity(self.marker(b.name, "com"))
            accel[b.name] = ca.jtimes(v, self.q, self.qd) + ca.jtimes(v, self.qd, qdd)
        parent_of = {}   # tree: body -> the body its pose came from
        for e in spec.tree:
            if e.joint.startswith("<free>"):
                continue
            j = spec.joint(e.joint)
            new, known = (j.child, j.parent) if e.forward else (j.parent, j.child)
            parent_of[new] = known
        out = {}
        for j in spec.joints:
            if j.name in cforce:
                out[j.name] = cforce[j.name]
                continue
            e = next(e for e in spec.tree if e.joint == j.name)
            D = j.child if e.forward else j.parent
            sub = {b.name for b in spec.bodies if _descends(b.name, D, parent_of)}
            F = sum((self.mass[b] * (accel[b] - g) for b in sub), ca.SX.zeros(2))
            for c in spec.constraint_joints:
                if c.child in sub and c.parent not in sub:
                    F -= cforce[c.name]
                elif c.parent in sub and c.child not in sub:
                    F += cforce[c.name]
            out[j.name] = F if e.forward else -F
        return out


def _descends(b: str, D: str, parent_of: dict) -> bool:
    while True:
        if b == D:
            return True
        if b not in parent_of:
            return False
        b = parent_of[b]


def build_kinematics(spec: MultibodySpec, xs: dict, number) -> Kinematics:
    """Body poses as SX of the coordinate symbols ``xs`` (name -> SX), in tree order."""
    q = ca.vertcat(*[xs[c] for c in spec.coordinates])
    qd = ca.vertcat(*[xs[f"{c}_dot"] for c in spec.coordinates])
    kin = Kinematics(spec, q, qd, number)
    for name, xy in spec.ground_markers:
        kin.local[(GROUND, name)] = np.array([number(xy[0]), number(xy[1])])
    kin.local[(GROUND, "origin")] = np.zeros(2)
    kin.pose[GROUND] = (ca.SX.zeros(2), ca.SX(0), np.zeros(2))
    for b in spec.bodies:
        kin.mass[b.name] = number(b.mass)
        kin.inertia[b.name] = number(b.inertia)
        if kin.mass[b.name] <= 0 or kin.inertia[b.name] <= 0:
            raise b.where.error("mass and inertia must be positive")
        com = np.zeros(2) if b.com is None else np.array([number(b.com[0]), number(b.com[1])])
        kin.local[(b.name, "com")] = com
        kin.local[(b.name, "origin")] = np.zeros(2)
        for m, xy in b.markers:
            kin.local[(b.name, m)] = np.array([number(xy[0]), number(xy[1])])
    for e in spec.tree:
        if e.joint.startswith("<free>"):
            b = e.joint[6:]
            x, y, th = (xs[c] for c in (f"{b}_x", f"{b}_y", f"{b}_theta"))
            kin.pose[b] = (ca.vertcat(x, y), th, kin.local[(b, "com")])
            continue
        j = spec.joint(e.joint)
        known, new = (j.parent, j.child) if e.forward else (j.child, j.parent)
        r_known = kin.local_point(known, j.parent_point if e.forward else j.child_point)
        r_new = kin.local_point(new, j.child_point if e.forward else j.parent_point)
        th_known = kin.angle(known)
        sign = 1.0 if e.forward else -1.0
        offset = number(j.angle) if j.angle is not None else 0.0
        P = kin.world(known, r_known)
        if j.type == "revolute":
            th_new = th_known + sign * xs[j.name]
        elif j.type == "weld":
            th_new = th_known + sign * offset
        elif j.type == "prismatic":
            th_parent = th_known if e.forward else th_known - offset
            axis = ca.mtimes(rot(th_parent), ca.DM(kin._axis(j)))
            P = P + sign * xs[j.name] * axis
            th_new = th_known + sign * offset
        else:  # point_on_line, forward only
            axis = ca.mtimes(rot(th_known), ca.DM(kin._axis(j)))
            P = P + xs[f"{j.name}_s"] * axis
            th_new = th_known + xs[f"{j.name}_angle"]
        kin.pose[new] = (P, th_new, np.asarray(r_new, dtype=float))
    return kin
