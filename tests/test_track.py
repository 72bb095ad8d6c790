"""Track irregularity: published PSD values, the variance integral, speed conversion, random profiles."""

import math

import numpy as np
import pytest
from scipy import integrate, signal

from antibend.cli import main
from antibend.parameters import ParameterError
from antibend.ride.track import TRACKS, get_track, random_profile

TEN_METRES = 2 * math.pi / 10  # rad/m


def test_ore_low_at_ten_metres():
    # ORE B176 (docs/vehicle.md): low level at a 10 m wavelength, 6.4547e-7 m²/(rad/m).
    assert TRACKS["ore-low"].spatial_psd(TEN_METRES) == pytest.approx(6.4547e-7, abs=5e-12)


def test_ore_high_in_cyclic_units():
    # ORE B176 published tables (docs/vehicle.md): ORE high, S(n) = 2 pi S(Omega),
    # 4.0897e-4 m³ at n = 0.02 and 1.0863e-5 m³ at n = 0.1 cycles/m.
    s = TRACKS["ore-high"].spatial_psd_cyclic([0.02, 0.1])
    assert s[0] == pytest.approx(4.0897e-4, abs=5e-9)
    assert s[1] == pytest.approx(1.0863e-5, abs=5e-10)


def test_fra_class_6_at_ten_metres():
    # FRA classes (docs/vehicle.md): class 6 at 10 m, 0.0136 cm²/(rad/m).
    assert TRACKS["fra6"].spatial_psd(TEN_METRES) * 1e4 == pytest.approx(0.0136, abs=5e-5)


def test_fra_classes_scale_with_their_coefficients():
    # Same shape, A_v = 1.2107 … 0.0339 cm² rad/m (FRA classes, docs/vehicle.md).
    av = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339]
    ratios = [TRACKS[f"fra{i}"].spatial_psd(0.3) / TRACKS["fra6"].spatial_psd(0.3) for i in range(1, 7)]
    np.testing.assert_allclose(ratios, np.array(av) / av[-1], rtol=1e-12)


@pytest.mark.parametrize("name", list(TRACKS))
@pytest.mark.parametrize("band", [(0.01, 0.1), (0.0628, 6.28), (0.5, 30.0)])
def test_variance_closed_form_against_quadrature(name, band):
    spectrum = TRACKS[name]
    numeric, err = integrate.quad(spectrum.spatial_psd, *band, limit=200, epsrel=1e-12)
    assert spectrum.variance(*band) == pytest.approx(numeric, rel=1e-10)


@pytest.mark.parametrize("name", ["ore-low", "ore-high"])
def test_ore_total_variance(name):
    spectrum = TRACKS[name]
    a, c, r = spectrum.coefficient, spectrum.cutoff, spectrum.lower_cutoff
    numeric = sum(
        integrate.quad(spectrum.spatial_psd, lo, hi, limit=200, epsrel=1e-12)[0] for lo, hi in ((0, 1), (1, np.inf))
    )
    # closed form over (0, inf): pi A Omega_c / (2 Omega_r (Omega_c + Omega_r))
    assert spectrum.variance() == pytest.approx(math.pi * a * c / (2 * r * (c + r)), rel=1e-12)
    assert spectrum.variance() == pytest.approx(numeric, rel=1e-9)


def test_fra_has_no_total_variance():
    with pytest.raises(ParameterError, match="Omega_min > 0"):
        TRACKS["fra3"].variance()


@pytest.mark.parametrize("speed", [22.2, 55.6])
def test_temporal_psd_keeps_the_variance(speed):
    # G(omega) = S(omega / V) / V: the variance over the band V [Omega_1, Omega_2] is unchanged,
    # and over frequency in Hz the one-sided PSD is 2 pi G.
    spectrum = TRACKS["ore-high"]
    lo, hi = 0.1, 5.0
    temporal, _ = integrate.quad(lambda w: spectrum.temporal_psd(w, speed), speed * lo, speed * hi, epsrel=1e-12)
    in_hz, _ = integrate.quad(
        lambda f: spectrum.temporal_psd_hz(f, speed),
        speed * lo / (2 * math.pi),
        speed * hi / (2 * math.pi),
        epsrel=1e-12,
    )
    assert temporal == pytest.approx(spectrum.variance(lo, hi), rel=1e-10)
    assert in_hz == pytest.approx(spectrum.variance(lo, hi), rel=1e-10)


@pytest.mark.parametrize("amplitudes", ["fixed", "rayleigh"])
def test_profile_psd_matches_the_spectrum(amplitudes):
    """Welch's estimate of a generated profile equals S in octave bands of the stated wavelength band.

    The profile holds the lines of the band 1–100 m.  Welch with a Hann window, 50 % overlap and K
    segments has a per-bin relative standard deviation of about sqrt(1.06 / K) for a Gaussian
    process (Welch 1967; the fixed-amplitude sum scatters less); adjacent Hann bins are correlated,
    so M bins of an octave count as M/2 independent ones.  The bound is 4 such standard deviations.
    The leakage bias of this smooth spectrum, ~ (S''/S) dn², stays below 0.3 % in the octaves
    tested (2–32 m), which keep clear of the band edges.
    """
    spectrum = TRACKS["ore-high"]
    dx, n = 0.25, 2**20
    profile = random_profile(spectrum, n * dx, dx, (1.0, 100.0), seed=20261213, amplitudes=amplitudes)
    eta = profile.elevation()
    nperseg = 8192
    freq, p = signal.welch(eta, fs=1 / dx, window="hann", nperseg=nperseg, noverlap=nperseg // 2)
    k_segments = (len(eta) - nperseg) // (nperseg // 2) + 1
    # Welch gives a one-sided PSD over cycles/m [m³]; S(Omega) = P(n) / (2 pi).
    ratio = p / (2 * math.pi * spectrum.spatial_psd(2 * math.pi * freq))
    for lam_hi in (4.0, 8.0, 16.0, 32.0):
        sel = (freq >= 1 / lam_hi) & (freq < 2 / lam_hi)
        sigma = math.sqrt(1.06 / k_segments / (sel.sum() / 2))
        assert abs(ratio[sel].mean() - 1) < 4 * sigma, (lam_hi, ratio[sel].mean(), sigma)
    # Nothing outside the band: below the longest wavelength's line the estimate is leakage only.
    assert p[(freq > 0) & (freq < 0.5 / 100)].max() < 1e-3 * p[freq >= 1 / 100].max()


def test_profile_variance_is_the_band_variance():
    # Lines every dOmega = 2 pi / L: for S decreasing on the band the line sum differs from the
    # integral by at most 2 dOmega S(Omega_min).
    spectrum = TRACKS["ore-low"]
    profile = random_profile(spectrum, 50_000.0, 0.5, (2.0, 150.0), seed=1)
    lo, hi = 2 * math.pi / 150.0, 2 * math.pi / 2.0
    bound = 2 * (2 * math.pi / profile.length) * spectrum.spatial_psd(lo)
    assert abs(profile.variance - spectrum.variance(lo, hi)) <= bound
    assert np.mean(profile.elevation() ** 2) == pytest.approx(profile.variance, rel=1e-12)


def test_profile_is_seeded_and_shifts_exactly():
    spectrum = TRACKS["fra4"]
    a = random_profile(spectrum, 2000.0, 0.2, (1.0, 100.0), seed=7)
    b = random_profile(spectrum, 2000.0, 0.2, (1.0, 100.0), seed=7)
    c = random_profile(spectrum, 2000.0, 0.2, (1.0, 100.0), seed=8)
    np.testing.assert_array_equal(a.elevation(), b.elevation())
    assert not np.allclose(a.elevation(), c.elevation())
    # eta(x - d) by phase shift equals the direct sum at x - d, for a lag that is no multiple of dx.
    x = a.x[:200]
    np.testing.assert_allclose(a.elevation(lag=2.56)[:200], a.evaluate(x - 2.56), atol=1e-12 * a.amplitudes.sum())


def test_bad_track_inputs():
    with pytest.raises(ParameterError, match="did you mean ore-high"):
        get_track("ore-hihg")
    with pytest.raises(ParameterError, match="lambda_min"):
        random_profile(TRACKS["ore-low"], 100.0, 1.0, (1.0, 50.0))
    with pytest.raises(ParameterError, match="speed"):
        TRACKS["ore-low"].temporal_psd(1.0, 0.0)


def test_cli_unknown_track_suggests(capsys, tmp_path):
    code = main(["comfort", "--speeds", "100", "--track", "fra7", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "fra1" in err and "did you mean" in err


@pytest.mark.parametrize("speed_kmh", [80.0, 120.0, 137.3, 160.0, 200.0])
def test_profile_holds_every_line_of_its_band(speed_kmh):
    """The band (V/f_max, V/f_min) holds the lines f_min T … f_max T, edges included, up to Nyquist."""
    v, fs, duration = speed_kmh / 3.6, 200.0, 60.0
    p = random_profile(get_track("ore-high"), v * duration, v / fs, (v / 50.0, v / 0.5), seed=3)
    np.testing.assert_array_equal(p.lines, np.arange(round(0.5 * duration), round(50.0 * duration) + 1))
    # A band up to fs/2 exactly is allowed (2 dx = shortest wavelength) and stops below Nyquist.
    p = random_profile(get_track("ore-high"), v * duration, v / fs, (v / (fs / 2), v / 0.5), seed=3)
    assert p.lines.max() == round(fs / 2 * duration) - 1
