"""Loads lowered for the kernel: every load's part at its body's nominal speed, `balance` resolved
by power (sum T_k Omega_k = 0), `operating_curve` generators by the region of the wind torque's
operating point (k w^2 below rated, P / w above), collected by kind."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import SpecErrors

MAX_SERIES_SAMPLES = 10_000_000  # of the balancing torque's grid (gearnet.components.loads has the same)


@dataclass(frozen=True)
class LoweredLoads:
    """Loads as the kernel reads them."""

    constant: dict  # body -> N m
    series: list  # (body, t0, dt, values) on uniform grids
    speed: list  # (body, k, Omega) of -k w|w| laws
    channels: dict  # load name -> ("constant", T) | ("series", t0, dt, values) | ("speed", k, Omega, body)
    #                 | ("power", P, Omega, body, (t0, dt, values) or None): P / w plus the series
    wind: tuple | None  # (t, v) of the wind speed, for the post-pass
    mean_torque: dict  # load name -> mean torque, N m
    power: list = ()  # (body, P, Omega) of P / w laws
    # load name -> (body, N m) at rest at the nominal speed and t = 0 (LoadPart.static_torque): the static solve's
    static_torque: dict = field(default_factory=dict)


def _balancing_series(parts: dict, loads: list, speeds: dict, w: float):
    """(t0, dt, values) of the torque at speed w that balances the varying loads' power at every
    instant (and the constant loads' mean power), on the finest of their grids; None if none varies."""
    varying = [(ld, parts[ld.name].series) for ld in loads if ld.name in parts and parts[ld.name].series]
    if not varying:
        return None
    dt = min(s[1] for _, s in varying)
    t0 = min(s[0] for _, s in varying)
    t1 = max(s[0] + s[1] * (len(s[2]) - 1) for _, s in varying)
    if (t1 - t0) / dt + 1 > MAX_SERIES_SAMPLES:
        raise ValueError(f"balancing the varying loads needs {(t1 - t0) / dt + 1:.3g} samples (their finest step "
                         f"{dt:g} s over {t1 - t0:g} s), over the limit of {MAX_SERIES_SAMPLES:.0e}")
    grid = np.arange(t0, t1 + 0.5 * dt, dt)
    p = np.zeros_like(grid)
    steady = sum(part.mean * speeds.get(ld.body, 0.0) for ld in loads if ld.name in parts
                 for part in (parts[ld.name],) if part.series is None)
    for ld, (s0, sdt, vals) in varying:
        p += np.interp(grid, s0 + sdt * np.arange(len(vals)), vals) * speeds.get(ld.body, 0.0)
    return float(t0), float(dt), -(p + steady) / w


def lower_loads(loads: list, speeds: dict, where: dict | None = None) -> LoweredLoads:
    """Constant, series and speed parts of every load; `balance` loads resolved by power.

    With `where` ({load name: its located mapping}) a load that cannot be lowered is a SpecErrors
    located at it; without, a ValueError."""
    def fail(ld, key, message):
        spec = (where or {}).get(ld.name)
        if spec is None or not hasattr(spec, "error"):
            raise ValueError(f"load {ld.name!r}: {message}")
        raise SpecErrors([spec.error(key, message) if key in spec else spec.error_here(message)])

    parts = {}
    for ld in loads:
        if not ld.balance:
            try:
                parts[ld.name] = ld.lowered(speeds.get(ld.body, 0.0))
            except ValueError as exc:
                fail(ld, "body", str(exc).removeprefix(f"load {ld.name!r}: "))
    balancing = [ld for ld in loads if ld.balance or getattr(ld, "follows_curve", False)]
    if len(balancing) > 1:
        fail(balancing[1], "value", f"only one load may be 'balance' or 'operating_curve' "
                                    f"({', '.join(ld.name for ld in balancing)})")
    for ld in balancing:
        w = speeds.get(ld.body, 0.0)
        curve_law = getattr(ld, "follows_curve", False)
        word = "operating_curve" if curve_law else "balance"
        if w == 0.0:
            fail(ld, "body", f"'{word}' needs a body with a nominal speed")
        power = sum(parts[o.name].mean * speeds.get(o.body, 0.0) for o in loads if o is not ld)
        if curve_law:
            parts[ld.name] = _curve_generator(ld, loads, power, w, fail)
            continue
        try:
            series = _balancing_series(parts, loads, speeds, w)
        except ValueError as exc:
            fail(ld, "value", str(exc))
        parts[ld.name] = ld.balanced(-power / w, w, series)
    constant, series, speed, power_laws, channels = {}, [], [], [], {}
    wind = None
    others = [ld for ld in loads if ld not in balancing]
    for ld in balancing + others:
        part, w = parts[ld.name], speeds.get(ld.body, 0.0)
        if part.speed_k is not None:
            speed.append((ld.body, part.speed_k, w))
            channels[ld.name] = ("speed", part.speed_k, w, ld.body)
        elif part.power is not None:
            power_laws.append((ld.body, part.power, w))
        elif part.series is None:
            constant[ld.body] = constant.get(ld.body, 0.0) + part.constant
            channels[ld.name] = ("constant", part.constant)
        wind = part.wind or wind
    for ld in others + balancing:  # series in order, the balancing one last
        part = parts[ld.name]
        if part.series is not None:
            t0, dt, vals = part.series
            series.append((ld.body, t0, dt, np.asarray(vals, float)))
            channels[ld.name] = ("series", t0, dt, np.asarray(vals, float))
        if part.power is not None:
            extra = None if part.series is None else channels[ld.name][1:]
            channels[ld.name] = ("power", part.power, speeds.get(ld.body, 0.0), ld.body, extra)
    static = {ld.name: (ld.body, parts[ld.name].static_torque(speeds.get(ld.body, 0.0))) for ld in loads}
    return LoweredLoads(constant, series, speed, channels, wind, {ld.name: parts[ld.name].mean for ld in loads},
                        power_laws, static)


def _curve_generator(ld, loads, power, w, fail):
    """The part of an `operating_curve` generator at speed w balancing the other loads' mean power:
    below rated -k w|w| (k through the operating point: the optimal gain in region 2), above rated
    the constant power -power / w on the low-pass filtered speed, whose corner lies below the
    drivetrain's modes: the torque -power / Omega (docs/model.md section 14; the same law on the
    instantaneous speed would damp the first torsional mode negatively)."""
    from ..components.load_part import LoadPart
    curves = [o for o in loads if getattr(o, "curve", None) is not None]
    if len(curves) != 1:
        fail(ld, "value", "'operating_curve' needs exactly one WindTorque with an operating_curve"
                          f"{'' if not curves else ' (there are ' + ', '.join(o.name for o in curves) + ')'}")
    mean = -power / w
    if curves[0].operating_point().above_rated:
        return LoadPart(mean=mean, constant=mean)
    return LoadPart(mean=mean, speed_k=-mean / (w * abs(w)))
