"""`WindTorque`: the aerodynamic rotor torque P / Omega, P = 1/2 rho pi R^2 v^3 C_p (docs/model.md
section 4), of a turbulent hub wind v(t) that realises its bin (docs/model.md section 11: the
Kaimal spectral synthesis by default, or the AR process of Ren et al. (2015); mean exactly the bin's
over the analysed window, sigma_1 over its 10-min realisation). The torque uses the nominal rotor
speed, so that C_p held constant adds no speed dependence of its own (docs/model.md section 8).
With an `operating_curve` the mean torque and the rotor speed follow the curve at the mean wind,
and the turbulence acts through the torque's sensitivity to the wind (docs/model.md section 14).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..input.params import Param, int_within, nonnegative, positive, within
from ..output.channel_spec import ChannelSpec
from ..physics import wind as wind_model
from ..physics import wind_realisation as realisation
from ..physics.operating_curve import CurveError, OperatingCurve, high_pass
from .load_laws import ConstantPowerLaw, SeriesLaw
from .load_part import LoadPart, uniform
from .loads import _TorqueLoad

WIND_PROCESS_PARAMS = {
    "mean": Param("speed", check=within(realisation.MIN_MEAN, realisation.MAX_MEAN, "m/s",
                                        why=" (the IEC class I extreme gust)")),
    "class": Param(kind="choice", default="B", choices=("A", "B", "C")),
    "intensity": Param("dimensionless", None, check=within(realisation.MIN_INTENSITY, realisation.MAX_INTENSITY,
                                                           why=" (sigma = V)")),
    "hub_height": Param("length", 90.0, check=within(realisation.MIN_HUB_HEIGHT, realisation.MAX_HUB_HEIGHT, "m")),
    "duration": Param("time", 600.0, check=positive,
                      doc=f"with the 600 s realisation period at most {realisation.MAX_SAMPLES:.0e} samples of dt"),
    "model": Param(kind="choice", default="kaimal", choices=realisation.MODELS,
                   doc="kaimal: spectral synthesis (IEC / TurbSim practice); ar: the AR process of Ren et al. (2015)"),
    "window_start": Param("time", 0.0, check=nonnegative,
                          doc="start of the analysed window (the run's start-up skip), where the mean is exact"),
    "window_end": Param("time", None, check=positive, doc="end of the analysed window (default: duration)"),
    "dt": Param("time", 0.05, check=within(wind_model.MIN_DT, 10, "s")),
    "order": Param(kind="int", default=None, check=int_within(1, wind_model.MAX_ORDER, "(the AR order)"),
                   doc="the AR order of model ar (default: chosen for the spectrum)"),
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
    model: str = "kaimal"  # kaimal (spectral synthesis) | ar (Ren et al. (2015))
    window: tuple | None = None  # (start, end) s of the analysed window; None: the whole series
    _series: tuple | None = field(default=None, init=False, repr=False, compare=False)

    type_name = "WindTorque"
    summary = "aerodynamic rotor torque P / Omega of a turbulent (Kaimal) hub wind that realises its bin"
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
    channels = _TorqueLoad.channels + (ChannelSpec("wind.speed", "m/s", "speed", "wind speed"),)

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
        window = (w["window_start"], w["duration"] if w["window_end"] is None else w["window_end"])
        curve = None
        if p["operating_curve"] is not None:
            curve = cls._read_curve(spec, p, w, errors)
            if curve is None:
                return None
        load = cls(name=name, body=p["body"], rotor_radius=p["rotor_radius"],
                   power_coefficient=p["power_coefficient"], air_density=p["air_density"], mean_speed=w["mean"],
                   turbulence_class=w["class"], intensity=w["intensity"], hub_height=w["hub_height"],
                   duration=w["duration"], dt=w["dt"], order=w["order"], seed=w["seed"], curve=curve,
                   model=w["model"], window=window)
        try:
            load.wind()
        except realisation.WindError as exc:  # out of range, or the series would go below 0 m/s
            errors.append(p["wind"].error(exc.key, exc.message))
            return None
        return load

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
        """(t, v) of the wind-speed series, m/s (realisation.realise_wind; the same seed gives the same
        series bit for bit). Generated once per load."""
        if self._series is None:
            self._series = realisation.realise_wind(
                self.mean_speed, self.duration, self.dt, turbulence_class=self.turbulence_class,
                intensity=self.intensity, hub_height=self.hub_height, order=self.order, seed=self.seed,
                model=self.model, window=self.window)
        return self._series

    def torque(self, v, omega):
        """T = P / Omega along the rotation (gearnet.physics.aerodynamics.aerodynamic_power)."""
        from ..physics.aerodynamics import aerodynamic_power
        return aerodynamic_power(v, self.rotor_radius, self.power_coefficient, self.air_density) / omega

    def lowered(self, speed):
        if speed == 0.0:
            raise ValueError(f"load {self.name!r}: a wind torque needs a body with a nominal speed")
        if self.curve is not None:
            return self._lowered_on_curve(speed)
        t, v = self.wind()
        torque = math.copysign(1.0, speed) * self.torque(v, abs(speed))
        return LoadPart(mean=float(np.mean(torque)), laws=(SeriesLaw(*uniform(t, torque)),),
                        signals=self._signals(t, v))

    def _lowered_on_curve(self, speed):
        """Below rated: T + (dT/dV)(v - V) at the nominal speed. Above rated: the pitch holds the
        power, P_rated / w at the actual speed w, plus the unpitched fluctuation (dT/dV)(v - V)
        through the pitch's high-pass."""
        op = self.operating_point()
        if not math.isclose(abs(speed), op.rotor_speed, rel_tol=1e-9):
            raise ValueError(f"load {self.name!r}: its body turns at {abs(speed) * 30 / math.pi:.6g} rpm, "
                             "the operating "
                             f"curve at {op.mean_wind:g} m/s at {op.rotor_speed * 30 / math.pi:.6g} rpm: give "
                             "`speed: {body: ..., value: operating_curve}`")
        t, v = self.wind()
        sign = math.copysign(1.0, speed)
        fluctuation = op.torque_per_wind * (v - op.mean_wind)
        if not op.above_rated:
            series = SeriesLaw(*uniform(t, sign * (op.torque + fluctuation)))
            return LoadPart(mean=sign * op.torque, laws=(series,), signals=self._signals(t, v))
        grid = uniform(t, fluctuation)
        pitched = high_pass(grid[2], grid[1], self.curve.pitch_time_constant)
        laws = (SeriesLaw(grid[0], grid[1], sign * pitched), ConstantPowerLaw(op.power))
        return LoadPart(mean=sign * op.torque, laws=laws, signals=self._signals(t, v))

    @staticmethod
    def _signals(t, v):
        """The wind speed as a post-pass channel (m/s)."""
        return (("wind.speed", t, v),)
