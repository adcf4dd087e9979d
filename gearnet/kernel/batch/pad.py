"""Cases whose load laws differ, made to share a batch: each case gets the law entries of all.

A design-load set mixes bins below and above rated: below, the generator's torque is the speed law
-k w |w| (block load_speed); above, constant power P / w (block load_power) on the generator and
the pitched rotor. Their kernels differ in those blocks' entries only, so they could not share a
batched kernel. `pad_laws` gives every case an entry for each DOF that any case of the batch has a
law on; an entry a case lacks adds exactly nothing: k = 0 (f - 0 k w |w| = f), P = 0 at a nominal
speed of infinity (f + 0 / inf = f). Every case's forces are then its own to the bit.

A block where a case has two laws on one DOF is left as it is (the order of their sums would
change): such cases share a batch only with cases of the same entries.
"""
from __future__ import annotations

import math

import numpy as np

from ..schema import KernelData

# The blocks that can be padded: their DOF array, and each value array's entry that adds nothing.
NULL_ENTRIES = {
    "sp_dof": {"sp_k": 0.0, "sp_w": 0.0},  # load_speed: -k w |w| with k = 0
    "pw_dof": {"pw_p": 0.0, "pw_w": math.inf},  # load_power: P / (Omega + theta') with P = 0, Omega = inf
}


def paddable(kernel, dof_name: str) -> bool:
    """Whether `kernel`'s laws of the block with DOF array `dof_name` can be padded: one law a DOF."""
    dofs = np.asarray(getattr(kernel, dof_name)).tolist()
    return len(set(dofs)) == len(dofs)


def pad_laws(kernels) -> list:
    """The KernelData `kernels` (a batch's cases, in order), each with the law entries of every
    case in the blocks of NULL_ENTRIES (in the order the DOFs first appear); unchanged where the
    cases' entries are equal already, or where one case has two laws on one DOF."""
    kernels = list(kernels)
    fields = [k._asdict() for k in kernels]
    for dof_name, nulls in NULL_ENTRIES.items():
        dofs = [np.asarray(getattr(k, dof_name)).tolist() for k in kernels]
        if all(d == dofs[0] for d in dofs) or not all(paddable(k, dof_name) for k in kernels):
            continue
        union = list(dict.fromkeys(i for d in dofs for i in d))
        for own, case in zip(dofs, fields):
            at = {dof: j for j, dof in enumerate(own)}
            values = {name: np.asarray(case[name]) for name in nulls}
            case[dof_name] = _like(np.array(union, dtype=np.int64), case[dof_name])
            for name, null in nulls.items():
                padded = np.array([values[name][at[i]] if i in at else null for i in union], dtype=np.float64)
                case[name] = _like(padded, values[name])
    return [KernelData(**f) for f in fields]


def _like(new, old):
    """`new` read-only where `old` is (the compiled kernels are typed on it: no new specialisation)."""
    new.setflags(write=np.asarray(old).flags.writeable)
    return new
