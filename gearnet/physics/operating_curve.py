"""A variable-speed, pitch-regulated wind turbine's operating curve (docs/model.md section 14).

For a mean hub wind V the curve gives the operating point: the rotor speed, the mean aerodynamic
torque and the generator's torque-speed law, and the quasi-steady sensitivity of the rotor torque
to the wind about that point.

Regions (Burton et al. (2011), Wind Energy Handbook, 2nd ed., section 8.2; Jonkman et al. (2009),
NREL/TP-500-38060, section 7.2):

- below rated wind (cut_in <= V < rated_wind): the rotor runs at the optimal tip-speed ratio,
  Omega = tsr V / R, clipped to [min_rotor_speed, rated_rotor_speed] (regions 1.5 and 2.5 where it
  is clipped, region 2 between); power P = 1/2 rho pi R^2 C_p V^3 with C_p held at cp_max
  (assumed also where the clip moves the tip-speed ratio off the optimum), T = P / Omega;
- above rated wind (rated_wind <= V <= cut_out, region 3): the pitch holds rated power at rated
  speed, T = rated_power / rated_rotor_speed;
- outside [cut_in, cut_out] the turbine is parked: no operating point (ValueError).

rated_wind is derived, not given: the wind at which the region 2 power reaches rated power,
V_rated = (2 P_rated / (rho pi R^2 cp_max))^(1/3), so that torque and power are continuous there.

Generator law (at the rotor; a gearbox divides it by its ratio): the optimal-mode gain
k = 1/2 rho pi R^5 cp_max / tsr^3 gives T = k Omega^2 below rated (Burton et al. (2011) section
8.2.2; Jonkman et al. (2009) section 7.2, its region 2), equal to the aerodynamic torque at the
optimal tip-speed ratio; above rated, constant power T = rated_power / Omega.

Turbulence (quasi-steady): dT = (dT/dV) (v - V) about the operating point. Below rated, at fixed
Omega, T = 1/2 rho pi R^2 C_p(lambda) V^3 / Omega with lambda = Omega R / V; at the optimum
dC_p/dlambda = 0, so dT/dV = 3 T / V exactly to first order (in regions 1.5 and 2.5 the model keeps
this value: the C_p(lambda) slope off the optimum is not modelled). Above rated the same
unpitched sensitivity 3 T_rated / V is passed through the pitch response, a first-order high-pass
s tau / (1 + s tau) (assumed: the pitch regulates away wind changes slower than tau and lets faster
ones through; tau of the order of the inverse of the 0.6 rad/s closed-loop natural frequency of
the NREL 5-MW baseline pitch controller, Jonkman et al. (2009) section 7.4).

All SI: m/s, m, W, rad/s, N m, s, kg/m^3.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .aerodynamics import BETZ_LIMIT

__all__ = ["CurveError", "OperatingCurve", "OperatingPoint", "high_pass"]

BELOW_RATED, ABOVE_RATED = "below_rated", "above_rated"


class CurveError(ValueError):
    """An inconsistent operating curve: the offending field `key` and the `message`."""

    def __init__(self, key: str, message: str):
        super().__init__(f"{key}: {message}")
        self.key, self.message = key, message


@dataclass(frozen=True)
class OperatingPoint:
    """The turbine at one mean wind: rotor speed (rad/s), mean aerodynamic torque (N m), power (W),
    region (below_rated / above_rated), torque sensitivity to the wind dT/dV (N m s/m, unpitched)."""

    mean_wind: float
    rotor_speed: float
    torque: float
    power: float
    region: str
    torque_per_wind: float

    @property
    def above_rated(self) -> bool:
        return self.region == ABOVE_RATED


@dataclass(frozen=True)
class OperatingCurve:
    cut_in: float  # m/s
    cut_out: float  # m/s
    rated_power: float  # W, aerodynamic = generator (lossless drivetrain)
    rated_rotor_speed: float  # rad/s
    min_rotor_speed: float  # rad/s
    optimal_tsr: float  # tip-speed ratio lambda = Omega R / V at cp_max
    cp_max: float  # power coefficient at optimal_tsr
    rotor_radius: float  # m
    air_density: float = 1.225  # kg/m^3
    pitch_time_constant: float = 1.7  # s, tau of the pitch's high-pass response above rated

    def __post_init__(self):
        problem = self.problem()
        if problem:
            raise CurveError(*problem)

    def problem(self):
        """(key, message) of the first inconsistency of the curve, else None."""
        for key in ("cut_in", "cut_out", "rated_power", "rated_rotor_speed", "min_rotor_speed", "optimal_tsr",
                    "cp_max", "rotor_radius", "air_density", "pitch_time_constant"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value > 0):
                return key, f"must be positive and finite, got {value!r}"
        if self.cp_max > BETZ_LIMIT:
            return "cp_max", f"{self.cp_max:g} is above the Betz limit 16/27"
        if self.min_rotor_speed > self.rated_rotor_speed:
            return "min_rotor_speed", "must not exceed rated_rotor_speed"
        if not self.cut_in < self.rated_wind < self.cut_out:
            return "rated_power", (f"the rated wind {self.rated_wind:.4g} m/s (where 1/2 rho pi R^2 cp V^3 reaches "
                                   f"rated_power) must lie between cut_in ({self.cut_in:g} m/s) and cut_out "
                                   f"({self.cut_out:g} m/s)")
        return None

    @property
    def swept_power_factor(self) -> float:
        """1/2 rho pi R^2 cp_max: the region 2 power per V^3, W s^3/m^3."""
        return 0.5 * self.air_density * math.pi * self.rotor_radius ** 2 * self.cp_max

    @property
    def rated_wind(self) -> float:
        """V at which the region 2 power reaches rated power, m/s (power continuous there)."""
        return (self.rated_power / self.swept_power_factor) ** (1.0 / 3.0)

    @property
    def optimal_gain(self) -> float:
        """k of the region 2 law T = k Omega^2: 1/2 rho pi R^5 cp_max / tsr^3, N m s^2/rad^2."""
        return self.swept_power_factor * self.rotor_radius ** 3 / self.optimal_tsr ** 3

    @property
    def rated_torque(self) -> float:
        return self.rated_power / self.rated_rotor_speed

    def operates_at(self, mean_wind: float) -> bool:
        """Whether the turbine runs at this mean wind (cut_in and cut_out included)."""
        return self.cut_in <= mean_wind <= self.cut_out

    def rotor_speed(self, mean_wind: float) -> float:
        """Omega = tsr V / R clipped to [min, rated] below rated wind; rated above, rad/s."""
        if mean_wind >= self.rated_wind:
            return self.rated_rotor_speed
        tracking = self.optimal_tsr * mean_wind / self.rotor_radius
        return min(max(tracking, self.min_rotor_speed), self.rated_rotor_speed)

    def operating_point(self, mean_wind: float) -> OperatingPoint:
        """The operating point at a mean wind within [cut_in, cut_out] (ValueError outside: parked)."""
        if not (math.isfinite(mean_wind) and self.operates_at(mean_wind)):
            raise ValueError(f"{mean_wind:g} m/s is outside the operating range {self.cut_in:g} .. "
                             f"{self.cut_out:g} m/s (cut-in .. cut-out): the turbine is parked")
        omega = self.rotor_speed(mean_wind)
        if mean_wind >= self.rated_wind:
            power, region = self.rated_power, ABOVE_RATED
        else:
            power, region = self.swept_power_factor * mean_wind ** 3, BELOW_RATED
        torque = power / omega
        return OperatingPoint(mean_wind=float(mean_wind), rotor_speed=omega, torque=torque, power=power,
                              region=region, torque_per_wind=3.0 * torque / mean_wind)

    def generator_torque(self, omega: float, mean_wind: float | None = None) -> float:
        """The generator's torque magnitude at the rotor (N m) at rotor speed omega: k omega^2 below
        rated, rated_power / omega above. With mean_wind, the region is that operating point's (in
        regions 1.5 and 2.5 the k omega^2 shape passes through the operating point, see
        `generator_gain`); without, it is chosen by omega (below or at rated speed: k omega^2)."""
        if mean_wind is None:
            above = omega > self.rated_rotor_speed
            k = self.optimal_gain
        else:
            above = self.operating_point(mean_wind).above_rated
            k = self.generator_gain(mean_wind)
        return self.rated_power / omega if above else k * omega ** 2

    def generator_gain(self, mean_wind: float) -> float:
        """k of the generator's k omega^2 law below rated that balances the mean aerodynamic torque at
        the operating point: the optimal gain in region 2, T / Omega^2 where the speed is clipped."""
        op = self.operating_point(mean_wind)
        return op.torque / op.rotor_speed ** 2

    def wind_torque(self, v, mean_wind: float):
        """Quasi-steady rotor torque (N m) for the wind samples v (m/s) about the operating point of
        mean_wind, before the pitch response: T + (dT/dV) (v - V)."""
        op = self.operating_point(mean_wind)
        return op.torque + op.torque_per_wind * (np.asarray(v, float) - op.mean_wind)


def high_pass(x, dt: float, tau: float) -> np.ndarray:
    """First-order high-pass s tau / (1 + s tau) of the samples x (step dt), settled on x[0] (y_0 = 0):
    y_n = a y_(n-1) + (x_n - x_(n-1)), a = exp(-dt / tau): the continuous filter's response sampled
    exactly for steps at the samples (a step of height h at sample k gives y_n = h exp(-(n - k) dt / tau))."""
    x = np.asarray(x, float)
    a = math.exp(-dt / tau)
    from .linear_filter import lfilter  # scipy.signal's, bit for bit, without its import
    return lfilter([1.0], [1.0, -a], np.diff(x, prepend=x[:1]))
