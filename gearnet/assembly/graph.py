"""The component graph (bodies as nodes, connectors as edges) and its validation.

Every problem found is reported at once, each located at the YAML that wrote it.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import SpecError, SpecErrors
from ..input.suggest import did_you_mean
from ..input.units import shown
from ..layout import GROUND

if TYPE_CHECKING:
    import networkx as nx


def build_graph(spec, connectors=None) -> nx.MultiGraph:
    """Bodies (and the ground) as nodes, connectors as edges keyed by name (networkx: imported here,
    for the Rerun schematic and the model info, not for every load)."""
    import networkx as nx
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


def validate(spec, errors: list | None = None) -> None:
    """Every problem of the component graph found (and those in `errors`) raised together
    (SpecErrors); build_graph then joins all the connectors."""
    errors = [] if errors is None else errors
    bodies = spec.bodies
    valid = {}
    for name, con in spec.connectors.items():
        bad = False
        for port, key, grounded in zip(con.ports, con.port_keys, con.grounded):
            if port == GROUND and not grounded:
                bad = True
                errors.append(_err(spec, name, key, f"a {con.type_name} joins bodies; {GROUND!r} is not a body"))
            elif port != GROUND and port not in bodies:
                bad = True
                if port in spec.failed:
                    continue  # its own error is reported already
                hint = did_you_mean(port, bodies)
                errors.append(_err(spec, name, key, f"unknown body {shown(port)!r}{hint}"))
        if bad:
            continue
        if con.ports[0] == con.ports[1]:
            errors.append(_err(spec, name, con.port_keys[1], f"joins {con.ports[0]!r} to itself"))
            continue
        valid[name] = con
        errors += [_err(spec, name, key, message) for key, message in con.check(bodies)]
    for name, ld in spec.loads.items():
        if ld.body not in bodies:
            if ld.body not in spec.failed:
                errors.append(_err(spec, name, "body", f"unknown body {shown(ld.body)!r}"))
        else:
            errors += [_err(spec, name, key, message) for key, message in ld.check(bodies, spec.loads)]
    for name, body in bodies.items():
        if body.eccentricity and body.frame is not None:
            errors.append(_err(spec, name, "eccentricity", "unbalance is modelled for bodies in fixed axes only"))
    if spec.input_speed is not None and spec.input_speed[0] not in bodies and spec.input_speed[0] not in spec.failed:
        errors.append(spec.where["<speed>"].error("body", f"unknown body {shown(spec.input_speed[0])!r}"))
    connected = {p for con in spec.connectors.values() for p in con.ports}  # incl. connectors that failed checks
    for name in bodies:
        if name not in connected and name not in spec.failed_ports:
            errors.append(_err(spec, name, None, "body is connected to nothing"))
    if errors:
        raise SpecErrors(errors)
