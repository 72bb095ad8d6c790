"""The bars' own loads: curvature rows, buckling, static payload, self-weight, random response, fatigue."""

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from antibend.analysis.buckling import critical_loads
from antibend.analysis.frf import direct_transfer
from antibend.cli import main
from antibend.model import ModelChoice
from antibend.model.bodies import FiniteElementBeam, ModalBeam
from antibend.model.fastened_bar import fastened_bar
from antibend.model.reduction import reduce_system
from antibend.model.vehicle import build_vehicle_system
from antibend.parameters import ParameterError, reference_vehicle
from antibend.parameters.config import update_vehicle
from antibend.parameters.strength import StrengthCriteria, yield_stress
from antibend.ride.bars_loads import (
    GRAVITY,
    STATIONS,
    bar_rows,
    bars_response,
    design_factors,
    fastened_bar_loads,
    physical_rows,
    static_payload,
)
from antibend.ride.fatigue import SNCurve, dirlik_damage_rate, flife_damage_rate, spectral_moments

fatpack = pytest.importorskip("fatpack")
FLife = pytest.importorskip("FLife")

#: The knee design of the README's design problem (7.28 m, 86 mm): the bars' flexural mode near 7 Hz.
KNEE = {"bars.length": 7.28, "bars.diameter": 0.086}


# Rows from the assembly -----------------------------------------------------------------------
def test_fe_curvature_rows_are_exact_for_a_cubic():
    # Hermite elements interpolate a cubic exactly, so its curvature 6 a x + 2 b is recovered
    # everywhere (nodal averages of an exactly linear curvature, interpolated linearly).
    beam = FiniteElementBeam("b", 4.0, 10.0, 1e6, 0.0, 0.7, (1.3,))
    a, b = 0.3, -0.2
    q = np.zeros(beam.n_dof)
    q[0::2] = a * beam.nodes**3 + b * beam.nodes**2
    q[1::2] = 3 * a * beam.nodes**2 + 2 * b * beam.nodes
    x = np.random.default_rng(1).uniform(0, 4, 50)
    np.testing.assert_allclose(beam.curvature_rows(x) @ q, 6 * a * x + 2 * b, rtol=1e-12, atol=1e-12)


def test_modal_curvature_rows_are_the_second_difference_of_the_displacement_rows():
    # Second method: a central difference of the displacement rows (step h: error ~ h² w'''' / 12).
    beam = ModalBeam("b", 5.28, 941.0, 8.6e6, 0.0, n_modes=4)
    x, h = np.linspace(0.3, 4.9, 9), 1e-3
    fd = (beam.displacement_rows(x + h) - 2 * beam.displacement_rows(x) + beam.displacement_rows(x - h)) / h**2
    np.testing.assert_allclose(beam.curvature_rows(x), fd, rtol=0, atol=1e-5 * np.abs(fd).max())


def test_the_end_moment_of_the_fe_bar_converges_to_the_fastenings():
    # At a free end with a rotational spring, EI w''(end) = the spring's moment (equilibrium): the
    # end element's own curvature converges to it as the mesh is refined (first order).
    v = reference_vehicle()
    errors = []
    for n in (8, 16, 32):
        s = fastened_bar(v, n, vertical_stiffness=1e12)
        bar = s.body("bar")
        q = np.linalg.solve(s.stiffness, -GRAVITY * (s.mass @ s.translation("bar")))
        rows = bar_rows(s, "bar")
        moment = rows.end_moment @ q  # x = l, x = 0
        ei = v.bars.youngs_modulus * v.bars.second_moment
        curvature = bar.curvature_rows([bar.length, 0.0]) @ q[s.slice(bar)]
        errors.append(np.abs(ei * curvature - moment).max() / np.abs(moment).max())
    assert errors[2] < errors[1] < errors[0] < 0.2
    assert errors[1] / errors[2] > 1.8  # first order: halving the elements halves the error


# Buckling --------------------------------------------------------------------------------------
def _critical(vehicle, elements, kz, kt):
    s = fastened_bar(vehicle, elements, vertical_stiffness=kz, rotational_stiffness=kt)
    return critical_loads(s.stiffness[None], s.body("bar").geometric_stiffness_matrix())[0]


@pytest.mark.parametrize("kt, factor", [(0.0, 1.0), (1e16, 4.0)])
def test_buckling_reaches_the_euler_loads_of_the_pinned_and_the_clamped_bar(kt, factor):
    # Timoshenko & Gere 1961, §2.1-2.3: pi² EI / l² (pinned) and 4 pi² EI / l² (clamped); the
    # fastening springs at 1e16 are rigid to 1e-8 of the bar's stiffness EI/l³ ~ 1e5 N/m.
    v = reference_vehicle()
    euler = math.pi**2 * v.bars.youngs_modulus * v.bars.second_moment / v.bars.length**2
    p = _critical(v, 32, 1e16, kt)
    # 32 Hermite elements: the load is converged to 1e-5 (rate below), the springs' 1e-8 aside
    assert p == pytest.approx(factor * euler, rel=1e-5)


def test_buckling_converges_with_the_fourth_power_of_the_element_size():
    v = reference_vehicle()
    loads = [_critical(v, n, 1e16, 1e16) for n in (4, 8, 16, 32, 64)]
    errors = np.abs(np.array(loads[:-1]) - loads[-1])
    slopes = np.log2(errors[:-1] / errors[1:])
    assert np.all((slopes[:2] > 3.6) & (slopes[:2] < 4.4)), slopes


@pytest.mark.parametrize("kt", [1e3, 1e5, 4.07e7, 1e9])
def test_buckling_lies_between_the_euler_limits_for_any_rotational_fastening(kt):
    v = reference_vehicle()
    euler = math.pi**2 * v.bars.youngs_modulus * v.bars.second_moment / v.bars.length**2
    p = _critical(v, 32, 1e16, kt)
    assert euler * (1 - 1e-6) < p < 4 * euler


# Static loads ------------------------------------------------------------------------------------
def test_static_payload_matches_the_closed_form_of_the_spring_model():
    # A beam on two supports (statically determinate: the suspension's reactions are q l_c / 2,
    # whatever its stiffness) with the bars as an axial spring at lever arm h between l_2 and l_1:
    # N = k_e h A_q / EI / (1 + 2 k_e h² (l_1 - l_2) / EI), A_q = ∫ M_q dx over the bars, and the
    # sag ∫ (x - l_c2) M / EI dx. Cubic Hermite elements are exact at their nodes for a uniform load
    # and point moments, so the two agree to the quadrature's precision (1e-9).
    v = reference_vehicle()
    mp = 6400.0
    sp = static_payload(v, {"bars.length": np.array([v.bars.length])}, mp, bars="spring", model=ModelChoice("fe"))
    cb, sus = v.carbody, v.suspension
    q, ei = mp * GRAVITY / cb.length, cb.bending_stiffness
    s2, r = sus.position_2, mp * GRAVITY / 2
    l1, l2 = v.support_positions
    h, ke = v.bars.lever_arm, v.effective_axial_stiffness

    def mq(x):
        return (r * (x - s2) if x > s2 else 0.0) - q * x**2 / 2

    n = ke * h * quad(mq, l2, l1, epsabs=0, epsrel=1e-13)[0] / ei / (1 + 2 * ke * h**2 * (l1 - l2) / ei)

    def m(x):
        return mq(x) - (2 * n * h if l2 <= x <= l1 else 0.0)

    sag = quad(lambda x: (x - s2) * m(x) / ei, s2, cb.length / 2, points=[l2], epsabs=0, epsrel=1e-13)[0]
    assert sp.axial_force[0] == pytest.approx(n, rel=1e-9)
    assert sp.axial_force[0] > 0  # a sagging carbody stretches the bars below its neutral axis
    assert sp.carbody_sag[0] == pytest.approx(sag, rel=1e-9)


def test_self_weight_matches_the_closed_form_of_a_beam_on_end_springs():
    # Uniform load q on a beam whose ends sit on vertical springs k_z and rotational springs
    # k_theta: end moment M_e = k_theta (q l³ / 24 EI) / (1 + k_theta l / 2 EI), mid-span deflection
    # 5 q l⁴ / 384 EI - M_e l² / 8 EI above the ends' q l / 2 k_z. The FE nodal values are exact
    # for a uniform load; the stresses come from curvatures averaged at nodes (error q h² / 12 EI,
    # 1e-3 of the moment with 32 elements) and, at the ends, from the springs (exact).
    v = update_vehicle(reference_vehicle(), {**KNEE, "fastening.vertical_stiffness": 2e8})
    br = v.bars
    res = fastened_bar_loads(v, {"bars.length": np.array([br.length])}, elements=32)
    ei, length = br.youngs_modulus * br.second_moment, br.length
    q = br.density * br.area * GRAVITY
    kt, kz = v.rotational_stiffness, v.fastening.vertical_stiffness
    me = kt * q * length**3 / (24 * ei) / (1 + kt * length / (2 * ei))
    sag = 5 * q * length**4 / (384 * ei) - me * length**2 / (8 * ei) + q * length / (2 * kz)
    section = br.diameter / 2 / br.second_moment
    assert res.self_weight_sag[0] == pytest.approx(sag, rel=1e-9)
    assert res.self_weight_stress[0, 0] == pytest.approx(-me * section, rel=1e-9)
    assert res.self_weight_stress[0, -1] == pytest.approx(-me * section, rel=1e-9)
    mid = (q * length**2 / 8 - me) * section
    assert res.self_weight_stress[0, len(STATIONS) // 2] == pytest.approx(mid, rel=2e-3)


# Random response against a second method ----------------------------------------------------------
@pytest.mark.slow
def test_bars_stress_matches_a_direct_solve_of_the_full_fe_model():
    # Second method: the full (unreduced) FE matrices solved at each frequency of a grid crowded
    # with 121 points over ±10 half-widths of every mode, against the batched pole–residue form
    # of the Craig–Bampton model with its mode-acceleration curvature correction, on its own
    # crowded grid. The knee design's bars ring at 7.2 Hz with 0.15 % damping; 24 carbody
    # elements give its bar 8, of which the reduction keeps the lowest fixed-interface modes.
    # Tolerance 1e-3: the batched grid's bound on a lone resonance (0.35 %, CROWD_OFFSETS) is
    # reached only where a wheelset-filter zero sits on the resonance; at these speeds the
    # symmetric filter's zeros lie more than 20 half-widths away (asserted), where the integrand
    # is a plain resonance and the grids agree within 5e-4 (the reduction's own error is 1e-4).
    from antibend.analysis.frf import crowded_frequencies
    from antibend.analysis.modes import natural_modes
    from antibend.ride.track import get_track

    base = reference_vehicle()
    model = ModelChoice("fe", elements=24)
    values = {k: np.array([x]) for k, x in KNEE.items()}
    speeds = [80.0, 160.0]
    r, _ = bars_response(base, values, track="ore-low", speeds_kmh=speeds, model=model)
    v = update_vehicle(base, KNEE)
    s = build_vehicle_system(v, "beam", "fe", elements=24)
    modes = natural_modes(s)
    band = (modes.damped_frequency_hz > 0.1) & (modes.damped_frequency_hz < 100)
    i = np.flatnonzero(band)[np.argmin(modes.damping_ratio[band])]
    f_bar, zeta = modes.damped_frequency_hz[i], modes.damping_ratio[i]
    half_ac, half_ab = (v.suspension.position_1 - v.suspension.position_2) / 2, v.bogie.wheelbase / 4
    for speed in speeds:
        zeros = [(2 * k + 1) * speed / 3.6 / (4 * a) for a in (half_ac, half_ab) for k in range(60)]
        assert min(abs(z - f_bar) for z in zeros) > 20 * zeta * f_bar
    rows = bar_rows(s)
    phys = physical_rows(rows, design_factors(v, {}, rows, [0]))[0]
    f = crowded_frequencies(
        0.1, 100.0, modes.damped_frequency_hz, modes.damping_ratio, n=3000, offsets=np.linspace(-10, 10, 121)
    )
    om = 2 * np.pi * f
    h = np.stack(
        [
            direct_transfer(
                s.mass[None],
                s.damping[None],
                s.stiffness[None],
                s.input_stiffness[:, j][None],
                s.input_damping[:, j][None],
                phys[None],
                om,
            )[0]
            for j in range(s.n_inputs)
        ],
        axis=-1,
    )
    ns = len(STATIONS)
    track = get_track("ore-low")
    for k, speed in enumerate(speeds):
        phase = np.exp(-1j * om[:, None] * np.asarray(s.wheelset_delays)[None, :] / (speed / 3.6))
        y = np.einsum("frj,fj->fr", h, phase)
        ms = np.trapezoid(np.abs(y) ** 2 * track.temporal_psd_hz(f, speed / 3.6)[:, None], f, axis=0)
        np.testing.assert_allclose(r.bending_stress_rms[0, :, k], np.sqrt(ms[ns : 2 * ns]), rtol=1e-3)
        np.testing.assert_allclose(r.displacement_rms[0, :, k], np.sqrt(ms[:ns]), rtol=1e-3)
        assert r.axial_force_rms[0, k] == pytest.approx(np.sqrt(ms[2 * ns]), rel=1e-3)


def test_the_mode_acceleration_correction_recovers_the_full_fe_curvature():
    # At single frequencies away from the bars' resonance (7.2 Hz, whose pole a cut basis shifts),
    # direct solves of both models: the reduced model's curvature with the residual-flexibility
    # term against the full FE model's. With two of the bar's fixed-interface modes kept (the
    # first truncated near 110 Hz), the truncated ones leave 1-8 % of its curvature; the correction
    # removes their static part and leaves their dynamic one, growing as (omega / omega_t)²: a
    # fiftieth of the error at 2 and 4 Hz, still a fifth at 12-15 Hz.
    v = update_vehicle(reference_vehicle(), KNEE)
    full = build_vehicle_system(v, "beam", "fe", elements=12)
    red = reduce_system(full, n_modes={"carbody": 10, "bars": 2})
    om = 2 * np.pi * np.array([2.0, 4.0, 12.0, 15.0])
    out = {}
    ns = len(STATIONS)
    for name, s in (("full", full), ("reduced", red)):
        rows = bar_rows(s)
        phys = physical_rows(rows, design_factors(v, {}, rows, [0]))[0]
        out[name] = direct_transfer(
            s.mass[None],
            s.damping[None],
            s.stiffness[None],
            s.input_stiffness[:, 0][None],
            s.input_damping[:, 0][None],
            phys[None],
            om,
        )[0]
    bend = slice(ns + 1, 2 * ns - 1)  # interior stations (the ends are the fastenings' moments)
    acc = slice(2 * ns + 7, 3 * ns + 5)
    plain = np.abs(out["reduced"][:, bend] / out["full"][:, bend] - 1).max(axis=1)
    corrected = out["reduced"][:, bend] + om[:, None] ** 2 * out["reduced"][:, acc]
    fixed = np.abs(corrected / out["full"][:, bend] - 1).max(axis=1)
    assert np.all(fixed[:2] < plain[:2] / 50) and np.all(fixed[2:] < plain[2:] / 5), (fixed, plain)


# Fatigue --------------------------------------------------------------------------------------
def _psd(seed):
    rng = np.random.default_rng(seed)
    f = np.linspace(0.05, 100.0, 8000)
    g = np.zeros_like(f)
    for _ in range(3):
        fn, z, a = rng.uniform(2, 60), rng.uniform(0.005, 0.1), rng.uniform(1e13, 1e15)
        g += a / ((f**2 - fn**2) ** 2 + (2 * z * fn * f) ** 2)
    return f, g


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_dirlik_damage_equals_flifes_density_integrated_on_the_sn_curve(seed):
    # Second implementation: FLife's Dirlik density integrated numerically (scipy quad, ~1e-10)
    # against the closed form with incomplete gamma functions.
    f, g = _psd(seed)
    curve = SNCurve(71.0)
    ours = dirlik_damage_rate(spectral_moments(f, g), curve)
    assert ours == pytest.approx(flife_damage_rate(f, g, curve), rel=1e-8)


def test_dirlik_single_slope_equals_flifes_closed_form_life():
    # With a line of one slope m = 3 and no limits, FLife's own closed-form life (its get_life,
    # S-N in amplitudes N = C s^-k) must equal the inverse of our damage rate on that line. The
    # line of detail category 160 MPa in ranges, N = 2e6 (dsigma / 160 MPa)^-3, is in amplitudes
    # s = dsigma / 2: N = 2e6 (80 MPa)^3 s^-3 (FLife's C), and in ranges C = 2e6 (160 MPa)^3.
    from antibend.ride.fatigue import PowerLaw

    f, g = _psd(3)
    sd = FLife.SpectralData(input={"PSD": g, "f": f})
    life = FLife.Dirlik(sd).get_life(C=2e6 * 80e6**3, k=3.0)
    rate = dirlik_damage_rate(spectral_moments(f, g), PowerLaw(3.0, 2e6 * 160e6**3))
    assert 1 / rate == pytest.approx(life, rel=1e-12)


def test_sn_curve_is_fatpacks_trilinear_curve():
    curve = SNCurve(80.0)
    ranges = np.geomspace(5e6, 5e8, 200)
    n = np.zeros_like(ranges)
    for low, high, m, c in curve.segments():
        sel = (ranges >= low) & (ranges < high)
        n[sel] = c * ranges[sel] ** -m
    endurance = curve.curve().get_endurance(ranges)
    finite = n > 0
    np.testing.assert_allclose(n[finite], endurance[finite], rtol=1e-12)
    assert np.all(np.isinf(endurance[~finite]) | (endurance[~finite] >= 1e300))


def test_yield_stress_of_en_10025_2():
    # EN 10025-2:2019 Table 7, S355: 355 MPa up to 16 mm, 315 MPa for 80-100 mm, 285 MPa for 150-200 mm.
    np.testing.assert_array_equal(yield_stress("S355", [0.016, 0.086, 0.17]), [355e6, 315e6, 285e6])
    with pytest.raises(ParameterError, match="250 mm"):
        yield_stress("S355", 0.3)


def test_a_detail_category_must_exist():
    with pytest.raises(ParameterError, match="160, 140, 125"):
        SNCurve(75.0)
    with pytest.raises(ParameterError, match="detail_category_mpa"):
        StrengthCriteria(detail_category_mpa=75.0)


@pytest.mark.slow
def test_dirlik_agrees_with_rainflow_counting_of_the_time_domain_stress():
    # The same vehicle, model and track: the stress at the most damaged section in a 1200-s run of
    # the time domain (periodic steady state on a seeded profile), rainflow-counted by fatpack,
    # against Dirlik's damage of its PSD; the tolerance is Dirlik's allowance and three standard
    # errors of the run's blocks (antibend.studies.strength). The paper model keeps it short.
    from antibend.ride.track import get_track
    from antibend.studies.strength import run

    v = update_vehicle(reference_vehicle(), KNEE)
    study = run(v, ModelChoice("paper"), get_track("ore-high"), [160.0], 6400.0, check_duration_s=1200.0)
    chk = study.check
    power_laws = chk.comparisons[1:]
    assert all(c.countable and c.within for c in power_laws), chk.to_dict()
    assert chk.within, chk.to_dict()
    # and the run's rms agrees with the PSD's within its sampling scatter (a few % over 1200 s)
    assert chk.rms_time == pytest.approx(chk.rms_spectral, rel=0.05)


# The command -----------------------------------------------------------------------------------
def test_strength_command_writes_its_outputs(tmp_path, capsys):
    out = tmp_path / "s"
    args = ["strength", "--fidelity", "paper", "--track", "ore-low", "--speeds", "120,160", "--payload-mass", "6400"]
    args += ["--mission", "120:60000,160:60000", "--check-duration", "0", "--out", str(out)]
    assert main(args) == 0
    doc = json.loads((out / "strength.json").read_text())
    assert set(doc) >= {"static", "buckling", "fatigue", "random", "settings", "units"}
    b = doc["buckling"]
    assert b["euler_pinned_n"] < b["critical_load_n"] < b["euler_clamped_n"]
    assert doc["static"]["bars_axial_force_n"] > 0
    assert "fastening 1 (x = l)" in doc["static"]["fastening_forces_n"]
    assert {r["section"] for r in doc["random"]} == {"mid-span", "support", "max"}
    # FLife's Dirlik on the kept PSD against the batched engine's closed form (quad's ~1e-10)
    fat = doc["fatigue"]
    assert fat["damage_per_hour"] == pytest.approx(fat["design_engine_damage_per_hour"], rel=1e-7)
    header = [ln for ln in (out / "bars_response.csv").read_text().splitlines() if not ln.startswith("#")][0]
    assert (
        header
        == "speed_kmh,bars,section,displacement_rms_m,bending_stress_rms_pa,axial_force_rms_n,fibre_stress_rms_pa"
    )
    settings = doc["settings"]
    assert settings["track"] == "ore-low" and settings["fidelity"] == "paper"
    assert settings["speeds_kmh"] == [120.0, 160.0] and settings["vehicle"].startswith("apostol-mazilu-dumitriu")
    text = (out / "bars_response.csv").read_text()  # and the CSV's own comment lines name them
    assert "# vehicle:" in text and "track: ore-low" in text and "fidelity paper" in text
    assert (out / "bars_stress_psd.png").stat().st_size > 0
    assert "Buckling" in (out / "report.md").read_text()


@pytest.mark.parametrize(
    "extra, flag",
    [
        (["--payload-mass", "-1"], "--payload-mass"),
        (["--payload-mass", "nan"], "--payload-mass"),
        (["--payload-mass", "100", "--mission", "120:0"], "--mission"),
        (["--payload-mass", "100", "--mission", "120:-5"], "--mission"),
        (["--payload-mass", "100", "--mission", "140:10"], "--mission"),
        (["--payload-mass", "100", "--speeds", "2000"], "--speeds"),
        (["--payload-mass", "100", "--bars", "none"], "--bars"),
        (["--payload-mass", "100", "--bars", "spring"], "--bars"),
        (["--payload-mass", "100", "--criterion", "detail_category_mpa=75"], "--criterion"),
    ],
)
def test_strength_command_refuses_bad_input(tmp_path, capsys, extra, flag):
    args = [
        "strength",
        "--fidelity",
        "paper",
        "--track",
        "ore-low",
        "--speeds",
        "120,160",
        "--out",
        str(tmp_path / "o"),
    ]
    if "--speeds" in extra:
        args[args.index("--speeds") + 1 : args.index("--speeds") + 2] = []
        args.remove("--speeds")
    assert main([*args, *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and flag in err, err
    assert not (tmp_path / "o").exists()


# In antibend design, comfort and uncertainty -------------------------------------------------------
def _problem(**kw):
    from antibend.design import DesignProblem, parse_vary

    variables = [parse_vary("bars.length=4:9"), parse_vary("bars.diameter=0.08:0.25")]
    args = dict(track="ore-low", speeds_kmh=[100.0, 160.0], position="centre", model=ModelChoice("paper"))
    return DesignProblem(reference_vehicle(), variables, **{**args, **kw})


def test_design_constraints_are_on_by_default_and_are_the_batched_engines_numbers():
    # Each design's strength columns equal the same design evaluated alone (the batch of one):
    # the batched engine's per-design factors against a build of each design.
    from antibend.ride.bars_strength import evaluate

    problem = _problem()
    assert problem.constraints == ("stress", "buckling", "fatigue")
    assert problem.constraint_names[-3:] == ("stress_margin", "buckling_margin", "fatigue_margin")
    x = np.array([[5.28, 0.17], [7.28, 0.086], [8.5, 0.09]])
    ev = problem.evaluate(x)
    assert ev.margins.shape == (3, 4)
    for i, (length, d) in enumerate(x):
        v = update_vehicle(reference_vehicle(), {"bars.length": length, "bars.diameter": d})
        one, _ = evaluate(
            v,
            {"bars.length": np.array([length])},
            criteria=problem.criteria,
            track="ore-low",
            speeds_kmh=[100.0, 160.0],
            model=ModelChoice("paper"),
            positions=("centre",),
        )
        for name in (
            "bars_fibre_stress_pa",
            "buckling_safety_factor",
            "bars_static_axial_force_n",
            "bars_self_weight_stress_pa",
        ):
            assert ev.columns[name][i] == pytest.approx(one.columns[name][0], rel=1e-7), name
    # The allowed stress by hand: S355's yield stress at each diameter (EN 10025-2:2019 Table 7:
    # 285 MPa for 150-200 mm, 315 MPa for 80-100 mm) over EN 12663-1's S1 = 1.15.
    np.testing.assert_allclose(ev.columns["bars_allowed_stress_pa"], np.array([285e6, 315e6, 315e6]) / 1.15, rtol=1e-15)
    # The stress margin is the share of the allowed stress left: nil where the yield stress is exactly
    # S1 times the design's fibre stress, one half where it is twice that (the fibre stress does not
    # depend on the criteria: the same batch gives the same number whatever they are).
    fibre = problem.evaluate(x[:1]).columns["bars_fibre_stress_pa"][0]
    for used, margin in ((1.0, 0.0), (0.5, 0.5)):
        at = _problem(criteria=StrengthCriteria(yield_stress_pa=1.15 * fibre / used)).evaluate(x[:1])
        assert at.columns["bars_fibre_stress_pa"][0] == fibre
        assert at.columns["stress_margin"][0] == pytest.approx(margin, abs=1e-12)


def test_design_constraints_can_be_switched_off_and_bind_when_strict():
    off = _problem(constraints=())
    assert off.constraint_names == ("geometry_margin_m",)
    strict = _problem(criteria=StrengthCriteria(yield_stress_pa=2e7))  # 20 MPa: the thin long bars fail
    ev = strict.evaluate(np.array([[8.5, 0.085], [5.28, 0.17]]))
    assert ev.columns["stress_margin"][0] < 0 < ev.columns["stress_margin"][1]
    assert not ev.feasible[0] and ev.feasible[1]
    with pytest.raises(ParameterError, match="displacement_ratio_limit"):
        _problem(constraints=("displacement",))
    with pytest.raises(ParameterError, match="beam"):
        _problem(bars="spring", constraints=("stress",))
    assert _problem(bars="spring").constraints == ()


def test_design_command_reports_the_binding_constraint(tmp_path, capsys):
    args = ["design", "--fidelity", "paper", "--vary", "bars.length=4:9", "--vary", "bars.diameter=0.08:0.25"]
    args += ["--track", "ore-low", "--speeds", "100,160", "--population", "6", "--generations", "1", "--quiet"]
    assert main([*args, "--criterion", "yield_stress_pa=3e7", "--out", str(tmp_path / "d")]) == 0
    report = (tmp_path / "d" / "report.md").read_text()
    assert "## Constraints at the knee" in report and "stress_margin" in report
    summary = json.loads((tmp_path / "d" / "summary.json").read_text())
    assert summary["binding_constraint"] in summary["knee_margins"]
    header = [ln for ln in (tmp_path / "d" / "pareto.csv").read_text().splitlines() if not ln.startswith("#")][0]
    for column in ("bars_fibre_stress_pa", "stress_margin", "buckling_safety_factor", "fatigue_life_hours"):
        assert column in header.split(",")
    assert main([*args, "--constraint", "none", "--out", str(tmp_path / "n")]) == 0
    assert "stress_margin" not in (tmp_path / "n" / "pareto.csv").read_text()
    assert main([*args, "--constraint", "strength", "--out", str(tmp_path / "e")]) == 2
    assert main([*args, "--criterion", "peak_factor=-1", "--out", str(tmp_path / "e")]) == 2
    assert "--criterion peak_factor" in capsys.readouterr().err


def test_comfort_writes_the_bars_response_with_beam_bars(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["comfort", "--speeds", "120,160", "--track", "ore-low", "--bars", "beam", "--out", str(out)]) == 0
    lines = [ln for ln in (out / "bars_response.csv").read_text().splitlines() if not ln.startswith("#")]
    assert (
        lines[0]
        == "speed_kmh,bars,section,displacement_rms_m,bending_stress_rms_pa,axial_force_rms_n,fibre_stress_rms_pa"
    )
    assert len(lines) == 1 + 2 * 3
    assert (out / "bars_stress_psd.png").exists() and (out / "bars_fastenings.csv").exists()
    assert (
        main(["comfort", "--speeds", "120", "--track", "ore-low", "--bars", "none", "--out", str(tmp_path / "n")]) == 0
    )
    assert not (tmp_path / "n" / "bars_response.csv").exists()


def test_uncertainty_strength_outputs(tmp_path, capsys):
    import xarray as xr

    out = tmp_path / "u"
    args = ["uncertainty", "--dist", "fastening.vertical_stiffness=loguniform:1e8:1e10", "--samples", "8"]
    args += ["--method", "montecarlo", "--output", "strength", "--track", "ore-low", "--speeds", "120,160"]
    assert main([*args, "--quiet", "--out", str(out)]) == 0
    ds = xr.open_dataset(out / "samples.nc")
    for name in ("bars_fibre_stress_rms", "buckling_safety_factor", "fatigue_life_hours"):
        assert name in ds
    assert np.all(ds["bars_fibre_stress_rms"].values > 0)
    ds.close()
    assert main([*args, "--bars", "spring", "--quiet", "--out", str(tmp_path / "s")]) == 2


@pytest.mark.slow
def test_the_comparison_script_renders_both_runs(capsys):
    # docs/strength_comparison.py on a small generation of the README's problem: the block it
    # would write names both problems and checks the first front against the criteria.
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "docs" / "strength_comparison.py"
    spec = importlib.util.spec_from_file_location("strength_comparison", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--population", "4", "--generations", "1"]) == 0
    text = capsys.readouterr().out
    assert "| comfort and mass only |" in text and "| with the constraints |" in text
    assert "meet every constraint (the strength criteria and the octave rule)" in text


# The result protocol -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def study():
    """A small strength study of the knee design with a short rainflow check (the paper model)."""
    from antibend.ride.track import get_track
    from antibend.studies.strength import run

    v = update_vehicle(reference_vehicle(), KNEE)
    return run(v, ModelChoice("paper"), get_track("ore-high"), [120.0, 160.0], 6400.0, check_duration_s=20.0)


def test_strength_study_to_pandas_is_one_row_per_speed_and_section(study):
    frame = study.to_pandas()
    speeds = study.response.speeds_kmh
    assert list(frame.columns) == [
        "speed_kmh",
        "section",
        "station_fraction",
        "displacement_rms_m",
        "bending_stress_rms_pa",
        "axial_force_rms_n",
        "fibre_stress_rms_pa",
        "mission_share",
        "damage_per_hour_at_speed",
        "fastening_1_vertical_force_rms_n",
        "fastening_2_vertical_force_rms_n",
        "fastening_1_moment_rms_n_m",
        "fastening_2_moment_rms_n_m",
    ]
    assert len(frame) == len(speeds) * 3
    assert frame.drop(columns=frame.columns[7:]).to_dict("records") == study.random_rows()
    doc = study.to_dict()
    for k, v in enumerate(speeds):
        at = frame[frame["speed_kmh"] == v]
        assert set(at["section"]) == {"mid-span", "support", "max"}
        assert (at["mission_share"] == study.strength.mission[k]).all()
        assert (at["damage_per_hour_at_speed"] == study.flife["per_hour_at_speed"][k]).all()
        for i in range(2):
            assert (
                at[f"fastening_{i + 1}_vertical_force_rms_n"] == study.response.fastening_vertical_rms[0, i, k]
            ).all()
            assert (at[f"fastening_{i + 1}_moment_rms_n_m"] == study.response.fastening_moment_rms[0, i, k]).all()
    a = frame.attrs
    assert a["vehicle"] == study.settings["vehicle"] and a["track"] == "ore-high" and a["model"]
    assert a["critical_load_n"] == doc["buckling"]["critical_load_n"]
    assert a["stress_margin"] == study.value("stress_margin")
    assert a["damage_per_hour"] == study.flife["per_hour"]
    # (a comparison without Dirlik damage has a NaN ratio: compared as JSON text)
    assert json.dumps(a["rainflow_check"]) == json.dumps(study.check.to_dict())
    assert a["fastening_forces_n"] == doc["static"]["fastening_forces_n"]


def test_strength_study_to_xarray_holds_the_same_numbers(study, tmp_path):
    import xarray as xr

    ds = study.to_xarray()
    r = study.response
    assert ds.sizes == {"speed_kmh": 2, "section": 3, "fastening": 2, "curve": 3}
    assert list(ds["section"].values) == ["mid-span", "support", "max"]
    np.testing.assert_array_equal(ds["speed_kmh"].values, r.speeds_kmh)
    assert all(isinstance(ds[name].attrs["units"], str) for name in ds.data_vars)
    for key in ("vehicle", "model", "track"):
        assert isinstance(ds.attrs[key], str) and ds.attrs[key]
    assert ds.attrs["vehicle"] == study.settings["vehicle"] and ds.attrs["track"] == "ore-high"
    assert all(isinstance(v, str) for v in ds.attrs.values())
    frame = study.to_pandas()
    for name in ("displacement_rms_m", "bending_stress_rms_pa", "fibre_stress_rms_pa", "station_fraction"):
        np.testing.assert_array_equal(ds[name].values.ravel(), frame[name].to_numpy())
    np.testing.assert_array_equal(ds["axial_force_rms_n"].values, r.axial_force_rms[0])
    np.testing.assert_array_equal(ds["damage_per_hour_at_speed"].values, study.flife["per_hour_at_speed"])
    np.testing.assert_array_equal(ds["vertical_force_rms_n"].values, r.fastening_vertical_rms[0].T)
    np.testing.assert_array_equal(ds["moment_rms_n_m"].values, r.fastening_moment_rms[0].T)
    np.testing.assert_array_equal(ds["static_vertical_force_n"].values, study.strength.static.fastening_vertical[0])
    for name, value in study.scalars().items():
        assert ds[name].item() == value, name
    assert ds["critical_load_n"].item() == study.strength.bar.critical_load[0]
    assert ds["critical_load_n"].attrs["units"] == "N" and ds["damage_per_hour"].attrs["units"] == "1/h"
    np.testing.assert_array_equal(
        ds["rainflow_damage_per_hour"].values, [c.rainflow_per_hour for c in study.check.comparisons]
    )
    assert ds["stress_rms_time_domain_pa"].item() == study.check.rms_time
    path = tmp_path / "strength.nc"
    ds.to_netcdf(path, engine="scipy")
    with xr.open_dataset(path, engine="scipy") as back:
        xr.testing.assert_identical(back.load(), ds)


def test_strength_study_without_a_check_says_so(study):
    from dataclasses import replace

    ds = replace(study, check=None).to_xarray()
    assert "curve" not in ds.dims and ds.attrs["rainflow_check"] == "not run"
    assert replace(study, check=None).to_pandas().attrs["rainflow_check"] is None


def test_strength_study_plots_and_has_a_short_repr(study):
    from matplotlib.figure import Figure

    fig = study.plot()
    assert isinstance(fig, Figure) and fig.axes and fig.axes[0].lines
    assert len(fig.axes[0].lines) == len(study.response.speeds_kmh)
    text = repr(study)
    assert len(text) < 400 and text.count("\n") == 0 and text.startswith("StrengthStudy(")
