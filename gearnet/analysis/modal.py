"""Modal analysis: linearised at the static operating point (mean mesh stiffness, tangent
stiffness of nonlinear connectors), undamped, with the gyroscopic terms of rotating frames.

Natural frequencies in Hz (rigid-body modes as 0 Hz), mode shapes by DOF name, and each mode's
kinetic-energy share by body and by DOF type.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .static import damping_matrix, rigid_body_modes, tangent_stiffness


@dataclass(frozen=True)
class Modes:
    frequency_hz: np.ndarray  # (m,)
    shapes: np.ndarray  # (n, m), real for undamped non-gyroscopic systems, complex otherwise
    dof_names: list
    damping_ratio: np.ndarray | None = None  # (m,) modal estimate; nan for rigid-body modes

    def energy_share(self, k: int) -> np.ndarray:
        """Kinetic-energy share of each DOF in mode k (sums to 1): m_i |phi_i|^2, or with a
        consistent mass (a beam shaft) Re(conj(phi_i) (M phi)_i), whose terms may be slightly negative."""
        phi = self.shapes[:, k]
        e = self._mass * np.abs(phi) ** 2 if self._mass.ndim == 1 else np.real(np.conj(phi) * (self._mass @ phi))
        return e / e.sum()

    def energy_by_body(self, k: int) -> dict:
        out = {}
        for name, e in zip(self.dof_names, self.energy_share(k)):
            body = name.rsplit(".", 1)[0]
            out[body] = out.get(body, 0.0) + float(e)
        return out

    def energy_by_dof_type(self, k: int) -> dict:
        out = {"x": 0.0, "y": 0.0, "z": 0.0, "theta": 0.0}  # and rx, ry where a body tilts
        for name, e in zip(self.dof_names, self.energy_share(k)):
            dof = name.rsplit(".", 1)[1]
            out[dof] = out.get(dof, 0.0) + float(e)
        return out

    def shape(self, k: int) -> dict:
        return dict(zip(self.dof_names, self.shapes[:, k]))

    def to_json(self) -> dict:
        modes = []
        for k, f in enumerate(self.frequency_hz):
            by_body = self.energy_by_body(k)
            modes.append({
                "index": k + 1,
                "frequency_hz": float(f),
                "damping_ratio": None if self.damping_ratio is None or not np.isfinite(self.damping_ratio[k])
                else float(self.damping_ratio[k]),
                "dominant_body": max(by_body, key=by_body.get),
                "energy_by_dof_type": self.energy_by_dof_type(k),
                "energy_by_body": by_body,
                "shape": {n: _jsonable(v) for n, v in self.shape(k).items()},
            })
        return {"dof_names": self.dof_names, "modes": modes}


def _jsonable(v):
    return float(v.real) if abs(v.imag) < 1e-12 * max(abs(v), 1e-300) else [float(v.real), float(v.imag)]


def modal_analysis(cm, q_static) -> Modes:
    M, G = cm.M, cm.G
    K = tangent_stiffness(cm, q_static)
    mass = np.diag(M) if not np.any(M - np.diag(np.diag(M))) else M  # M itself where a beam couples it
    n_rigid = rigid_body_modes(M, K).shape[1]
    if not G.any() and np.allclose(K, K.T, rtol=1e-10, atol=1e-12 * np.abs(K).max()):
        import scipy.linalg  # imported when used: `gearnet info` loads this module, not scipy.linalg
        w2, phi = scipy.linalg.eigh(0.5 * (K + K.T), M)
        w2[:n_rigid] = 0.0
        if (w2 < 0).any():
            raise ValueError("the linearised drivetrain is unstable (negative stiffness eigenvalue)")
        freq = np.sqrt(w2) / (2 * np.pi)
        shapes = phi / np.abs(phi).max(axis=0)
    else:
        freq, shapes = _gyroscopic(M, G, K, n_rigid)
    m = Modes(freq, shapes, list(cm.dof_names), modal_damping(M, damping_matrix(cm), freq, shapes))
    object.__setattr__(m, "_mass", mass)
    return m


def modal_damping(M, C, freq, shapes) -> np.ndarray:
    """Damping ratio of each undamped mode, zeta_k = Re(phi^H C phi) / (2 omega phi^H M phi): the
    modal (light-damping) estimate, which neglects the coupling of modes through C. nan at 0 Hz."""
    zeta = np.full(len(freq), np.nan)
    for k, f in enumerate(freq):
        if f > 0:
            phi = shapes[:, k]
            zeta[k] = float(np.real(np.conj(phi) @ C @ phi) / (2 * 2 * np.pi * f * np.real(np.conj(phi) @ M @ phi)))
    return zeta


def _gyroscopic(M, G, K, n_rigid):
    """Undamped gyroscopic eigenproblem in first-order form; one entry per conjugate pair."""
    n = M.shape[0]
    diagonal = not np.any(M - np.diag(np.diag(M)))
    Minv = np.diag(1.0 / np.diag(M)) if diagonal else np.linalg.inv(M)  # a beam's consistent mass
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ G]])
    lam, vec = np.linalg.eig(A)
    order = np.argsort(np.abs(lam))
    rigid = np.zeros(len(lam), bool)
    rigid[order[:2 * n_rigid]] = True  # each rigid-body mode is a double zero eigenvalue
    idx = np.nonzero(~rigid & (lam.imag > 0))[0]
    idx = idx[np.argsort(lam.imag[idx])]
    freq = np.concatenate([np.zeros(n_rigid), lam.imag[idx] / (2 * np.pi)])
    zero_vecs = vec[:n, order[:2 * n_rigid:2]]
    shapes = np.hstack([zero_vecs, vec[:n, idx]])
    for k in range(shapes.shape[1]):
        j = np.argmax(np.abs(shapes[:, k]))
        shapes[:, k] /= shapes[j, k]
    return freq, shapes
