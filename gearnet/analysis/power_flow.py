"""Shaft torques in the direction of power flow: the one place that decides their sign.

A connector's raw column is the force or torque it puts on its first body (support_force). For a
connector that passes torque from one body to the next (a Shaft, a TorsionalCoupling: its class
says `transmits_torque`) that number is minus the torque it transmits whenever the power flows
from its first body to its second, so a drivetrain's shafts read negative or positive by the
order of `between` and the sense of rotation. Instead, the theta column of such a connector, its
`<name>.T` channel, is the torque it transmits, positive when it carries power from the input
side to the output side at the operating point: its sign is chosen once per connector so that
the static solve's torque is positive (with one nominal speed at both ends, the mean power it
transmits is then positive). With no static torque through it, it is the torque on its second
body, k (theta_a - theta_b) + c (theta_a - theta_b)'.

`present` is applied where results are made (gearnet.analysis.simulate.make_results, every run
and every streamed block) and to the static result (gearnet.analysis.static.solve_static), so
the recording, the tables, the load durations and the DELs all see the same sign. Other
connectors (bearings, supports to ground) keep the force on their first body.
"""
from __future__ import annotations

import numpy as np

_SIGNS = "_torque_signs"  # where a compiled model keeps its signs once decided
SIGN_TOL = 1e-9  # of the largest load torque: a static torque below it is none


def remember(cm, support_force: dict) -> dict:
    """Decide the signs from the raw static support forces (once per compiled model); the signs."""
    signs = cm.__dict__.get(_SIGNS)
    if signs is not None:
        return signs
    scale = max((abs(t) for t in cm.torques.values()), default=0.0)
    signs = {}
    for name in cm.transmitting:
        raw = support_force.get(name)
        on_first = float(np.asarray(raw).reshape(-1)[_theta(cm, name)]) if raw is not None else 0.0
        signs[name] = 1.0 if on_first > SIGN_TOL * max(scale, 1e-300) else -1.0
    cm.__dict__[_SIGNS] = signs
    return signs


def torque_signs(cm) -> dict:
    """{connector: +1 or -1}, the factor from a transmitting connector's raw theta column (the
    torque on its first body) to its torque in the direction of power flow."""
    signs = cm.__dict__.get(_SIGNS)
    if signs is None:
        from .static import solve_static  # decides them (remember) on the way
        try:
            solve_static(cm)
        except ValueError:  # no static state (a run from rest of a model that has none): the default sign
            remember(cm, {})
        signs = cm.__dict__[_SIGNS]
    return signs


def present(cm, support_force: dict, signs: dict | None = None) -> dict:
    """`support_force` with each transmitting connector's theta column in the direction of power
    flow (a new dict; the arrays of other connectors are passed through)."""
    if not cm.transmitting:
        return support_force
    signs = torque_signs(cm) if signs is None else signs
    out = dict(support_force)
    for name, sign in signs.items():
        if name in out and sign != 1.0:
            values = np.array(out[name], dtype=float)
            values[..., _theta(cm, name)] *= sign
            out[name] = values
    return out


def _theta(cm, name) -> int:
    """The column of the theta torque among the connector's support DOFs (a coupling's only one)."""
    dofs = cm.support_dofs.get(name, ["theta"])
    return list(dofs).index("theta")
