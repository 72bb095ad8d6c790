"""The batched solvers of the sweeps against LAPACK: Newton-refined damped poles against ``eig`` of the
state matrix, Jacobi rotations against ``eigh``, the batched assignment against scipy's, and the
sweep's outputs by either pole method, on random designs and through the veering region."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.optimize import linear_sum_assignment

import antibend.analysis.modes as modes_module
from antibend.analysis.assignment import assign
from antibend.analysis.jacobi import symmetric_eigh
from antibend.analysis.modes import balanced_state_matrix, mode_poles, natural_modes
from antibend.analysis.poles import refined_poles
from antibend.analysis.sweep import Stages, parse_grid, plan_sweep, run_sweep
from antibend.model.arrangements import build_system
from antibend.parameters import ParameterError
from antibend.parameters.config import update_vehicle
from tolerances import damping_ratio_rounding

EPS = np.finfo(float).eps


# Modal problems ---------------------------------------------------------------------------
def modal_problem(rng, b, n, zeta_range=(1e-5, 0.3), close=None):
    """``b`` random lightly damped modal problems: ω ascending in [1, 1e4] rad/s and C̃ = D^½ R D^½
    (R a random correlation matrix, D = 2ζω), so C̃ is symmetric positive semi-definite with
    diagonal 2ζ_r ω_r; ``close`` puts two neighbouring frequencies that close (relative)."""
    omega = np.sort(10 ** rng.uniform(0, 4, (b, n)), axis=1)
    if close is not None and n > 1:
        j = rng.integers(0, n - 1, b)
        rows = np.arange(b)
        omega[rows, j + 1] = omega[rows, j] * (1 + close)
        omega = np.sort(omega, axis=1)
    zeta = 10 ** rng.uniform(*np.log10(zeta_range), (b, n))
    g = rng.standard_normal((b, n, n + 1))
    r = g @ g.transpose(0, 2, 1)
    d = np.sqrt(np.einsum("bii->bi", r))
    r = r / d[:, :, None] / d[:, None, :]
    s = np.sqrt(2 * zeta * omega)
    return omega, s[:, :, None] * r * s[:, None, :]


def pole_tolerance(omega, ct):
    """The eigensolver's own error bound per pole: 64 eps ‖A‖₂ κ (κ = 1/|yᴴx| of unit left and
    right eigenvectors of the balanced state matrix A; Golub & Van Loan 2013, §7.2.2), sorted
    like the upper poles by imaginary part — no double-precision answer is guaranteed closer."""
    out = []
    for w, c in zip(omega, ct):
        a = balanced_state_matrix(w[None], c[None])[0]
        lam, vl, vr = scipy.linalg.eig(a, left=True, right=True)
        kappa = 1 / np.abs(np.einsum("ij,ij->j", vl.conj(), vr))
        tol = 64 * EPS * np.linalg.norm(a, 2) * kappa
        up = lam.imag > 0
        out.append((lam[up], tol[up]))
    return out


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 6),
    close=st.one_of(st.none(), st.floats(1e-7, 1e-1)),
    zeta_max=st.floats(1e-3, 0.9),
)
# two designs with a mode a hair from critical damping: Newton found a complex pair where eig's
# rounding split the double root into two real ones (now left to eig: analysis.poles.NEAR_CRITICAL)
@example(seed=94, n=5, close=0.0625, zeta_max=0.875)
@example(seed=94, n=4, close=0.015625, zeta_max=0.890625)
def test_newton_poles_are_the_eigensolvers(seed, n, close, zeta_max):
    """Every mode's pole, its partner, the pole set and the vectors: Newton (with eig where it declines)
    against eig on every design, within eig's own error bound; the pairing is the same."""
    rng = np.random.default_rng(seed)
    omega, ct = modal_problem(rng, 80, n, (1e-5, zeta_max), close)
    newton, eig = mode_poles(omega, ct, "newton"), mode_poles(omega, ct, "eig")
    assert newton.paired == eig.paired
    np.testing.assert_array_equal(np.isnan(newton.partner), np.isnan(eig.partner))
    np.testing.assert_allclose(newton.partner, eig.partner, rtol=1e-10)
    for b, (lam, tol) in enumerate(pole_tolerance(omega, ct)):
        for r in range(n):
            if newton.pole[b, r].imag <= 0:  # an overdamped mode: left to eig, so the same pole
                assert newton.pole[b, r] == eig.pole[b, r]
                continue
            # the pole eig pairs with mode r, and Newton's: within eig's bound of that eigenvalue
            j = np.argmin(np.abs(lam - eig.pole[b, r]))
            assert abs(newton.pole[b, r] - eig.pole[b, r]) <= 2 * tol[j], (b, r)
    # The vectors, normalised on the entry of largest magnitude, span the same lines.
    for got, want, p_got, p_want in zip(newton.vectors, eig.vectors, newton.poles, eig.poles):
        for k, pole in enumerate(p_want):
            i = np.argmin(np.abs(p_got - pole))
            x, y = got[:, i], want[:, k]
            x, y = x / x[np.argmax(np.abs(y))], y / y[np.argmax(np.abs(y))]
            assert np.abs(x - y).max() <= 1e-6 + 1e6 * EPS * np.linalg.norm(omega, axis=1).max()


def test_newton_accepts_the_lightly_damped_and_declines_the_ambiguous():
    """Well separated, lightly damped modes are refined (no eig); two equal modes that the damping
    mixes half and half (no pole is either mode's own), and overdamped modes, are left to eig."""
    rng = np.random.default_rng(1)
    omega, ct = modal_problem(rng, 200, 4, (1e-4, 0.05))
    assert refined_poles(omega, ct)[2].mean() > 0.9
    omega = np.tile([10.0, 10.0, 30.0], (64, 1))
    ct = np.tile(np.array([[0.2, 0.1, 0.0], [0.1, 0.2, 0.0], [0.0, 0.0, 0.3]]), (64, 1, 1))
    assert not refined_poles(omega, ct)[2].any()
    omega, ct = modal_problem(rng, 200, 3, (2.0, 3.0))
    assert not refined_poles(omega, ct)[2].any()


def test_auto_method_uses_eig_for_small_stacks(monkeypatch):
    calls = []
    monkeypatch.setattr(modes_module, "refined_poles", lambda *a: calls.append(1) or refined_poles(*a))
    omega, ct = modal_problem(np.random.default_rng(2), modes_module.NEWTON_MIN_DESIGNS - 1, 3)
    mode_poles(omega, ct)
    assert not calls
    omega, ct = modal_problem(np.random.default_rng(2), modes_module.NEWTON_MIN_DESIGNS, 3)
    mode_poles(omega, ct)
    assert calls


# Jacobi rotations -----------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 6), grading=st.floats(0, 9))
def test_jacobi_eigenpairs_are_lapacks(seed, n, grading):
    """Random symmetric stacks, some graded over up to nine decades (as the mass-normalised stiffness
    of a stiff fastening): eigenvalues within LAPACK's bound eps‖A‖ of eigh's, residual and
    orthogonality at rounding, ascending; vectors along eigh's where the gap resolves them."""
    rng = np.random.default_rng(seed)
    q = np.linalg.qr(rng.standard_normal((70, n, n)))[0]
    w0 = np.sort(10 ** rng.uniform(0, grading, (70, n)), axis=1) * rng.choice([-1, 1], (70, 1))
    a = q @ (w0[:, :, None] * q.transpose(0, 2, 1))
    a = 0.5 * (a + a.transpose(0, 2, 1))
    w, v = symmetric_eigh(a)
    we, ve = np.linalg.eigh(a)
    norm = np.abs(a).max(axis=(1, 2))
    assert np.all(np.diff(w, axis=1) >= 0)
    assert np.all(np.abs(w - we) <= 64 * n * EPS * norm[:, None])
    assert np.all(np.abs(a @ v - v * w[:, None, :]).max(axis=(1, 2)) <= 64 * n * EPS * norm)
    np.testing.assert_allclose(v.transpose(0, 2, 1) @ v, np.broadcast_to(np.eye(n), a.shape), atol=64 * n * EPS)
    gap = np.diff(we, axis=1).min(axis=1) / norm
    sure = gap > 1e-6
    dots = np.abs(np.einsum("bij,bij->bj", v, ve))[sure]
    np.testing.assert_allclose(dots, 1.0, atol=1e-8)


def test_jacobi_handles_diagonal_and_repeated_matrices():
    a = np.zeros((64, 4, 4))
    a[:, [0, 1, 2, 3], [0, 1, 2, 3]] = [3.0, 1.0, 2.0, 1.0]
    w, v = symmetric_eigh(a)
    np.testing.assert_array_equal(w, np.broadcast_to([1.0, 1.0, 2.0, 3.0], w.shape))
    np.testing.assert_allclose(np.abs(v) @ np.ones(4), np.ones((64, 4)))  # a permutation


# The batched assignment -------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), r=st.integers(1, 7), c=st.integers(1, 8), ties=st.booleans())
def test_batched_assignment_is_scipys(seed, r, c, ties):
    """On random stacks with masks — with exact ties and zeros when ``ties`` — the same columns as
    scipy's linear_sum_assignment of each matrix."""
    rng = np.random.default_rng(seed)
    w = rng.random((300, r, c))
    if ties:
        w = np.round(w * 3) / 3
        w[rng.random(w.shape) < 0.3] = 0.0
    rows, cols = rng.random((300, r)) < 0.6, rng.random((300, c)) < 0.7
    got = assign(w, rows, cols)
    for b in range(300):
        want = np.full(r, -1)
        rr, cc = np.flatnonzero(rows[b]), np.flatnonzero(cols[b])
        if len(rr) and len(cc):
            i, j = linear_sum_assignment(-w[b][np.ix_(rr, cc)])
            want[rr[i]] = cc[j]
        np.testing.assert_array_equal(got[b], want)


# Sweeps by either pole method ---------------------------------------------------------------
FIELDS_UNDAMPED = ("natural_frequency_hz", "carbody_bending_share")
FIELDS_DAMPED = ("damped_frequency_hz", "damping_ratio", "peak_frequency_hz", "peak_magnitude")


def assert_same_sweep(a, b):
    """The undamped outputs (the same code) bit for bit; the damped ones to 1e-10 relative.

    A damping ratio ζ = -Re(s)/|s| is known to 1e-10 of itself only where it exceeds its
    rounding: either method leaves each pole off by about eps·ω_max (ω_max the design's largest
    undamped frequency), i.e. ζ off by about eps·ω_max/ω.  So a nearly undamped mode (ζ ~ 1e-7,
    e.g. the bars' flexure with neither body's material damping) compares to that absolute
    error instead: 1e-16 apart there, 2e-10 of ζ (a case hypothesis found, kept below as an
    example)."""
    for name in FIELDS_UNDAMPED:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(a.label_of(...), b.label_of(...))
    np.testing.assert_array_equal(a.mixed, b.mixed)
    rounding = damping_ratio_rounding(a.natural_frequency_hz)
    for name in FIELDS_DAMPED:
        x, y = getattr(a, name), getattr(b, name)
        np.testing.assert_array_equal(np.isnan(x), np.isnan(y))
        if name == "damping_ratio":
            ok = np.isnan(x) | (np.abs(x - y) <= 1e-10 * np.abs(y) + rounding)
            assert ok.all(), (name, x[~ok], y[~ok], rounding[~ok])
        else:
            np.testing.assert_allclose(x, y, rtol=1e-10, err_msg=name)


@pytest.fixture(scope="module")
def veering(vehicle):
    """k_z × K through the veering of the carbody bending with the bars' bounce (mixed modes)."""
    axes = [
        parse_grid("fastening.vertical_stiffness=3e6:5e8:12:log"),
        parse_grid("fastening.longitudinal_factor=0.5:10:6"),
    ]
    return plan_sweep(vehicle, axes)


def test_sweep_by_newton_equals_eig_through_the_veering_region(veering, monkeypatch):
    accepted = []

    def spy(omega, ct):
        out = refined_poles(omega, ct)
        accepted.append(int(out[2].sum()))
        return out

    monkeypatch.setattr(modes_module, "refined_poles", spy)
    newton = run_sweep(veering, pole_method="newton", workers=1)
    eig = run_sweep(veering, pole_method="eig", workers=1)
    assert sum(accepted) >= veering.n_designs  # the symmetric motion of every design by Newton
    assert newton.mixed.any(axis=-1).mean() > 0.2  # the grid reaches the veering
    assert_same_sweep(newton, eig)


def test_sweep_by_rotations_equals_single_designs_in_the_veering_region(vehicle, veering):
    """72 designs in one chunk: the symmetric motion by Jacobi rotations; natural_modes (one design)
    by LAPACK's eigh, as the other sweep tests compare."""
    res = run_sweep(veering)
    kz, factor = (a.values for a in veering.axes)
    for i, j in [(0, 0), (5, 2), (7, 4), (11, 5), (3, 1)]:
        system = build_system(
            update_vehicle(vehicle, {"fastening.vertical_stiffness": kz[i], "fastening.longitudinal_factor": factor[j]})
        )
        one = natural_modes(system)
        # the Rayleigh quotients of either's vectors: eps × the stiffest fastening over the suspension
        # (as test_sweep's designs) bounds both
        rtol = EPS * 5e8 / vehicle.suspension.vertical_stiffness
        np.testing.assert_allclose(res.natural_frequency_hz[i, j], one.natural_frequency_hz, rtol=max(rtol, 1e-12))
        np.testing.assert_allclose(res.damping_ratio[i, j], one.damping_ratio, rtol=0, atol=1e-10)
        assert list(res.label_of((i, j))) == list(one.label)
        np.testing.assert_allclose(res.carbody_bending_share[i, j], one.carbody_bending_share, atol=1e-10)


KEYS = {
    "fastening.vertical_stiffness": (1e5, 1e11, True),
    "fastening.longitudinal_factor": (0.3, 20.0, False),
    "carbody.material_damping": (1e-4, 2e-2, True),
    "suspension.vertical_damping": (5e3, 2e5, True),
    "bars.material_damping": (1e-6, 1e-3, True),
}


@settings(max_examples=12, deadline=None)
@example(  # neither body's material damping: a mode with ζ ~ 4e-7, where eig and Newton differ by rounding
    keys=["fastening.vertical_stiffness", "bars.material_damping", "carbody.material_damping"],
    fractions=[(0.0, 1.0), (0.0, 0.0), (0.0, 0.0)],
    bars="beam",
)
@given(
    keys=st.lists(st.sampled_from(sorted(KEYS)), min_size=3, max_size=3, unique=True),
    fractions=st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1)), min_size=3, max_size=3),
    bars=st.sampled_from(["beam", "spring"]),
)
def test_sweep_by_newton_equals_eig_on_random_designs(vehicle, keys, fractions, bars):
    """Three random keys, four values each (64 designs, one chunk, Newton under "auto"): the same outputs
    as the eigensolver's."""
    axes = []
    for key, (u, v) in zip(keys, fractions):
        lo, hi, log = KEYS[key]
        a, b = sorted((u, v))
        b = max(b, a + 0.05)
        if log:
            start, stop = lo * (hi / lo) ** a, lo * (hi / lo) ** min(b, 1.0)
            axes.append(parse_grid(f"{key}={start!r}:{stop!r}:4:log"))
        else:
            start, stop = lo + (hi - lo) * a, lo + (hi - lo) * min(b, 1.0)
            axes.append(parse_grid(f"{key}={start!r}:{stop!r}:4"))
    plan = plan_sweep(vehicle, axes, bars)
    assert_same_sweep(run_sweep(plan, workers=1), run_sweep(plan, pole_method="eig", workers=1))


def test_overdamped_designs_left_to_eig_in_a_newton_chunk(vehicle):
    """A suspension damping grid that overdamps the bounce of some designs: those are solved by eig
    (every design then carries all its poles), the others by Newton, as natural_modes."""
    plan = plan_sweep(vehicle, [parse_grid("suspension.vertical_damping=3e4:3e6:64:log")], "none")
    newton = run_sweep(plan, pole_method="newton", workers=1)
    assert np.any(newton.damping_ratio > 1)
    assert_same_sweep(newton, run_sweep(plan, pole_method="eig", workers=1))
    for i in (0, 40, 63):
        c = float(plan.axes[0].values[i])
        one = natural_modes(build_system(update_vehicle(vehicle, {"suspension.vertical_damping": c}), "none"))
        np.testing.assert_allclose(newton.damping_ratio[i], one.damping_ratio, rtol=1e-8)


def test_stages_cover_the_sweep(veering):
    stages = Stages()
    run_sweep(veering, stages=stages, workers=2)
    assert set(stages.wall_s) == {
        "undamped modes",
        "bars' flexure",
        "identity",
        "damped poles",
        "residues",
        "joining blocks",
        "mode character",
        "peaks",
        "storing results",
        "labels",
    }
    assert all(v >= 0 for v in (*stages.wall_s.values(), *stages.cpu_s.values()))


def test_pole_method_is_checked(veering):
    with pytest.raises(ParameterError, match="pole_method"):
        run_sweep(veering, pole_method="qr")
