"""The natural frequencies published by Apostol, Mazilu & Dumitriu (Technologies 2025, 13(1), 31, Section 4; docs/model.md)."""

import math

import pytest

from antibend import build_system, natural_modes
from antibend.parameters.config import update_vehicle
from antibend.studies.article import fourth_resonance_zoom, natural_frequency_checks
from antibend.studies.published import PUBLISHED_FREQUENCIES

# Apostol, Mazilu & Dumitriu, text of Figs. 6–7 (undamped natural frequencies, Hz):
# no bars 1.328 / 8.058; spring model 1.334 / 14.05; beams k_z = 1 MN/m bars 6.597 / 31.91;
# beams k_z = 10 MN/m bars 11.08 / 58.40.  Tolerance: half a unit of the last printed digit.
CASES = [
    ("none", None, "carbody bounce", 1.328, 3),
    ("none", None, "carbody bending", 8.058, 3),
    ("spring", None, "carbody bounce", 1.334, 3),
    ("spring", None, "carbody bending", 14.05, 2),
    ("beam", 1e6, "bars bounce", 6.597, 3),
    ("beam", 1e6, "bars bending", 31.91, 2),
    ("beam", 1e7, "bars bounce", 11.08, 2),
    ("beam", 1e7, "bars bending", 58.40, 2),
]


@pytest.mark.parametrize(("bars", "kz", "mode", "published", "decimals"), CASES)
def test_published_natural_frequency(vehicle, bars, kz, mode, published, decimals):
    v = vehicle if kz is None else update_vehicle(vehicle, {"fastening.vertical_stiffness": kz})
    v = update_vehicle(v, {"fastening.longitudinal_factor": math.inf})
    modes = natural_modes(build_system(v, bars, damped=False))
    assert modes.natural_frequency_hz[modes.find(mode)] == pytest.approx(published, abs=0.5 * 10.0**-decimals)


def test_published_table_is_the_one_tested():
    """The values the report quotes are the ones checked above."""
    assert [(p.bars, p.vertical_stiffness, p.mode, p.frequency_hz, p.decimals) for p in PUBLISHED_FREQUENCIES] == CASES


def test_report_checks_agree(vehicle):
    for row in natural_frequency_checks(vehicle):
        assert abs(row["computed_hz"] - row["published_hz"]) <= 0.5 * 10.0 ** -row["decimals"]


def test_fourth_resonance_needs_sub_microhertz_resolution(vehicle):
    """The article could only see the fourth resonance of the k_z = 10 kN/m case with a 0.1 µHz step.

    Consistent with that: the pole and the zero next to it are less than 1 µHz apart, and wider apart
    for the stiffer 100 kN/m fastening.
    """
    _, rows = fourth_resonance_zoom(vehicle)
    weakest, next_ = rows
    assert weakest["pole_zero_gap_hz"] < 1e-6
    assert next_["pole_zero_gap_hz"] > weakest["pole_zero_gap_hz"]
