"""Scattered-design engine and the design optimiser."""

import numpy as np
import pytest

from antibend.analysis import natural_modes
from antibend.analysis.sweep import evaluate_designs, fit_factor_model, parse_grid, sweep
from antibend.analysis.sweep.plan import system_builder
from antibend.model import ModelChoice
from antibend.parameters import ParameterError, reference_vehicle


def test_scattered_designs_equal_the_grid_sweep():
    # Second method: the grid engine (per-value builds of the factors) on the same designs.
    grid = sweep(
        reference_vehicle(),
        [
            parse_grid("fastening.vertical_stiffness=1e6:1e10:5:log"),
            parse_grid("fastening.longitudinal_factor=0.5:5:4"),
        ],
        "beam",
        ModelChoice("paper"),
    )
    kz, kf = np.meshgrid(grid.axes[0].values, grid.axes[1].values, indexing="ij")
    order = np.random.default_rng(0).permutation(kz.size)
    values = {"fastening.vertical_stiffness": kz.ravel()[order], "fastening.longitudinal_factor": kf.ravel()[order]}
    res = evaluate_designs(reference_vehicle(), values, "beam", ModelChoice("paper"))
    np.testing.assert_allclose(
        res.natural_frequency_hz, grid.natural_frequency_hz.reshape(kz.size, -1)[order], rtol=1e-9
    )
    np.testing.assert_allclose(res.peak_frequency_hz, grid.peak_frequency_hz.ravel()[order], rtol=1e-9)
    labels = np.asarray(res.labels, dtype=object)[res.mode_label]
    np.testing.assert_array_equal(labels, grid.label_of(...).reshape(kz.size, -1)[order])


def test_scattered_fe_designs_equal_the_single_design_modes():
    rng = np.random.default_rng(5)
    n = 8
    values = {
        "bars.length": rng.choice([4.5, 7.0], n),
        "bars.diameter": rng.choice([0.1, 0.2], n),
        "bars.lever_arm": rng.uniform(0.8, 1.5, n),
        "fastening.vertical_stiffness": 10 ** rng.uniform(6, 10, n),
        "fastening.longitudinal_factor": rng.uniform(0.5, 5, n),
    }
    res = evaluate_designs(reference_vehicle(), values, "beam", ModelChoice("fe"))
    build = system_builder(reference_vehicle(), "beam", ModelChoice("fe"))
    bending = res.frequency_of("carbody bending")
    for i in (0, 3, 7):
        modes = natural_modes(build({k: float(v[i]) for k, v in values.items()}))
        want = modes.natural_frequency_hz[list(modes.label).index("carbody bending")]
        assert bending[i] == pytest.approx(want, rel=1e-9)
        np.testing.assert_allclose(res.natural_frequency_hz[i], modes.natural_frequency_hz[:12], rtol=1e-9)


def test_factor_models_are_the_simplest_rationals():
    build = system_builder(reference_vehicle(), "beam", ModelChoice("paper"))
    kz = fit_factor_model(build, "fastening.vertical_stiffness", (1e6, 1e10))
    kf = fit_factor_model(build, "fastening.longitudinal_factor", (0.5, 5.0))
    # k_z enters linearly; k_e = (EA/l) K/(K + 2) is rational of degree (1, 1) in K.
    assert np.count_nonzero(kz.denominator[:, 1:]) == 0 and kz.numerator[:, 2:].max() == 0
    assert np.count_nonzero(kf.denominator[:, 1]) > 0
    x = np.random.default_rng(1).uniform(0.5, 5.0, 50)
    axial = np.flatnonzero(kf.denominator[:, 1])
    np.testing.assert_allclose(kf(x)[:, axial[0]], x / (x + 2), rtol=1e-10)
    # A length changes the parts' shape: no factor model.
    assert fit_factor_model(build, "bars.length", (4.0, 9.0)) is None


def test_bad_design_values_are_refused():
    with pytest.raises(ParameterError, match="bars.lenght.*bars.length"):
        evaluate_designs(reference_vehicle(), {"bars.lenght": [5.0]})
    with pytest.raises(ParameterError, match="same length"):
        evaluate_designs(reference_vehicle(), {"bars.length": [5.0, 6.0], "bars.lever_arm": [1.0]})
