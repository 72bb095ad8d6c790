"""Uncertainty propagation and Sobol' indices: analytic test functions, quadrature, invariants, CLI."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from antibend.parameters import ParameterError
from antibend.uncertainty import Distribution, parse_distribution, propagate, sample_unit

pytest.importorskip("SALib")

PI = math.pi


def ishigami(values, a=7.0, b=0.1):
    """Ishigami & Homma (1990): ``sin x1 + a sin² x2 + b x3⁴ sin x1``, ``x_i ~ U(−π, π)``."""
    x1, x2, x3 = values["x1"], values["x2"], values["x3"]
    return {"y": np.sin(x1) + a * np.sin(x2) ** 2 + b * x3**4 * np.sin(x1)}


def ishigami_indices(a=7.0, b=0.1):
    """Analytic first-order and total indices of the Ishigami function (Ishigami & Homma 1990;
    Sobol' & Levitan 1999): V1 = (1 + b π⁴/5)²/2, V2 = a²/8, V13 = b² π⁸ (1/18 − 1/50)."""
    v1 = 0.5 * (1 + b * PI**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * PI**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


ISHIGAMI = [Distribution(k, "uniform", (-PI, PI)) for k in ("x1", "x2", "x3")]


@pytest.fixture(scope="module")
def ishigami_result():
    return propagate(ishigami, ISHIGAMI, 2**12, seed=7)


def test_ishigami_analytic_indices_are_the_published_ones():
    s1, st_ = ishigami_indices()
    # Ishigami & Homma (1990), a = 7, b = 0.1, printed to 4 digits.
    np.testing.assert_allclose(s1, [0.3139, 0.4424, 0.0], atol=5e-5)
    np.testing.assert_allclose(st_, [0.5576, 0.4424, 0.2437], atol=5e-5)


def test_ishigami_indices_reproduced_within_their_confidence_intervals(ishigami_result):
    s1, st_ = ishigami_indices()
    table = ishigami_result.sobol()
    assert list(table.key) == ["x1", "x2", "x3"]
    assert np.all(np.abs(table.S1 - s1) <= table.S1_conf), table
    assert np.all(np.abs(table.ST - st_) <= table.ST_conf), table
    # the intervals are informative at this N, not arbitrarily wide
    assert table.S1_conf.max() < 0.05 and table.ST_conf.max() < 0.05


def test_ishigami_convergence_intervals_shrink_with_n(ishigami_result):
    conv = ishigami_result.convergence()
    assert sorted(set(conv.base_samples)) == [2**9, 2**10, 2**11, 2**12]
    width = conv.groupby("base_samples")[["S1_conf", "ST_conf"]].mean()
    # bootstrap half-widths fall roughly as N^(-1/2): at least a factor 2 over a factor 8 in N
    assert (width.iloc[0] > 2 * width.iloc[-1]).all(), width
    s1, st_ = ishigami_indices()
    for n, f in conv.groupby("base_samples"):
        assert np.all(np.abs(f.ST.to_numpy() - st_) <= f.ST_conf.to_numpy() + 1e-12), (n, f)


def test_wide_interval_warns():
    # the warning follows the intervals' half-widths (the table's fields): some above 0.1 at 16 base
    # samples, none at 8192
    small = propagate(ishigami, ISHIGAMI, 2**4, seed=3)
    table = small.sobol()
    assert max(table.S1_conf.max(), table.ST_conf.max()) > 0.1
    assert any("wider than 0.1" in m for m in small.warnings(table))
    big = propagate(ishigami, ISHIGAMI, 2**13, seed=3)
    table = big.sobol()
    assert max(table.S1_conf.max(), table.ST_conf.max()) <= 0.1 and not big.warnings(table)


@pytest.mark.parametrize("seed", [0, 11])
def test_same_seed_same_numbers_other_seed_other_numbers(seed):
    # Seed 0 too: SALib leaves its bootstrap unseeded for a falsy seed, which gave other
    # confidence intervals at every run of the default --seed 0.
    a = propagate(ishigami, ISHIGAMI, 2**6, seed=seed)
    b = propagate(ishigami, ISHIGAMI, 2**6, seed=seed)
    c = propagate(ishigami, ISHIGAMI, 2**6, seed=seed + 1)
    np.testing.assert_array_equal(a.inputs, b.inputs)
    np.testing.assert_array_equal(a.outputs["y"], b.outputs["y"])
    assert a.sobol().equals(b.sobol())
    assert not np.array_equal(a.inputs, c.inputs)
    m1 = propagate(ishigami, ISHIGAMI, 100, method="montecarlo", seed=11)
    m2 = propagate(ishigami, ISHIGAMI, 100, method="montecarlo", seed=11)
    np.testing.assert_array_equal(m1.outputs["y"], m2.outputs["y"])


def test_batches_give_the_same_numbers_as_one_call():
    calls = []

    def model(v):
        calls.append(len(v["x1"]))
        return ishigami(v)

    whole = propagate(ishigami, ISHIGAMI, 2**5, seed=2)
    parts = propagate(model, ISHIGAMI, 2**5, seed=2, batch=50)
    assert calls == [50, 50, 50, 10]  # 2^5 × (3 + 2) = 160 rows
    np.testing.assert_array_equal(whole.outputs["y"], parts.outputs["y"])


# Distributions ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text, frozen",
    [
        ("carbody.mass=normal:34000:1000", stats.norm(34000, 1000)),
        ("fastening.vertical_stiffness=lognormal:1e9:0.5", stats.lognorm(0.5, scale=1e9)),
        ("carbody.material_damping=uniform:2e-4:8e-4", stats.uniform(2e-4, 6e-4)),
        ("fastening.vertical_stiffness=loguniform:1e8:1e11", stats.loguniform(1e8, 1e11)),
        ("fastening.longitudinal_factor=triangular:1:2:5", stats.triang(0.25, loc=1, scale=4)),
    ],
)
def test_distribution_maps_unit_samples_by_its_ppf(text, frozen):
    dist = parse_distribution(text)
    u = np.linspace(0.01, 0.99, 7)
    np.testing.assert_allclose(dist.transform(u), frozen.ppf(u), rtol=1e-14)
    assert dist.key == text.split("=")[0]


@pytest.mark.parametrize(
    "text, needle",
    [
        ("carbody.mass=normal:34000:-10", "SD > 0"),
        ("carbody.mass=normal:34000:10000", "must be a finite number from 100 to 1e+07"),  # MEAN − 6 SD < 0
        ("carbody.mass=uniform:-1:5", "must be a finite number from 100 to 1e+07"),
        ("carbody.mass=uniform:3e4:2e7", "must be a finite number from 100 to 1e+07"),
        ("carbody.material_damping=uniform:-1e-4:5e-4", "must be a finite number from 0 to 0.1"),
        ("carbody.mass=uniform:5:1", "LOW < HIGH"),
        ("carbody.mass=uniforn:1:2", "did you mean uniform"),
        ("carbody.mass=gaussian:1:2", "must be one of normal"),
        ("carbody.mass=uniform:1", "takes 2 numbers"),
        ("carbody.mass=uniform:a:b", "must be numbers"),
        ("carbody.mas=uniform:1:2", "did you mean carbody.mass"),
        ("carbody.mass", "KEY="),
        ("fastening.vertical_stiffness=loguniform:0:1e9", "LOW > 0"),
        ("bars.length=triangular:5:9:7", "LOW <= MODE <= HIGH"),
    ],
)
def test_bad_distribution_is_a_parameter_error(text, needle):
    with pytest.raises(ParameterError) as err:
        parse_distribution(text)
    assert err.value.key == "--dist"
    assert needle in str(err.value)


def test_duplicate_key_is_an_error():
    d = parse_distribution("carbody.mass=uniform:3e4:4e4")
    with pytest.raises(ParameterError, match="one distribution only"):
        propagate(lambda v: {"y": v["carbody.mass"]}, [d, d], 4)


def test_sobol_needs_a_power_of_two():
    with pytest.raises(ParameterError, match="power of 2"):
        sample_unit(2, 1000, "sobol")


@settings(max_examples=25, deadline=None)
@given(
    low=st.floats(1.0, 1e3),
    width=st.floats(1e-3, 1e3),
    u=st.lists(st.floats(1e-6, 1 - 1e-6), min_size=1, max_size=5),
)
def test_uniform_and_triangular_values_stay_within_their_bounds(low, width, u):
    u = np.array(u)
    for dist in (
        Distribution("k", "uniform", (low, low + width)),
        Distribution("k", "triangular", (low, low, low + width)),
    ):
        x = dist.transform(u)
        assert np.all((x >= low) & (x <= low + width * (1 + 1e-12)))


# One input: Monte Carlo against Gauss quadrature ----------------------------------------
def test_monte_carlo_mean_and_variance_agree_with_gauss_hermite():
    # y = exp(sin x) + x², x ~ N(1, 0.3²): mean and variance by 40-point Gauss–Hermite
    def model(v):
        x = v["x"]
        return {"y": np.exp(np.sin(x)) + x**2}

    mu, sd = 1.0, 0.3
    t, w = np.polynomial.hermite_e.hermegauss(40)
    w = w / w.sum()
    yq = model({"x": mu + sd * t})["y"]
    mean_q = w @ yq
    var_q = w @ (yq - mean_q) ** 2
    n = 20_000
    r = propagate(model, [Distribution("x", "normal", (mu, sd))], n, method="montecarlo", seed=5)
    y = r.outputs["y"]
    se_mean = y.std(ddof=1) / math.sqrt(n)
    # standard error of the sample variance: sqrt((m4 − σ⁴)/n)
    se_var = math.sqrt((np.mean((y - y.mean()) ** 4) - y.var() ** 2) / n)
    assert abs(y.mean() - mean_q) <= 3 * se_mean
    assert abs(y.var(ddof=1) - var_q) <= 3 * se_var


# The vehicle ------------------------------------------------------------------------------
VEHICLE_DISTS = [
    "fastening.vertical_stiffness=loguniform:1e8:1e11",
    "fastening.longitudinal_factor=uniform:0.5:5",
    "carbody.mass=normal:34000:1500",
    "carbody.material_damping=uniform:4e-4:8e-4",
]


@pytest.fixture(scope="module")
def vehicle_sobol(vehicle):
    from antibend.uncertainty.vehicle import VehicleModel

    dists = [parse_distribution(t) for t in VEHICLE_DISTS]
    vm = VehicleModel(vehicle, ("bending", "peak"), dists)
    return propagate(vm, dists, 2**9, seed=4, nominal=vm.nominal_values(), units=vm.units, attrs=vm.attrs)


def test_vehicle_outputs_match_the_single_design_analysis(vehicle, vehicle_sobol):
    # Second method: build each sampled design and run natural_modes and carbody_bending_peak.
    from antibend.analysis.modes import natural_modes
    from antibend.analysis.peaks import carbody_bending_peak
    from antibend.model.arrangements import build_system
    from antibend.parameters import update_vehicle

    r = vehicle_sobol
    for i in np.random.default_rng(1).choice(len(r.inputs), 5, replace=False):
        v = update_vehicle(vehicle, {k: float(x) for k, x in zip(r.keys, r.inputs[i])})
        system = build_system(v, "beam")
        modes = natural_modes(system)
        f = modes.natural_frequency_hz[modes.find("carbody bending")]
        peak = carbody_bending_peak(system)
        assert r.outputs["bending_frequency_hz"][i] == pytest.approx(f, rel=1e-9)
        assert r.outputs["peak_frequency_hz"][i] == pytest.approx(peak.frequency_hz, rel=1e-8)
        assert r.outputs["peak_magnitude"][i] == pytest.approx(peak.magnitude, rel=1e-7)
    # the deterministic value is the vehicle as given
    modes = natural_modes(build_system(vehicle, "beam"))
    f0 = modes.natural_frequency_hz[modes.find("carbody bending")]
    assert r.nominal["bending_frequency_hz"] == pytest.approx(f0, rel=1e-9)


def test_vehicle_indices_obey_s1_le_st_and_sum_le_one(vehicle_sobol):
    table = vehicle_sobol.sobol()
    for _, f in table.groupby("output"):
        assert np.all(f.S1 - f.S1_conf <= f.ST + f.ST_conf), f
        assert f.S1.sum() - math.sqrt((f.S1_conf**2).sum()) <= 1.0, f
        assert np.all(f.ST + f.ST_conf >= 0)
    # material damping leaves the undamped frequency exactly alone
    f = table[(table.output == "bending_frequency_hz") & (table.key == "carbody.material_damping")]
    assert float(f.ST.iloc[0]) == 0.0


def test_vehicle_one_input_monte_carlo_against_gauss_legendre(vehicle):
    # bending frequency with a uniform carbody mass: mean and variance by 16-point Gauss–Legendre
    # of the same batched model, against Monte Carlo within its standard error
    from antibend.uncertainty.vehicle import VehicleModel

    dist = parse_distribution("carbody.mass=uniform:28000:40000")
    vm = VehicleModel(vehicle, ("bending",), [dist])
    t, w = np.polynomial.legendre.leggauss(16)
    y = vm({"carbody.mass": 34000 + 6000 * t})["bending_frequency_hz"]
    w = w / 2
    mean_q = w @ y
    var_q = w @ (y - mean_q) ** 2
    n = 4000
    r = propagate(vm, [dist], n, method="montecarlo", seed=9)
    ys = r.outputs["bending_frequency_hz"]
    se_mean = ys.std(ddof=1) / math.sqrt(n)
    se_var = math.sqrt((np.mean((ys - ys.mean()) ** 4) - ys.var() ** 2) / n)
    assert abs(ys.mean() - mean_q) <= 3 * se_mean
    assert abs(ys.var(ddof=1) - var_q) <= 3 * se_var


def test_comfort_scales_with_the_track_level_for_every_sample(vehicle):
    # ORE B176 high and low differ only in A: a_w ∝ sqrt(A), sqrt(1.080e-6 / 4.032e-7) for every design
    from antibend.uncertainty.vehicle import VehicleModel

    dists = [parse_distribution("fastening.vertical_stiffness=loguniform:1e7:1e11")]
    kw = {"speeds_kmh": (80.0, 160.0), "positions": ("centre", "rear"), "model": _paper()}
    values = {"fastening.vertical_stiffness": np.geomspace(1e7, 1e11, 5)}
    high = VehicleModel(vehicle, ("comfort",), dists, track="ore-high", **kw)(values)
    low = VehicleModel(vehicle, ("comfort",), dists, track="ore-low", **kw)(values)
    assert list(high) == [
        "weighted_rms_centre_80kmh",
        "weighted_rms_rear_80kmh",
        "weighted_rms_centre_160kmh",
        "weighted_rms_rear_160kmh",
    ]
    for name in high:
        np.testing.assert_allclose(high[name] / low[name], math.sqrt(1.080e-6 / 4.032e-7), rtol=1e-12)
    # names follow (speed, position): the rear at 160 km/h is the engine's [.., 1, 1].  The engine's own
    # factor fits span these five values, ours the distribution's support 1e7-1e11: each fit meets
    # FIT_RTOL relative to its factor's largest value on its interval, so over four decades a factor
    # at the low end may be off by FIT_RTOL * 1e4 relative to itself; the outputs agree to that.
    from antibend.analysis.sweep.designs import FIT_RTOL
    from antibend.ride.batched import batched_comfort

    ref = batched_comfort(
        vehicle, values, track="ore-high", speeds_kmh=(80.0, 160.0), positions=("centre", "rear"), model=_paper()
    )
    rtol = FIT_RTOL * 1e11 / 1e7
    np.testing.assert_allclose(high["weighted_rms_rear_160kmh"], ref.weighted_rms[:, 1, 1], rtol=rtol)
    np.testing.assert_allclose(high["weighted_rms_rear_80kmh"], ref.weighted_rms[:, 0, 1], rtol=rtol)
    assert not np.allclose(ref.weighted_rms[:, 1, 1], ref.weighted_rms[:, 0, 1], rtol=1e-3)


def _paper():
    from antibend.model.arrangements import ModelChoice

    return ModelChoice("paper")


# The command ------------------------------------------------------------------------------
def _run(tmp_path, name, *extra):
    from antibend.cli import main

    out = tmp_path / name
    argv = ["uncertainty", *[a for t in VEHICLE_DISTS[:3] for a in ("--dist", t)], "--samples", "32", "--quiet"]
    argv += ["--fidelity", "paper"]  # the point is the outputs, not the model
    return main([*argv, *extra, "--out", str(out)]), out


def test_cli_writes_every_output_and_repeats_with_the_same_seed(tmp_path, capsys):
    import pandas as pd
    import xarray as xr

    code, out = _run(tmp_path, "a", "--seed", "3")
    assert code == 0
    assert sorted(p.name for p in out.iterdir()) == [
        "convergence.csv",
        "histograms.png",
        "report.md",
        "samples.nc",
        "sobol.csv",
        "sobol.png",
        "summary.csv",
    ]
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary.columns) == ["output", "unit", "mean", "std", "p05", "p50", "p95"]
    assert list(summary.output) == ["bending_frequency_hz", "peak_frequency_hz", "peak_magnitude"]
    sobol = pd.read_csv(out / "sobol.csv")
    assert list(sobol.columns) == ["key", "output", "S1", "S1_conf", "ST", "ST_conf"]
    assert len(sobol) == 9
    ds = xr.open_dataset(out / "samples.nc", engine="scipy")
    assert ds.sizes["sample"] == 32 * 5
    assert ds["carbody.mass"].attrs["distribution"] == "normal:34000:1500"
    np.testing.assert_allclose(ds["bending_frequency_hz"].mean(), summary["mean"][0], rtol=1e-9)
    # the run's settings, as fields of the samples' file
    assert ds.attrs["vehicle"] == "apostol-mazilu-dumitriu" and ds.attrs["model"].startswith("article's model")
    assert int(ds.attrs["seed"]) == 3 and ds.attrs["method"] == "sobol" and int(ds.attrs["samples"]) == 32
    assert "carbody.mass=normal:34000:1500" in ds.attrs["distributions"].split()
    ds.close()
    report = (out / "report.md").read_text()
    # 32 base samples: wide intervals (sobol.csv), said so in the report; --quiet: one line on stderr
    # for every warning
    assert max(sobol.S1_conf.max(), sobol.ST_conf.max()) > 0.1
    assert "wider than 0.1" in report
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("antibend uncertainty: ") and line.endswith("(not shown: --quiet)")
    listed = report.split("## Warnings", 1)[1].split("\n## ", 1)[0]
    assert f" {listed.count(chr(10) + '* ')} warnings, each in " in line
    code, again = _run(tmp_path, "b", "--seed", "3")
    assert code == 0
    for name in ("summary.csv", "sobol.csv", "convergence.csv"):
        assert (out / name).read_text() == (again / name).read_text()


def test_cli_comfort_names_track_and_weighting(tmp_path, capsys):
    code, out = _run(
        tmp_path, "c", "--output", "comfort", "--track", "ore-low", "--speeds", "120", "--method", "montecarlo"
    )
    import xarray as xr

    assert code == 0
    assert not (out / "sobol.csv").exists()
    with xr.open_dataset(out / "samples.nc", engine="scipy") as ds:
        attrs = dict(ds.attrs)
        assert "weighted_rms_centre_120kmh" in ds.data_vars
    assert attrs["track"].split(":")[0] == "ore-low" and attrs["weighting"].split(":")[0] == "wb-en12299"
    assert attrs["speeds_kmh"] == "120" and attrs["method"] == "montecarlo" and int(attrs["samples"]) == 32
    report = (out / "report.md").read_text()
    assert "ore-low" in report and "wb-en12299" in report  # and the report names them


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--dist", "carbody.mass=normal:34000:-1"], "SD > 0"),
        (["--dist", "bars.length=uniform:-1:6"], "must be a finite number from 0.1 to 100"),
        (["--dist", "bars.length=weibull:1:2"], "must be one of"),
        (["--dist", "carbody.mass=uniform:3e4:4e4"], "one distribution only"),
        (["--samples", "100"], "power of 2"),
        (["--output", "comfort"], "--track = None: the comfort output needs a track"),
        (["--track", "ore-low", "--speeds", "100", "--output", "bending"], "neither among the outputs"),
        (["--track", "ore-middle", "--speeds", "100"], "--track"),
        (["--weighting", "wd"], "vertical weighting"),
    ],
)
def test_cli_errors_are_one_line(tmp_path, capsys, extra, needle):
    code, out = _run(tmp_path, "e", *extra)
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


# FE samples of the carbody mass: one reduction serves every value ---------------------------
def test_reduced_fe_parts_scale_exactly_with_the_carbody_mass(vehicle):
    # The Craig–Bampton basis spans the same eigenspaces for M and αM (their eigenvectors agree),
    # and its canonical form does not depend on their scaling: the reduced mass is exactly α times.
    from antibend.model.arrangements import build_system
    from antibend.model.reduction import reduce_system
    from antibend.parameters import update_vehicle

    def carbody(v):
        return next(b for b in reduce_system(build_system(v, "beam", "fe")).bodies if b.name == "carbody")

    c0 = carbody(vehicle)
    c1 = carbody(update_vehicle(vehicle, {"carbody.mass": 1.07 * vehicle.carbody.mass}))
    m0, m1 = c0.mass_matrix(), c1.mass_matrix()
    assert np.abs(m1 - 1.07 * m0).max() <= 1e-12 * np.abs(m1).max()
    np.testing.assert_allclose(
        c1.stiffness_matrix(), c0.stiffness_matrix(), rtol=0, atol=1e-12 * np.abs(c0.stiffness_matrix()).max()
    )


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), scale=st.floats(0.1, 10.0))
def test_canonical_modes_ignore_rotations_within_a_cluster_and_scaling(seed, scale):
    from antibend.model.reduction import canonical_modes

    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((8, 8)))
    w2 = np.array([1.0, 2.0, 2.0, 2.0, 5.0])  # a threefold cluster
    phi = q[:, :5]
    rot, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    other = phi.copy()
    other[:, 1:4] = phi[:, 1:4] @ rot
    other[:, [0, 4]] *= -1
    np.testing.assert_allclose(canonical_modes(w2, scale * other), canonical_modes(w2, phi), atol=1e-12)


# Robust design --------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def robust_problem(vehicle):
    pytest.importorskip("pymoo")
    from antibend.design import parse_vary
    from antibend.design.robust import RobustDesignProblem

    return RobustDesignProblem(
        vehicle,
        [parse_vary("bars.diameter=0.08:0.25"), parse_vary("bars.lever_arm=0.8:1.5")],
        track="ore-low",
        speeds_kmh=[80.0, 160.0],
        model=_paper(),
        distributions=(
            parse_distribution("fastening.vertical_stiffness=loguniform:1e8:1e11"),
            parse_distribution("carbody.mass=normal:34000:1500"),
        ),
        samples=8,
        seed=2,
    )


def test_robust_objective_is_the_95th_percentile_of_the_single_design_comfort(vehicle, robust_problem):
    # Second method: each draw's vehicle through wheelset_transfer + random_response + weighted_rms
    # on the problem's frequency grid (the batched integral's own grid: agreement to rounding).
    from antibend.analysis.sweep.plan import system_builder
    from antibend.parameters import update_vehicle
    from antibend.ride.comfort import weighted_rms
    from antibend.ride.random_response import random_response, wheelset_transfer
    from antibend.ride.track import get_track

    p = robust_problem
    x = np.array([[0.17, 1.2], [0.1, 0.9]])
    ev = p.evaluate(x)
    f, track = p.frequency_hz, get_track("ore-low")
    outputs = ["carbody centre", "carbody above front bogie", "carbody above rear bogie"]
    worst = []
    for j in range(p.samples):
        draw = {k: float(v[j]) for k, v in p.draws.items()}
        v = update_vehicle(vehicle, {"bars.diameter": 0.17, "bars.lever_arm": 1.2, **draw})
        transfer = wheelset_transfer(system_builder(v, "beam", _paper(), full_vehicle=True)({}), f, outputs)
        worst.append(
            max(weighted_rms(f, random_response(transfer, track, s / 3.6).psd, "wb-en12299").max() for s in (80, 160))
        )
    assert ev.columns["comfort_aw_p95"][0] == pytest.approx(np.percentile(worst, 95), rel=1e-8)
    assert ev.objectives[0, p.objectives.index("comfort")] == ev.columns["comfort_aw_p95"][0]
    # common random numbers: a design's robust objective does not depend on its batch
    alone = p.evaluate(x[1:])
    assert alone.columns["comfort_aw_p95"][0] == pytest.approx(ev.columns["comfort_aw_p95"][1], rel=1e-9)
    # the nominal a_w is the plain problem's
    from antibend.design import DesignProblem

    plain = DesignProblem(vehicle, p.variables, track="ore-low", speeds_kmh=[80.0, 160.0], model=_paper())
    np.testing.assert_allclose(ev.columns["comfort_aw"], plain.evaluate(x).columns["comfort_aw"], rtol=1e-9)


def test_robust_bending_and_its_constraint_are_the_low_percentile_of_the_single_design_modes(vehicle):
    # Second method: natural_modes of each draw's vehicle; the robust bending objective and the
    # bending constraint take the (100 - P)th percentile over the draws, the comfort the P-th.
    pytest.importorskip("pymoo")
    from antibend.analysis.modes import natural_modes
    from antibend.analysis.sweep.plan import system_builder
    from antibend.design import parse_vary
    from antibend.design.robust import RobustDesignProblem
    from antibend.parameters import update_vehicle

    p = RobustDesignProblem(
        vehicle,
        [parse_vary("bars.diameter=0.08:0.25")],
        objectives=("bending", "mass"),
        track="ore-low",
        speeds_kmh=[120.0],
        model=_paper(),
        min_bending_hz=12.0,
        distributions=(parse_distribution("fastening.longitudinal_factor=uniform:0.5:5"),),
        samples=6,
        seed=3,
        percentile=80,
    )
    assert p.robust_columns["bending"] == "carbody_bending_hz_p20"
    ev = p.evaluate(np.array([[0.17]]))
    bending = []
    for j in range(p.samples):
        v = update_vehicle(
            vehicle,
            {"bars.diameter": 0.17, "fastening.longitudinal_factor": p.draws["fastening.longitudinal_factor"][j]},
        )
        m = natural_modes(system_builder(v, "beam", _paper())({}))
        bending.append(m.natural_frequency_hz[list(m.label).index("carbody bending")])
    low = np.percentile(bending, 20)
    assert ev.columns["carbody_bending_hz_p20"][0] == pytest.approx(low, rel=1e-9)
    assert ev.objectives[0, 0] == pytest.approx(-low, rel=1e-9)
    assert ev.margins[0, p.constraint_names.index("bending_margin_hz")] == pytest.approx(low - 12.0, rel=1e-9)
    # the nominal (K = inf) bending frequency stays in its column, above every draw's
    assert ev.columns["carbody_bending_hz"][0] > max(bending)


def test_robust_design_writes_both_fronts(tmp_path):
    pytest.importorskip("pymoo")
    import pandas as pd

    from antibend.cli import main

    out = tmp_path / "d"
    argv = ["design", "--vary", "bars.diameter=0.08:0.25", "--vary", "bars.lever_arm=0.8:1.5", "--track", "ore-low"]
    argv += ["--speeds", "80,160", "--fidelity", "paper", "--population", "6", "--generations", "2", "--quiet"]
    argv += ["--robust", "--dist", "carbody.mass=normal:34000:1500", "--robust-samples", "4", "--out", str(out)]
    assert main(argv) == 0
    fronts = pd.read_csv(out / "fronts.csv")
    assert set(fronts.front) == {"nominal", "robust"}
    assert np.all(np.isfinite(fronts.comfort_aw_m_per_s2_p95))
    assert (out / "fronts.png").exists() and (out / "robust" / "pareto.csv").exists()
    assert "95th percentile" in (out / "robust.md").read_text()
    # the robust run's own report gives its objectives, the percentiles, beside the nominal values
    table = (out / "robust" / "report.md").read_text().split("## Result")[1]
    assert "| a_w nominal [m/s²] | carbody bending nominal [Hz] | a_w p95 [m/s²] | bending p5 [Hz] |" in table
    assert "## The two knees" in (out / "robust.md").read_text() and "## Findings" in (out / "robust.md").read_text()


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--dist", "carbody.mass=normal:34000:1500"], "--robust only"),
        (["--robust"], "give the uncertain parameters"),
        (["--robust", "--dist", "bars.lever_arm=uniform:1:1.2"], "is a design variable"),
        (["--robust", "--dist", "carbody.mass=normal:34000:-3"], "SD > 0"),
        (["--robust", "--dist", "carbody.mass=normal:34000:1500", "--robust-percentile", "30"], "--robust-percentile"),
        (["--robust", "--dist", "carbody.mass=normal:34000:1500", "--robust-samples", "1"], "--robust-samples"),
    ],
)
def test_robust_design_errors_are_one_line(tmp_path, capsys, extra, needle):
    pytest.importorskip("pymoo")
    from antibend.cli import main

    argv = ["design", "--vary", "bars.lever_arm=0.8:1.5", "--track", "ore-low", "--speeds", "80", "--fidelity", "paper"]
    assert main([*argv, "--quiet", *extra, "--out", str(tmp_path / "e")]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


# Identity ---------------------------------------------------------------------------------
def _flagged_ishigami(values):
    """Ishigami's function, with the rows where x3 > 2.5 flagged mixed (code 2) and given a value
    that would wreck the indices if it entered them."""
    y = ishigami(values)["y"]
    mixed = values["x3"] > 2.5
    return {"y": np.where(mixed, 1e6, y), "flag": np.where(mixed, 2.0, 0.0)}


_flagged_ishigami.records = ("flag",)
_flagged_ishigami.identity_of = {"y": "flag"}


def test_sobol_indices_leave_out_the_base_points_of_mixed_samples():
    from antibend.analysis.identity import FOLLOWS

    r = propagate(_flagged_ishigami, ISHIGAMI, 2**12, seed=7)
    assert set(r.outputs) == {"y"} and set(r.records) == {"flag"}
    counts = r.identity_counts("y")
    assert counts["mixed"] == int(np.count_nonzero(r.inputs[:, 2] > 2.5)) > 0
    assert sum(counts.values()) == len(r.inputs) and set(counts) == set(FOLLOWS)
    kept = r.base_points_kept("y")
    d = len(ISHIGAMI)
    rows = r.inputs.reshape(r.samples, d + 2, d)
    # a base point is kept exactly when none of its d + 2 rows is flagged
    assert np.array_equal(kept, np.flatnonzero((rows[:, :, 2] <= 2.5).all(axis=1)))
    table = r.sobol()
    assert np.all(np.isfinite(table.S1)) and np.all(np.abs(table.S1) < 1.5)  # the 1e6 values stayed out
    # Second method: the same estimator on the kept base points alone, by hand.
    from antibend.uncertainty.propagation import sobol_indices

    y = r.outputs["y"].reshape(r.samples, d + 2)[kept].ravel()
    ref = sobol_indices(y, d, seed=r.seed)
    np.testing.assert_allclose(table.ST, ref["ST"], rtol=1e-12)
    assert any("left out of the Sobol' indices" in m for m in r.warnings())


def test_report_says_not_computed_and_names_no_dominant_input_for_nan_indices():
    import pandas as pd

    from antibend.output.uncertainty import report_markdown

    def no_peak(values):
        y = ishigami(values)["y"]
        return {"y": y, "never": np.full(len(y), np.nan)}

    r = propagate(no_peak, ISHIGAMI, 2**6, seed=1)
    sobol = r.sobol()
    assert sobol[sobol.output == "never"].ST.isna().all()
    text = report_markdown(r, r.summary(), sobol)
    dominant = text.split("Dominant input of each output (largest ST):")[1].split("##")[0]
    assert "* never: not computed" in dominant and "`x" not in dominant.split("* never")[1]
    table = [line for line in text.splitlines() if line.startswith("| never") and "`x" in line]  # Sobol' rows
    assert table and all("not computed" in line and "nan" not in line for line in table)
    assert isinstance(sobol, pd.DataFrame)


def test_vehicle_samples_across_the_veering_are_reassigned_to_the_carbody_bending(vehicle):
    # From the nominal 10 GN/m, samples down to 1 MN/m: the nominal's carbody bending, followed by
    # continuation, becomes the bars' bounce (issue of mode swaps); each sample's outputs are its
    # own carbody bending, checked one design at a time.
    from antibend.analysis.identity import FOLLOWS
    from antibend.analysis.modes import natural_modes
    from antibend.analysis.peaks import carbody_bending_peak
    from antibend.model.arrangements import build_system
    from antibend.parameters import update_vehicle
    from antibend.uncertainty.vehicle import FOLLOW_RECORD, VehicleModel

    dist = parse_distribution("fastening.vertical_stiffness=loguniform:1e6:1e10")
    vm = VehicleModel(vehicle, ("bending", "peak"), [dist])
    r = propagate(vm, [dist], 24, method="montecarlo", seed=5)
    code = r.records[FOLLOW_RECORD]
    assert set(r.identity_of) == {"bending_frequency_hz", "peak_frequency_hz", "peak_magnitude"}
    assert np.count_nonzero(code == FOLLOWS.index("character")) > 0  # swaps, re-assigned
    for i in range(len(code)):
        v = update_vehicle(vehicle, {dist.key: float(r.inputs[i, 0])})
        system = build_system(v, "beam")
        modes = natural_modes(system)
        assert r.outputs["bending_frequency_hz"][i] == pytest.approx(modes.frequency("carbody bending"), rel=1e-9)
        assert r.records["carbody_bending_share"][i] == pytest.approx(
            float(modes.identity("carbody bending").share), abs=1e-9
        )
        assert (code[i] == FOLLOWS.index("mixed")) == bool(modes.identity("carbody bending").mixed)
        assert r.outputs["peak_frequency_hz"][i] == pytest.approx(carbody_bending_peak(system).frequency_hz, rel=1e-9)


# The study's result protocol: to_pandas, to_xarray, plot, repr --------------------------------
@pytest.fixture(scope="module")
def comfort_study(vehicle):
    from antibend.uncertainty.study import run

    dists = [parse_distribution(t) for t in VEHICLE_DISTS[:2]]
    return run(
        vehicle, dists, ("bending", "comfort"), model=_paper(), track="ore-low", speeds_kmh=(120.0,), samples=8, seed=2
    )


def test_uncertainty_study_frame_is_the_summary_with_its_metadata(comfort_study):
    r = comfort_study.result
    frame = comfort_study.to_pandas()
    assert list(frame.columns) == ["output", "mean", "std", "p05", "p50", "p95"]
    assert list(frame.output) == list(r.outputs) == ["bending_frequency_hz", "weighted_rms_centre_120kmh"]
    for row in frame.itertuples():
        y = r.outputs[row.output]
        assert row.mean == pytest.approx(np.mean(y[np.isfinite(y)]), rel=1e-12)
        assert row.p95 == pytest.approx(np.percentile(y[np.isfinite(y)], 95), rel=1e-12)
    assert frame.attrs["units"] == {"bending_frequency_hz": "Hz", "weighted_rms_centre_120kmh": "m/s^2"}
    assert frame.attrs["vehicle"] == r.attrs["vehicle"] and frame.attrs["track"] == r.attrs["track"]


def test_uncertainty_study_dataset_carries_units_and_metadata_and_round_trips(vehicle, comfort_study, tmp_path):
    import xarray as xr

    from antibend.parameters import parameter_keys, vehicle_summary

    r = comfort_study.result
    ds = comfort_study.to_xarray()
    assert dict(ds.sizes) == {"sample": len(r.inputs)} == {"sample": 8 * (2 + 2)}
    np.testing.assert_array_equal(ds["sample"].values, np.arange(len(r.inputs)))
    for i, key in enumerate(r.keys):
        np.testing.assert_array_equal(ds[key].values, r.inputs[:, i])
        assert ds[key].attrs["units"] == parameter_keys()[key]["unit"]
    for name, y in r.outputs.items():
        np.testing.assert_array_equal(ds[name].values, y)
        assert ds[name].attrs["units"] == r.units[name]
    assert all("units" in v.attrs or "flag_values" in v.attrs for v in ds.data_vars.values())
    a = ds.attrs
    assert a["vehicle"] == vehicle_summary(vehicle)
    assert a["model"] == _paper().description and a["bars"] == "beam"
    assert a["track"].startswith("ore-low: ") and a["weighting"].startswith("wb-en12299: ")
    assert all(isinstance(a[k], str) for k in ("vehicle", "model", "track", "weighting", "speeds_kmh", "method"))
    assert (a["method"], a["samples"], a["seed"]) == ("sobol", 8, 2)
    # the command's samples.nc, the result's own dataset, is unchanged: no units on the inputs
    assert "units" not in r.to_xarray()[r.keys[0]].attrs
    path = tmp_path / "samples.nc"
    ds.to_netcdf(path, engine="scipy")
    with xr.open_dataset(path, engine="scipy") as back:
        for name in [*r.keys, *r.outputs]:
            np.testing.assert_array_equal(back[name].values, ds[name].values)
        assert back.attrs["vehicle"] == a["vehicle"] and back.attrs["weighting"] == a["weighting"]


def test_uncertainty_study_plots_the_commands_figures(vehicle, comfort_study):
    from matplotlib.figure import Figure

    from antibend.uncertainty.study import run

    fig = comfort_study.plot()  # the Sobol' design: the indices, one panel per output
    assert isinstance(fig, Figure)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == len(comfort_study.result.outputs)
    s1 = comfort_study.sobol[comfort_study.sobol.output == "bending_frequency_hz"].S1.to_numpy()
    bars = [p.get_width() for p in visible[0].patches]
    np.testing.assert_allclose(bars[: len(s1)], s1)
    fig = comfort_study.plot("histograms")
    assert (
        sum(p.get_height() for p in fig.axes[0].patches)
        == np.isfinite(comfort_study.result.outputs["bending_frequency_hz"]).sum()
    )
    mc = run(
        vehicle, [parse_distribution(VEHICLE_DISTS[2])], ("bending",), model=_paper(), samples=16, method="montecarlo"
    )
    fig = mc.plot()  # Monte Carlo: the histograms
    assert isinstance(fig, Figure) and len(fig.axes[0].patches) > 0
    with pytest.raises(ParameterError) as err:
        mc.plot("sobol")
    assert err.value.key == "kind"
    with pytest.raises(ParameterError):
        mc.plot("scatter")


def test_uncertainty_results_have_a_short_repr(comfort_study, ishigami_result):
    for obj in (comfort_study, comfort_study.result, ishigami_result):
        text = repr(obj)
        assert len(text) < 400 and text.count("\n") == 0, text
    assert repr(ishigami_result) == "UncertaintyResult(sobol, N = 4096, seed 7: 20480 samples of 3 inputs; outputs y)"
