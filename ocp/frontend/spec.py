"""Problem files -> validated, frozen :class:`ProblemSpec` (structure only; no CasADi yet).

Expressions stay text (:class:`Expr`, with the YAML position) until :mod:`ocp.model.compile` compiles
them; this stage checks keys, types, declarations and name clashes.
"""
from __future__ import annotations

import keyword
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import Where, did_you_mean
from .expr import RESERVED
from .yamlio import View, load_file, load_text, nfkc, same_name

if TYPE_CHECKING:   # the bodies form loads its parser only when a problem uses it
    from .multibody_spec import MultibodySpec

PROBLEM_KEYS = ("name", "source", "description", "parameters", "definitions", "states",
                "controls", "dynamics", "mechanics", "time", "path_constraints",
                "initial_constraints", "final_constraints", "objective", "outputs",
                "reference")
REFERENCE_KEYS = ("states", "controls", "costates", "source")
VARIABLE_KEYS = ("bounds", "initial", "final", "guess", "unit", "description")
CONTROL_KEYS = ("bounds", "guess", "unit", "description")
MECHANICS_KEYS = ("coordinates", "kinetic_energy", "mass_matrix", "potential_energy",
                  "constraints", "generalized_forces", "bodies", "joints", "actuators",
                  "gravity", "muscles")
MUSCLE_KEYS = ("length", "max_force", "activation", "excitation", "time_constant",
               "optimal_length", "max_velocity", "description")
TIME_KEYS = ("initial", "final", "bounds", "guess", "unit")
OBJECTIVE_KEYS = ("sense", "terminal", "running")


@dataclass(frozen=True)
class Expr:
    """An expression of the problem language as written (string or number) and where."""
    text: Any
    where: Where


@dataclass(frozen=True)
class Boundary:
    """An initial or final condition: ``free``, a fixed ``value`` or a ``range`` [lo, hi]."""
    kind: str  # "free" | "value" | "range"
    lo: Expr | None = None
    hi: Expr | None = None


FREE = Boundary("free")


@dataclass(frozen=True)
class Guess:
    """An initial guess: one expression (constant or of t), or a [start, end] line."""
    start: Expr
    end: Expr | None = None


@dataclass(frozen=True)
class Variable:
    """A declared state or control with bounds, boundary conditions, guess and unit."""
    name: str
    where: Where
    lower: Expr | None = None
    upper: Expr | None = None
    initial: Boundary = FREE
    final: Boundary = FREE
    guess: Guess | None = None
    unit: str = ""


@dataclass(frozen=True)
class TimeSpec:
    """Horizon [t0, tf]: tf fixed (``final`` expression) or free with bounds and guess."""
    where: Where
    initial: Expr | None
    final: Expr | None          # None means free
    lower: Expr | None = None
    upper: Expr | None = None
    guess: Expr | None = None
    unit: str = "s"

    @property
    def free(self) -> bool:
        return self.final is None


@dataclass(frozen=True)
class MechanicsSpec:
    """A Lagrangian system: coordinates q, T(q, qd) or M(q), V(q), Phi(q) = 0, and Q = B(q) u."""
    where: Where
    coordinates: tuple[str, ...]
    kinetic_energy: Expr | None
    mass_matrix: tuple[tuple[Expr, ...], ...] | None
    potential_energy: Expr | None
    constraints: tuple[tuple[str, Expr], ...]
    generalized_forces: tuple[tuple[str, Expr], ...]
    multibody: MultibodySpec | None = None
    muscles: tuple = ()            # (MuscleSpec, ...)

    @property
    def velocities(self) -> tuple[str, ...]:
        return tuple(f"{c}_dot" for c in self.coordinates)


@dataclass(frozen=True)
class MuscleSpec:
    """A muscle: path length l(q), force F = F_max a f_l(l) f_v(l_dot) along it, activation a
    a control in [0, 1] (or a state driven by an excitation control with a time constant)."""
    name: str
    where: Where
    length: Expr
    max_force: Expr
    activation: str
    excitation: str | None = None
    time_constant: Expr | None = None
    optimal_length: Expr | None = None
    max_velocity: Expr | None = None


@dataclass(frozen=True)
class ObjectiveSpec:
    """Bolza objective: ``terminal`` (of final values and tf) + integral of ``running``."""
    where: Where
    sense: str
    terminal: Expr | None
    running: Expr | None


@dataclass(frozen=True)
class ProblemSpec:
    """A validated problem file."""
    file: str
    name: str
    source: str
    parameters: tuple[tuple[str, Expr], ...]
    definitions: tuple[tuple[str, Expr], ...]
    states: tuple[Variable, ...]
    controls: tuple[Variable, ...]
    dynamics: tuple[tuple[str, Expr], ...]
    mechanics: MechanicsSpec | None
    time: TimeSpec
    path_constraints: tuple[tuple[str, Expr], ...]
    initial_constraints: tuple[tuple[str, Expr], ...]
    final_constraints: tuple[tuple[str, Expr], ...]
    objective: ObjectiveSpec
    outputs: tuple[tuple[str, Expr], ...] = ()
    reference: tuple = ()      # ((kind, name, Expr), ...): analytic solution as functions of t

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.states)

    @property
    def control_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.controls)


# --------------------------------------------------------------------------------------------
def _expr(v: View) -> Expr:
    value = v.value
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise v.error("expected an expression (a string or a number)")
    return Expr(value, v.where())


def _opt_expr(v: View) -> Expr | None:
    return None if v.value is None else _expr(v)


def _label(name, v: View, what: str) -> str:
    """A name outside the expression namespace (constraint, output, body, joint, marker),
    NFKC-normalised like the keys (:func:`ocp.frontend.yamlio.nfkc`)."""
    name = nfkc(name)
    if (not isinstance(name, str) or not name.isidentifier() or name.startswith("_")
            or keyword.iskeyword(name)):
        raise v.error(f"'{name}' is not a valid {what} name",
                      "names start with a letter and contain letters, digits and _")
    return name


def _identifier(name, v: View, what: str) -> str:
    """A name of the expression namespace, NFKC-normalised as Python's parser normalises the
    identifiers of the expressions (so a fullwidth or ligature spelling is the same name)."""
    name = nfkc(name)
    if (not isinstance(name, str) or not name.isidentifier() or name.startswith("_")
            or keyword.iskeyword(name) or name in ("True", "False", "None")):
        raise v.error(f"'{name}' is not a valid {what} name",
                      "names start with a letter, contain letters, digits and _, "
                      "and are not Python keywords")
    if name in RESERVED:
        raise v.error(f"'{name}' is reserved (a built-in function, constant, t or tf)")
    return name


def _named_exprs(v: View, what: str) -> tuple[tuple[str, Expr], ...]:
    if v.value is None:
        return ()
    check = _label if what in ("constraint", "output") else _identifier
    return tuple((check(k, kv, what), _expr(kv)) for k, kv in v.items())


def _pair(v: View) -> tuple[Expr | None, Expr | None]:
    val = v.value
    if not isinstance(val, list) or len(val) != 2:
        raise v.error("expected [lower, upper] (use null for no bound)")
    return _opt_expr(v[0]), _opt_expr(v[1])


def _boundary(v: View) -> Boundary:
    val = v.value
    if val is None or val == "free":
        return FREE
    if isinstance(val, list):
        lo, hi = _pair(v)
        return Boundary("range", lo, hi)
    e = _expr(v)
    return Boundary("value", e, e)


def _guess(v: View) -> Guess | None:
    val = v.value
    if val is None:
        return None
    if isinstance(val, list):
        if len(val) != 2:
            raise v.error("a guess list is [start, end] (a straight line in time)")
        return Guess(_expr(v[0]), _expr(v[1]))
    return Guess(_expr(v))


def _variable(name: str, v: View, control: bool) -> Variable:
    v.mapping(CONTROL_KEYS if control else VARIABLE_KEYS)
    name = _identifier(name, v, "control" if control else "state")
    lower = upper = None
    if v.has("bounds") and v.get("bounds") is not None:
        lower, upper = _pair(v["bounds"])
    unit = v["unit"].text() if v.get("unit") is not None else ""
    if v.has("description"):
        v["description"].text()
    return Variable(name, v.where(), lower, upper,
                    FREE if control else _boundary(v["initial"]) if v.has("initial") else FREE,
                    FREE if control else _boundary(v["final"]) if v.has("final") else FREE,
                    _guess(v["guess"]) if v.has("guess") else None, unit)


def _time(v: View) -> TimeSpec:
    if v.value is None:
        raise v.error("missing 'time'", "e.g. time: {final: 1} or "
                      "time: {final: free, bounds: [0.1, 10], guess: 1}")
    v.mapping(TIME_KEYS, required=("final",))
    final = v["final"]
    free = final.value == "free"
    lower = upper = None
    if v.has("bounds"):
        if not free:
            raise v["bounds"].error("bounds apply only to a free final time (final: free)")
        lower, upper = _pair(v["bounds"])
    if v.has("guess") and not free:
        raise v["guess"].error("a guess applies only to a free final time (final: free)")
    if free and not v.has("bounds"):
        raise v.error("a free final time needs bounds: [lower, upper]")
    unit = v["unit"].text() if v.has("unit") else "s"
    return TimeSpec(v.where(), _opt_expr(v["initial"]) if v.has("initial") else None,
                    None if free else _expr(final), lower, upper,
                    _opt_expr(v["guess"]) if v.has("guess") else None, unit)


def _time_missing(root: View):
    raise root.error("missing required key 'time'", "e.g. time: {final: 1} or "
                     "time: {final: free, bounds: [0.1, 10], guess: 1}")


def _xy(v: View, what: str) -> tuple[Expr, Expr]:
    val = v.value
    if not isinstance(val, list) or len(val) != 2 or any(x is None for x in val):
        raise v.error(f"a {what} is [x, y] (two expressions)")
    return _expr(v[0]), _expr(v[1])


def _bodies_mechanics(v: View) -> MechanicsSpec:
    from .multibody_spec import constraint_names, parse_multibody
    for k in ("kinetic_energy", "mass_matrix"):
        if v.has(k):
            raise v[k].error(f"'{k}' is derived from the bodies; remove it")
    mb = parse_multibody(v, v["coordinates"], _expr, _xy, _label)
    seen: dict = {}
    for j in mb.constraint_joints:
        for n in constraint_names(j):
            if n in seen:
                raise j.where.error(f"joint '{j.name}' generates constraint '{n}', as does "
                                    f"joint '{seen[n]}'", "rename one of the joints")
            seen[n] = j.name
    cons = _named_exprs(v["constraints"], "constraint") if v.has("constraints") else ()
    generated = {n for j in mb.constraint_joints for n in constraint_names(j)}
    for name, e in cons:
        if name in generated:
            raise e.where.error(f"constraint name '{name}' clashes with a joint constraint")
    forces = _named_exprs(v["generalized_forces"], "coordinate") if v.has(
        "generalized_forces") else ()
    for k, e in forces:
        if k not in mb.coordinates:
            raise v["generalized_forces"][k].error(
                f"'{k}' is not a coordinate", did_you_mean(k, mb.coordinates))
    return MechanicsSpec(v.where(), mb.coordinates, None, None,
                         _opt_expr(v["potential_energy"]) if v.has("potential_energy") else None,
                         cons, forces, mb, _muscles(v))


def _muscles(v: View) -> tuple:
    if not v.has("muscles"):
        return ()
    out = []
    for name, mv in v["muscles"].items():
        _label(name, mv, "muscle")
        mv.mapping(MUSCLE_KEYS, required=("length", "max_force", "activation"))
        act = _identifier(mv["activation"].text(), mv["activation"], "activation")
        exc = _identifier(mv["excitation"].text(), mv["excitation"], "excitation") \
            if mv.has("excitation") else None
        if exc and not mv.has("time_constant"):
            raise mv.error("a muscle driven by an excitation needs 'time_constant' (s)")
        opt = lambda k: _expr(mv[k]) if mv.has(k) else None  # noqa: E731
        out.append(MuscleSpec(name, mv.where(), _expr(mv["length"]), _expr(mv["max_force"]),
                              act, exc, opt("time_constant"), opt("optimal_length"),
                              opt("max_velocity")))
    return tuple(out)


def _mechanics(v: View) -> MechanicsSpec:
    v.mapping(MECHANICS_KEYS, required=("coordinates",))
    if v.has("bodies"):
        return _bodies_mechanics(v)
    for k in ("joints", "actuators", "gravity"):
        if v.has(k):
            raise v[k].error(f"'{k}' belongs to the bodies form (add 'bodies:')")
    coords_v = v["coordinates"]
    coords = tuple(_identifier(c.value, c, "coordinate") for c in coords_v.seq())
    if not coords:
        raise coords_v.error("at least one coordinate is needed")
    for i, c in enumerate(coords):
        if c in coords[:i]:
            first = coords.index(c)
            a, b = coords_v[first], coords_v[i]
            raise b.error("coordinates must be distinct" if a.value == b.value else
                          same_name(a.value, a.where().line, b.value, b.where().line))
    has_t, has_m = v.has("kinetic_energy"), v.has("mass_matrix")
    if has_t == has_m:
        raise v.error("give exactly one of 'kinetic_energy' and 'mass_matrix'")
    mass = None
    if has_m:
        rows = v["mass_matrix"].seq()
        if len(rows) != len(coords) or any(
                not isinstance(r.value, list) or len(r.value) != len(coords) for r in rows):
            raise v["mass_matrix"].error(
                f"mass_matrix must be {len(coords)} rows of {len(coords)} expressions")
        mass = tuple(tuple(_expr(c) for c in r.seq()) for r in rows)
    forces = _named_exprs(v["generalized_forces"], "coordinate") if v.has(
        "generalized_forces") else ()
    for k, e in forces:
        if k not in coords:
            raise v["generalized_forces"][k].error(
                f"'{k}' is not a coordinate", "generalized_forces has one entry per coordinate")
    return MechanicsSpec(
        v.where(), coords, _expr(v["kinetic_energy"]) if has_t else None, mass,
        _opt_expr(v["potential_energy"]) if v.has("potential_energy") else None,
        _named_exprs(v["constraints"], "constraint") if v.has("constraints") else (),
        forces, None, _muscles(v))


def _objective(v: View) -> ObjectiveSpec:
    v.mapping(OBJECTIVE_KEYS)
    sense = v["sense"].text(("minimize", "maximize")) if v.has("sense") else "minimize"
    term = _opt_expr(v["terminal"]) if v.has("terminal") else None
    run = _opt_expr(v["running"]) if v.has("running") else None
    if term is None and run is None:
        raise v.error("objective needs 'terminal', 'running' or both")
    return ObjectiveSpec(v.where(), sense, term, run)


def parse_problem(root: View) -> ProblemSpec:
    """Validate the structure of a problem document."""
    root.mapping(PROBLEM_KEYS, required=("name", "objective"))
    name = root["name"].text()
    source = root["source"].text() if root.get("source") is not None else ""
    if root.get("description") is not None:
        root["description"].text()
    mech = _mechanics(root["mechanics"]) if root.has("mechanics") else None
    states = tuple(_variable(k, sv, False) for k, sv in root["states"].items()) \
        if root.has("states") else ()
    controls = tuple(_variable(k, cv, True) for k, cv in root["controls"].items()) \
        if root.has("controls") else ()
    dynamics = _named_exprs(root["dynamics"], "state") if root.has("dynamics") else ()
    if not dynamics and mech is None:
        raise root.error("give the plant as 'dynamics' (an ODE) or 'mechanics' (a Lagrangian)")

    mech_states = set(mech.coordinates + mech.velocities) if mech else set()
    muscle_states = {mu.activation for mu in mech.muscles if mu.excitation} if mech else set()
    control_names = {c.name for c in controls}
    for mu in (mech.muscles if mech else ()):
        needed = mu.excitation or mu.activation
        if needed not in control_names:
            raise mu.where.error(f"muscle '{mu.name}': '{needed}' is not a declared control")
        if mu.excitation and mu.activation not in {s.name for s in states}:
            raise mu.where.error(f"muscle '{mu.name}': declare the activation state "
                                 f"'{mu.activation}' under states (its dynamics are derived)")
    dyn_names = {k for k, _ in dynamics}
    for k, e in dynamics:
        if k in mech_states:
            raise e.where.error(f"'{k}' is a mechanics state; its dynamics are derived")
        if k not in {s.name for s in states}:
            raise e.where.error(f"dynamics given for undeclared state '{k}'",
                                "declare it under 'states:'")
    for s in states:
        if s.name not in dyn_names and s.name not in mech_states | muscle_states:
            raise s.where.error(f"state '{s.name}' has no dynamics",
                                "add it under 'dynamics:'" + (
                                    " or name a coordinate / <coordinate>_dot" if mech else ""))
    if mech:  # mechanics states first (q, qd), then the others in the order declared
        declared = {s.name: s for s in states}
        mvars = tuple(declared.get(n) or Variable(n, mech.where)
                      for n in mech.coordinates + mech.velocities)
        states = mvars + tuple(s for s in states if s.name not in mech_states)
        for k, e in dynamics:
            if k in muscle_states:
                raise e.where.error(f"'{k}' is a muscle activation; its dynamics are derived")

    seen: dict[str, Where] = {}
    groups = [("parameter", [(k, e.where) for k, e in _named_exprs(root["parameters"], "parameter")]
               if root.has("parameters") else []),
              ("definition", [(k, e.where) for k, e in _named_exprs(root["definitions"], "definition")]
               if root.has("definitions") else []),
              ("state", [(s.name, s.where) for s in states]),
              ("control", [(c.name, c.where) for c in controls])]
    for what, names in groups:
        for n, w in names:
            if what in ("state", "control") and n.startswith("lam_"):
                raise w.error(f"{what} names may not start with 'lam_' (reserved for the "
                              "constraint multipliers in solution.npz)")
            if n in seen:
                raw = [root.tree.renamed.get(x.key, n) for x in (seen[n], w)]
                raise w.error(same_name(raw[0], seen[n].line, raw[1], w.line) if raw[0] != raw[1]
                              else f"{what} '{n}' clashes with a name declared at line "
                                   f"{seen[n].line}")
            seen[n] = w
    return ProblemSpec(
        file=root.tree.file, name=name, source=source,
        parameters=_named_exprs(root["parameters"], "parameter") if root.has("parameters") else (),
        definitions=_named_exprs(root["definitions"], "definition") if root.has("definitions") else (),
        states=states, controls=controls, dynamics=dynamics, mechanics=mech,
        time=_time(root["time"]) if root.has("time") else _time_missing(root),
        path_constraints=_named_exprs(root["path_constraints"], "constraint") if root.has(
            "path_constraints") else (),
        initial_constraints=_named_exprs(root["initial_constraints"], "constraint") if root.has(
            "initial_constraints") else (),
        final_constraints=_named_exprs(root["final_constraints"], "constraint") if root.has(
            "final_constraints") else (),
        objective=_objective(root["objective"]),
        outputs=_named_exprs(root["outputs"], "output") if root.has("outputs") else (),
        reference=_reference(root, states, controls))


def _reference(root: View, states, controls) -> tuple:
    """reference: {states|controls|costates: {name: expression of t, tf and parameters}}."""
    if not root.has("reference"):
        return ()
    v = root["reference"].mapping(REFERENCE_KEYS)
    known = {"states": {s.name for s in states}, "controls": {c.name for c in controls},
             "costates": {s.name for s in states}}
    out = []
    for kind in ("states", "controls", "costates"):
        if not v.has(kind):
            continue
        for name, ev in v[kind].items():
            if name not in known[kind]:
                raise ev.error(f"'{name}' is not a {kind[:-1]} of this problem",
                               did_you_mean(name, known[kind]))
            out.append((kind, name, _expr(ev)))
    return tuple(out)


def load_problem(path: str | Path) -> ProblemSpec:
    """Read, parse and validate a problem file."""
    return parse_problem(View(load_file(path)))


def problem_from_text(text: str, file: str = "<string>") -> ProblemSpec:
    """Parse a problem given as YAML text (for tests and notebooks)."""
    return parse_problem(View(load_text(text, file)))
