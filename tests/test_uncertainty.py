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
    small = propagate(ishigami, ISHIGAMI, 2**4, seed=3)
    msgs = small.warnings(small.sobol())
    assert any("wider than 0.1" in m for m in msgs)
    big = propagate(ishigami, ISHIGAMI, 2**13, seed=3)
    assert not big.warnings(big.sobol())


def test_same_seed_same_numbers_other_seed_other_numbers():
    a = propagate(ishigami, ISHIGAMI, 2**6, seed=11)
    b = propagate(ishigami, ISHIGAMI, 2**6, seed=11)
    c = propagate(ishigami, ISHIGAMI, 2**6, seed=12)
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
        ("carbody.mass=normal:34000:10000", "must be > 0"),  # MEAN − 6 SD < 0
        ("carbody.mass=uniform:-1:5", "must be > 0"),
        ("carbody.material_damping=uniform:-1e-4:5e-4", "must be >= 0"),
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
