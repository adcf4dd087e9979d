"""gearnet.assembly.kinematics: the null space that tells a body whose speed the input leaves open
(`_null_space`) is scipy.linalg.null_space's, computed with numpy's SVD. Against scipy's on the
speed constraints' shapes (more rows than columns, fewer, rank-deficient): the same dimension, the
same subspace (projectors equal to 1e-12, a few hundred ulps of the SVD's rounding), orthonormal."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from gearnet.assembly.kinematics import _null_space

RNG = np.random.default_rng(7)
MATRICES = [
    np.array([[1.0, 2.0, 0.0], [0.0, 0.0, 1.0], [1.0, 2.0, 1.0]]),  # rank 2: a loose direction
    RNG.standard_normal((4, 7)),  # under-determined: 3 loose directions
    RNG.standard_normal((9, 5)),  # over-determined, full rank: none
    np.outer(RNG.standard_normal(6), RNG.standard_normal(6)),  # rank 1: 5
    np.array([[97.0, 36.0, 0.0], [0.0, 1.0, -1.0], [1.0, 0.0, 0.0]]),  # a mesh, a shaft, the input: none
]


@pytest.mark.parametrize("A", MATRICES)
def test_the_null_space_is_scipys(A):
    ours, theirs = _null_space(A), scipy.linalg.null_space(A)
    assert ours.shape == theirs.shape
    assert np.allclose(ours @ ours.T, theirs @ theirs.T, rtol=0, atol=1e-12)
    assert np.allclose(ours.T @ ours, np.eye(ours.shape[1]), rtol=0, atol=1e-12)
    assert np.abs(A @ ours).max(initial=0.0) <= 1e-12 * np.abs(A).max()
