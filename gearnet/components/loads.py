"""Loads: external torques on a body's theta (causal inputs, not connectors).

`value: balance` gives the torque that balances the power of every other load at the nominal
speeds (a generator in steady state): sum of T_k Omega_k = 0.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..params import Param, read_params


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


TORQUE_PARAMS = {
    "body": Param(kind="str"),
    "value": Param(kind="any"),
    "sense": Param(kind="choice", default="ccw", choices=("ccw", "driving", "braking")),
}


def torque_from_spec(name, spec, errors):
    from ..units import UnitError, to_si
    n_err = len(errors)
    p = read_params(spec, TORQUE_PARAMS, errors, ignore=("type",))
    if len(errors) > n_err:
        return None
    value = None
    if p["value"] != "balance":
        try:
            value = to_si(p["value"], "torque")
        except UnitError as exc:
            errors.append(spec.error("value", f"{exc} (or 'balance')"))
            return None
    return Torque(name=name, body=p["body"], value=value, sense=p["sense"])


def resolve_balance(loads: list, speeds: dict):
    """Signed torques {load name: T}; a `balance` load takes minus the power of the others."""
    out, balancing = {}, []
    for ld in loads:
        if ld.value is None:
            balancing.append(ld)
        else:
            out[ld.name] = ld.signed(speeds.get(ld.body, 0.0))
    if balancing:
        if len(balancing) > 1:
            raise ValueError("only one load may be 'balance'")
        ld = balancing[0]
        w = speeds.get(ld.body, 0.0)
        if w == 0.0:
            raise ValueError(f"load {ld.name!r}: 'balance' needs a body with a nominal speed")
        power = sum(out[o.name] * speeds.get(o.body, 0.0) for o in loads if o is not ld)
        out[ld.name] = -power / w
    return out
