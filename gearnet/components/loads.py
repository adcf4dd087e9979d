"""Loads: external torques on a body's theta (causal inputs, not connectors).

- `Torque`: a constant torque, or `value: balance`, which balances the power of every other load
  at the nominal speeds (Ren et al. (2015) eq. 19, T_out = T_in / i; in general sum T_k Omega_k = 0).
  When the other loads vary in time, the balancing torque follows them instantaneously. Or
  `value: operating_curve`: the variable-speed generator law of the wind torque's operating curve
  (k w^2 below rated, constant power P / w above, w the actual speed; docs/model.md section 14).
- `TorqueSeries`: a time series read from a CSV file (time, torque), linearly interpolated.
- `GeneratorTorque`: T = -k (Omega + theta') |Omega + theta'| (a k omega^2 law), k given or `balance`.
- `WindTorque`: aerodynamic rotor torque P / Omega, P = 1/2 rho pi R^2 v^3 C_p (docs/model.md
  section 4), v(t) the AR wind process fitted to the Kaimal spectrum. The torque uses the nominal
  rotor speed, so that C_p held constant adds no speed dependence of its own (docs/model.md section 8).
  With an `operating_curve` the mean torque and the rotor speed follow the curve at the mean wind,
  and the turbulence acts through the torque's sensitivity to the wind (docs/model.md section 14).

Each load lowers to a LoadPart (gearnet.components.load_part): a constant, a uniform-grid series, or
a speed law (gearnet.assembly.lower_loads resolves `balance` and collects the parts).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..input.params import Param, angle_between, int_within, positive, quantity, within
from ..input.series import read_series_csv
from ..input.units import UnitError, convert_to, shown, to_si
from ..physics import wind as wind_model
from ..physics.operating_curve import CurveError, OperatingCurve, high_pass
from .base import Load, SinkHint
from .load_part import MAX_SERIES_SAMPLES, LoadPart, grid_samples, uniform

__all__ = ["GeneratorTorque", "LoadPart", "MAX_SERIES_SAMPLES", "Torque", "TorqueSeries", "WindTorque", "grid_samples",
           "uniform"]


def _value_or_balance(spec, key, raw, convert, errors, words=("balance",)):
    """(ok, SI value, or the word for one of `words`); a bad value is reported at `key`."""
    if raw in words:
        return True, raw
    alternatives = " or ".join(f"'{w}'" for w in words)
    try:
        return True, convert(raw)
    except UnitError as exc:
        errors.append(spec.error(key, f"{exc} (or {alternatives})"))
        return False, None
    except (ValueError, TypeError):
        errors.append(spec.error(key, f"{shown(raw)} is not a number with a unit (or {alternatives})"))
        return False, None


class _TorqueLoad(Load):
    """Shared parts of the load types: a body, and a balancing variant for some."""

    sink = SinkHint(group="loads", unit="N m")

    @property
    def balance(self) -> bool:
        return False

    @property
    def follows_curve(self) -> bool:
        """A generator law taken from the wind torque's operating curve (resolved with `balance`)."""
        return False

    def lowered(self, speed: float) -> LoadPart:
        raise NotImplementedError

    def balanced(self, mean: float, speed: float, series) -> LoadPart:
        """The part of a `balance` load of mean torque `mean`; `series` (t0, dt, values) is the
        torque that balances the varying loads instantaneously, or None when nothing varies."""
        raise NotImplementedError


@dataclass
class Torque(_TorqueLoad):
    name: str
    body: str
    value: float | None  # N m, counter-clockwise positive; None: balance or operating_curve
    sense: str = "ccw"  # ccw: value as signed; driving: along the nominal rotation; braking: against it
    operating_curve: bool = False  # the generator law of the wind torque's operating curve

    type_name = "Torque"
    summary = ("constant torque, or `balance` (balances the power of the other loads), or `operating_curve` "
               "(k w^2 below rated, P / w above)")
    schema = {
        "body": Param(kind="str"),
        "value": Param(kind="any", doc="torque (N m), or balance, or operating_curve"),
        "sense": Param(kind="choice", default="ccw", choices=("ccw", "driving", "braking")),
    }

    @classmethod
    def from_spec(cls, name, spec, errors):
        p = cls.read(spec, errors, ignore=("type",))
        if p is None:
            return None
        ok, value = _value_or_balance(spec, "value", p["value"], lambda v: quantity(v, "torque"), errors,
                                      words=("balance", "operating_curve"))
        if not ok:
            return None
        if isinstance(value, str):
            return cls(name=name, body=p["body"], value=None, sense=p["sense"],
                       operating_curve=value == "operating_curve")
        return cls(name=name, body=p["body"], value=value, sense=p["sense"])

    @property
    def balance(self):
        return self.value is None and not self.operating_curve

    @property
    def follows_curve(self):
        return self.operating_curve

    def signed(self, speed: float) -> float:
        if self.sense == "ccw" or self.value is None:
            return self.value
        direction = 1.0 if speed >= 0 else -1.0
        return abs(self.value) * (direction if self.sense == "driving" else -direction)

    def lowered(self, speed):
        T = self.signed(speed)
        return LoadPart(mean=T, constant=T)

    def balanced(self, mean, speed, series):
        return LoadPart(mean=mean, series=series) if series is not None else LoadPart(mean=mean, constant=mean)


@dataclass
class TorqueSeries(_TorqueLoad):
    name: str
    body: str
    time: np.ndarray
    torque: np.ndarray  # N m, counter-clockwise positive
    file: str = ""

    type_name = "TorqueSeries"
    summary = "torque time series from a two-column CSV file (time s, torque N m), linearly interpolated"
    schema = {
        "body": Param(kind="str"),
        "file": Param(kind="str", doc="CSV path, relative to the YAML file; uneven times are resampled at "
                                      f"their smallest step, to at most {MAX_SERIES_SAMPLES:.0e} samples"),
        "scale": Param("dimensionless", 1.0, check=within(-1e6, 1e6)),
    }

    @classmethod
    def from_spec(cls, name, spec, errors):
        p = cls.read(spec, errors, ignore=("type",))
        if p is None:
            return None
        from pathlib import Path
        path = Path(spec.file).parent / p["file"] if spec.file else Path(p["file"])
        try:
            t, torque = read_series_csv(path)
        except (OSError, ValueError) as exc:
            errors.append(spec.error("file", str(exc)))
            return None
        n = grid_samples(t)
        if not n <= MAX_SERIES_SAMPLES:
            errors.append(spec.error("file", f"{path}: uneven times resampled at their smallest step "
                                             f"({np.diff(t).min():g} s) need {n:.3g} samples, over the limit of "
                                             f"{MAX_SERIES_SAMPLES:.0e}: write the series on an even time grid"))
            return None
        return cls(name=name, body=p["body"], time=t, torque=p["scale"] * torque, file=str(path))

    def lowered(self, speed):
        return LoadPart(mean=float(np.mean(self.torque)), series=uniform(self.time, self.torque))


MAX_K = 1e12  # N m s^2/rad^2 of a k omega^2 law


def _k_omega2(value):
    """k of a k omega^2 law, a bare number (SI) or a string with units, e.g. '1.4 N*m*s^2/rad^2'."""
    if isinstance(value, str):
        try:
            k = convert_to(value, "N*m*s**2/rad**2")
        except UnitError:
            raise UnitError(f"'{shown(value)}' is not a k of a k omega^2 law (N*m*s^2/rad^2)") from None
    else:
        k = to_si(value, "dimensionless")
    if not 0 < k <= MAX_K:
        raise UnitError(f"k must be positive and at most {MAX_K:g} N*m*s^2/rad^2")
    return k


@dataclass
class GeneratorTorque(_TorqueLoad):
    name: str
    body: str
    k: float | None  # N m s^2 / rad^2; None: balance at the nominal speed

    type_name = "GeneratorTorque"
    summary = "generator torque -k w |w| (a k omega^2 law), k given or `balance`"
    schema = {
        "body": Param(kind="str"),
        "k": Param(kind="any", doc="N m s^2/rad^2, or balance"),
    }

    @classmethod
    def from_spec(cls, name, spec, errors):
        p = cls.read(spec, errors, ignore=("type",))
        if p is None:
            return None
        ok, k = _value_or_balance(spec, "k", p["k"], _k_omega2, errors)
        return cls(name=name, body=p["body"], k=None if k == "balance" else k) if ok else None

    @property
    def balance(self):
        return self.k is None

    def lowered(self, speed):
        return LoadPart(mean=-self.k * speed * abs(speed), speed_k=self.k)

    def balanced(self, mean, speed, series):
        return LoadPart(mean=mean, speed_k=-mean / (speed * abs(speed)))


WIND_PROCESS_PARAMS = {
    "mean": Param("speed", check=within(1, 100, "m/s")),
    "class": Param(kind="choice", default="B", choices=("A", "B", "C")),
    "intensity": Param("dimensionless", None, check=within(0, 2, lo_open=True)),
    "hub_height": Param("length", 90.0, check=within(0, 1000, "m", lo_open=True)),
    "duration": Param("time", 600.0, check=positive,
                      doc=f"at most {wind_model.MAX_SAMPLES:.0e} samples of dt"),
    "dt": Param("time", 0.05, check=within(wind_model.MIN_DT, 10, "s")),
    "order": Param(kind="int", default=None, check=int_within(1, wind_model.MAX_ORDER, "(the AR order)")),
    "seed": Param(kind="int", default=0, check=int_within(0, 2**63 - 1)),
}


OPERATING_CURVE_PARAMS = {
    "cut_in": Param("speed", check=within(0, 100, "m/s", lo_open=True)),
    "cut_out": Param("speed", check=within(0, 100, "m/s", lo_open=True)),
    "rated_power": Param("power", check=within(0, 1e9, "W", lo_open=True),
                         doc="aerodynamic = generator power (lossless); the rated wind follows from it"),
    "rated_rotor_speed": Param("angular_velocity", check=within(0, 100, "rad/s", lo_open=True)),
    "min_rotor_speed": Param("angular_velocity", check=within(0, 100, "rad/s", lo_open=True)),
    "optimal_tsr": Param("dimensionless", check=within(0, 30, lo_open=True),
                         doc="tip-speed ratio Omega R / V at power_coefficient (then C_p max)"),
    "pitch_time_constant": Param("time", 1.7, check=within(0, 1000, "s", lo_open=True),
                                 doc="tau of the pitch's high-pass s tau / (1 + s tau) above rated"),
}
# Where a problem of the OperatingCurve dataclass is reported: the curve's own keys, or the load's.
_CURVE_KEYS_ON_LOAD = {"cp_max": "power_coefficient", "rotor_radius": "rotor_radius", "air_density": "air_density"}


@dataclass
class WindTorque(_TorqueLoad):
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
    curve: OperatingCurve | None = None  # variable-speed operation; None: fixed speed, constant C_p

    type_name = "WindTorque"
    summary = "aerodynamic rotor torque P / Omega of a turbulent (Kaimal AR) hub wind"
    schema = {
        "body": Param(kind="str"),
        "rotor_radius": Param("length", check=within(0, 500, "m", lo_open=True)),
        "power_coefficient": Param("dimensionless", check=lambda x: None if 0 < x <= 16 / 27 else
                                   "must be in (0, 16/27], the Betz limit"),
        "air_density": Param("density", 1.225, check=within(0, 100, "kg/m^3", lo_open=True)),
        "wind": Param(kind="map", doc="the wind process: " + ", ".join(WIND_PROCESS_PARAMS)),
        "operating_curve": Param(kind="map", default=None,
                                 doc="variable-speed operation (power_coefficient is then C_p max): "
                                     + ", ".join(OPERATING_CURVE_PARAMS)),
    }
    nested = {"wind": WIND_PROCESS_PARAMS, "operating_curve": OPERATING_CURVE_PARAMS}  # (docs, JSON Schema)

    @classmethod
    def from_spec(cls, name, spec, errors):
        p = cls.read(spec, errors, ignore=("type",))
        if p is None:
            return None
        if not hasattr(p["wind"], "items"):
            errors.append(spec.error("wind", "expected a mapping {mean, class, hub_height, seed, ...}"))
            return None
        n_err = len(errors)
        from ..input.params import read_params
        w = read_params(p["wind"], WIND_PROCESS_PARAMS, errors)
        if len(errors) > n_err:
            return None
        problem = wind_model.series_problem(w["duration"], w["dt"])
        if problem:
            errors.append(p["wind"].error(problem[0], problem[1]))
            return None
        curve = None
        if p["operating_curve"] is not None:
            curve = cls._read_curve(spec, p, w, errors)
            if curve is None:
                return None
        return cls(name=name, body=p["body"], rotor_radius=p["rotor_radius"],
                   power_coefficient=p["power_coefficient"], air_density=p["air_density"], mean_speed=w["mean"],
                   turbulence_class=w["class"], intensity=w["intensity"], hub_height=w["hub_height"],
                   duration=w["duration"], dt=w["dt"], order=w["order"], seed=w["seed"], curve=curve)

    @staticmethod
    def _read_curve(spec, p, w, errors):
        """The OperatingCurve of the `operating_curve` mapping, or None (the problem in errors); the
        mean wind must lie within cut-in .. cut-out (outside, the turbine is parked)."""
        raw = p["operating_curve"]
        if not hasattr(raw, "items"):
            errors.append(spec.error("operating_curve", "expected a mapping {cut_in, cut_out, rated_power, ...}"))
            return None
        from ..input.params import read_params
        n_err = len(errors)
        c = read_params(raw, OPERATING_CURVE_PARAMS, errors)
        if len(errors) > n_err:
            return None
        fields = dict(cut_in=c["cut_in"], cut_out=c["cut_out"], rated_power=c["rated_power"],
                      rated_rotor_speed=c["rated_rotor_speed"], min_rotor_speed=c["min_rotor_speed"],
                      optimal_tsr=c["optimal_tsr"], cp_max=p["power_coefficient"], rotor_radius=p["rotor_radius"],
                      air_density=p["air_density"], pitch_time_constant=c["pitch_time_constant"])
        try:
            curve = OperatingCurve(**fields)
        except CurveError as exc:
            where = spec if exc.key in _CURVE_KEYS_ON_LOAD else raw
            errors.append(where.error(_CURVE_KEYS_ON_LOAD.get(exc.key, exc.key), exc.message))
            return None
        if not curve.operates_at(w["mean"]):
            errors.append(p["wind"].error("mean", f"{w['mean']:g} m/s is outside the operating curve's "
                                                  f"{curve.cut_in:g} .. {curve.cut_out:g} m/s (cut-in .. cut-out): "
                                                  "the turbine is parked"))
            return None
        return curve

    def operating_point(self):
        """The operating curve's point at this load's mean wind (None without a curve)."""
        return None if self.curve is None else self.curve.operating_point(self.mean_speed)

    def wind(self):
        """(t, v) of the wind-speed series, m/s (the same seed gives the same series)."""
        from ..physics.wind import generate_wind
        return generate_wind(self.mean_speed, self.duration, self.dt, turbulence_class=self.turbulence_class,
                             intensity=self.intensity, hub_height=self.hub_height, order=self.order, seed=self.seed)

    def torque(self, v, omega):
        """T = P / Omega along the rotation (gearnet.physics.wind.aerodynamic_power)."""
        from ..physics.wind import aerodynamic_power
        return aerodynamic_power(v, self.rotor_radius, self.power_coefficient, self.air_density) / omega

    def lowered(self, speed):
        if speed == 0.0:
            raise ValueError(f"load {self.name!r}: a wind torque needs a body with a nominal speed")
        if self.curve is not None:
            return self._lowered_on_curve(speed)
        t, v = self.wind()
        torque = math.copysign(1.0, speed) * self.torque(v, abs(speed))
        return LoadPart(mean=float(np.mean(torque)), series=uniform(t, torque), wind=(t, v))

    def _lowered_on_curve(self, speed):
        """Below rated: T + (dT/dV)(v - V) at the nominal speed. Above rated: the pitch holds the
        power, P_rated / w at the actual speed w, plus the unpitched fluctuation (dT/dV)(v - V)
        through the pitch's high-pass."""
        op = self.operating_point()
        if not math.isclose(abs(speed), op.rotor_speed, rel_tol=1e-9):
            raise ValueError(f"load {self.name!r}: its body turns at {abs(speed) * 30 / math.pi:.6g} rpm, the operating "
                             f"curve at {op.mean_wind:g} m/s at {op.rotor_speed * 30 / math.pi:.6g} rpm: give "
                             "`speed: {body: ..., value: operating_curve}`")
        t, v = self.wind()
        sign = math.copysign(1.0, speed)
        fluctuation = op.torque_per_wind * (v - op.mean_wind)
        if not op.above_rated:
            return LoadPart(mean=sign * op.torque, series=uniform(t, sign * (op.torque + fluctuation)), wind=(t, v))
        grid = uniform(t, fluctuation)
        pitched = high_pass(grid[2], grid[1], self.curve.pitch_time_constant)
        return LoadPart(mean=sign * op.torque, power=op.power, series=(grid[0], grid[1], sign * pitched), wind=(t, v))
