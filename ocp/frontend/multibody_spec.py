"""Planar multibody descriptions (``mechanics: bodies: / joints:``) -> validated structure.

Structure only (no CasADi): bodies with mass, centre of mass, inertia and markers; joints
(revolute, prismatic, weld, point_on_line) to ``ground`` or between bodies; the spanning tree
for relative coordinates (joints in the order written; ``cut: true`` forces a loop closure);
and the generated coordinate and constraint names.

Coordinates: ``relative`` -> one per tree joint (revolute: the angle theta_child - theta_parent,
named after the joint; prismatic: the slide; point_on_line: <joint>_s and <joint>_angle),
<body>_x, <body>_y, <body>_theta for a body not connected to ground; every joint off the tree
becomes holonomic constraints. ``absolute`` -> <body>_x, <body>_y (world position of the centre
of mass) and <body>_theta for every body; every joint is a constraint; M is constant diagonal.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import Where, did_you_mean
from .yamlio import View, nfkc

JOINT_TYPES = ("revolute", "prismatic", "weld", "point_on_line")
BODY_KEYS = ("mass", "com", "inertia", "markers", "description")
JOINT_KEYS = ("type", "parent", "child", "parent_point", "child_point", "axis", "angle", "cut",
              "description")
BUILTIN_MARKERS = ("origin", "com")
GROUND = "ground"


@dataclass(frozen=True)
class PointRef:
    """A point on a body: a marker name, or body-frame coordinates (expressions) ``xy``."""
    where: Where
    marker: str | None = None
    xy: tuple | None = None        # (Expr, Expr)


@dataclass(frozen=True)
class BodySpec:
    """A rigid body: mass, centre of mass and markers in the body frame, inertia about the com."""
    name: str
    where: Where
    mass: object                   # Expr
    com: tuple                     # (Expr, Expr)
    inertia: object                # Expr
    markers: tuple                 # ((name, (Expr, Expr)), ...)


@dataclass(frozen=True)
class JointSpec:
    """A joint between ``parent`` and ``child`` (either may be ground)."""
    name: str
    where: Where
    type: str
    parent: str
    child: str
    parent_point: PointRef
    child_point: PointRef
    axis: tuple | None             # (Expr, Expr) in the parent frame (prismatic, point_on_line)
    angle: object | None           # Expr: weld / prismatic relative angle (default 0)
    cut: bool = False


@dataclass(frozen=True)
class TreeEdge:
    """A tree joint; ``forward`` when the parent's pose is known first (else the child's)."""
    joint: str
    forward: bool


@dataclass(frozen=True)
class MultibodySpec:
    """A planar mechanism with its coordinate choice, tree, and generated names."""
    where: Where
    mode: str                      # "relative" | "absolute"
    gravity: tuple                 # (Expr, Expr)
    ground_markers: tuple          # ((name, (Expr, Expr)), ...)
    bodies: tuple                  # (BodySpec, ...)
    joints: tuple                  # (JointSpec, ...)
    actuators: tuple               # ((joint name, Expr), ...)
    tree: tuple                    # (TreeEdge, ...) in evaluation order
    floating: tuple                # bodies given free (x, y, theta) coordinates in relative mode
    coordinates: tuple             # generated coordinate names
    constraint_joints: tuple       # joints that become holonomic constraints

    def body(self, name: str) -> BodySpec:
        return next(b for b in self.bodies if b.name == name)

    def joint(self, name: str) -> JointSpec:
        return next(j for j in self.joints if j.name == name)


def constraint_names(j: JointSpec) -> tuple[str, ...]:
    """Names of the scalar constraints a joint contributes when it is a constraint."""
    return {"revolute": (f"{j.name}_x", f"{j.name}_y"),
            "prismatic": (f"{j.name}_normal", f"{j.name}_angle"),
            "weld": (f"{j.name}_x", f"{j.name}_y", f"{j.name}_angle"),
            "point_on_line": (j.name,)}[j.type]


def tree_coordinates(j: JointSpec) -> tuple[str, ...]:
    """Names of the coordinates a tree joint contributes in relative mode."""
    return {"revolute": (j.name,), "prismatic": (j.name,), "weld": (),
            "point_on_line": (f"{j.name}_s", f"{j.name}_angle")}[j.type]


def body_coordinates(name: str) -> tuple[str, ...]:
    return (f"{name}_x", f"{name}_y", f"{name}_theta")


def parse_multibody(v: View, mode_view: View, expr, pair, identifier) -> MultibodySpec:
    """Validate ``mechanics:`` in the bodies form. ``expr``/``pair``/``identifier`` are the
    problem parser's helpers (so both forms share one notion of expression and name)."""
    mode = mode_view.text(("relative", "absolute"))
    gravity = pair(v["gravity"], "gravity") if v.has("gravity") else None
    bodies, ground_markers = [], ()
    for name, bv in v["bodies"].items():
        if name == GROUND:
            bv.mapping(("markers", "description"))
            ground_markers = _markers(bv, expr, pair, identifier)
            continue
        identifier(name, bv, "body")
        bv.mapping(BODY_KEYS, required=("mass", "inertia"))
        com = pair(bv["com"], "com") if bv.has("com") else None
        bodies.append(BodySpec(name, bv.where(), expr(bv["mass"]), com, expr(bv["inertia"]),
                               _markers(bv, expr, pair, identifier)))
    if not bodies:
        raise v["bodies"].error("at least one body (besides ground) is needed")
    names = {b.name for b in bodies} | {GROUND}
    markers = {b.name: {m for m, _ in b.markers} | set(BUILTIN_MARKERS) for b in bodies}
    markers[GROUND] = {m for m, _ in ground_markers} | {"origin"}

    joints = []
    if not v.has("joints"):
        raise v.error("the bodies form needs 'joints' (at least one body must be connected)")
    for name, jv in v["joints"].items():
        identifier(name, jv, "joint")
        jv.mapping(JOINT_KEYS, required=("type", "parent", "child"))
        jtype = jv["type"].text(JOINT_TYPES)
        ends = []
        for end in ("parent", "child"):
            b = nfkc(jv[end].text())   # names as values are normalised like the keys
            if b not in names:
                raise jv[end].error(f"unknown body '{b}'", did_you_mean(b, names))
            ends.append(b)
        if ends[0] == ends[1]:
            raise jv.error("a joint connects two different bodies")
        pts = []
        for end, b in zip(("parent_point", "child_point"), ends):
            pts.append(_point(jv[end], b, markers[b], pair) if jv.has(end)
                       else PointRef(jv.where(), marker="origin"))
        axis = pair(jv["axis"], "axis") if jv.has("axis") else None
        if jtype in ("prismatic", "point_on_line") and axis is None:
            raise jv.error(f"a {jtype} joint needs 'axis' (a direction in the parent frame)")
        if jtype in ("revolute", "weld") and axis is not None:
            raise jv["axis"].error(f"a {jtype} joint has no axis")
        angle = expr(jv["angle"]) if jv.has("angle") else None
        if angle is not None and jtype not in ("weld", "prismatic"):
            raise jv["angle"].error("'angle' applies to weld and prismatic joints")
        cut = jv["cut"].boolean() if jv.has("cut") else False
        joints.append(JointSpec(name, jv.where(), jtype, ends[0], ends[1], pts[0], pts[1],
                                axis, angle, cut))

    actuators = ()
    if v.has("actuators"):
        acts = []
        jnames = {j.name: j for j in joints}
        for name, av in v["actuators"].items():
            if name not in jnames:
                raise av.error(f"'{name}' is not a joint", did_you_mean(name, jnames))
            if jnames[name].type not in ("revolute", "prismatic"):
                raise av.error("actuators drive revolute (torque) or prismatic (force) joints")
            acts.append((name, expr(av)))
        actuators = tuple(acts)

    tree, floating = _spanning_tree(joints, [b.name for b in bodies], mode)
    if mode == "absolute":
        coords = tuple(c for b in bodies for c in body_coordinates(b.name))
        cons = tuple(joints)
    else:
        tree_names = {e.joint for e in tree}
        coords = []
        for e in tree:
            if e.joint.startswith("<free>"):
                coords += body_coordinates(e.joint[6:])
            else:
                coords += tree_coordinates(next(j for j in joints if j.name == e.joint))
        coords = tuple(coords)
        cons = tuple(j for j in joints if j.name not in tree_names)
    return MultibodySpec(v.where(), mode, gravity, ground_markers, tuple(bodies), tuple(joints),
                         actuators, tuple(tree), tuple(floating), coords, cons)


def _markers(bv: View, expr, pair, identifier) -> tuple:
    if not bv.has("markers"):
        return ()
    out = []
    for m, mv in bv["markers"].items():
        identifier(m, mv, "marker")
        if m in BUILTIN_MARKERS:
            raise mv.error(f"'{m}' is a built-in marker of every body")
        out.append((m, pair(mv, "marker")))
    return tuple(out)


def _point(pv: View, body: str, markers: set, pair) -> PointRef:
    val = nfkc(pv.value)
    if isinstance(val, str):
        if val not in markers:
            raise pv.error(f"body '{body}' has no marker '{val}'", did_you_mean(val, markers))
        return PointRef(pv.where(), marker=val)
    return PointRef(pv.where(), xy=pair(pv, "point"))


def _spanning_tree(joints, bodies, mode):
    """Tree joints in evaluation order (joints in the order written, each tree joint adding a
    body whose pose follows from an already known one); a body left unreached gets a free
    (x, y, theta) 'joint' to ground. In absolute mode every body is free."""
    if mode == "absolute":
        return [TreeEdge(f"<free>{b}", True) for b in bodies], list(bodies)
    known, tree, floating = {GROUND}, [], []
    remaining = [j for j in joints if not j.cut]
    while len(known) < len(bodies) + 1:
        progress = False
        for j in list(remaining):
            if j.parent in known and j.child not in known:
                tree.append(TreeEdge(j.name, True))
                known.add(j.child)
            elif j.child in known and j.parent not in known:
                if j.type == "point_on_line":
                    continue  # only traversed from the line body to the point body
                tree.append(TreeEdge(j.name, False))
                known.add(j.parent)
            else:
                continue
            remaining.remove(j)
            progress = True
        if not progress:
            b = next(b for b in bodies if b not in known)
            tree.append(TreeEdge(f"<free>{b}", True))
            floating.append(b)
            known.add(b)
    return tree, floating
