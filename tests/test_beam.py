"""Free–free beam modes against published roots, analytic identities and the article's shape values."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antibend.model.beam import free_free_roots, modal_integrals, mode_shape


def test_roots_match_published_values():
    # Free–free beam (docs/model.md; any vibration handbook): roots of cos(l) cosh(l) = 1, 6 decimals.
    published = [4.730041, 7.853205, 10.995608, 14.137165]
    np.testing.assert_allclose(free_free_roots(4), published, atol=5e-7)


def test_roots_tend_to_odd_half_pi():
    n = np.arange(1, 41)
    lam = free_free_roots(40)
    # |cos l| = 1/cosh l, so l - (2n+1) pi/2 ~ ±2 e^{-l}: below 1e-12 from mode 12 on.
    assert np.all(np.abs(lam[11:] - (2 * n[11:] + 1) * np.pi / 2) < 1e-12)
    assert np.all(np.abs(np.cos(lam) * np.cosh(lam) - 1) < 1e-9 * np.cosh(lam))


def test_shape_is_free_free():
    """Free ends: zero bending moment Y'' and shear Y''' at x = 0 and x = L, for high modes too."""
    for lam in free_free_roots(30):
        scale = lam**3
        for k in (2, 3):
            ends = mode_shape(lam, 1.0, [0.0, 1.0], k)
            assert np.all(np.abs(ends) < 1e-9 * scale)


def test_stable_form_equals_textbook_form_for_low_modes():
    lam, length = free_free_roots(1)[0], 26.4
    x = np.linspace(0, length, 11)
    a = lam / length
    s = (np.sin(lam) - np.sinh(lam)) / (np.cosh(lam) - np.cos(lam))
    textbook = np.sin(a * x) + np.sinh(a * x) + s * (np.cos(a * x) + np.cosh(a * x))
    np.testing.assert_allclose(mode_shape(lam, length, x), textbook, atol=1e-13)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(1, 25), length=st.floats(0.5, 50.0))
def test_modal_integral_identities(n, length):
    lam = free_free_roots(n)[-1]
    ints = modal_integrals(lam, length)
    # Free–free identity: int Y^2 = L Y(L)^2 / 4; int Y''^2 = a^4 int Y^2 (Rayleigh quotient = eigenvalue).
    assert ints["Y2"] == pytest.approx(length * mode_shape(lam, length, length) ** 2 / 4, rel=1e-10)
    assert ints["Ypp2"] == pytest.approx((lam / length) ** 4 * ints["Y2"], rel=1e-9)
    # Orthogonality to the rigid modes.
    assert abs(ints["Y"]) < 1e-10 * length * np.sqrt(ints["Y2"] / length)
    assert abs(ints["xY"]) < 1e-10 * length**2 * np.sqrt(ints["Y2"] / length)


def test_modes_are_mutually_orthogonal():
    lams = free_free_roots(8)
    nodes, weights = np.polynomial.legendre.leggauss(200)
    x = (nodes + 1) / 2
    y = np.array([mode_shape(lam, 1.0, x) for lam in lams])
    gram = (y * weights / 2) @ y.T
    off = gram - np.diag(np.diag(gram))
    assert np.max(np.abs(off)) < 1e-11


def test_article_shape_values(vehicle):
    # Apostol, Mazilu & Dumitriu 2025 (docs/model.md, shape values): eps, beta, beta', gamma, gamma', Y_c(l_c/2) printed to 4–5 significant digits.
    lam = free_free_roots(1)[0]
    lc, lb = vehicle.carbody.length, vehicle.bars.length
    l1, l2 = vehicle.support_positions
    assert mode_shape(lam, lc, 22.7) == pytest.approx(-0.7240, abs=5e-5)
    assert mode_shape(lam, lc, 3.7) == pytest.approx(-0.7240, abs=5e-5)
    assert mode_shape(lam, lc, l1) == pytest.approx(1.0590, abs=5e-5)
    assert mode_shape(lam, lc, l2) == pytest.approx(1.0590, abs=5e-5)
    assert mode_shape(lam, lc, l1, 1) == pytest.approx(-0.13313, abs=5e-6)
    assert mode_shape(lam, lc, l2, 1) == pytest.approx(0.13313, abs=5e-6)
    assert mode_shape(lam, lb, 0.0) == pytest.approx(-2.0356, abs=5e-5)
    assert mode_shape(lam, lb, lb) == pytest.approx(-2.0356, abs=5e-5)
    assert mode_shape(lam, lb, 0.0, 1) == pytest.approx(1.7917, abs=5e-5)
    assert mode_shape(lam, lb, lb, 1) == pytest.approx(-1.7917, abs=5e-5)
    assert mode_shape(lam, lc, lc / 2) == pytest.approx(1.2373, abs=5e-5)


def test_article_modal_constants(vehicle):
    """The article's modal masses and stiffnesses, within the rounding of the inputs it used.

    Apostol, Mazilu & Dumitriu 2025 (docs/model.md): m_mc = 35 224 kg, m_m = 975 kg follow from int Y^2 ~ 1.036 L (printed to
    4 digits: ±0.0005 L); k_mc = 88.998 MN/m and k_m = 30.33 MN/m match lambda = 4.73 (3 decimals:
    ±0.0005, i.e. ±4.2e-4 relative on lambda^4).  The exact values differ by less than these roundings.
    """
    lam = free_free_roots(1)[0]
    cb, br = vehicle.carbody, vehicle.bars
    y2_c = modal_integrals(lam, cb.length)["Y2"]
    y2_b = modal_integrals(lam, br.length)["Y2"]
    assert cb.mass / cb.length * y2_c == pytest.approx(35_224, abs=0.0005 * cb.mass)
    assert br.mass / br.length * y2_b == pytest.approx(975, abs=0.0005 * br.mass + 0.5)
    lam4_rel = 4 * 0.0005 / 4.73
    k_mc = cb.bending_stiffness * modal_integrals(lam, cb.length)["Ypp2"]
    k_m = br.youngs_modulus * br.second_moment * modal_integrals(lam, br.length)["Ypp2"]
    assert k_mc == pytest.approx(88.998e6, rel=lam4_rel)
    assert k_m == pytest.approx(30.33e6, rel=lam4_rel + 0.005 / 30.33)


def test_cached_matrices_are_read_only():
    """The matrices a body caches and hands to every caller cannot be changed by one of them."""
    from antibend.model.arrangements import build_system
    from antibend.model.bodies import FiniteElementBeam
    from antibend.model.reduction import reduce_system
    from antibend.parameters.presets import reference_vehicle

    beam = FiniteElementBeam(
        "beam", length=10.0, mass=1000.0, bending_stiffness=1e7, material_damping=0.0, element_size=1.0
    )
    for matrix in (beam.mass_matrix(), beam.stiffness_matrix()):
        with pytest.raises(ValueError, match="read-only"):
            matrix[0, 0] = 0.0
    reduced = reduce_system(build_system(reference_vehicle(), "beam", "fe"))
    body = next(b for b in reduced.bodies if hasattr(b, "transform"))
    for matrix in (body.mass_matrix(), body.stiffness_matrix(), body.damping_matrix()):
        with pytest.raises(ValueError, match="read-only"):
            matrix[0, 0] = 0.0
