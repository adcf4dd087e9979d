"""Loads: external torques on a body's theta (causal inputs, not connectors).

- `Torque`: a constant torque, or `value: balance`, which balances the power of every other load
  at the nominal speeds (seed eq. 19, T_out = T_in / i, in general sum of T_k Omega_k = 0). When
  the other loads vary in time, the balancing torque follows them instantaneously.
- `TorqueSeries`: a time series read from a CSV file (time, torque), linearly interpolated.
- `GeneratorTorque`: T = -k (Omega + theta') |Omega + theta'| (a k omega^2 law), k given or `balance`.
- `WindTorque`: aerodynamic rotor torque P / Omega, P = 1/2 rho pi R^2 v^3 C_p (MODEL.md section 4,
  the seed's eq. 18 corrected), v(t) the AR wind process fitted to the Kaimal spectrum. The torque
  uses the nominal rotor speed: with C_p held constant, P / (Omega + theta') would add a
  non-physical negative damping to the rotor.

Each load lowers to a constant, a uniform-grid series, or a speed law (see `lower_loads`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..input.params import Param, positive, read_params
from ..input.series import read_series_csv
from ..input.units import UnitError, to_si


@dataclass
class Torque:
    name: str
    body: str
    value: float | None  # N m, counter-clockwise positive; None: balance
    sense: str = "ccw"  # ccw: value as signed; driving: along the nominal rotation; braking: against it

    type_name = "Torque"

    def signed(self, speed: float) -> float:
        if self.sense == "ccw" or self.value is None:
            return self.value
        direction = 1.0 if speed >= 0 else -1.0
        return abs(self.value) * (direction if self.sense == "driving" else -direction)


@dataclass
class TorqueSeries:
    name: str
    body: str
    time: np.ndarray
    torque: np.ndarray  # N m, counter-clockwise positive
    file: str = ""

    type_name = "TorqueSeries"


@dataclass
class GeneratorTorque:
    name: str
    body: str
    k: float | None  # N m s^2 / rad^2; None: balance at the nominal speed

    type_name = "GeneratorTorque"


@dataclass
class WindTorque:
    name: str
    body: str
    rotor_radius: float
    power_coefficient: float
    air_density: float
    mean_speed: float
    turbulence_class: str = "B"
    intensity: float | None = None
    hub_height: float = 90.0
    duration: float = 600.0
    dt: float = 0.05
    order: int | None = None
    seed: int = 0

    type_name = "WindTorque"

    def wind(self):
        """(t, v) of the wind-speed series, m/s (the same seed gives the same series)."""
        from ..physics.wind import generate_wind
        return generate_wind(self.mean_speed, self.duration, self.dt, turbulence_class=self.turbulence_class,
                             intensity=self.intensity, hub_height=self.hub_height, order=self.order, seed=self.seed)

    def torque(self, v, omega):
        """T = P / Omega along the rotation (gearnet.physics.wind.aerodynamic_power)."""
        from ..physics.wind import aerodynamic_power
        return aerodynamic_power(v, self.rotor_radius, self.power_coefficient, self.air_density) / omega


TORQUE_PARAMS = {
    "body": Param(kind="str"),
    "value": Param(kind="any"),
    "sense": Param(kind="choice", default="ccw", choices=("ccw", "driving", "braking")),
}
SERIES_PARAMS = {
    "body": Param(kind="str"),
    "file": Param(kind="str"),
    "scale": Param("dimensionless", 1.0),
}
GENERATOR_PARAMS = {
    "body": Param(kind="str"),
    "k": Param(kind="any", doc="N m s^2/rad^2, or balance"),
}
WIND_PARAMS = {
    "body": Param(kind="str"),
    "rotor_radius": Param("length", check=positive),
    "power_coefficient": Param("dimensionless", check=lambda x: None if 0 < x <= 16 / 27 else
                               "must be in (0, 16/27], the Betz limit"),
    "air_density": Param("density", 1.225, check=positive),
    "wind": Param(kind="map"),
}
WIND_PROCESS_PARAMS = {
    "mean": Param("speed", check=positive),
    "class": Param(kind="choice", default="B", choices=("A", "B", "C")),
    "intensity": Param("dimensionless", None, check=positive),
    "hub_height": Param("length", 90.0, check=positive),
    "duration": Param("time", 600.0, check=positive),
    "dt": Param("time", 0.05, check=positive),
    "order": Param(kind="int", default=None),
    "seed": Param(kind="int", default=0),
}
LOAD_TYPES = ("Torque", "TorqueSeries", "GeneratorTorque", "WindTorque")


def load_from_spec(name, spec, errors):
    type_name = spec.get("type")
    if type_name not in LOAD_TYPES:
        errors.append(spec.error("type" if "type" in spec else "body",
                                 f"unknown load type {type_name!r}; one of {', '.join(LOAD_TYPES)}"))
        return None
    n_err = len(errors)
    if type_name == "Torque":
        p = read_params(spec, TORQUE_PARAMS, errors, ignore=("type",))
        if len(errors) > n_err:
            return None
        ok, value = _value_or_balance(spec, "value", p["value"], lambda v: to_si(v, "torque"), errors)
        return Torque(name=name, body=p["body"], value=value, sense=p["sense"]) if ok else None
    if type_name == "GeneratorTorque":
        p = read_params(spec, GENERATOR_PARAMS, errors, ignore=("type",))
        if len(errors) > n_err:
            return None
        ok, k = _value_or_balance(spec, "k", p["k"], lambda v: to_si(v, "dimensionless")
                                  if isinstance(v, (int, float)) else _k_omega2(v), errors)
        if not ok:
            return None
        return GeneratorTorque(name=name, body=p["body"], k=k)
    if type_name == "TorqueSeries":
        p = read_params(spec, SERIES_PARAMS, errors, ignore=("type",))
        if len(errors) > n_err:
            return None
        path = Path(spec.file).parent / p["file"] if spec.file else Path(p["file"])
        try:
            t, torque = read_series_csv(path)
        except (OSError, ValueError) as exc:
            errors.append(spec.error("file", str(exc)))
            return None
        return TorqueSeries(name=name, body=p["body"], time=t, torque=p["scale"] * torque, file=str(path))
    p = read_params(spec, WIND_PARAMS, errors, ignore=("type",))
    if len(errors) > n_err:
        return None
    if not hasattr(p["wind"], "items"):
        errors.append(spec.error("wind", "expected a mapping {mean, class, hub_height, seed, ...}"))
        return None
    w = read_params(p["wind"], WIND_PROCESS_PARAMS, errors)
    if len(errors) > n_err:
        return None
    return WindTorque(name=name, body=p["body"], rotor_radius=p["rotor_radius"],
                      power_coefficient=p["power_coefficient"], air_density=p["air_density"], mean_speed=w["mean"],
                      turbulence_class=w["class"], intensity=w["intensity"], hub_height=w["hub_height"],
                      duration=w["duration"], dt=w["dt"], order=w["order"], seed=w["seed"])


def _value_or_balance(spec, key, raw, convert, errors):
    """(ok, SI value or None for 'balance'); a bad value is reported at `key`."""
    if raw == "balance":
        return True, None
    try:
        return True, convert(raw)
    except UnitError as exc:
        errors.append(spec.error(key, f"{exc} (or 'balance')"))
        return False, None


def _k_omega2(text):
    """k of a k omega^2 law from a string with units, e.g. '1.4 N*m*s^2/rad^2'."""
    from ..input.units import _ureg
    ureg = _ureg()
    try:
        q = ureg.parse_expression(text)
        return float(q.to("N*m*s**2/rad**2").magnitude)
    except Exception:
        raise UnitError(f"'{text}' is not a k of a k omega^2 law (N*m*s^2/rad^2)") from None


@dataclass(frozen=True)
class LoweredLoads:
    """Loads as the kernel reads them."""

    constant: dict  # body -> N m
    series: list  # (body, t0, dt, values) on uniform grids
    speed: list  # (body, k, Omega) of -k w|w| laws
    channels: dict  # load name -> callable(times) -> torque, for the post-pass
    wind: tuple | None  # (t, v) of the wind speed, for the post-pass
    mean_torque: dict  # load name -> mean torque, N m


def _uniform(t, values, dt=None):
    """Resample (t, values) onto a uniform grid (the grid of t if it already is one)."""
    t = np.asarray(t, float)
    steps = np.diff(t)
    if dt is None:
        dt = steps.min()
    if np.allclose(steps, dt, rtol=1e-9, atol=0):
        return float(t[0]), float(dt), np.asarray(values, float)
    grid = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    return float(t[0]), float(dt), np.interp(grid, t, values)


def lower_loads(loads: list, speeds: dict) -> LoweredLoads:
    """Constant, series and speed parts of every load; `balance` loads resolved by power."""
    constant, series, speed, channels, mean = {}, [], [], {}, {}
    wind = None
    varying = []  # (name, body, t0, dt, values) before balancing
    for ld in loads:
        w = speeds.get(ld.body, 0.0)
        if isinstance(ld, Torque) and ld.value is not None:
            mean[ld.name] = ld.signed(w)
        elif isinstance(ld, TorqueSeries):
            varying.append((ld.name, ld.body, *_uniform(ld.time, ld.torque)))
            mean[ld.name] = float(np.mean(ld.torque))
        elif isinstance(ld, WindTorque):
            if w == 0.0:
                raise ValueError(f"load {ld.name!r}: a wind torque needs a body with a nominal speed")
            t, v = ld.wind()
            torque = math.copysign(1.0, w) * ld.torque(v, abs(w))
            varying.append((ld.name, ld.body, *_uniform(t, torque)))
            wind = (t, v)
            mean[ld.name] = float(np.mean(torque))
        elif isinstance(ld, GeneratorTorque) and ld.k is not None:
            mean[ld.name] = -ld.k * w * abs(w)
    balancing = [ld for ld in loads if (isinstance(ld, Torque) and ld.value is None)
                 or (isinstance(ld, GeneratorTorque) and ld.k is None)]
    if len(balancing) > 1:
        raise ValueError(f"only one load may be 'balance' ({', '.join(ld.name for ld in balancing)})")
    for ld in balancing:
        w = speeds.get(ld.body, 0.0)
        if w == 0.0:
            raise ValueError(f"load {ld.name!r}: 'balance' needs a body with a nominal speed")
        power = sum(mean[o.name] * speeds.get(o.body, 0.0) for o in loads if o is not ld)
        mean[ld.name] = -power / w
        if isinstance(ld, GeneratorTorque):
            ld_k = -mean[ld.name] / (w * abs(w))
            speed.append((ld.body, ld_k, w))
            channels[ld.name] = ("speed", ld_k, w, ld.body)
        elif varying:
            # follows the varying loads' power instantaneously (seed eq. 19)
            dt = min(v[3] for v in varying)
            t0 = min(v[2] for v in varying)
            t1 = max(v[2] + v[3] * (len(v[4]) - 1) for v in varying)
            grid = np.arange(t0, t1 + 0.5 * dt, dt)
            p = np.zeros_like(grid)
            const_power = sum(mean[o.name] * speeds.get(o.body, 0.0) for o in loads
                              if (isinstance(o, Torque) and o.value is not None)
                              or (isinstance(o, GeneratorTorque) and o.k is not None))
            for name, body, s0, sdt, vals in varying:
                p += np.interp(grid, s0 + sdt * np.arange(len(vals)), vals) * speeds.get(body, 0.0)
            varying.append((ld.name, ld.body, t0, dt, -(p + const_power) / w))
        else:
            constant[ld.body] = constant.get(ld.body, 0.0) + mean[ld.name]
            channels[ld.name] = ("constant", mean[ld.name])
    for ld in loads:
        if isinstance(ld, Torque) and ld.value is not None:
            constant[ld.body] = constant.get(ld.body, 0.0) + mean[ld.name]
            channels[ld.name] = ("constant", mean[ld.name])
        elif isinstance(ld, GeneratorTorque) and ld.k is not None:
            speed.append((ld.body, ld.k, speeds.get(ld.body, 0.0)))
            channels[ld.name] = ("speed", ld.k, speeds.get(ld.body, 0.0), ld.body)
    for name, body, t0, dt, vals in varying:
        series.append((body, t0, dt, np.asarray(vals, float)))
        channels[name] = ("series", t0, dt, np.asarray(vals, float))
    return LoweredLoads(constant, series, speed, channels, wind, mean)

