"""Basic rating life L10 (ISO 281) of every rolling bearing of a run, from its load and speed history
over the analysed window (docs/model.md, "Bearing life (ISO 281)").

    from gearnet.analysis.bearing_life import BearingLifeSink, bearing_life, unrated_bearings
    lives = bearing_life(results, t_from=1.0)     # {bearing: BearingLife} of whole Results
    lives["stage1.planet1_bearing"].L10h          # hours at the bearing's own speed

    sink = BearingLifeSink(t_from=1.0)            # the same, chunk by chunk (a gearnet.sinks.Sink)
    sink.open(info, meta); sink.write(chunk); ...; lives = sink.close(status)
    unrated_bearings(info)                        # {bearing: why it has no life} (no C, no X/Y)

Per output sample, of a bearing `b` (its ModelInfo ConnectorInfo.life_rating, from the RollingBearing):
- loads Fr = hypot(b.Fx, b.Fy), Fa = |b.Fz| (its support_force channels), P = X Fr + Y Fa
  (gearnet.physics.bearing_rating.equivalent_load, ISO 281 Table 3);
- speed n of the inner ring relative to the outer ring: the nominal speeds of its two bodies
  (BodyInfo.speed; ground 0) plus their theta velocities when the run recorded them
  (`<body>.theta.velocity`); for a planet bearing that is the planet relative to the carrier;
- revolutions |n| dt / 2 pi, dt the step from the previous sample of the window (the first sample
  of the window carries none), so that a stream of chunks gives what the whole window gives.

Over the window, with p = 3 (balls) or 10/3 (rollers), the revolution-weighted p-mean
P_eq = (sum P^p |n| dt / sum |n| dt)^(1/p), L10 = (C / P_eq)^p million revolutions,
L10h = L10 1e6 / (60 n_mean) hours, n_mean the mean speed in rpm (revolutions / window).
The ISO 281 modified rating life L10m = a_ISO L10 (a_ISO per load bin, kappa at n_mean:
gearnet.analysis.modified_life) beside it, and both against the design life: DESIGN_YEARS of
continuous operation at the window's load and speed (`design_years`).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..output.sink import Sink
from ..physics.bearing_rating import LoadFactors, equivalent_load
from .modified_life import DamageBins, modified_life

GROUND = "ground"
DESIGN_YEARS = 20.0  # IEC 61400-1's design life of a wind turbine
HOURS_PER_YEAR = 8766.0  # 365.25 days
UNITS = {"dynamic_load_rating": "N", "life_exponent": "1", "equivalent_load": "N", "mean_speed": "rpm",
         "revolutions": "1", "duration": "s", "L10": "1e6 rev", "L10h": "h", "L10m": "1e6 rev", "L10mh": "h",
         "a_ISO": "1", "kappa": "1", "viscosity": "mm^2/s", "rated_viscosity": "mm^2/s", "contamination_factor": "1",
         "fatigue_load_limit": "N", "design_hours": "h", "damage": "1"}


@dataclass(frozen=True)
class BearingLife:
    """The basic rating life of one bearing over the analysed window (units: UNITS)."""

    name: str
    kind: str  # ball | roller
    dynamic_load_rating: float  # C, N
    rating_source: str  # "catalogue" or "ISO 281"
    life_exponent: float  # p
    equivalent_load: float  # P_eq, N (nan when it did not turn)
    mean_speed: float  # inner relative to outer ring, rpm
    revolutions: float  # over the window
    duration: float  # the window, s
    L10: float  # million revolutions (nan when it did not turn)
    L10h: float  # hours at mean_speed (nan when it did not turn)
    L10m: float = float("nan")  # ISO 281 modified rating life, 1e6 rev (nan: `note` says why)
    L10mh: float = float("nan")  # hours at mean_speed
    a_ISO: float = float("nan")  # L10m / L10
    kappa: float = float("nan")  # viscosity ratio nu / nu1
    viscosity: float = float("nan")  # nu of the oil at its temperature, mm^2/s
    rated_viscosity: float = float("nan")  # nu1, mm^2/s
    contamination_factor: float = float("nan")  # e_C
    fatigue_load_limit: float = float("nan")  # C_u, N
    design_hours: float = float("nan")  # the design life's hours of operation
    damage: float = float("nan")  # design_hours / L10mh (L10h without L10m): 1 is the design life used up
    assumed: str = ""  # the assumed inputs ("; " between them)
    note: str = ""  # why L10m is missing or flagged

    units = UNITS

    def to_dict(self) -> dict:
        return asdict(self)


def rated_bearings(info) -> dict:
    """{bearing: its life_rating} of the connectors that have a C and X/Y factors."""
    return {c.name: c.life_rating for c in info.connectors
            if c.life_rating and c.life_rating.get("dynamic_load_rating") and c.life_rating.get("load_factors")}


def unrated_bearings(info) -> dict:
    """{bearing: reason} of the rolling bearings with no life (no C from the part or ISO 281, or no
    X/Y factors for their contact angle)."""
    out = {}
    for c in info.connectors:
        r = c.life_rating
        if not r:
            continue
        if not r.get("dynamic_load_rating"):
            out[c.name] = r.get("rating_source") or "no dynamic load rating"
        elif not r.get("load_factors"):
            out[c.name] = r.get("load_factors_note") or "no X, Y factors"
    return out


class _Accumulator:
    """Sums of (P/C)^p revolutions and of revolutions of one bearing."""

    def __init__(self, name, rating, ports, info):
        self.name, self.rating, self.ports = name, rating, ports
        self.factors = LoadFactors.from_dict(rating["load_factors"])
        self.C, self.p = float(rating["dynamic_load_rating"]), float(rating["life_exponent"])
        self.nominal = [0.0 if b == GROUND or info.body(b) is None else info.body(b).speed for b in ports]
        self.weighted, self.revolutions = 0.0, 0.0
        self.bins = DamageBins(self.C, self.p)
        self.modified = rating.get("modified") or {}

    def relative_speed(self, chunk) -> np.ndarray:
        """Inner relative to outer ring, rad/s (the sign is of no matter: |n| counts)."""
        n = len(chunk.time)
        speeds = []
        for body, nominal in zip(self.ports, self.nominal):
            w = np.full(n, nominal)
            dof = f"{body}.theta"
            if chunk.v is not None and dof in chunk.dof_names:
                w = w + np.asarray(chunk.v)[:, chunk.dof_names.index(dof)]
            speeds.append(w)
        return speeds[0] - speeds[1]

    def loads(self, chunk) -> tuple:
        """(Fr, Fa) per sample, N."""
        force = np.asarray(chunk.support_force[self.name]).reshape(len(chunk.time), -1)
        cols = list(chunk.support_dofs.get(self.name, ["x", "y", "z"]))
        col = lambda d: force[:, cols.index(d)] if d in cols else np.zeros(len(chunk.time))  # noqa: E731
        return np.hypot(col("x"), col("y")), np.abs(col("z"))

    def add(self, chunk, keep, dt) -> None:
        Fr, Fa = self.loads(chunk)
        P = equivalent_load(Fr[keep], Fa[keep], self.factors, self.rating.get("static_load_rating"))
        rev = np.abs(self.relative_speed(chunk)[keep]) * dt / (2 * math.pi)
        damage = (P / self.C) ** self.p * rev
        self.weighted += float(np.sum(damage))
        self.revolutions += float(np.sum(rev))
        self.bins.add(P, rev, damage)

    def result(self, duration, design_hours) -> BearingLife:
        turned = self.revolutions > 0
        life = self.revolutions / self.weighted if self.weighted > 0 else (math.inf if turned else math.nan)
        p_eq = self.C * (self.weighted / self.revolutions) ** (1 / self.p) if turned else math.nan
        rpm = 60.0 * self.revolutions / duration if duration > 0 else math.nan
        hours = life * 1e6 / (60.0 * rpm) if turned else math.nan
        m = modified_life(self.bins, self.modified, rpm) if self.modified else None
        mod = {}
        if m is not None:
            to_hours = 1e6 / (60.0 * rpm) if turned else math.nan
            mod = dict(L10m=float(m.L10m), L10mh=float(m.L10m * to_hours), a_ISO=float(m.a_ISO), kappa=float(m.kappa),
                       viscosity=self.modified.get("viscosity", math.nan), rated_viscosity=m.rated_viscosity,
                       contamination_factor=self.modified.get("contamination_factor", math.nan),
                       fatigue_load_limit=self.modified.get("fatigue_load_limit", math.nan),
                       assumed="; ".join(self.modified.get("assumed", ())), note=m.note)
        governing = mod.get("L10mh", math.nan)
        governing = hours if math.isnan(governing) else governing
        damage = float(design_hours / governing) if governing > 0 else math.nan
        return BearingLife(self.name, self.rating["kind"], self.C, self.rating["rating_source"], self.p, p_eq, rpm,
                           self.revolutions, duration, life, hours, **mod, design_hours=design_hours, damage=damage)


class BearingLifeSink(Sink):
    """A sink of the rated bearings' L10 over the analysed window (t >= t_from), chunk by chunk:
    close() gives {bearing: BearingLife}; `bearings` (names) restricts it, None: every rated one.
    The chunks need the bearings' support forces (`<bearing>.Fx`, `.Fy`, `.Fz`)."""

    def __init__(self, t_from: float = 0.0, bearings=None, design_years: float = DESIGN_YEARS):
        self.path, self.t_from = None, float(t_from)
        self.design_hours = float(design_years) * HOURS_PER_YEAR
        self.bearings = None if bearings is None else list(bearings)

    def open(self, info, meta: dict) -> None:
        if info is None:
            raise ValueError("bearing life: these results carry no model info (ModelInfo), hence no bearing ratings")
        rated = rated_bearings(info)
        names = list(rated) if self.bearings is None else self.bearings
        missing = [n for n in names if n not in rated]
        if missing:
            why = unrated_bearings(info)
            types = {c.name: c.type for c in info.connectors}
            for n in missing:
                if n not in why and types.get(n) == "Bearing":
                    why[n] = ("a linear Bearing without a rating: give it rating: {kind, dynamic_load_rating, e, X, Y, "
                              "bore, outer_diameter, ...}")
                elif n not in why:
                    why[n] = (f"not a bearing of the model (rated: {', '.join(rated) or 'none'})" if n not in types
                              else f"a {types[n]}, not a rated bearing")
            raise KeyError("bearing life: " + "; ".join(f"{n!r}: {why[n]}" for n in missing))
        ports = {c.name: c.ports for c in info.connectors}
        self.acc = {n: _Accumulator(n, rated[n], ports[n], info) for n in names}
        self.t_last, self.duration = None, 0.0

    def write(self, chunk) -> None:
        t = np.asarray(chunk.time, dtype=float)
        keep = t >= self.t_from - 1e-12
        tk = t[keep]
        if tk.size == 0:
            return
        before = tk[0] if self.t_last is None else self.t_last
        dt = np.diff(tk, prepend=before)
        for acc in self.acc.values():
            acc.add(chunk, keep, dt)
        self.duration += float(tk[-1] - before)
        self.t_last = float(tk[-1])

    def close(self, status: str) -> dict:
        return {n: acc.result(self.duration, self.design_hours) for n, acc in self.acc.items()}

    def abort(self) -> None:
        self.acc = {}


def bearing_life(results, t_from: float = 0.0, bearings=None, design_years: float = DESIGN_YEARS) -> dict:
    """BearingLifeSink of whole Results: {bearing: BearingLife}."""
    sink = BearingLifeSink(t_from, bearings, design_years)
    sink.open(results.info, results.meta)
    sink.write(results)
    return sink.close(results.status)


__all__ = ["BearingLife", "BearingLifeSink", "UNITS", "bearing_life", "rated_bearings", "unrated_bearings"]
