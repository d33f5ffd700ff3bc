"""Collocation schemes assert their identities; the interpolant reproduces polynomials."""
from __future__ import annotations

import numpy as np
import pytest

from ocp.transcription.collocation import scheme

SCHEMES = [("trapezoidal", 3), ("hermite-simpson", 3)] + [("radau", d) for d in range(1, 8)]


@pytest.mark.parametrize("method, degree", SCHEMES)
def test_scheme_identities(method, degree):
    """b integrates t^k exactly up to the scheme's degree, A satisfies C(s), A's last row is b."""
    sc = scheme(method, degree)
    sc.check()
    assert sc.exact_degree == {"trapezoidal": 1, "hermite-simpson": 3}.get(method, 2 * degree - 2)


def test_hermite_simpson_is_the_separated_form():
    """Lobatto IIIA with c = (0, 1/2, 1): the c = 1 row is Simpson's rule (1/6, 2/3, 1/6), the
    c = 1/2 row (5/24, 1/3, -1/24) is the Hermite condition x_m = (x_k + x_k+1)/2 + h/8 (f_k - f_k+1)."""
    sc = scheme("hermite-simpson")
    assert np.allclose(sc.A[2], [1 / 6, 2 / 3, 1 / 6])
    hermite = 0.5 * sc.A[2] + np.array([1 / 8, 0, -1 / 8])
    assert np.allclose(sc.A[1], hermite)


def test_radau_points_are_the_flipped_legendre_gauss_radau_nodes():
    """Radau IIA degree 2: c = (1/3, 1), b = (3/4, 1/4) (Hairer & Wanner, Table IV.5.5)."""
    sc = scheme("radau", 2)
    assert np.allclose(sc.c, [1 / 3, 1]) and np.allclose(sc.b, [3 / 4, 1 / 4])


@pytest.mark.parametrize("method, degree", SCHEMES)
def test_interpolant_integrates_stage_polynomials(method, degree):
    """x(theta) = x0 + sum_j beta_j(theta) F_j is exact for x' = p(theta) of degree < stages."""
    sc = scheme(method, degree)
    theta = np.linspace(0, 1, 7)
    k = sc.stages - 1
    F = sc.c ** k                       # derivative theta^k sampled at the stages
    assert np.allclose(sc.beta(theta) @ F, theta ** (k + 1) / (k + 1), atol=1e-12)
