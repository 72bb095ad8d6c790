"""Batched comfort of scattered designs against the single-design random response."""

import numpy as np
import pytest

from antibend.analysis.sweep.plan import system_builder
from antibend.model import ModelChoice
from antibend.parameters import ParameterError, reference_vehicle
from antibend.ride.batched import batched_comfort, comfort_frequencies, trapezoid_weights
from antibend.ride.comfort import weighted_rms
from antibend.ride.random_response import random_response, wheelset_transfer
from antibend.ride.track import get_track

OUTPUTS = ["carbody centre", "carbody above front bogie", "carbody above rear bogie"]


def _single(vehicle, bars, model, values, i, track, speeds, f, weighting="wb-en12299"):
    system = system_builder(vehicle, bars, model, full_vehicle=True)({k: float(a[i]) for k, a in values.items()})
    transfer = wheelset_transfer(system, f, OUTPUTS)
    return np.array([weighted_rms(f, random_response(transfer, track, v / 3.6).psd, weighting) for v in speeds])


@pytest.mark.parametrize(
    ("bars", "fidelity"),
    [pytest.param("beam", "fe", marks=pytest.mark.slow), ("spring", "paper"), ("beam", "modal")],
)
def test_batched_comfort_matches_single_design_path(bars, fidelity):
    # Second method: wheelset_transfer (frequency_response, one input at a time) + random_response
    # + weighted_rms of each design on the same frequency grid: the same integral, so rounding only.
    rng = np.random.default_rng(7)
    n = 6
    values = {
        "bars.length": rng.choice([4.5, 6.0, 8.0], n),
        "fastening.vertical_stiffness": 10 ** rng.uniform(6, 10, n),
        "fastening.longitudinal_factor": rng.uniform(0.5, 5, n),
    }
    model = ModelChoice(fidelity, modes=3 if fidelity == "modal" else 1)
    track, speeds = get_track("ore-high"), [80.0, 160.0, 200.0]
    f = comfort_frequencies(n=1200)
    res = batched_comfort(
        reference_vehicle(), values, track=track, speeds_kmh=speeds, bars=bars, model=model, frequency_hz=f
    )
    assert res.weighted_rms.shape == (n, 3, 3)
    for i in (0, 3, 5):
        want = _single(reference_vehicle(), bars, model, values, i, track, speeds, f)
        np.testing.assert_allclose(res.weighted_rms[i], want, rtol=1e-9)
    assert "ore-high" in res.attrs["track"] and "wb-en12299" in res.attrs["weighting"]


@pytest.mark.slow
def test_shared_grid_converges_to_the_mode_crowded_grid():
    # The single-design default grid crowds 61 points around every mode; the shared log grid
    # of 2000 points resolves the same integral (a sixth of a half-bandwidth at 2 % damping).
    values = {"fastening.vertical_stiffness": np.array([1e7, 1e10])}
    track, speeds = get_track("ore-low"), [120.0]
    res = batched_comfort(reference_vehicle(), values, track=track, speeds_kmh=speeds)
    for i, kz in enumerate(values["fastening.vertical_stiffness"]):
        system = system_builder(reference_vehicle(), "beam", ModelChoice("fe"), full_vehicle=True)(
            {"fastening.vertical_stiffness": kz}
        )
        transfer = wheelset_transfer(system, None, OUTPUTS)
        want = weighted_rms(transfer.frequency_hz, random_response(transfer, track, 120 / 3.6).psd, "wb-en12299")
        np.testing.assert_allclose(res.weighted_rms[i, 0], want, rtol=1e-3)


def test_trapezoid_weights_are_the_trapezoid_rule():
    from scipy.integrate import trapezoid

    x = np.sort(np.random.default_rng(3).uniform(0, 5, 40))
    y = np.sin(x)
    assert trapezoid_weights(x) @ y == pytest.approx(trapezoid(y, x), rel=1e-13)


def test_worst_is_the_largest_over_speeds_and_positions():
    values = {"bars.lever_arm": np.array([0.9, 1.2, 1.5])}
    res = batched_comfort(
        reference_vehicle(), values, track="ore-low", speeds_kmh=[100, 180], model=ModelChoice("paper")
    )
    np.testing.assert_array_equal(res.worst("worst"), res.weighted_rms.max(axis=(1, 2)))
    np.testing.assert_array_equal(res.worst("centre"), res.weighted_rms[:, :, 0].max(axis=1))
    assert res.to_xarray().sizes == {"design": 3, "speed_kmh": 2, "position": 3}


def test_bad_inputs_name_the_argument():
    with pytest.raises(ParameterError, match="track"):
        batched_comfort(reference_vehicle(), {"bars.lever_arm": [1.0]}, track="ore-lo", speeds_kmh=[100])
    with pytest.raises(ParameterError, match="speeds_kmh"):
        batched_comfort(reference_vehicle(), {"bars.lever_arm": [1.0]}, track="ore-low", speeds_kmh=[-1])
    with pytest.raises(ParameterError, match="bars.lenght"):
        batched_comfort(reference_vehicle(), {"bars.lenght": [5.0]}, track="ore-low", speeds_kmh=[100])
