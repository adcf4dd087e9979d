"""The component graph (bodies as nodes, connectors as edges) and its validation.

Every problem found is reported at once, each located at the YAML that wrote it.
"""
from __future__ import annotations

import networkx as nx

from ..components.bodies import Gear
from ..components.mesh import Mesh
from ..components.rolling_bearing import RollingBearing
from ..components.support import Bearing, Shaft
from ..errors import SpecError, SpecErrors
from ..input.suggest import did_you_mean
from .layout import GROUND


def build_graph(spec, connectors=None) -> nx.MultiGraph:
    g = nx.MultiGraph(name=spec.name)
    g.add_node(GROUND, kind="Ground")
    for name, body in spec.bodies.items():
        g.add_node(name, kind=body.kind, dofs=body.dofs)
    for name, con in (spec.connectors if connectors is None else connectors).items():
        a, b = con.ports
        g.add_edge(a, b, key=name, kind=con.type_name)
    return g


def _err(spec, name, key, message):
    """A SpecError at `key` of the component's mapping, or at its name when key is None."""
    where = spec.where.get(name)
    if key is None and name in spec.name_where:
        return SpecError(message, *spec.name_where[name])
    if where is None:
        return SpecError(message, spec.file, None, f"{name}.{key}" if key else name)
    if key and key in where:
        return where.error(key, message)
    return where.error_here(f"{key}: {message}" if key else message)


def validate(spec, errors: list | None = None) -> nx.MultiGraph:
    """The component graph; every problem found (and those in `errors`) raised together."""
    errors = [] if errors is None else errors
    bodies = spec.bodies
    valid = {}
    for name, con in spec.connectors.items():
        port_keys = ("body", "other") if isinstance(con, (Bearing, RollingBearing)) else ("between", "between")
        bad = False
        for port, key in zip(con.ports, port_keys):
            if port != GROUND and port not in bodies:
                bad = True
                if port in spec.failed:
                    continue  # its own error is reported already
                hint = did_you_mean(port, bodies)
                errors.append(_err(spec, name, key, f"unknown body {port!r}{hint}"))
        if bad:
            continue
        valid[name] = con
        errors += _check_connector(spec, name, con)
    for name, ld in spec.loads.items():
        if ld.body not in bodies:
            if ld.body not in spec.failed:
                errors.append(_err(spec, name, "body", f"unknown body {ld.body!r}"))
        elif "theta" not in bodies[ld.body].dofs:
            errors.append(_err(spec, name, "body", f"body {ld.body!r} has no theta DOF for a torque"))
    for name, body in bodies.items():
        if body.eccentricity and body.frame is not None:
            errors.append(_err(spec, name, "eccentricity", "unbalance is modelled for bodies in fixed axes only"))
    if spec.input_speed is not None and spec.input_speed[0] not in bodies and spec.input_speed[0] not in spec.failed:
        errors.append(spec.where["<speed>"].error("body", f"unknown body {spec.input_speed[0]!r}"))
    g = build_graph(spec, valid)
    connected = {p for con in spec.connectors.values() for p in con.ports}  # incl. connectors that failed checks
    for name in bodies:
        if g.degree(name) == 0 and name not in connected and name not in spec.failed_ports:
            errors.append(_err(spec, name, None, "body is connected to nothing"))
    if errors:
        raise SpecErrors(errors)
    return g


def _check_connector(spec, name, con):
    bodies = spec.bodies
    out = []
    if isinstance(con, Mesh):
        gi, gj = bodies[con.gear_i], bodies[con.gear_j]
        for b in (gi, gj):
            if not isinstance(b, Gear):
                out.append(_err(spec, name, "between", f"{b.name!r} is a {b.kind}, not a gear"))
        if out:
            return out
        if gi.internal and not gj.internal:
            con.gear_i, con.gear_j = con.gear_j, con.gear_i  # the ring is always gear j
            gi, gj = gj, gi
        if gi.internal:
            out.append(_err(spec, name, "between", "two internal gears cannot mesh"))
        if gi.frame != gj.frame:
            out.append(_err(spec, name, "between", f"{gi.name!r} and {gj.name!r} are in different frames"))
        if abs(gi.transverse_pressure_angle - gj.transverse_pressure_angle) > 1e-9:
            out.append(_err(spec, name, "between", "the gears' pressure or helix angles differ"))
        if gi.teeth and gj.teeth and abs(gi.module - gj.module) > 1e-12:
            out.append(_err(spec, name, "between", "the gears' modules differ"))
        if gi.hand_sign or gj.hand_sign:
            same = gi.hand_sign == gj.hand_sign
            if gj.internal != same:
                need = "the same hand" if gj.internal else "opposite hands"
                out.append(_err(spec, name, "between", f"a helical {'internal' if gj.internal else 'external'} mesh needs {need}"))
        if not any(d in b.dofs for b in (gi, gj) for d in ("x", "y", "z", "theta")):
            out.append(_err(spec, name, "between", "neither gear has a DOF"))
        if con.varying == "rectangular" and not (gi.teeth and gj.teeth):
            out.append(_err(spec, name, "varying_stiffness", "a rectangular wave needs the teeth counts"))
        if con.stiffness is None and (gi.face_width is None or gj.face_width is None or not (gi.teeth and gj.teeth)):
            out.append(_err(spec, name, "stiffness", "give the mesh stiffness, or teeth and face widths for ISO 6336"))
    elif isinstance(con, Bearing):
        inner = bodies[con.body]
        for d in con.dofs:
            if d not in inner.dofs:
                out.append(_err(spec, name, "stiffness", f"a bearing on {d} but {con.body!r} has no {d} DOF"))
        if con.other != GROUND:
            other = bodies[con.other]
            if other.frame != inner.frame:
                out.append(_err(spec, name, "other", f"{con.body!r} and {con.other!r} are in different frames"))
        elif inner.frame is not None and any(d in con.dofs for d in ("x", "y")):
            for table in (con.stiffness, con.damping):
                if table.get("x", 0.0) != table.get("y", 0.0):
                    out.append(_err(spec, name, "stiffness", "a support to ground of a body in a rotating frame "
                                                              "must be isotropic in x and y"))
                    break
    elif isinstance(con, RollingBearing):
        inner = bodies[con.body]
        if "x" not in inner.dofs:
            out.append(_err(spec, name, "body", f"a rolling bearing needs x and y DOFs, {con.body!r} has none"))
        if con.contact_angle and "z" not in inner.dofs:
            out.append(_err(spec, name, "contact_angle", f"an angular-contact bearing needs a z DOF on {con.body!r}"))
        if con.other != GROUND and bodies[con.other].frame != inner.frame:
            out.append(_err(spec, name, "other", f"{con.body!r} and {con.other!r} are in different frames"))
    elif isinstance(con, Shaft):
        for b in con.ports:
            if "theta" not in bodies[b].dofs:
                out.append(_err(spec, name, "between", f"{b!r} has no theta DOF for a shaft"))
    return out
