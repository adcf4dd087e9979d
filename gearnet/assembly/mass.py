"""The kernel's view of the mass matrix: 1 / the diagonal where M is diagonal, and a sparse
Cholesky factor of the block of DOFs that a consistent mass (a beam shaft's) couples.

The kernel divides the forces by the diagonal, then solves L L^T a_C = f_C in place on the coupled
DOFs C (forward, then back substitution: no scratch, nothing allocated). C is ordered by reverse
Cuthill-McKee, so a beam's banded mass keeps its factor banded. A model without a coupled mass has
C empty, and the kernel's two loops over it do nothing.
"""
from __future__ import annotations

import numpy as np


def mass_arrays(M: np.ndarray) -> dict:
    """inv_mass (0 for a DOF without mass, 1 on the coupled DOFs) and the mc_* arrays of the factor."""
    n = M.shape[0]
    diag = np.diag(M).copy()
    off = M - np.diag(diag)
    coupled = np.nonzero(np.any(off != 0.0, axis=1))[0]
    inv_mass = np.zeros(n)
    inv_mass[diag > 0] = 1.0 / diag[diag > 0]
    inv_mass[coupled] = 1.0
    block = M[np.ix_(coupled, coupled)]
    order = _rcm(block) if len(coupled) else []
    dofs = coupled[np.asarray(order, dtype=np.int64)]
    L = np.linalg.cholesky(M[np.ix_(dofs, dofs)]) if len(dofs) else np.zeros((0, 0))
    lo, up = np.tril(L, -1), np.tril(L, -1).T
    return dict(inv_mass=inv_mass, mc_dof=dofs.astype(np.int64), mc_diag=np.diag(L).copy(),
                **_csr("mc_lo", lo), **_csr("mc_up", up))


def _rcm(block: np.ndarray) -> np.ndarray:
    """The reverse Cuthill-McKee order of a symmetric block (scipy.sparse.csgraph's, imported only
    for a model with a coupled mass: `gearnet info` on a model without stays without scipy.sparse)."""
    import scipy.sparse
    from scipy.sparse.csgraph import reverse_cuthill_mckee
    return reverse_cuthill_mckee(scipy.sparse.csr_matrix(block), symmetric_mode=True)


def _csr(prefix, a) -> dict:
    """CSR of a's non-zeros: rows of positions in mc_dof."""
    ptr, idx, val = [0], [], []
    for row in a:
        nz = np.nonzero(row)[0]
        idx.extend(nz)
        val.extend(row[nz])
        ptr.append(len(idx))
    return {f"{prefix}_ptr": np.array(ptr, dtype=np.int64), f"{prefix}_idx": np.array(idx, dtype=np.int64),
            f"{prefix}_val": np.array(val, dtype=np.float64)}
