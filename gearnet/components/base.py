"""The component contract: bodies, connectors and loads, each one type in its own file.

A concrete type declares, on its class:
- `type_name` (the YAML `type:`), `summary` (one line for docs/components.md) and `schema`
  (every YAML key as an input.params.Param: quantity and unit, default, check); `nested` gives
  the schema of a key whose value is a mapping of its own (a mesh's `transmission_error`);
- `from_spec(name, spec, errors, **given)`: the object from its located YAML mapping, every
  problem appended to `errors` (None if it cannot be built);
- what the assembly asks of it (see Body, Connector and Load below): ports and the DOFs it needs,
  speed constraints, characteristic frequencies, how it lowers to kernel arrays, its post-pass
  channels, its tangent for the static solve and modal analysis, and what a sink needs to show it;
- `channels` (or `channel_specs(self)`): the channels it adds to a run, each a ChannelSpec (name,
  SI unit, kind, where the post-pass puts it, what fatigue does with it; gearnet.components.
  channel_spec). The catalogue, the outputs' units, fatigue and the recording read them alone.

Types register themselves by name when their class is defined; the contract is checked then, so a
broken component fails at import (a connector with a post-pass that declares no channels, a
declaration of an unknown kind or the wrong unit). A post-pass channel that no item declares is an
error naming its type when a run computes it (gearnet.analysis.simulate.make_results).
`registry(role)` lists them: parse, graph, lowering, the static solve, the post-pass,
docs/components.md and `gearnet schema` all read the registry.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..errors import SpecErrors
from ..input.assumed import ASSUMED_KEY, check_assumed
from ..input.params import read_params
from ..input.yamlio import LocatedMap, located_from_python
from ..layout import GROUND
from ..output.channel_spec import ChannelSpec

ROLES = ("body", "connector", "load")
_REGISTRY: dict = {role: {} for role in ROLES}


@dataclass(frozen=True)
class SinkHint:
    """How a sink shows a component: its display group (`staged`: in its planetary stage's group
    when it has one), the unit of its post-pass channels, and how the schematic draws it: a body as
    "gear", "ring", "carrier" or "disc"; a connector as "mesh" (it places its gears), "link"
    (a line between its ports, a torque channel) or "none". `display`: {kind: unit} the recording
    shows its channels of that kind in, where not the kind's default (channel_spec.KINDS);
    `color`: (r, g, b) of its channels' series in the recording (None: the palette's)."""

    group: str = ""
    unit: str = ""
    schematic: str = "none"
    staged: bool = True
    display: dict = field(default_factory=dict)
    color: tuple | None = None


def registry(role: str) -> dict:
    """{type_name: class} of the registered types of one role, in registration order."""
    return dict(_REGISTRY[role])


def unregister(role: str, type_name: str) -> type:
    """Take a registered type out of the registry (a test's own type, once the test is done)."""
    return _REGISTRY[role].pop(type_name)


class Component:
    """Base of every component type (abstract: no `type_name`)."""

    role: ClassVar[str] = ""
    type_name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    schema: ClassVar[dict] = {}
    nested: ClassVar[dict] = {}  # {key: schema} of keys whose value is a mapping of its own (docs, JSON Schema)
    sink: ClassVar[SinkHint] = SinkHint()
    channels: ClassVar[tuple] = ()  # ChannelSpec of every item (channel_specs where they depend on the item)
    optional_channels: ClassVar[tuple] = ()  # ChannelSpec that channel_specs adds for some items only (docs list them)
    name: str

    _REQUIRED: ClassVar[tuple] = ("from_spec",)

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        type_name = cls.__dict__.get("type_name")
        if not type_name:
            return  # an abstract base or a helper class
        problems = [f"needs a {attr}" for attr in ("role", "summary") if not getattr(cls, attr)]
        problems += [f"does not define {m}" for m in cls._REQUIRED if getattr(cls, m, None) is None]
        if cls.role not in ROLES:
            problems.append(f"role {cls.role!r} is not one of {ROLES}")
        elif type_name in _REGISTRY[cls.role] and _REGISTRY[cls.role][type_name] is not cls:
            problems.append(f"{cls.role} type {type_name!r} is registered already "
                            f"({_REGISTRY[cls.role][type_name].__module__})")
        problems += cls._channel_problems()
        if problems:
            raise TypeError(f"component {cls.__module__}.{cls.__qualname__}: " + "; ".join(problems))
        _REGISTRY[cls.role][type_name] = cls

    @classmethod
    def _channel_problems(cls) -> list:
        out = [p for c in tuple(cls.channels) + tuple(cls.optional_channels) for p in
               (c.problems() if isinstance(c, ChannelSpec) else [f"channel {c!r} is not a ChannelSpec"])]
        makes = getattr(cls, "kernel_block", None) is not None or "derived_channels" in _own(cls, Connector)
        declares = bool(cls.channels) or "channel_specs" in _own(cls, Component)
        if makes and not declares:
            out.append("has a post-pass but declares no channels (`channels` or `channel_specs`)")
        return out

    def channel_specs(self) -> tuple:
        """The ChannelSpec of this item's channels (the class's `channels`; override where they
        depend on the item)."""
        return tuple(self.channels)

    @classmethod
    def read(cls, spec: LocatedMap, errors: list, ignore=("type", "part")) -> dict | None:
        """SI values of the class's schema from `spec`; None (problems in `errors`) if any is bad.
        Every type takes `assumed:` (gearnet.input.assumed), checked against its schema here."""
        n_err = len(errors)
        p = read_params(spec, cls.schema, errors, ignore=(*ignore, ASSUMED_KEY))
        check_assumed(spec, cls.schema, errors, cls.nested, cls.type_name)
        return None if len(errors) > n_err else p

    @classmethod
    def build(cls, name: str, spec, **given):
        """One component on its own, from a YAML-like dict (units allowed) or a located mapping:
        for unit tests and scripts. Raises SpecErrors with every problem."""
        if not isinstance(spec, LocatedMap):
            spec = located_from_python(dict(spec), f"<{cls.type_name} {name}>")
        errors: list = []
        obj = cls.from_spec(name, spec, errors, **given)
        if errors or obj is None:
            raise SpecErrors(errors or [spec.error_here("could not be built")])
        return obj

    @classmethod
    def from_spec(cls, name, spec, errors, **given):
        raise NotImplementedError


@dataclass
class Group:
    """The lowered items of one connector type in a compiled model."""

    cls: type
    names: list
    items: list
    rows: object = None  # dense rows (k * len(items), n) of the items' relative displacements
    data: dict = None  # type-specific lowered values (the kernel arrays are in KernelData)


@dataclass
class PostPass:
    """Derived channels of one connector type at the output samples."""

    meshes: tuple | None = None  # (names, force (samples, k), deflection (samples, k)): gear meshes
    supports: dict = None  # name -> (force (samples, dofs) on the connector's first body, dof names)
    channels: dict = None  # name -> (samples,) other signals


class Connector(Component):
    """Base of the connector types: joins two ports (bodies, or ground where allowed).

    Linear connectors (kernel_block None) give `matrices(layout)` -> (B, Kb, Cb): d = B q and the
    generalised force -B^T (Kb B q + Cb B v); they are folded into K and C once.
    Nonlinear connectors name their kernel block (a module in gearnet.kernel.schema.BLOCKS) and give
    the class methods `lower_block`, `tangent`, `post_pass` (and optionally `contact_stiffness`,
    `open_floor`, `mean_arrays`, `static_loads`).
    """

    role = "connector"
    port_keys: ClassVar[tuple] = ("between", "between")  # the YAML key that names each port
    grounded: ClassVar[tuple] = (False, False)  # which port may be ground
    port_dofs: ClassVar[tuple] = ()  # DOF types each port body must have (any one of them)
    kernel_block: ClassVar[str | None] = None
    # passes torque from one body to the next (a shaft): its theta column is presented in the
    # direction of power flow (gearnet.analysis.power_flow), not as the torque on its first body
    transmits_torque: ClassVar[bool] = False
    _REQUIRED = ("from_spec", "ports")

    @property
    def ports(self) -> tuple:
        raise NotImplementedError

    # --- assembly ---------------------------------------------------------------------------
    def check(self, bodies: dict) -> list:
        """[(yaml key, message)] of problems that need the port bodies (the ports exist)."""
        return []

    def speed_constraint(self, bodies: dict) -> dict | None:
        """{body: c} with sum c Omega_body = 0 on the nominal speeds, or None (no constraint)."""
        return None

    def couples_axially(self, bodies: dict) -> bool:
        """Whether the connector acts on its bodies' z (a helical mesh, an axial bearing): a
        planetary member that nothing couples axially gets no z DOF (gearnet.assembly.planetary)."""
        return False

    def couples_tilt(self, bodies: dict, body: str) -> bool:
        """Whether the connector acts on `body`'s tilts (rx, ry): a tilting stiffness, a force off
        the body's reference plane, a helical mesh's axial force at the pitch radius. A body that
        tilts with nothing coupling it is warned of (gearnet.assembly.planetary.warn_free_tilt)."""
        return False

    def centre_offset(self, bodies: dict):
        """Nominal centre of port b minus that of port a in the inertial plane (a 2-vector), for
        connectors that fix where their bodies sit relative to each other; None otherwise."""
        return None

    def frequencies(self, layout) -> dict:
        """Characteristic frequencies {suffix: Hz}, named `<connector>.<suffix>`."""
        return {}

    # --- linear connectors --------------------------------------------------------------------
    @property
    def support_dofs(self) -> list:
        """Names of the rows of B (the post-pass channels of a linear connector)."""
        return []

    def matrices(self, layout):
        return None

    def frame_stiffness(self, layout) -> list:
        """[(i, j, value)] added to K: terms of a damper seen from a rotating frame."""
        return []

    def derived_channels(self, d, d_rate) -> dict:
        """{channel name: (samples,)} of a linear connector's own channels (declared in `channels`)
        from its relative displacements d = q B^T and their rates (samples, rows of B)."""
        return {}

    def inertia_matrices(self, layout):
        """(P, M_e, G_e) of a connector with mass of its own (a beam element): q_e = P q, and
        M += P^T M_e P, G += Omega P^T G_e P (G_e per unit speed, Omega its first body's nominal
        speed); None: massless (every other connector)."""
        return None

    def radial_stiffness(self) -> float | None:
        """The stiffness with which a bearing holds its body (a planet) on a turning carrier
        against the centrifugal load (inf: a contact law); None for connectors that hold nothing."""
        return None

    # --- nonlinear connectors (classmethods over all items of the type) ----------------------
    @classmethod
    def lower_block(cls, items: list, layout, choices: dict) -> tuple:
        """(kernel arrays {name: array}, Group) of the items; `choices` per item (a mesh's flank)."""
        raise NotImplementedError

    @classmethod
    def mean_arrays(cls, kernel) -> dict:
        """Kernel arrays replaced for the mean (static) conditions."""
        return {}

    @classmethod
    def tangent(cls, cm, group: Group, q, t=0.0):
        """-df/dq of the items at q (n x n), mean conditions."""
        raise NotImplementedError

    @classmethod
    def damping(cls, cm, group: Group):
        """The items' viscous damping (n x n) linearised with every contact closed (modal damping)."""
        return 0.0

    @classmethod
    def contact_stiffness(cls, cm, group: Group):
        """Stiffness (n x n) with every contact closed: what the loaded drivetrain resists with."""
        return 0.0

    @classmethod
    def open_floor(cls, cm, group: Group, q, floor):
        """A small stiffness (n x n) on contacts that are open at q, so that Newton can start."""
        return 0.0

    @classmethod
    def static_loads(cls, cm, group: Group, q) -> dict:
        """{'mesh_force' or 'support_force': {name: value}} at the static state q."""
        return {}

    @classmethod
    def post_pass(cls, cm, group: Group, times, Y, recorded=None) -> PostPass:
        """The type's channels at the output samples (times, Y = [q, v] rows). `recorded`: what the
        integrator kept of them for this type's kernel block (gearnet.kernel.rk4: the rolling
        bearings' channels), or None: compute everything from the states."""
        raise NotImplementedError

    # --- choices resolved from the static load --------------------------------------------------
    def initial_choice(self, bodies):
        """A lowering choice the static load may revise (a mesh's loaded flank); None: no choice."""
        return None

    def revised_choice(self, choice, static_loads: dict):
        """The choice after a static solve, given the type's static_loads."""
        return choice


class Load(Component):
    """Base of the load types: an external load on one body (a causal input), a torque on its theta
    and, for a located load, forces and moments on its other DOFs.

    A load type gives `lowered(speed)` -> LoadPart (gearnet.components.load_part): its mean torque at
    its body's nominal speed and the load laws (gearnet.components.load_laws) whose sum it applies;
    the laws are its kernel blocks, its static torque and its post-pass channel. A located load's
    part adds `forces`: laws along the force and moment components at a point of its body's axis
    (a rotor's weight, thrust and bending moments), lowered onto the body's DOFs through that
    point's rows. A `balance` load (balance True) gives `balanced(mean, speed, series)` instead
    (gearnet.assembly.lower_loads).
    """

    role = "load"
    body: str
    balance: ClassVar[bool] = False  # resolved by power from the other loads
    follows_curve: ClassVar[bool] = False  # a generator law taken from a wind torque's operating curve
    _REQUIRED = ("from_spec", "lowered")

    def check(self, bodies: dict, loads: dict) -> list:
        """[(yaml key, message)] of problems that need its body (which exists) and the other loads
        ({name: load}); a torque needs its body's theta."""
        if "theta" not in bodies[self.body].dofs:
            return [("body", f"body {self.body!r} has no theta DOF for a torque")]
        return []

    def held_at_rest(self, part) -> "Load":
        """The load held at its static value (t = 0) given its LoadPart: a Campbell diagram's held
        operating loads. A torque is held as a Torque by gearnet.design.campbell; a located load
        without a torque gives itself with its varying sources at t = 0."""
        return self

    def lowered_in(self, speed: float, loads: dict, gravity: float):
        """The LoadPart among the model's loads ({name: load}) under its gravity (m/s^2, 0 when off):
        what lowering calls; a load that needs neither is its `lowered(speed)`."""
        return self.lowered(speed)


def _own(cls, base) -> set:
    """Names defined by cls or a class between it and `base` (not by base itself)."""
    return {k for c in cls.__mro__ if c is not base and issubclass(c, base) for k in vars(c)}


def between_ports(spec, errors):
    """(a, b) of a two-body connector's `between: [a, b]`, or None (the problem in errors)."""
    pair = spec.get("between")
    if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(p, str) for p in pair)):
        errors.append(spec.error("between" if "between" in spec else "type", "needs between: [body_a, body_b]"))
        return None
    if GROUND in pair:
        errors.append(spec.error("between", f"joins two bodies; {GROUND!r} is not a body"))
        return None
    return tuple(pair)


def pack_rows(rows: list, n: int):
    """Rows {index: coefficient} -> (indices, weights) padded to the longest row, and the dense rows.
    A kernel block loops over the padded slots (at most x, y, z, theta of two bodies)."""
    slots = max((len(r) for r in rows), default=1) or 1
    dof = np.zeros((len(rows), slots), dtype=np.int64)
    w = np.zeros((len(rows), slots))
    dense = np.zeros((len(rows), n))
    for r, row in enumerate(rows):
        for slot, (i, v) in enumerate(sorted(row.items())):
            dof[r, slot], w[r, slot] = i, v
            dense[r, i] = v
    return dof, w, dense
