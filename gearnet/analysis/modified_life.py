"""ISO 281:2007 modified rating life L10m = a1 a_ISO L10 (a1 = 1: 90 % reliability) of a rated
bearing over a load history (docs/design_loads.md, "Modified rating life"; the factors:
gearnet.physics.life_modification, the oil: gearnet.physics.lubricant).

    inputs = modified_inputs(life_rating, lubrication)   # at ModelInfo time: d_m, C_u, e_C, nu, assumptions
    bins = DamageBins(C, p); bins.add(P, revolutions)    # as the run streams
    modified_life(bins, inputs, kind, mean_rpm) -> ModifiedLife (L10m, a_ISO, kappa, nu1, note)

a_ISO depends on the load P (through e_C C_u / P), so over a varying load the damage is summed per
load bin with its own a_ISO (ISO 281's practice for a load spectrum, as ISO 16281 does):
1 / L10m = sum_i (U_i / L10m_i), U_i the share of the revolutions at P_i, L10m_i = a_ISO(P_i)
(C / P_i)^p. The bins are BIN_DECADE wide in log10(P/C), each keeping the exact sums of (P/C)^p
rev and rev (L10 from them is exact); its a_ISO is taken at the bin's own p-mean load. kappa =
nu / nu1 at the window's mean speed (the speed L10h is given at).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..physics import life_modification as iso

BIN_DECADE = 0.002  # decades of P/C per bin: a_ISO changes by well under 0.1 % across one
LOG_MIN, LOG_MAX = -7.0, 1.0  # P/C from 1e-7 (a_ISO is 50 there) to 10 (beyond any rating); outside: the end bins
N_BINS = int(round((LOG_MAX - LOG_MIN) / BIN_DECADE))
ASSUMED_C0_RATIO = {"roller": 1.0, "ball": 0.5}  # C0 / C assumed when neither C_u nor C0 is given


@dataclass(frozen=True)
class ModifiedLife:
    L10m: float  # 1e6 rev (nan: not computed, `note` says why)
    a_ISO: float  # the effective factor L10m / L10
    kappa: float
    rated_viscosity: float  # nu1, mm^2/s
    note: str = ""


def _lubrication_dict(lubrication) -> dict:
    from ..components.lubrication import DEFAULT
    lub = lubrication if lubrication is not None else DEFAULT
    return lub if isinstance(lub, dict) else lub.to_dict()


def modified_inputs(rating: dict, lubrication=None) -> dict:
    """What L10m needs of a rated bearing besides its load: d_m (mm), C_u (N) and its source, e_C and
    its source, the oil's nu (mm^2/s) and the assumptions, as plain data. The bearing's own
    lubrication (rating["lubrication"]) before the assembly's `lubrication`, before the default."""
    kind = rating.get("rating_kind") or ("roller" if rating.get("life_exponent", 3.0) > 3.0 else "ball")
    dm_m = rating.get("mean_diameter")
    lub = _lubrication_dict(rating.get("lubrication") or lubrication)
    assumed = [f"lubrication: {lub['assumed']}"] if lub.get("assumed") else []
    out = {"kind": kind, "thrust": bool(rating.get("thrust")), "lubrication": lub, "viscosity": lub["viscosity"],
           "mean_diameter": None if dm_m is None else 1e3 * dm_m, "assumed": assumed, "problem": ""}
    if dm_m is None:
        out["problem"] = "no d_m: give the rating's bore and outer_diameter"
        return out
    dm = 1e3 * dm_m
    c = rating.get("dynamic_load_rating")
    if rating.get("fatigue_load_limit"):
        out["fatigue_load_limit"], out["fatigue_load_limit_source"] = float(rating["fatigue_load_limit"]), "catalogue"
    elif rating.get("static_load_rating"):
        out["fatigue_load_limit"] = iso.fatigue_load_limit(float(rating["static_load_rating"]), dm, kind)
        out["fatigue_load_limit_source"] = "ISO 281 Annex B from C0"
    elif c:
        ratio = ASSUMED_C0_RATIO[kind]
        out["fatigue_load_limit"] = iso.fatigue_load_limit(ratio * float(c), dm, kind)
        out["fatigue_load_limit_source"] = f"assumed: C0 = {ratio:g} C, then ISO 281 Annex B"
        assumed.append(f"C_u: without fatigue_load_limit or static_load_rating, C0 = {ratio:g} C is assumed (the low "
                       f"end of catalogue C0/C for {kind} bearings) and C_u = {out['fatigue_load_limit'] / 1e3:.4g} kN "
                       "follows by ISO 281 Annex B")
    if lub.get("contamination_factor") is not None:
        out["contamination_factor"], out["contamination_source"] = float(lub["contamination_factor"]), "given"
    else:
        out["contamination_factor"] = iso.contamination_factor(lub["cleanliness"], dm)
        out["contamination_source"] = (f"ISO 281 Table 13, {lub['cleanliness']} cleanliness, d_m "
                                       f"{'<' if dm < iso.DM_SPLIT else '>='} 100 mm (the range's lower value)")
    return out


class DamageBins:
    """Sums of (P/C)^p rev and of rev per log10(P/C) bin."""

    def __init__(self, c: float, p: float):
        self.c, self.p = float(c), float(p)
        self.damage = np.zeros(N_BINS)
        self.revolutions = np.zeros(N_BINS)

    def add(self, P, rev, damage=None) -> None:
        """damage: (P/C)^p rev per sample when the caller has it (the bearing's sum: not computed twice)."""
        ratio = np.asarray(P, dtype=float) / self.c
        with np.errstate(divide="ignore"):
            index = np.floor((np.log10(ratio) - LOG_MIN) / BIN_DECADE)
        index = np.clip(np.nan_to_num(index, nan=0.0, neginf=0.0), 0, N_BINS - 1).astype(np.int64)
        self.damage += np.bincount(index, ratio ** self.p * rev if damage is None else damage, N_BINS)
        self.revolutions += np.bincount(index, rev, N_BINS)


def modified_life(bins: DamageBins, inputs: dict, mean_rpm: float) -> ModifiedLife:
    """L10m of the binned history at the mean speed (nan with the reason where ISO 281 gives none)."""
    nan = math.nan
    if inputs.get("problem"):
        return ModifiedLife(nan, nan, nan, nan, inputs["problem"])
    if not mean_rpm > 0 or not bins.revolutions.sum() > 0:
        return ModifiedLife(nan, nan, nan, nan, "it did not turn")
    nu1 = float(iso.rated_viscosity(mean_rpm, inputs["mean_diameter"]))
    kappa = inputs["viscosity"] / nu1
    used = bins.revolutions > 0
    damage = bins.damage[used]
    if not damage.sum() > 0:
        return ModifiedLife(math.inf, nan, kappa, nu1, "no load")
    P = bins.c * (damage / bins.revolutions[used]) ** (1.0 / bins.p)
    x = inputs["contamination_factor"] * inputs["fatigue_load_limit"] / P
    try:
        a = iso.life_modification(inputs["kind"], kappa, x, inputs["thrust"])
    except iso.KappaError as exc:
        return ModifiedLife(nan, nan, kappa, nu1, f"{exc}: no L10m")
    life = bins.revolutions.sum() / float(np.sum(damage / a))
    l10 = bins.revolutions.sum() / damage.sum()
    note = "kappa above 4: taken as 4 (ISO 281)" if kappa > iso.KAPPA_MAX else ""
    return ModifiedLife(life, life / l10, kappa, nu1, note)


__all__ = ["DamageBins", "ModifiedLife", "modified_inputs", "modified_life"]


def kappa_problems(spec, speeds) -> list:
    """SpecErrors, located at the lubrication that applies, of the rated bearings whose viscosity
    ratio at their nominal speed is below ISO 281's 0.1 (bad input: the oil is too thin for the
    bearing there). The default lubrication is not the user's input: there the result is flagged
    instead (modified_life's note)."""
    from ..errors import SpecError
    out = []
    for name, con in spec.connectors.items():
        rating = con.life_rating() if callable(getattr(con, "life_rating", None)) else None
        if not rating or not rating.get("dynamic_load_rating") or rating.get("mean_diameter") is None:
            continue
        lub = rating.get("lubrication") or (None if spec.lubrication is None else spec.lubrication.to_dict())
        if lub is None or not lub.get("where"):
            continue
        n = abs(speeds.get(con.ports[0], 0.0) - speeds.get(con.ports[1], 0.0)) * 30.0 / math.pi
        if n == 0.0:
            continue
        dm = 1e3 * rating["mean_diameter"]
        nu1 = float(iso.rated_viscosity(n, dm))
        kappa = lub["viscosity"] / nu1
        if kappa < iso.KAPPA_MIN:
            file, line, key = lub["where"]
            out.append(SpecError(f"{name}: kappa = nu / nu1 = {lub['viscosity']:.4g} / {nu1:.4g} = {kappa:.3g} at its "
                                 f"nominal {n:.4g} rpm (d_m {dm:.4g} mm) is below 0.1, outside ISO 281's a_ISO: a "
                                 "higher viscosity grade or a lower temperature", file, line, key))
    return out
