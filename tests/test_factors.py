"""A grid axis's part factors, fitted on a few builds, against the builder at every value."""

from __future__ import annotations

import numpy as np
import pytest

from antibend.analysis.sweep import factors, parse_grid, plan_sweep, run_sweep
from antibend.analysis.sweep.factors import GRID_FIT_RTOL, axis_factors, part_matrices
from antibend.analysis.sweep.plan import system_builder
from antibend.model.arrangements import ModelChoice
from antibend.parameters.presets import reference_vehicle
from tolerances import damping_ratio_rounding, share_rounding

# Long axes (more than 24 values, so fitted): a linear stiffness over five decades, the
# longitudinal factor (k_e = (EA/l) K/(K + 2): rational), the bars' diameter (A ∝ d², I ∝ d⁴), a
# damping from zero, the carbody's mass.
LONG_AXES = [
    "fastening.vertical_stiffness=1e6:1e11:200:log",
    "fastening.longitudinal_factor=0.5:10:100",
    "bars.diameter=0.05:0.2:60",
    "suspension.vertical_damping=0:2e5:40",
    "carbody.mass=2e4:5e4:30",
]


class Counting:
    """A builder that counts its builds."""

    def __init__(self, build):
        self.build, self.calls = build, 0

    def __call__(self, values):
        self.calls += 1
        return self.build(values)


@pytest.fixture(scope="module")
def build():
    return system_builder(reference_vehicle(), "beam", ModelChoice("paper"))


@pytest.mark.parametrize("grid", LONG_AXES)
def test_fitted_factors_are_the_builders_at_every_value(build, grid):
    axis = parse_grid(grid)
    sig0, base = part_matrices(build({}))
    counting = Counting(build)
    fitted = axis_factors(counting, axis.key, axis.values, sig0, base)
    assert counting.calls == 15  # fitted, not built per value
    built = factors._ratios(build, axis.key, axis.values, sig0, base)
    scale = np.abs(built).max(axis=0)
    # each value to GRID_FIT_RTOL of itself (of 1e-9 of the part's largest factor through zero)
    tol = GRID_FIT_RTOL * np.maximum(np.abs(built), 1e-9 * scale)
    assert np.all(np.abs(fitted - built) <= tol)


def test_a_key_that_changes_the_parts_shape_gives_none(build):
    axis = parse_grid("bars.length=5:9:50")
    sig0, base = part_matrices(build({}))
    assert axis_factors(build, axis.key, axis.values, sig0, base) is None


class _Terms:
    """A one-part system whose stiffness scales as ``f(value)``."""

    n_dof, n_inputs = 1, 0

    def __init__(self, factor):
        self.factor = factor

    def terms(self):
        return [("stiffness", "spring", np.array([[self.factor]]))]


@pytest.mark.parametrize(
    ("law", "fitted"),
    [
        (lambda v: 3.0 * v + 1.0, True),  # a degree-one polynomial
        (lambda v: v / (v + 2.0), True),  # rational, the pole outside the axis
        (np.sqrt, False),  # no rational fit of the allowed degrees: built at every value
        (lambda v: np.where(v < 40.0, v, 2 * v), False),  # a kink between the fitted values
    ],
)
def test_a_factor_without_a_rational_fit_is_built_at_every_value(law, fitted):
    values = np.linspace(1.0, 100.0, 50)
    counting = Counting(lambda vals: _Terms(float(law(vals["k"])) if vals else 1.0))
    sig0, base = part_matrices(_Terms(law(1.0)))
    got = axis_factors(counting, "k", values, sig0, base)
    assert counting.calls == (15 if fitted else 50)  # without a fit each value is built once
    np.testing.assert_allclose(got[:, 0], law(values) / law(1.0), rtol=GRID_FIT_RTOL)


def test_a_fitted_sweep_is_the_sweep_built_at_every_value(monkeypatch):
    """Every output of a sweep over two long axes, planned with fits and built per value, to 1e-10.

    The fitted factors are within a few ulps of the built ones; a damping ratio and a share,
    known only to their rounding (:func:`tolerances.damping_ratio_rounding`,
    :func:`tolerances.share_rounding`), compare to that where it is larger.
    """
    vehicle = reference_vehicle()
    axes = [
        parse_grid("fastening.vertical_stiffness=1e6:1e11:60:log"),
        parse_grid("fastening.longitudinal_factor=0.5:10:40"),
    ]
    fitted = run_sweep(plan_sweep(vehicle, axes))
    monkeypatch.setattr(factors, "_BUILT_AXIS", 10**9)
    built = run_sweep(plan_sweep(vehicle, axes))
    a, b = fitted.to_xarray(), built.to_xarray()
    assert set(a.data_vars) == set(b.data_vars)
    f = a["natural_frequency_hz"].values
    rounding = {"damping_ratio": damping_ratio_rounding(f), "carbody_bending_share": share_rounding(f)}
    for name in a.data_vars:
        x, y = a[name].values, b[name].values
        np.testing.assert_array_equal(np.isnan(x), np.isnan(y), err_msg=name)
        atol = rounding.get(name, 0.0)
        ok = np.isnan(x) | (np.abs(x - y) <= 1e-10 * np.abs(y) + atol)
        assert ok.all(), (name, x[~ok], y[~ok])


def test_an_axis_in_any_order_or_with_inf_is_fitted_or_built_to_the_same_factors(build):
    """Values out of order are fitted on their ranks; an axis reaching ``inf`` (K = ∞) is built."""
    sig0, base = part_matrices(build({}))
    values = np.random.default_rng(5).permutation(np.linspace(0.5, 10.0, 40))
    built = factors._ratios(build, "fastening.longitudinal_factor", values, sig0, base)
    counting = Counting(build)
    got = axis_factors(counting, "fastening.longitudinal_factor", values, sig0, base)
    assert counting.calls == 15
    np.testing.assert_allclose(got, built, rtol=GRID_FIT_RTOL)
    with_inf = np.r_[values, np.inf]
    counting = Counting(build)
    got = axis_factors(counting, "fastening.longitudinal_factor", with_inf, sig0, base)
    assert counting.calls == len(with_inf)
    np.testing.assert_array_equal(got, factors._ratios(build, "fastening.longitudinal_factor", with_inf, sig0, base))
