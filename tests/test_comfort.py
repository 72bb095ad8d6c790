"""Comfort: weighting gains, Sperling, N_MVZ, time domain against frequency domain, the comfort command."""

import csv
import json
import math

import numpy as np
import pytest
from scipy import signal
from scipy.integrate import trapezoid

from antibend.cli import main
from antibend.model.vehicle import build_vehicle_system
from antibend.parameters import ParameterError
from antibend.ride.comfort import (
    WEIGHTINGS,
    comfort_scale,
    mean_comfort_vertical,
    sperling_index,
    sperling_weighting,
    weighted_rms,
)
from antibend.ride.random_response import random_response, response_frequencies, wheelset_transfer
from antibend.ride.timedomain import simulate
from antibend.ride.track import TRACKS

# --- weightings ------------------------------------------------------------------------


def test_wb_iso_reference_gains():
    wb = WEIGHTINGS["wb-iso"]
    # ISO 2631-4 / ISO 8041-1 (docs/vehicle.md): Wb (ISO) 0.3853 at 1 Hz, 1.054 at 6.310 Hz, 0.1154 at 100 Hz, 0.8126 at 100 rad/s.
    assert wb.gain_at(1.0) == pytest.approx(0.3853, abs=5e-5)
    assert wb.gain_at(6.310) == pytest.approx(1.054, abs=5e-4)
    assert wb.gain_at(100.0) == pytest.approx(0.1154, abs=5e-5)
    assert wb.gain_at(100.0 / (2 * math.pi)) == pytest.approx(0.8126, abs=5e-5)


def test_sperling_weighting_values():
    # Sperling's weighting (docs/vehicle.md): B_z at 1, 4, 16 Hz is 0.4891, 0.7728, 0.2768.
    np.testing.assert_allclose(sperling_weighting([1.0, 4.0, 16.0]), [0.4891, 0.7728, 0.2768], atol=5e-5)


def _factored(w, f):
    """W(s) straight from the factor formulas of vehicle.md §4 (independent of the polynomial form)."""
    s = 2j * np.pi * np.asarray(f)
    w1, w2, w3, w4 = (2 * np.pi * x for x in (w.f1, w.f2, w.f3, w.f4))
    q = 1 / math.sqrt(2)
    h = 1 / (1 + w1 / (q * s) + (w1 / s) ** 2) / (1 + s / (q * w2) + (s / w2) ** 2)
    h = h * w.gain * (1 + s / w3) / (1 + s / (w.q4 * w4) + (s / w4) ** 2)
    if w.f5 is not None:
        w5, w6 = 2 * np.pi * w.f5, 2 * np.pi * w.f6
        h = h * (w5 / w6) ** 2 * (1 + s / (w.q5 * w5) + (s / w5) ** 2) / (1 + s / (w.q6 * w6) + (s / w6) ** 2)
    return h


@pytest.mark.parametrize("name", list(WEIGHTINGS))
def test_filters_are_the_formulas(name):
    w = WEIGHTINGS[name]
    f = np.geomspace(0.05, 400, 200)
    np.testing.assert_allclose(w.response(f), _factored(w, f), rtol=1e-12)
    # the scipy objects (transfer function and balanced state space) are the same filter
    _, h_tf = signal.freqs(*w.polynomials(), worN=2 * np.pi * f)
    np.testing.assert_allclose(h_tf, _factored(w, f), rtol=1e-10)
    a, b, c, d = w.state_space()
    h_ss = [(c @ np.linalg.solve(2j * np.pi * x * np.eye(len(a)) - a, b) + d)[0, 0] for x in f[::20]]
    np.testing.assert_allclose(h_ss, _factored(w, f[::20]), rtol=1e-9)


def test_en_variant_differs_where_its_q_factors_act():
    iso, en = WEIGHTINGS["wb-iso"], WEIGHTINGS["wb-en12299"]
    # Same band limits and gain: equal far outside the step and transition bands, different within.
    assert en.gain_at(0.05) == pytest.approx(iso.gain_at(0.05), rel=1e-3)
    assert abs(en.gain_at(16.0) / iso.gain_at(16.0) - 1) > 0.05


def test_weighted_rms_of_a_narrow_band_is_the_gain():
    # A PSD concentrated in a narrow band around f0 gives a_w = |W(f0)| * rms.
    f = np.linspace(5.99, 6.01, 2001)
    psd = np.full_like(f, 1.0 / 0.02)  # unit variance
    assert weighted_rms(f, psd, "wb-iso") == pytest.approx(WEIGHTINGS["wb-iso"].gain_at(6.0), rel=1e-6)


def test_sperling_spectral_form_units():
    # Wz = (2 ∫ G B_z² df)^(1/6.67) with G in (cm/s²)²/Hz; for a white PSD G0 [(m/s²)²/Hz] on
    # 0.5–30 Hz that is (2e4 G0 ∫ B_z² df)^(1/6.67).  The spec's shorthand 4.42 a^0.3 rounds
    # (2e4)^(1/6.67) = 4.414 and 2/6.67 = 0.2999.
    from scipy.integrate import quad

    g0 = 1e-3
    f = np.linspace(0.1, 40, 40001)
    expected = (2e4 * g0 * quad(lambda x: sperling_weighting(x) ** 2, 0.5, 30, epsabs=0)[0]) ** (1 / 6.67)
    assert sperling_index(f, np.full_like(f, g0)) == pytest.approx(expected, rel=1e-6)


def test_mean_comfort_of_known_signals():
    fs = 200.0
    t = np.arange(int(60 * fs)) / fs
    # A sine of amplitude A: every 5-s block has rms A/sqrt 2, N_MVZ = 6 A / sqrt 2.
    n, blocks = mean_comfort_vertical(0.2 * np.sin(2 * np.pi * 3.0 * t), fs)
    assert len(blocks) == 12 and n == pytest.approx(6 * 0.2 / math.sqrt(2), rel=1e-9)
    # Blocks of rms 1..12 (constant-magnitude square wave): the 95th percentile by linear
    # interpolation is 1 + 0.95 * 11 = 11.45.
    level = np.repeat(np.arange(1.0, 13.0), int(5 * fs)) * np.where(np.arange(len(t)) % 2, 1.0, -1.0)
    assert mean_comfort_vertical(level, fs)[0] == pytest.approx(6 * 11.45, rel=1e-12)
    assert [comfort_scale(x) for x in (0.5, 1.5, 3, 4.5, 6)] == [
        "very comfortable",
        "comfortable",
        "medium",
        "uncomfortable",
        "very uncomfortable",
    ]


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"sample_rate_hz": 0.0}, "sample_rate_hz"),
        ({"sample_rate_hz": None}, "sample_rate_hz"),
        ({"sample_rate_hz": 200.0, "block_s": float("nan")}, "block_s"),
        ({"sample_rate_hz": 200.0, "weighted_acceleration": np.ones((3, 2000))}, "weighted_acceleration"),
    ],
)
def test_mean_comfort_bad_input_names_the_parameter(kwargs, name):
    kwargs = {"weighted_acceleration": np.ones(4000), **kwargs}
    with pytest.raises(ParameterError, match=name):
        mean_comfort_vertical(**kwargs)


# --- time domain against frequency domain -------------------------------------------------

SPEED = 160 / 3.6
BAND = (0.5, 60.0)
RATE = 400.0


@pytest.fixture(scope="module")
def system(vehicle):
    return build_vehicle_system(vehicle, "beam", "paper")


@pytest.mark.parametrize("amplitudes, fidelity", [("fixed", "paper"), ("rayleigh", "paper"), ("fixed", "fe")])
def test_time_domain_is_the_exact_discretisation(vehicle, amplitudes, fidelity):
    """The run's mean square is the sum over the profile's lines of |W H|² a_k²/2 sinc⁴(f_k dt).

    The first-order hold makes the discrete system exact for the linear interpolant of the
    samples; interpolating a harmonic of frequency f scales it by sinc²(f dt) and adds images at
    m fs ± f (above 340 Hz here, which the suspension and Wb's 100 Hz low-pass remove).  Over
    one period the harmonics are orthogonal, so no statistical scatter enters: the agreement is
    to rounding (weighted) and to the images (unweighted, < 1e-4).
    """
    system = build_vehicle_system(vehicle, "beam", fidelity, elements=8)
    run = simulate(
        system, TRACKS["ore-high"], SPEED, 30.0, seed=5, sample_rate_hz=RATE, band_hz=BAND, amplitudes=amplitudes
    )
    p = run.profile
    f = p.lines / 30.0
    h = wheelset_transfer(system, f, list(run.outputs)).combined(SPEED)
    lines = np.abs(h) ** 2 * (p.amplitudes**2 / 2 * np.sinc(f / RATE) ** 4)[:, None]
    wb = WEIGHTINGS["wb-en12299"].gain_at(f)[:, None] ** 2
    np.testing.assert_allclose(np.mean(run.weighted**2, axis=0), (wb * lines).sum(axis=0), rtol=1e-7)
    np.testing.assert_allclose(np.mean(run.acceleration**2, axis=0), lines.sum(axis=0), rtol=1e-4)


def test_time_domain_rms_within_the_scatter_of_the_run(system):
    """A Gaussian profile: the run's mean square scatters about the frequency-domain one.

    With independent Gaussian lines every dOmega (amplitudes "rayleigh") each line's power is
    exponential with mean p_k, so the run's mean square has standard deviation
    sqrt(sum p_k²) = sqrt(∫ G² df / T) for a run of length T (lines 1/T apart).  Add the
    hold's known bias ∫ G (1 - sinc⁴) df; the bound is 4 standard deviations plus that bias.
    """
    duration = 60.0
    fd = random_response(system, TRACKS["ore-high"], SPEED, frequency_hz=response_frequencies(system, BAND))
    f, g = fd.frequency_hz, fd.psd
    wb = WEIGHTINGS["wb-en12299"].gain_at(f)[:, None] ** 2
    run = simulate(
        system, TRACKS["ore-high"], SPEED, duration, seed=11, sample_rate_hz=RATE, band_hz=BAND, amplitudes="rayleigh"
    )
    for psd, td in ((g, run.acceleration), (wb * g, run.weighted)):
        ms_fd = trapezoid(psd, f, axis=0)
        sigma = np.sqrt(trapezoid(psd**2, f, axis=0) / duration)
        bias = trapezoid(psd * (1 - np.sinc(f / RATE)[:, None] ** 4), f, axis=0)
        ms_td = np.mean(td**2, axis=0)
        assert np.all(np.abs(ms_td - ms_fd) <= 4 * sigma + bias), (ms_td / ms_fd - 1, sigma / ms_fd)
        assert np.all(sigma / ms_fd < 0.2)  # the bound is informative, not vacuous


def test_n_mvz_is_en12299_whatever_the_weighting(system):
    """N_MVZ is defined with EN 12299's Wb: choosing the ISO Wb for a_w leaves it unchanged."""
    runs = {
        w: simulate(system, TRACKS["ore-high"], SPEED, 20.0, seed=3, sample_rate_hz=RATE, band_hz=BAND, weighting=w)
        for w in ("wb-en12299", "wb-iso")
    }
    en, iso = runs["wb-en12299"], runs["wb-iso"]
    np.testing.assert_array_equal(en.weighted, en.comfort_weighted)
    # The two runs discretise state spaces of different sizes, so they agree to rounding: ~1e-9
    # of the signal, once the periodic steady state is solved equilibrated (~1e-7 without).
    scale = np.abs(en.weighted).max()
    np.testing.assert_allclose(iso.comfort_weighted, en.weighted, rtol=0, atol=1e-8 * scale)
    np.testing.assert_allclose(iso.acceleration, en.acceleration, rtol=0, atol=1e-8 * np.abs(en.acceleration).max())
    np.testing.assert_allclose(iso.n_mvz(), en.n_mvz(), rtol=1e-8)
    assert np.all(np.abs(iso.weighted_rms() / en.weighted_rms() - 1) > 1e-4)  # a_w does follow the choice


@pytest.mark.parametrize(
    "kwargs, name",
    [({"sample_rate_hz": None}, "sample_rate_hz"), ({"band_hz": (1.0,)}, "band_hz"), ({"band_hz": 5.0}, "band_hz")],
)
def test_simulate_bad_input_names_the_parameter(system, kwargs, name):
    with pytest.raises(ParameterError, match=name):
        simulate(system, TRACKS["ore-high"], SPEED, 10.0, **kwargs)


# --- the command -------------------------------------------------------------------------


def _read(path):
    """The rows of a comfort.csv (after its ``#`` comment lines)."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def test_comfort_command_writes_everything(capsys, tmp_path):
    out = tmp_path / "run"
    code = main(
        [
            "comfort",
            "--fidelity",
            "paper",
            "--speeds",
            "100,160",
            "--track",
            "ore-low",
            "--bars",
            "none",
            "--bars",
            "beam",
        ]
        + ["--time-domain", "--duration", "15", "--out", str(out)]
    )
    _, err = capsys.readouterr()
    assert code == 0, err
    with open(out / "comfort.csv", newline="") as fh:
        header = next(csv.reader(line for line in fh if not line.startswith("#")))
    assert header == ["speed_kmh", "bars", "position", "weighted_rms_m_per_s2", "sperling_wz", "n_mvz"]
    rows = _read(out / "comfort.csv")
    assert len(rows) == 2 * 2 * 3
    assert {r["position"] for r in rows} == {"centre", "front", "rear"} and {r["bars"] for r in rows} == {
        "none",
        "beam",
    }
    assert all(float(r["n_mvz"]) > 0 and float(r["weighted_rms_m_per_s2"]) > 0 for r in rows)
    settings = json.loads((out / "comfort.json").read_text())
    assert settings["track"] == "ore-low" and settings["weighting"] == "wb-en12299"
    report = (out / "report.md").read_text()
    assert "ore-low" in report and "wb-en12299" in report and "## Findings" in report
    for png in ("comfort_speed.png", "psd_centre.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # frequency-domain columns agree with the library
    system = build_vehicle_system(__import__("antibend").reference_vehicle(), "beam")
    r = random_response(system, TRACKS["ore-low"], 160 / 3.6)
    centre = next(x for x in rows if x["bars"] == "beam" and x["position"] == "centre" and x["speed_kmh"] == "160")
    keep = r.frequency_hz <= 100.0
    aw = weighted_rms(r.frequency_hz[keep], r.psd[keep, 0], "wb-en12299")
    assert float(centre["weighted_rms_m_per_s2"]) == pytest.approx(float(aw), rel=1e-5)


def test_comfort_without_time_domain_leaves_n_mvz_empty(capsys, tmp_path):
    code = main(
        [
            "comfort",
            "--fidelity",
            "paper",
            "--speeds",
            "120",
            "--track",
            "fra5",
            "--bars",
            "spring",
            "--weighting",
            "wb-iso",
        ]
        + ["--out", str(tmp_path)]
    )
    capsys.readouterr()
    rows = _read(tmp_path / "comfort.csv")
    assert code == 0 and len(rows) == 3 and all(r["n_mvz"] == "" for r in rows)
    assert "wb-iso" in (tmp_path / "report.md").read_text()


def test_bars_with_zero_stiffness_give_the_comfort_without_bars(capsys, tmp_path):
    """Bars as beams on fastenings of zero stiffness are decoupled: the comfort is that without bars.

    k_z = 0 and k_theta = 0 remove the vertical and rotational coupling.  The axial coupling is
    2 k_e with k_e = k K / (K + 2), K = k_x / k: K = 0 is not allowed (K > 0: a fastening with no
    longitudinal stiffness would not hold the bar), so K = 1e-300 gives k_e = 4.5e-292 N/m,
    which vanishes against the carbody's stiffness in floating point: the matrices are the
    no-bars ones plus a free, unexcited bar body.
    """
    common = ["comfort", "--fidelity", "paper", "--speeds", "90,150", "--track", "ore-high", "--time-domain"]
    common += ["--duration", "10"]
    assert main([*common, "--bars", "none", "--out", str(tmp_path / "none")]) == 0
    zero = ["--set", "fastening.vertical_stiffness=0", "--set", "fastening.rotational_stiffness=0"]
    zero += ["--set", "fastening.longitudinal_factor=1e-300"]
    assert main([*common, "--bars", "beam", *zero, "--out", str(tmp_path / "zero")]) == 0
    capsys.readouterr()
    none, beam = _read(tmp_path / "none" / "comfort.csv"), _read(tmp_path / "zero" / "comfort.csv")
    assert len(none) == len(beam) == 6
    for a, b in zip(none, beam):
        assert (a["speed_kmh"], a["position"]) == (b["speed_kmh"], b["position"])
        for key in ("weighted_rms_m_per_s2", "sperling_wz", "n_mvz"):
            assert float(b[key]) == pytest.approx(float(a[key]), rel=1e-5)  # CSV keeps 6 digits


@pytest.mark.parametrize(
    "args, message",
    [
        (["--speeds", "80:200:x"], "--speeds"),
        (["--speeds", "200:80:3"], "START <= STOP"),
        (["--speeds", "0,100"], "from 1 to 1200 km/h"),
        (["--speeds", "80:200:5000"], "from 1 to 1000"),
        (["--track", "ore-hi"], "did you mean ore-high"),
        (["--weighting", "wb-isoo"], "did you mean wb-iso"),
        (["--time-domain", "--duration", "0"], "--duration"),
        (["--time-domain", "--duration", "-5"], "--duration"),
        (["--bars", "rods"], "--bars"),
    ],
)
def test_comfort_bad_input_is_one_line(capsys, tmp_path, args, message):
    base = {"--speeds": "100", "--track": "ore-low"}
    argv = ["comfort"]
    for key, value in base.items():
        if key not in args:
            argv += [key, value]
    code = main([*argv, *args, "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and message in err and "Traceback" not in err
    assert not (tmp_path / "o" / "comfort.csv").exists()


def test_comfort_unwritable_out_dir(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code = main(["comfort", "--speeds", "100", "--track", "ore-low", "--out", str(blocker / "sub")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "--out" in err


@pytest.mark.parametrize("fidelity, reference", [("paper", "none"), ("modal", "none"), ("fe", "spring")])
def test_zero_stiffness_bars_leave_the_carbody_response_unchanged(vehicle, fidelity, reference):
    """Library level, to rounding: the decoupled bar body changes nothing on the carbody floor.

    At fe the meshes of "none" and "beam" differ (the bar supports become carbody nodes), so the
    reference there is the spring model with the same near-zero axial coupling, on the same mesh.
    """
    from antibend.parameters.config import update_vehicle

    zero = update_vehicle(
        vehicle,
        {
            "fastening.vertical_stiffness": 0.0,
            "fastening.rotational_stiffness": 0.0,
            "fastening.longitudinal_factor": 1e-300,
        },
    )
    f = np.geomspace(0.5, 60, 300)
    outputs = ["carbody centre", "carbody above front bogie", "carbody above rear bogie"]
    kw = dict(modes=3, elements=8)
    ref = build_vehicle_system(zero, reference, fidelity, **kw)
    beam = build_vehicle_system(zero, "beam", fidelity, **kw)
    # The FE systems are solved at condition numbers up to ~1e7 (stiff mesh against soft suspension),
    # and a different matrix size changes the order of the blocked LU's rounding: 1e-6 there.
    rtol = 1e-6 if fidelity == "fe" else 1e-9
    for speed in (25.0, 50.0):
        a = random_response(ref, TRACKS["ore-low"], speed, f, outputs).psd
        b = random_response(beam, TRACKS["ore-low"], speed, f, outputs).psd
        np.testing.assert_allclose(b, a, rtol=rtol, atol=1e-12 * a.max())


def test_comfort_scales_with_the_track_level(system):
    """Invariant: ORE high and low differ only in A, so a_w scales by sqrt(A_high/A_low), Wz by its 1/6.67 power."""
    f = response_frequencies(system)
    lo = random_response(system, TRACKS["ore-low"], 40.0, f)
    hi = random_response(system, TRACKS["ore-high"], 40.0, f)
    ratio = 1.080e-6 / 4.032e-7  # ORE B176: A of the high and the low level [m rad], as published
    np.testing.assert_allclose(
        weighted_rms(f, hi.psd, "wb-iso") / weighted_rms(f, lo.psd, "wb-iso"), math.sqrt(ratio), rtol=1e-12
    )
    np.testing.assert_allclose(sperling_index(f, hi.psd) / sperling_index(f, lo.psd), ratio ** (1 / 6.67), rtol=1e-12)


# ISO 2631-4 / ISO 8041-1 and EN 12299 (table in docs/vehicle.md), weighting parameters (f1 f2 f3 f4 Q4 f5 Q5 f6 Q6 K), as printed.
WEIGHTING_TABLE = {
    "wb-iso": (0.4, 100, 16, 16, 0.55, 2.5, 0.90, 4.0, 0.95, 1.024),
    "wb-en12299": (0.4, 100, 16, 16, 0.63, 2.5, 0.80, 4.0, 0.80, 1.024),
    "wd": (0.4, 100, 2, 2, 0.63, None, None, None, None, 1),
}


@pytest.mark.parametrize("name", sorted(WEIGHTING_TABLE))
def test_weighting_parameters_are_the_published_ones(name):
    from antibend.ride.comfort import WEIGHTINGS

    w = WEIGHTINGS[name]
    assert (w.f1, w.f2, w.f3, w.f4, w.q4, w.f5, w.q5, w.f6, w.q6, w.gain) == WEIGHTING_TABLE[name]


def test_comfort_study_integrates_over_its_band(vehicle):
    """The frequency grid is built on the band (its edges included), not trimmed from the default one."""
    from antibend.model.arrangements import ModelChoice
    from antibend.studies.comfort import comfort_study

    args = (vehicle, ModelChoice(), TRACKS["ore-low"], [120.0], ["beam"], WEIGHTINGS["wb-en12299"])
    narrow = comfort_study(*args, band_hz=(0.5, 40.0))
    f = narrow.responses[("beam", 120.0)].frequency_hz
    assert f[0] == 0.5 and f[-1] == 40.0
    wide = comfort_study(*args)
    # Wb passes little above 40 Hz: the narrower band loses a small part of the weighted rms.
    a_narrow = [r["weighted_rms"] for r in narrow.rows]
    a_wide = [r["weighted_rms"] for r in wide.rows]
    assert np.all(np.array(a_narrow) <= np.array(a_wide)) and np.allclose(a_narrow, a_wide, rtol=0.05)
    with pytest.raises(ParameterError, match="band"):
        comfort_study(*args, band_hz=(40.0, 0.5))


# --- the result protocol ---------------------------------------------------------------


@pytest.fixture(scope="module")
def comfort(vehicle):
    """A small comfort study: no bars and bars as beams, two speeds, a short time-domain run."""
    from antibend.model.arrangements import ModelChoice
    from antibend.studies.comfort import run

    return run(
        vehicle, ModelChoice("paper"), "ore-low", [120.0, 160.0], ("none", "beam"), time_domain=True, duration_s=10.0
    )


def test_comfort_study_to_xarray_holds_the_rows(comfort, tmp_path):
    import xarray as xr

    ds = comfort.to_xarray()
    assert ds.sizes == {"speed_kmh": 2, "bars": 2, "position": 3}
    assert list(ds["bars"].values) == ["none", "beam"] and list(ds["position"].values) == ["centre", "front", "rear"]
    np.testing.assert_array_equal(ds["speed_kmh"].values, comfort.speeds)
    assert all(isinstance(ds[name].attrs["units"], str) for name in ds.data_vars)
    assert ds["weighted_rms"].attrs["units"] == "m/s^2" and ds["sperling_wz"].attrs["units"] == "-"
    for key in ("vehicle", "model", "track", "weighting"):
        assert ds.attrs[key] == comfort.settings[key] and isinstance(ds.attrs[key], str)
    assert all(isinstance(v, str) for v in ds.attrs.values())
    frame = comfort.to_pandas()
    for key in ("weighted_rms", "sperling_wz", "n_mvz", "rms", "td_weighted_rms"):
        for row in frame.itertuples():
            at = ds[key].sel(speed_kmh=row.speed_kmh, bars=row.bars, position=row.position)
            assert at.item() == getattr(row, key) == comfort.value(row.speed_kmh, row.bars, row.position, key)
    assert ds["carbody_bending_hz"].sel(bars="beam").item() == comfort.bending_hz["beam"]
    assert ds["bars_middle_rms"].sel(bars="beam", speed_kmh=160.0).item() == comfort.bars_middle_rms[("beam", 160.0)]
    path = tmp_path / "comfort.nc"
    ds.to_netcdf(path, engine="scipy")
    with xr.open_dataset(path, engine="scipy") as back:
        xr.testing.assert_identical(back.load(), ds)


def test_comfort_study_without_a_time_domain_run_has_nan_n_mvz(vehicle):
    from antibend.model.arrangements import ModelChoice
    from antibend.ride.comfort import get_weighting
    from antibend.ride.track import get_track
    from antibend.studies.comfort import comfort_study

    study = comfort_study(
        vehicle, ModelChoice("paper"), get_track("ore-low"), [120.0], ("none",), get_weighting("wb-iso")
    )
    ds = study.to_xarray()
    assert np.isnan(ds["n_mvz"].values).all() and np.isfinite(ds["weighted_rms"].values).all()
    assert "bars_middle_rms" not in ds and ds.attrs["weighting"] == "wb-iso"


def test_comfort_study_plots_and_has_a_short_repr(comfort):
    from matplotlib.figure import Figure

    fig = comfort.plot()
    assert isinstance(fig, Figure) and any(ax.lines for ax in fig.axes)
    text = repr(comfort)
    assert len(text) < 400 and text.count("\n") == 0 and text.startswith("ComfortStudy(")
