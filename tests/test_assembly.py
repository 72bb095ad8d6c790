"""The one assembly against the matrices of Apostol, Mazilu & Dumitriu 2025 (corrected, docs/model.md), limits, and invariants."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antibend import build_system, frequency_response, natural_modes
from antibend.model.beam import free_free_roots, mode_shape
from antibend.parameters import Vehicle
from antibend.parameters.config import update_vehicle


def _spec_constants(v):
    """eps, beta, beta', gamma, gamma' and the modal constants, straight from the beam formulas."""
    lam = free_free_roots(1)[0]
    cb, br, sus = v.carbody, v.bars, v.suspension
    l1, _ = v.support_positions
    nodes, w = np.polynomial.legendre.leggauss(80)

    def integrals(length):
        x = (nodes + 1) * length / 2
        return (w * length / 2) @ mode_shape(lam, length, x) ** 2, (w * length / 2) @ mode_shape(lam, length, x, 2) ** 2

    y2c, ypp2c = integrals(cb.length)
    y2b, ypp2b = integrals(br.length)
    return {
        "eps": mode_shape(lam, cb.length, sus.position_1),
        "beta": mode_shape(lam, cb.length, l1),
        "betap": mode_shape(lam, cb.length, l1, 1),
        "gamma": mode_shape(lam, br.length, 0.0),
        "gammap": mode_shape(lam, br.length, 0.0, 1),
        "m_mc": cb.mass / cb.length * y2c,
        "k_mc": cb.bending_stiffness * ypp2c,
        "m_m": br.mass / br.length * y2b,
        "k_m": br.youngs_modulus * br.second_moment * ypp2b,
    }


def _index(system, names):
    coords = system.coordinate_names
    return [coords.index(n) for n in names]


SYM = ["carbody bounce", "carbody bending", "bars bounce", "bars bending"]
ANTI = ["carbody pitch", "bars pitch"]


@pytest.mark.parametrize("factor", [math.inf, 2.0])
@pytest.mark.parametrize("kz", [0.0, 1e6, 1e10])
def test_symmetric_set_matches_spec(vehicle, kz, factor):
    v = update_vehicle(vehicle, {"fastening.vertical_stiffness": kz, "fastening.longitudinal_factor": factor})
    s = build_system(v, "beam")
    c = _spec_constants(v)
    kzc, czc = v.suspension.vertical_stiffness / 2, v.suspension.vertical_damping / 2
    kt, ke, h = v.rotational_stiffness, v.effective_axial_stiffness, v.bars.lever_arm
    e, b, bp, g, gp = c["eps"], c["beta"], c["betap"], c["gamma"], c["gammap"]
    m, br = v.carbody.mass, v.bars.mass
    # Apostol, Mazilu & Dumitriu 2025, symmetric set (corrected: docs/model.md) q = [z_c, T_c, z, T].
    k_spec = np.array(
        [
            [4 * (kzc + kz), 4 * (e * kzc + b * kz), -4 * kz, -4 * g * kz],
            [0, c["k_mc"] + 4 * e**2 * kzc + 4 * b**2 * kz + 4 * bp**2 * kt + 8 * bp**2 * h**2 * ke, -4 * b * kz,
             -4 * (b * g * kz - bp * gp * kt)],
            [0, 0, 4 * kz, 4 * g * kz],
            [0, 0, 0, 2 * c["k_m"] + 4 * g**2 * kz + 4 * gp**2 * kt],
        ]
    )  # fmt: skip
    k_spec = np.triu(k_spec) + np.triu(k_spec, 1).T
    m_spec = np.diag([m, c["m_mc"], 2 * br, 2 * c["m_m"]])
    c_spec = np.zeros((4, 4))
    c_spec[:2, :2] = [[4 * czc, 4 * e * czc], [4 * e * czc, c["k_mc"] * v.carbody.material_damping + 4 * e**2 * czc]]
    c_spec[3, 3] = 2 * c["k_m"] * v.bars.material_damping
    i = _index(s, SYM)
    scale = np.abs(k_spec).max()
    np.testing.assert_allclose(s.stiffness[np.ix_(i, i)], k_spec, rtol=1e-12, atol=1e-12 * scale)
    np.testing.assert_allclose(s.mass[np.ix_(i, i)], m_spec, rtol=1e-12)
    np.testing.assert_allclose(s.damping[np.ix_(i, i)], c_spec, rtol=1e-12, atol=1e-9)
    # Force per unit symmetric input: [4 k_zc, 4 eps k_zc, 0, 0] (+ i w times the damping part).
    u = np.array([1.0, 1.0])
    np.testing.assert_allclose((s.input_stiffness @ u)[i], [4 * kzc, 4 * e * kzc, 0, 0], rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose((s.input_damping @ u)[i], [4 * czc, 4 * e * czc, 0, 0], rtol=1e-12, atol=1e-6)
    # The symmetric and antisymmetric sets do not couple when the supports are symmetric.
    j = _index(s, ANTI)
    assert np.max(np.abs(s.stiffness[np.ix_(i, j)])) < 1e-9 * scale
    assert np.max(np.abs((s.input_stiffness @ u)[j])) < 1e-9


@pytest.mark.parametrize("kz", [0.0, 1e6, 1e10])
def test_antisymmetric_set_matches_spec(vehicle, kz):
    v = update_vehicle(vehicle, {"fastening.vertical_stiffness": kz})
    s = build_system(v, "beam")
    kzc, czc = v.suspension.vertical_stiffness / 2, v.suspension.vertical_damping / 2
    a_c = (v.suspension.position_1 - v.suspension.position_2) / 2
    lb, kt = v.bars.length, v.rotational_stiffness
    # Apostol, Mazilu & Dumitriu 2025, antisymmetric set (corrected: docs/model.md) q = [theta_c, theta].
    coupling = lb**2 * kz + 4 * kt
    k_spec = np.array([[4 * a_c**2 * kzc + coupling, -coupling], [-coupling, coupling]])
    m_spec = np.diag([v.carbody.mass * v.carbody.length**2 / 12, 2 * v.bars.mass * lb**2 / 12])
    j = _index(s, ANTI)
    np.testing.assert_allclose(s.stiffness[np.ix_(j, j)], k_spec, rtol=1e-12)
    np.testing.assert_allclose(s.mass[np.ix_(j, j)], m_spec, rtol=1e-12)
    np.testing.assert_allclose(s.damping[np.ix_(j, j)], [[4 * a_c**2 * czc, 0], [0, 0]], rtol=1e-12, atol=1e-9)
    u = np.array([1.0, -1.0])
    np.testing.assert_allclose((s.input_stiffness @ u)[j], [4 * a_c * kzc, 0], rtol=1e-12, atol=1e-6)


def test_reference_cases_drop_the_bars(vehicle):
    c = _spec_constants(vehicle)
    kzc = vehicle.suspension.vertical_stiffness / 2
    none, spring = build_system(vehicle, "none"), build_system(vehicle, "spring")
    assert none.coordinate_names == spring.coordinate_names == ["carbody bounce", "carbody pitch", "carbody bending"]
    i = _index(none, ["carbody bounce", "carbody bending"])
    e, bp, h, k = c["eps"], c["betap"], vehicle.bars.lever_arm, vehicle.bars.axial_stiffness
    k_none = np.array([[4 * kzc, 4 * e * kzc], [4 * e * kzc, c["k_mc"] + 4 * e**2 * kzc]])
    np.testing.assert_allclose(none.stiffness[np.ix_(i, i)], k_none, rtol=1e-12)
    # Spring model: k_e = k, k_z = k_theta = 0.
    k_spring = k_none + np.array([[0, 0], [0, 8 * bp**2 * h**2 * k]])
    np.testing.assert_allclose(spring.stiffness[np.ix_(i, i)], k_spring, rtol=1e-12)


def _carbody_modes(system, labels=("carbody bounce", "carbody pitch", "carbody bending")):
    m = natural_modes(system)
    return np.array([m.natural_frequency_hz[m.find(lab)] for lab in labels])


def test_vanishing_fastening_gives_no_bars(vehicle):
    v = update_vehicle(
        vehicle,
        {
            "fastening.vertical_stiffness": 0.0,
            "fastening.rotational_stiffness": 0.0,
            "fastening.longitudinal_factor": 1e-12,
        },
    )
    beam, none = build_system(v, "beam", damped=False), build_system(vehicle, "none", damped=False)
    # k_e ~ k K / 2 ~ 5e-4 N/m: relative effect ~ 1e-12 on the bending stiffness.
    np.testing.assert_allclose(_carbody_modes(beam), _carbody_modes(none), rtol=1e-9)
    f = np.geomspace(0.1, 100, 50)
    h_beam = frequency_response(beam.with_damping(True), f).values
    h_none = frequency_response(none.with_damping(True), f).values
    np.testing.assert_allclose(h_beam, h_none, rtol=1e-8)


def test_massless_bars_on_rigid_fastenings_give_spring_model(vehicle):
    # Bars 1e-4 of steel's density, vertical fastening 10x stiffer than the reference and free to rotate:
    # the bars follow the supports and only their axial stiffness acts.  Both residues (bar mass
    # ~0.2 kg against 34 t, carbody stiffness / k_z ~ 1e-3 on the fastening deflection) are < 1e-4.
    v = update_vehicle(
        vehicle,
        {"bars.density": 0.785, "fastening.vertical_stiffness": 1e11, "fastening.rotational_stiffness": 0.0},
    )
    beam, spring = build_system(v, "beam", damped=False), build_system(vehicle, "spring", damped=False)
    np.testing.assert_allclose(_carbody_modes(beam), _carbody_modes(spring), rtol=1e-4)


# Invariants over random designs --------------------------------------------------------
designs = st.fixed_dictionaries(
    {
        "fastening.vertical_stiffness": st.floats(1e3, 1e12),
        "fastening.longitudinal_factor": st.one_of(st.just(math.inf), st.floats(0.05, 50.0)),
        "bars.length": st.floats(2.0, 12.0),
        "bars.diameter": st.floats(0.05, 0.3),
        "bars.lever_arm": st.floats(0.3, 2.0),
        "bars.centre_position": st.one_of(st.none(), st.floats(8.0, 18.0)),
        "carbody.bending_stiffness": st.floats(5e8, 2e10),
        "suspension.vertical_stiffness": st.floats(2e5, 5e6),
    }
)


@settings(max_examples=40, deadline=None)
@given(values=designs, bars=st.sampled_from(["none", "spring", "beam"]), fidelity=st.sampled_from(["paper", "modal"]))
def test_matrices_symmetric_and_definite(values, bars, fidelity):
    s = build_system(update_vehicle(Vehicle(), values), bars, fidelity, modes=3)
    for mat in (s.mass, s.stiffness, s.damping):
        np.testing.assert_allclose(mat, mat.T, rtol=0, atol=1e-12 * np.abs(mat).max())
    assert np.linalg.eigvalsh(s.mass).min() > 0
    kmax = np.abs(s.stiffness).max()
    assert np.linalg.eigvalsh(s.stiffness).min() > -1e-9 * kmax
    assert np.linalg.eigvalsh(s.damping).min() > -1e-9 * max(np.abs(s.damping).max(), 1.0)


@settings(max_examples=40, deadline=None)
@given(
    values=designs,
    bars=st.sampled_from(["none", "spring", "beam"]),
    excitation=st.sampled_from(["symmetric", "antisymmetric"]),
)
def test_static_response_follows_the_bogies(values, bars, excitation):
    """At 0 Hz the whole system follows the bogies rigidly: H = 1 (or the rigid pitch) everywhere."""
    v = update_vehicle(Vehicle(), values)
    s = build_system(v, bars)
    points = list(s.points.values())
    h = frequency_response(s, [0.0], points, excitation).values[0]
    z1, z2 = (1.0, 1.0) if excitation == "symmetric" else (1.0, -1.0)
    x1, x2 = v.suspension.position_1, v.suspension.position_2
    # Carbody coordinates of the points (bar points sit on the supports' line).
    l1, l2 = v.support_positions
    xs = [v.carbody.length / 2] + ([l2 + v.bars.length / 2] if bars == "beam" else [])
    expected = [z2 + (z1 - z2) * (x - x2) / (x1 - x2) for x in xs]
    # The static solve K q = f is accurate to its forward-error bound n·κ(K)·eps (Higham, Accuracy and
    # Stability of Numerical Algorithms, 2002, §7.1); stiff fastenings on a soft suspension reach κ ~ 1e8.
    bound = s.n_dof * np.linalg.cond(s.stiffness) * np.finfo(float).eps
    np.testing.assert_allclose(h, expected, rtol=1e-7, atol=max(1e-9, bound))


@settings(max_examples=30, deadline=None)
@given(values=designs, f=st.floats(0.1, 80.0), xa=st.floats(0.0, 1.0), xb=st.floats(0.0, 1.0))
def test_reciprocity(values, f, xa, xb):
    """Dynamic flexibility is symmetric: force at A → displacement at B equals force at B → displacement at A."""
    v = update_vehicle(Vehicle(), values)
    s = build_system(v, "beam")
    carbody, bars = s.body("carbody"), s.body("bars")
    ra, rb = s.output_rows([carbody.at(xa * carbody.length), bars.at(xb * bars.length)])
    w = 2 * np.pi * f
    a = s.stiffness + 1j * w * s.damping - w**2 * s.mass
    ab, ba = rb @ np.linalg.solve(a, ra), ra @ np.linalg.solve(a, rb)
    assert abs(ab - ba) <= 1e-8 * max(abs(ab), 1e-300)
