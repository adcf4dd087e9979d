"""The planetary stage block: `planets: N` expands into sun, ring, carrier, N planets,
2N meshes and N planet bearings (plus optional sun, ring and carrier supports to ground).

Every member of the stage lives in the carrier's rotating frame (Lin & Parker 1999). Planet n
sits at angle psi_n on the carrier radius; its x is radial and y tangential.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..components import registry
from ..physics import gear_geometry as geo
from ..input.params import Param, positive_int, read_params
from ..input.yamlio import LocatedMap
from .layout import GROUND

STAGE_PARAMS = {
    "type": Param(kind="str", default="Planetary"),
    "planets": Param(kind="int", check=positive_int),
    "planet_angles": Param("angle", None, kind="list", doc="default: equally spaced"),
    "ring_mesh_phase": Param("dimensionless", 0.0, doc="ring-planet mesh lag behind the sun-planet mesh, cycles"),
}
MEMBERS = {"sun": "Sun", "ring": "Ring", "carrier": "Carrier", "planet": "Planet"}
SUB_SPECS = ("sun_mesh", "ring_mesh", "planet_bearing", "sun_support", "ring_support", "carrier_support")
REQUIRED_SUBS = tuple(MEMBERS) + ("sun_mesh", "ring_mesh", "planet_bearing")
SUPPORT_TYPES = ("Bearing", "RollingBearing")  # the first is the default
SUB_TYPES = {"sun_mesh": ("Mesh",), "ring_mesh": ("Mesh",),
             **{key: SUPPORT_TYPES for key in ("planet_bearing", "sun_support", "ring_support", "carrier_support")}}
SUB_DOCS = {  # for docs/components.md and the JSON Schema
    "sun": "the sun gear",
    "ring": "the ring gear",
    "carrier": "the planet carrier",
    "planet": "the planet gear, one spec for every planet",
    "sun_mesh": "every sun-planet mesh (the stage names its gears)",
    "ring_mesh": "every ring-planet mesh (the stage names its gears)",
    "planet_bearing": "every planet's bearing on its carrier pin (the stage names its bodies)",
    "sun_support": "the sun's support to ground",
    "ring_support": "the ring's support to ground",
    "carrier_support": "the carrier's support to ground",
}


@dataclass
class StageInfo:
    name: str
    sun: str
    ring: str
    carrier: str
    planets: list
    planet_angles: list


def expand_planetary(stage, raw: LocatedMap, library, errors, default_dofs):
    n_err = len(errors)
    p = read_params(raw, STAGE_PARAMS, errors, ignore=tuple(MEMBERS) + SUB_SPECS)
    subs = {}
    for key in tuple(MEMBERS) + SUB_SPECS:
        value = raw.get(key)
        if value is None:
            if key in REQUIRED_SUBS:
                errors.append(raw.error_here(f"missing key {key!r}"))
            continue
        if not isinstance(value, LocatedMap):
            errors.append(raw.error(key, "expected a mapping"))
            continue
        resolved = library.resolve(value, errors)
        if resolved is not None:
            subs[key] = resolved
    if len(errors) > n_err:
        return None
    n = p["planets"]
    psi = p["planet_angles"] if p["planet_angles"] is not None else list(geo.equally_spaced(n))
    if len(psi) != n:
        errors.append(raw.error("planet_angles", f"gives {len(psi)} angles for {n} planets"))
        return None

    names = {m: f"{stage}.{m}" for m in ("sun", "ring", "carrier")}
    made = {}
    for member, type_name in MEMBERS.items():
        spec = subs[member]
        if "type" in spec and spec["type"] != type_name:
            errors.append(spec.error("type", f"the stage's {member} is a {type_name}"))
            continue
        if member == "planet":
            made[member] = spec
            continue
        body = registry("body")[type_name].from_spec(names[member], spec, errors, default_dofs=default_dofs)
        if body is not None:
            made[member] = (body, spec)
    if len(errors) > n_err:
        return None
    sun, ring, carrier = made["sun"][0], made["ring"][0], made["carrier"][0]
    planets = []
    for k in range(n):
        body = registry("body")["Planet"].from_spec(f"{stage}.planet{k + 1}", made["planet"], errors,
                                                   default_dofs=default_dofs)
        if body is None:
            return None
        planets.append(body)

    radius = carrier.radius
    if radius is None:
        if not (sun.teeth and planets[0].teeth):
            errors.append(subs["carrier"].error_here("give the carrier radius (the gears have no teeth counts)"))
            return None
        radius = sun.pitch_radius + planets[0].pitch_radius
        carrier.radius = radius
    if sun.teeth and ring.teeth and planets[0].teeth:
        ring_distance = ring.pitch_radius - planets[0].pitch_radius
        if abs(ring_distance - (sun.pitch_radius + planets[0].pitch_radius)) > 1e-6 * radius:
            errors.append(raw.error_here(
                f"sun-planet and ring-planet centre distances differ ({1e3 * (sun.pitch_radius + planets[0].pitch_radius):.3f}"
                f" vs {1e3 * ring_distance:.3f} mm): teeth must satisfy z_ring = z_sun + 2 z_planet"))
            return None
        rel = [a - psi[0] for a in psi]
        if not geo.planet_assembly_ok(sun.teeth, ring.teeth, rel):
            errors.append(raw.error("planet_angles" if "planet_angles" in raw else "planets",
                                    f"planets cannot be assembled at these angles: (z_sun + z_ring) psi / 2 pi "
                                    f"must be an integer (z_sun + z_ring = {sun.teeth + ring.teeth})"))
            return None

    frame = names["carrier"]
    for b in (sun, ring, carrier):
        b.frame, b.stage = frame, stage
    for k, b in enumerate(planets):
        b.frame, b.stage, b.axis_angle = frame, stage, psi[k]
        b.position = (radius * math.cos(psi[k]), radius * math.sin(psi[k]))

    bodies = {b.name: (b, made[m][1]) for m, b in (("sun", sun), ("ring", ring), ("carrier", carrier))}
    connectors = {}
    for k, planet in enumerate(planets):
        bodies[planet.name] = (planet, made["planet"])
        rel = psi[k] - psi[0]
        for key, gi, gj, gear, extra in (("sun_mesh", sun.name, planet.name, sun.name, 0.0),
                                         ("ring_mesh", planet.name, ring.name, ring.name, p["ring_mesh_phase"])):
            mesh = registry("connector")["Mesh"].from_spec(f"{stage}.{key.split('_')[0]}_planet{k + 1}", subs[key],
                                                           errors, gears=(gi, gj))
            if mesh is None:
                return None
            mesh.center_line_angle = psi[k]
            mesh.carrier = frame
            mesh.phase += extra
            mesh.phasing = (gear, rel)
            connectors[mesh.name] = (mesh, subs[key])
        bearing = _support(f"{stage}.planet{k + 1}_bearing", subs["planet_bearing"], errors, planet.name, frame)
        if bearing is None:
            return None
        connectors[bearing.name] = (bearing, subs["planet_bearing"])
    for member in ("sun", "ring", "carrier"):
        key = f"{member}_support"
        if key in subs:
            b = _support(f"{stage}.{key}", subs[key], errors, names[member], GROUND)
            if b is None:
                return None
            connectors[b.name] = (b, subs[key])
    info = StageInfo(stage, names["sun"], names["ring"], frame, [b.name for b in planets], list(psi))
    return info, bodies, connectors


def _support(name, spec, errors, body, other):
    """A linear Bearing, or a RollingBearing (`type: RollingBearing`; a planet's inner race is on
    the carrier pin, its outer race in the planet)."""
    type_name = spec.get("type", SUPPORT_TYPES[0])
    if type_name not in SUPPORT_TYPES:
        errors.append(spec.error("type", f"a stage support is one of {', '.join(SUPPORT_TYPES)}"))
        return None
    given = {"body": body, "other": other}
    if type_name == "RollingBearing" and other != GROUND:
        given["inner_race"] = "other"
    return registry("connector")[type_name].from_spec(name, spec, errors, **given)
