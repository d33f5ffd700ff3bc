"""Collocation schemes as data: points c, Butcher matrix A, weights b, with self-checks.

Every scheme is the implicit Runge-Kutta collocation method on its points c in [0, 1]:
a_ij = int_0^{c_i} l_j(s) ds and b_j = int_0^1 l_j(s) ds, where l_j are the Lagrange
polynomials on c. On an interval of length h with stage derivatives F_j = f(X_j, U_j, t_j)
the stage states are X_i = x_k + h sum_j a_ij F_j, and the continuous state is
x(t_k + theta h) = x_k + h sum_j beta_j(theta) F_j with beta_j(theta) = int_0^theta l_j.

- trapezoidal:      c = {0, 1} (Lobatto IIIA, 2 stages; order 2).
- hermite-simpson:  c = {0, 1/2, 1} (Lobatto IIIA, 3 stages; the separated Hermite-Simpson
  form: the c = 1/2 row is the Hermite interpolation condition, the c = 1 row is Simpson's
  rule; order 4). Betts (2010), Practical Methods for Optimal Control, Sec. 4.6.
- radau (degree d): c = the d Legendre-Gauss-Radau points in (0, 1] including 1 (Radau IIA;
  order 2d - 1), from ``casadi.collocation_points(d, 'radau')``. Hairer & Wanner (1996),
  Solving ODEs II, Sec. IV.5; Garg et al. (2010), Automatica 46(11).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

METHODS = ("trapezoidal", "hermite-simpson", "radau")


@dataclass(frozen=True)
class Scheme:
    """Collocation points c, Butcher matrix A, quadrature weights b, quadrature exactness."""
    name: str
    c: np.ndarray
    A: np.ndarray
    b: np.ndarray
    exact_degree: int   # b integrates polynomials up to this degree exactly

    @property
    def stages(self) -> int:
        return len(self.c)

    @property
    def starts_at_node(self) -> bool:
        """True when c_0 = 0 (Lobatto): the first stage is the interval's start node."""
        return self.c[0] == 0.0

    @property
    def active(self) -> np.ndarray:
        """Indices of the stages with c > 0: one defect row (nx equations) per active stage."""
        return np.flatnonzero(self.c > 0.0)

    @property
    def interior(self) -> np.ndarray:
        """Indices of the stages strictly inside (0, 1): their states are extra variables."""
        return np.flatnonzero((self.c > 0.0) & (self.c < 1.0))

    def beta(self, theta) -> np.ndarray:
        """beta_j(theta) = int_0^theta l_j(s) ds, shape (len(theta), stages)."""
        theta = np.atleast_1d(np.asarray(theta, dtype=float))
        return np.stack([np.polyval(p, theta) for p in _integrated_basis(tuple(self.c))], axis=1)

    def check(self) -> None:
        """Assert the identities that make this a collocation method (raises AssertionError)."""
        s, c, A, b = self.stages, self.c, self.A, self.b
        assert np.all(np.diff(c) > 0) and c[-1] == 1.0, "points increase and end at 1"
        for k in range(self.exact_degree + 1):  # quadrature exact to its degree
            assert abs(b @ c ** k - 1.0 / (k + 1)) < 1e-12, f"b fails on t^{k}"
        for k in range(s):  # simplifying condition C(s): stage rows integrate degree < s
            assert np.allclose(A @ c ** k, c ** (k + 1) / (k + 1), atol=1e-12), f"A fails C({k})"
        assert np.allclose(A[-1], b, atol=1e-14), "stiffly accurate: last row of A equals b"
        assert abs(b.sum() - 1.0) < 1e-12, "weights sum to one (constants integrate exactly)"
        if self.starts_at_node:
            assert np.allclose(A[0], 0.0), "the start stage is the node itself"


@lru_cache(maxsize=None)
def _integrated_basis(c: tuple) -> list:
    out = []
    for j in range(len(c)):
        p = np.poly1d([1.0])
        for m, cm in enumerate(c):
            if m != j:
                p *= np.poly1d([1.0, -cm]) / (c[j] - cm)
        out.append(np.polyint(p).coeffs)  # zero at 0
    return out


def _from_points(name: str, c, exact_degree: int) -> Scheme:
    c = np.asarray(c, dtype=float)
    basis = _integrated_basis(tuple(c))
    A = np.array([[np.polyval(p, ci) for p in basis] for ci in c])
    b = np.array([np.polyval(p, 1.0) for p in basis])
    scheme = Scheme(name, c, A, b, exact_degree)
    scheme.check()
    return scheme


@lru_cache(maxsize=None)
def scheme(method: str, degree: int = 3) -> Scheme:
    """The scheme named in a config: trapezoidal, hermite-simpson, or radau of ``degree``."""
    if method == "trapezoidal":
        return _from_points(method, [0.0, 1.0], 1)
    if method == "hermite-simpson":
        return _from_points(method, [0.0, 0.5, 1.0], 3)
    if method == "radau":
        pts = ca.collocation_points(degree, "radau")
        return _from_points(f"radau{degree}", pts, 2 * degree - 2)
    raise ValueError(f"unknown transcription method '{method}'")
