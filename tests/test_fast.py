"""The modal (pole–residue) FRFs against the direct solve, on the article's studies (spec §7)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antibend.analysis.frf import _transfer, frequency_response, point_rows
from antibend.analysis.modal import modal_transfer, pole_residue
from antibend.analysis.modes import natural_modes
from antibend.analysis.peaks import response_peaks
from antibend.model.arrangements import build_system
from antibend.parameters import ParameterError
from antibend.parameters.presets import reference_vehicle
from antibend.studies.article import LONGITUDINAL_FACTORS, STIFF_FASTENINGS, WEAK_FASTENINGS, with_fastening

F_BAND = np.geomspace(0.1, 100.0, 1500)


def _compare(system, excitation=(1.0, 1.0), names=None):
    """Largest modal-vs-direct difference over the §7 band, in units of the allowed error.

    The allowed relative error at ``ω`` is 1e-10, or where it is larger the forward-error
    bound of a backward-stable solve, ``n κ(A(ω)) eps`` (``A = K + iωC - ω²M`` of ``n``
    coordinates; Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM,
    2002, §7.1): no double-precision answer is guaranteed closer than that.  With a 100 GN/m
    fastening κ reaches ~5e7 near the low modes; measured against a 40-digit solve of the
    same matrices the direct solve is then off by up to 5e-10 and the modal sum by 3e-10.
    Frequencies within 5 % of a natural frequency are left out, and so are points where |H|
    is below 1 % of its largest value in the band (near a zero, a relative difference only
    measures where the zero sits).
    """
    if names is None:
        names = [p for p in ("carbody centre", "bars middle") if p in system.points]
    rows, _ = point_rows(system, names)
    fn = natural_modes(system).damped_frequency_hz
    fn = fn[fn > 0]
    f = F_BAND[np.min(np.abs(F_BAND[:, None] / fn[None, :] - 1.0), axis=1) > 0.05]
    w = 2 * np.pi * f
    u = np.asarray(excitation, dtype=complex)
    direct = _transfer(system, w, rows, u)
    modal, _ = modal_transfer(system, w, rows, u)
    a = (
        system.stiffness[None]
        + 1j * w[:, None, None] * system.damping[None]
        - w[:, None, None] ** 2 * system.mass[None]
    )
    allowed = np.maximum(1e-10, system.n_dof * np.linalg.cond(a) * np.finfo(float).eps)[:, None]
    big = np.abs(direct) >= 1e-2 * np.abs(direct).max(axis=0)
    rel = (np.abs(modal - direct) / np.abs(direct))[big]
    return float((rel / np.broadcast_to(allowed, big.shape)[big]).max()), float(rel.max())


def _cases():
    yield "none", math.inf, 1e10
    yield "spring", math.inf, 1e10
    for kz in WEAK_FASTENINGS + STIFF_FASTENINGS:
        yield "beam", math.inf, kz
    for kz in STIFF_FASTENINGS:
        for factor in LONGITUDINAL_FACTORS[1:]:
            yield "beam", factor, kz


@pytest.mark.parametrize("damped", [True, False], ids=["damped", "undamped"])
@pytest.mark.parametrize(("bars", "factor", "kz"), list(_cases()))
def test_modal_equals_direct_paper(bars, factor, kz, damped):
    v = with_fastening(reference_vehicle(), vertical_stiffness=kz, longitudinal_factor=factor)
    system = build_system(v, bars, "paper", damped=damped)
    ratio, worst = _compare(system)
    assert ratio < 1.0
    if kz <= 1e10:  # moderate stiffness spread: 1e-10 everywhere in the band
        assert worst < 1e-10


@pytest.mark.parametrize("damped", [True, False], ids=["damped", "undamped"])
@pytest.mark.parametrize(
    ("bars", "factor", "kz"),
    [("none", math.inf, 1e10), ("spring", math.inf, 1e10), ("beam", math.inf, 1e6), ("beam", 2.0, 1e10)],
)
def test_modal_equals_direct_fe(bars, factor, kz, damped):
    v = with_fastening(reference_vehicle(), vertical_stiffness=kz, longitudinal_factor=factor)
    system = build_system(v, bars, "fe", elements=12, damped=damped)
    assert _compare(system)[0] < 1.0


def test_antisymmetric_and_general_excitation():
    system = build_system(reference_vehicle(), "beam", "modal", modes=3)
    off_centre = [system.body("carbody").at(3.0), system.body("bars").at(1.0)]  # the centres do not pitch
    assert _compare(system, (1.0, -1.0), off_centre)[0] < 1.0
    assert _compare(system, (0.3 + 0.2j, -1.1), off_centre)[0] < 1.0


def test_frequency_response_methods_agree():
    system = build_system(reference_vehicle(), "beam")
    f = np.linspace(0.5, 30.0, 500)
    modal = frequency_response(system, f, ["carbody centre", "bars middle"], method="modal").values
    direct = frequency_response(system, f, ["carbody centre", "bars middle"], method="direct").values
    auto = frequency_response(system, f, ["carbody centre", "bars middle"], quantity="acceleration").values
    np.testing.assert_allclose(modal, direct, rtol=1e-9)
    np.testing.assert_allclose(auto, -((2 * np.pi * f) ** 2)[:, None] * direct, rtol=1e-9)
    with pytest.raises(ParameterError, match="method"):
        frequency_response(system, f, method="fast")


def test_derivatives_match_finite_differences():
    system = build_system(reference_vehicle(), "beam")
    rows, _ = point_rows(system, ["carbody centre"])
    form = pole_residue(system, rows, np.array([1.0, 1.0]))
    w, dw = 2 * np.pi * 7.3, 1e-4
    h, dh, d2h = form.derivatives([w - dw, w, w + dw])
    np.testing.assert_allclose(dh[1], (h[2] - h[0]) / (2 * dw), rtol=1e-6)
    np.testing.assert_allclose(d2h[1], (dh[2] - dh[0]) / (2 * dw), rtol=1e-6)
    np.testing.assert_allclose(h[:, 0], form.evaluate([w - dw, w, w + dw])[:, 0], rtol=1e-12)


def test_undamped_poles_are_the_natural_frequencies():
    system = build_system(reference_vehicle(), "beam", damped=False)
    rows, _ = point_rows(system, ["carbody centre"])
    form = pole_residue(system, rows, np.array([1.0, 1.0]))
    modes = natural_modes(system)
    np.testing.assert_allclose(form.omega_n / (2 * np.pi), modes.natural_frequency_hz, rtol=1e-10)


def test_peaks_unchanged_by_modal_bracketing():
    """The peaks are roots of the exact derivative; the grid only brackets them."""
    system = build_system(with_fastening(reference_vehicle(), vertical_stiffness=1e9, longitudinal_factor=2.0), "beam")
    peaks = response_peaks(system)
    for p in peaks:
        w = 2 * np.pi * p.frequency_hz
        mags = np.abs(frequency_response(system, [p.frequency_hz * (1 - 1e-7), p.frequency_hz * (1 + 1e-7)]).values)
        assert np.all(mags[:, 0] <= p.magnitude * (1 + 1e-12)), w


def test_numpy_and_numexpr_sums_agree(monkeypatch):
    """The fused (numexpr) and the chunked numpy evaluation of the same pole–residue form."""
    import antibend.analysis.modal as fast

    system = build_system(with_fastening(reference_vehicle(), longitudinal_factor=2.0), "beam", "modal", modes=2)
    rows, _ = point_rows(system, ["carbody centre", "bars middle"])
    form = pole_residue(system, rows, np.array([1.0, -0.5]))
    w = 2 * np.pi * np.geomspace(0.1, 100.0, 3000)
    fused = form.evaluate(w)
    monkeypatch.setattr(fast, "_numexpr", lambda: None)
    plain = form.evaluate(w, chunk=256)
    np.testing.assert_allclose(fused, plain, rtol=1e-12, atol=1e-14 * np.abs(plain).max())
