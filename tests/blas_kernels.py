"""Two numba kernels for ``tests/unit/test_numba_blas.py``'s fresh interpreters: one that calls
BLAS (``np.dot``) and one that calls LAPACK (``np.linalg.solve``), cached so that only the
first run compiles them."""

import numpy as np
from numba import njit


@njit(cache=True)
def dot(a, b):
    return np.dot(a, b)


@njit(cache=True)
def solve(a, b):
    return np.linalg.solve(a, b)
