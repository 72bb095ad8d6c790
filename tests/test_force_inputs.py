"""Force inputs: receptance, mobility and accelerance FRFs of every model, checked independently."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antibend.analysis.frf import frequency_response
from antibend.analysis.modal import pole_residue
from antibend.model.arrangements import build_system
from antibend.model.bodies import RigidBody
from antibend.model.connectors import KelvinVoigt
from antibend.model.system import System
from antibend.model.vehicle import build_vehicle_system
from antibend.parameters import ParameterError


def _point(system, body, fraction):
    b = system.body(body)
    return b.at(fraction * b.length)


@pytest.mark.parametrize("fidelity", ["paper", "modal", "fe"])
@settings(max_examples=15, deadline=None)
@given(a=st.floats(0, 1), b=st.floats(0, 1), body_a=st.sampled_from(["carbody", "bars"]), f=st.floats(0.2, 60))
def test_receptance_is_reciprocal(vehicle, fidelity, a, b, body_a, f):
    """Maxwell–Betti: the displacement at A per force at B equals that at B per force at A."""
    system = build_system(vehicle, "beam", fidelity, modes=3, elements=12)
    pa, pb = _point(system, body_a, a), _point(system, "carbody", b)
    h_ab = frequency_response(system, [f], [pa], system.force_excitation([pb]), method="direct").values[0, 0]
    h_ba = frequency_response(system, [f], [pb], system.force_excitation([pa]), method="direct").values[0, 0]
    assert h_ab == pytest.approx(h_ba, rel=1e-9, abs=1e-12 * abs(h_ab))


@pytest.mark.parametrize("fidelity", ["paper", "modal", "fe"])
def test_static_receptance_is_the_flexibility(vehicle, fidelity):
    """At 0 Hz the receptance matrix is K⁻¹ restricted to the points: rows K⁻¹ rowsᵀ."""
    system = build_system(vehicle, "beam", fidelity, modes=3, elements=12)
    points = [_point(system, "carbody", x) for x in (0.1, 0.5, 0.8)] + [_point(system, "bars", 0.5)]
    rows = system.output_rows(points)
    flexibility = rows @ np.linalg.solve(system.stiffness, rows.T)
    for j, p in enumerate(points):
        h = frequency_response(system, [0.0], points, system.force_excitation([p]), method="direct").values[0]
        np.testing.assert_allclose(h.real, flexibility[:, j], rtol=1e-9)
        np.testing.assert_allclose(h.imag, 0.0, atol=1e-15 * np.abs(flexibility).max())


def test_mobility_and_accelerance_are_the_derivatives(vehicle):
    system = build_system(vehicle, "beam", "paper")
    exc = system.force_excitation([system.points["carbody centre"]])
    f = np.linspace(0.5, 30, 50)
    w = 2 * np.pi * f
    r = frequency_response(system, f, ["carbody centre"], exc, "displacement")
    v = frequency_response(system, f, ["carbody centre"], exc, "velocity")
    a = frequency_response(system, f, ["carbody centre"], exc, "acceleration")
    np.testing.assert_allclose(v.values[:, 0], 1j * w * r.values[:, 0], rtol=1e-12)
    np.testing.assert_allclose(a.values[:, 0], -(w**2) * r.values[:, 0], rtol=1e-12)
    assert (r.metadata["unit"], v.metadata["unit"], a.metadata["unit"]) == ("m/N", "(m/s)/N", "(m/s²)/N")


def test_point_mass_on_a_spring_damper():
    """One rigid body on a ground Kelvin–Voigt element: H = 1/(k + iωc − ω²m), exactly."""
    m, k, c = 120.0, 4.0e5, 900.0
    body = RigidBody("mass", 1.0, m, 10.0)
    # two springs at the ends so pitch is restrained too; a force at the centre drives bounce only
    system = System(
        (body,),
        (KelvinVoigt(body.at(0.0), None, k / 2, c / 2, "left"), KelvinVoigt(body.at(1.0), None, k / 2, c / 2, "right")),
    )
    f = np.linspace(0.0, 40.0, 81)
    w = 2 * np.pi * f
    exc = system.force_excitation([body.at(0.5)])
    for method in ("direct", "modal"):
        h = frequency_response(system, f, [body.at(0.5)], exc, method=method).values[:, 0]
        np.testing.assert_allclose(h, 1 / (k + 1j * w * c - w**2 * m), rtol=1e-10)


def test_fe_receptance_converges_and_meets_the_modal_one(vehicle):
    """FE receptances converge under mesh refinement (Cauchy: successive differences shrink at
    better than h²) and land within 1 % of the 12-mode modal model's, off resonance."""
    f = np.array([3.0, 15.0, 40.0])

    def receptance(system):
        exc = system.force_excitation([_point(system, "carbody", 0.3)])
        return frequency_response(system, f, [_point(system, "carbody", 0.7)], exc, method="direct").values[:, 0]

    h = [receptance(build_system(vehicle, "beam", "fe", elements=n)) for n in (6, 12, 24, 48)]
    steps = [np.abs(b - a).max() / np.abs(h[-1]).max() for a, b in zip(h[:-1], h[1:])]
    assert steps[1] < steps[0] / 4 and steps[2] < steps[1] / 4
    modal = receptance(build_system(vehicle, "beam", "modal", modes=12))
    assert np.abs(h[-1] - modal).max() < 1e-2 * np.abs(modal).max()


@pytest.mark.parametrize("builder", [build_system, build_vehicle_system])
def test_pole_residue_matches_the_direct_solve(vehicle, builder):
    system = builder(vehicle, "beam", "fe", elements=10)
    points = [_point(system, "carbody", 0.2), _point(system, "bars", 0.5)]
    exc = system.force_excitation([points[0]], [2.5])
    f = np.geomspace(0.3, 80, 200)
    direct = frequency_response(system, f, points, exc, method="direct").values
    modal = frequency_response(system, f, points, exc, method="modal").values
    np.testing.assert_allclose(modal, direct, rtol=1e-7, atol=1e-9 * np.abs(direct).max())
    form = pole_residue(system, system.output_rows(points), exc)
    assert form.residues.shape[1] == 2


def test_full_vehicle_force_on_a_bogie(vehicle):
    """A force on the front bogie of the full vehicle: static response = flexibility (K⁻¹)."""
    system = build_vehicle_system(vehicle, "none", "paper")
    point = system.body("front bogie").at(vehicle.bogie.wheelbase / 2)
    h = frequency_response(system, [0.0], [point], system.force_excitation([point]), method="direct").values[0, 0]
    row = system.output_rows([point])
    assert h.real == pytest.approx((row @ np.linalg.solve(system.stiffness, row.T))[0, 0], rel=1e-10)


def test_force_on_a_prescribed_input_is_refused(vehicle):
    system = build_system(vehicle, "beam", "paper")
    with pytest.raises(ValueError, match="free body"):
        system.force_excitation([system.body("bogies").at(0)])
    with pytest.raises(ParameterError, match="quantity"):
        frequency_response(system, [1.0], quantity="jerk")
