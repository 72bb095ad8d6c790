"""The article's printed numbers and statements, judged on computed data (antibend.studies.claims).

Every verdict function is tried on hand-made numbers that make each of its parts pass and fail
(below: ``hand_run`` and ``BREAKERS``); the verdicts of a real run are checked through its data
(an ArticleRun per model and the study tables), never through report text.  The converged model
runs on a coarse mesh here (8 carbody elements) to keep the suite fast; ``antibend reproduce``
uses the default mesh.
"""

from __future__ import annotations

import functools
import importlib.util
import math
import re
import tomllib
from dataclasses import replace
from decimal import ROUND_DOWN, ROUND_HALF_UP, Decimal
from fnmatch import fnmatch
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import eig, eigh

from antibend.analysis.frf import frequency_response
from antibend.analysis.peaks import carbody_bending_peak
from antibend.analysis.results import Peak
from antibend.model.arrangements import ModelChoice
from antibend.model.beam import free_free_roots, modal_integrals, mode_shape
from antibend.parameters import reference_vehicle, update_vehicle
from antibend.studies.article import run_studies, with_fastening
from antibend.studies.claims import (
    DOES_NOT_HOLD,
    GRID_STARTS,
    GRID_STEPS_HZ,
    HOLDS,
    NOT_FULLY_JUDGED,
    NOT_JUDGED,
    PARTLY,
    PRINTED_CONSTANTS,
    VERDICTS,
    ArticleRun,
    BarsResonance,
    Comparison,
    FasteningCase,
    FourthResonance,
    IdentifiedMode,
    LengthCase,
    ReferenceCase,
    Resonance,
    Table3Cell,
    bars_between_supports_bending,
    judge,
    judge_all,
    load_claims,
    parse_claims,
    verdict_of,
)
from antibend.studies.published import (
    BAR_LENGTH_ENDS,
    FIG11C_PEAK,
    FIG11C_SPRING,
    FOURTH_RESONANCE,
    PUBLISHED_FREQUENCIES,
    TABLE3,
    TABLE3_NOTES,
    TABLE3_SWAPPED,
)

ROOT = Path(__file__).resolve().parents[1]

IDENTIFIERS = ["F6", "F7", "F7cd", "F9", "U1", "U2", "F10ab", "F10cd", "F11ab", "F11cd", "F12", "F12c", "F13"]
IDENTIFIERS += ["A1"] + [f"({c})" for c in "abcdef"]


@pytest.fixture(scope="module")
def result():
    from threadpoolctl import threadpool_limits

    v = reference_vehicle()
    with threadpool_limits(1):
        runs = {m.fidelity: run_studies(v, m) for m in (ModelChoice(), ModelChoice("fe", elements=8))}
        return judge_all(v, runs)


# The claims as data ----------------------------------------------------------------------------------
def test_claims_file_is_package_data_and_every_claim_has_a_verdict():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    shipped = config["tool"]["setuptools"]["package-data"]["antibend.studies.claims"]
    assert any(fnmatch("claims.toml", pattern) for pattern in shipped)
    claims = load_claims()
    assert list(claims) == IDENTIFIERS and set(VERDICTS) == set(IDENTIFIERS)
    assert [r.id for r in claims["U1"].readings] == ["bounce", "bounce_and_bending"]
    for i in claims:
        c = claims[i]
        assert c.title and c.statement and c.source and c.readings
        for r in c.readings:
            assert r.text and r.why and c.parts_of(r.id)
        for p in c.parts.values():
            assert "{" not in p.test and "}" not in p.test, p.test  # every threshold filled in


def _relabelled(doc: dict) -> dict:
    """The claims file with every display label changed (identifiers kept)."""
    for c in doc["claims"].values():
        c["title"] = c["statement"] = c["source"] = "x"
        for r in c["readings"].values():
            r["text"] = r["why"] = r["label"] = "y"
        for p in c["parts"].values():
            p["test"] = "z"
            p["numbers"] = {k: f"label {k}" for k in p.get("numbers", {})}
    return doc


def test_editing_a_label_changes_no_verdict():
    doc = tomllib.loads((ROOT / "src/antibend/studies/claims/claims.toml").read_text(encoding="utf-8"))
    claims, relabelled = parse_claims(doc), parse_claims(_relabelled(doc))
    run = hand_run()
    for i in claims:
        a = [(v.reading_id, v.verdict, [(p.id, p.passed, p.numbers) for p in v.parts]) for v in judge(i, run, claims)]
        b = [
            (v.reading_id, v.verdict, [(p.id, p.passed, p.numbers) for p in v.parts]) for v in judge(i, run, relabelled)
        ]
        assert a == b
    assert {p.test for v in judge("F6", run, relabelled) for p in v.parts} == {"z"}


def test_a_part_without_a_label_for_its_number_is_refused():
    doc = tomllib.loads((ROOT / "src/antibend/studies/claims/claims.toml").read_text(encoding="utf-8"))
    del doc["claims"]["F6"]["parts"]["bounce_unchanged"]["numbers"]["bounce_change"]
    with pytest.raises(KeyError, match="bounce_change"):
        judge("F6", hand_run(), parse_claims(doc))


def test_verdict_rule():
    assert verdict_of([True, True]) == HOLDS
    assert verdict_of([True, False, None]) == PARTLY
    assert verdict_of([False, False]) == DOES_NOT_HOLD
    assert verdict_of([False, None]) == DOES_NOT_HOLD
    # a statement with a part not judged is never "holds"
    assert verdict_of([True, None]) == NOT_FULLY_JUDGED
    assert verdict_of([None]) == NOT_JUDGED


def test_half_power_band_of_an_identified_mode():
    # ζ = 0.01 at 10 Hz: |Re s| / 2π = ζ f_n = 0.1 Hz either side of the damped frequency
    m = IdentifiedMode(10.0, 9.9995, 0.01, 0.9, False)
    assert m.half_power_band_hz == pytest.approx((9.8995, 10.0995))
    assert m.near(10.09) and not m.near(10.11) and not m.near(9.89)
    assert not IdentifiedMode().found and not IdentifiedMode().near(1.0)


# Verdict functions on hand-made numbers ------------------------------------------------------------
# A run written by hand, with numbers of the size the article's model gives, in which every statement
# holds as the article says it (where two statements cannot both hold, e.g. U1's second reading
# against F6, the test makes the run pass that part by hand); each test below then breaks one part
# with one hand-chosen number and checks that exactly that part fails.
INF = math.inf
WEAK, STIFF = (1e4, 1e5, 1e6, 1e7), (1e8, 1e9, 1e10, 1e11)


def _mode(f, zeta=0.005, share=0.95, **kw):
    return IdentifiedMode(f, f, zeta, share, share <= 0.5, **kw)


def _peak(f, magnitude):
    return Peak(f, magnitude, "carbody centre")


def _resonance(f, magnitude, half):
    return Resonance(f, magnitude, (f - half, f + half))


#: k_z → bars' bounce, bars' bending [Hz] (rising), as the article's Figs. 7 and 9 show them.
_BARS = {1e4: (0.72, 28.1), 1e5: (2.38, 28.5), 1e6: (6.6, 31.9), 1e7: (11.1, 58.4)}
_BARS |= {1e8: (15.1, 168.0), 1e9: (18.5, 526.0), 1e10: (41.06, 1661.0), 1e11: (123.0, 5253.0)}
#: k_z → carbody bounce, carbody bending [Hz] and the bending's damped peak [Hz].
_CARBODY = {1e4: (1.35, 14.05, 14.045), 1e5: (1.28, 14.06, 14.055), 1e6: (1.281, 14.15, 14.15)}
_CARBODY |= {1e7: (1.282, 14.6, 14.6), 1e8: (1.282, 15.1, 12.2), 1e9: (1.282, 13.2, 13.2)}
_CARBODY |= {1e10: (1.282, 13.53, 13.524), 1e11: (1.282, 13.56, 13.558)}
#: Table 3 as the article prints it (the swapped digits read as 10.70).
_TABLE3 = {
    1e8: (12.20, 11.51, 10.70, 9.88, 9.11),
    1e9: (13.21, 11.98, 10.93, 10.00, 9.18),
    1e10: (13.52, 12.16, 11.04, 10.07, 9.22),
    1e11: (13.56, 12.19, 11.05, 10.08, 9.23),
}
_KS = (INF, 5.0, 2.0, 1.0, 0.5)
_LENGTHS = (5.28, 6.08, 6.88, 7.68, 8.48)
#: K → carbody bending peak along the length [Hz], rising to make up the whole loss (13.52 Hz at K = ∞).
_LENGTH_PEAKS = {2.0: (11.04, 11.7, 12.4, 13.0, 13.6), 5.0: (12.16, 12.6, 13.0, 13.3, 13.6)}


def _fastening(k):
    bb, bend = _BARS[k]
    cb_bounce, cb_bending, cb_peak = _CARBODY[k]
    weak = k in WEAK
    peaks = [_peak(cb_bounce, 2.0), _peak(cb_peak, 15.0)]
    if bb < 100 and k != 1e11:
        peaks.append(_peak(bb, 5.0))  # the bars' bounce shows in the carbody FRF ((a))
    if k == 1e8:  # two peaks between 10 and 20 Hz, lower than the spring model's 20.0 (F11ab)
        peaks = [_peak(cb_bounce, 2.0), _peak(12.2, 14.0), _peak(15.1, 19.5)]
    if k == 1e9:
        peaks = [_peak(cb_bounce, 2.0), _peak(13.2, 18.0), _peak(18.5, 12.0)]
    peaks.sort(key=lambda p: p.frequency_hz)
    resonances = {  # the resonance peaks of |H_c|: F10ab at the weakest two, F11cd at the stiffest two
        1e4: (_resonance(0.72, 40.0, 0.002), _resonance(1.333, 2.0, 0.15), _resonance(14.045, 20.0, 0.2)),
        1e5: (_resonance(1.268, 2.1, 0.15), _resonance(2.38, 30.0, 0.02), _resonance(14.055, 20.0, 0.2)),
        1e10: (_resonance(1.282, 2.0, 0.15), _resonance(13.524, 15.0, 0.2), _resonance(41.06, 0.01, 0.03)),
        1e11: (_resonance(1.282, 2.0, 0.15), _resonance(13.558, 15.0, 0.2)),
    }.get(k, ())
    return FasteningCase(
        vertical_stiffness=k,
        carbody_bounce_hz=cb_bounce,
        carbody_pitch_hz=1.66,
        carbody_bending=_mode(cb_bending, 0.014, 0.9, peak_frequency_hz=cb_peak),
        bars_bounce=_mode(bb, 0.005),
        bars_bending=_mode(bend, 0.0025),
        bars_flexural=_mode(bend if weak else bb),
        bars_modes_hz=(bb, bend),
        resonances_carbody=4 if weak else (2 if k == 1e11 else 3),
        resonances_bars=4 if weak else 3,
        peaks_carbody=tuple(peaks),
        peaks_bars=(Peak(bb, {1e5: 32.0, 1e6: 19.0, 1e7: 8.0}.get(k, 30.0), "bars middle"),)
        + (Peak(bend, {1e5: 0.001, 1e6: 0.024, 1e7: 0.15}.get(k, 0.1), "bars middle"),),
        resonance_peaks_carbody=resonances,
        ratio_at_bars_bounce={1e4: 43.0, 1e5: 13.0, 1e6: 29.0, 1e7: 25.0}.get(k, 9.0),
        ratio_at_bars_bending={1e4: 12.0, 1e5: 15.0, 1e6: 32.0, 1e7: 16.0}.get(k, 5.0),
        ratio_at_carbody_bending_peak={1e6: 0.38, 1e7: 1.9}.get(k, 1.0),
        ratio_at_peaks=tuple(3.0 for _ in peaks),
        bars_resonances=(BarsResonance(bb, 30.0), BarsResonance(bend, 12.0))
        if weak
        else ((BarsResonance(bb, {1e8: 9.5, 1e9: 7.4, 1e10: 6.0}[k]),) if k != 1e11 else ()),
        follow_deviation=0.02,
        ratio_rising=True,
    )


def _comparisons():
    ids = [p.id for p in PUBLISHED_FREQUENCIES] + [b.id for b in FOURTH_RESONANCE] + [p.id for p in TABLE3]
    ids += [p.id for p in BAR_LENGTH_ENDS] + [FIG11C_PEAK.id, FIG11C_SPRING.id]
    return {i: Comparison(i, "q", "s", "c", "hand", 1.0, 2, 1.0, True) for i in ids}


def hand_run() -> ArticleRun:
    """Every statement of the article holds on these numbers (but U1's second reading, see above)."""
    spring_res = (_resonance(1.3165, 2.02, 0.15), _resonance(14.044, 20.0, 0.2))
    table3 = tuple(
        Table3Cell(
            k,
            factor,
            value,
            0.9,
            math.nan,
            False,
            bars_bounce_branch_hz={1e8: 15.1 - 0.3 * i, 1e9: 18.5 - 0.1 * i, 1e10: 41.06 - 0.02 * i}.get(k, 123.0),
            bars_bounce=_mode(_BARS[k][0] - 0.05 * i),
        )
        for k, row in _TABLE3.items()
        for i, (factor, value) in enumerate(zip(_KS, row))
    )
    lengths = tuple(
        LengthCase(
            factor,
            length,
            peak,
            0.9,
            False,
            _mode(peak + 0.01, 0.014, 0.92 - 0.03 * i),
            bars_bounce_branch_hz=41.0 - 5 * i,
            bars_bounce=_mode(41.0 - 5 * i),
            bars_flexural=_mode(41.0 - 3 * i),
            free_free_bars_bending_hz=(28.08, 21.17, 16.54, 13.27, 10.88)[i],
        )
        for factor, peaks in _LENGTH_PEAKS.items()
        for i, (length, peak) in enumerate(zip(_LENGTHS, peaks))
    )
    return ArticleRun(
        "hand",
        True,
        ReferenceCase("none", 1.328, 1.665, 8.058, 8.05, 10.0, ()),
        ReferenceCase("spring", 1.334, 1.665, 14.05, 14.044, 20.0, spring_res),
        tuple(_fastening(k) for k in WEAK + STIFF),
        table3,
        lengths,
        (FourthResonance(1e4, 28.1152, 4e-7), FourthResonance(1e5, 28.4618, 6e-6)),
        _comparisons(),
    )


def _fc(run, k, **changes):
    return replace(
        run, fastenings=tuple(replace(c, **changes) if c.vertical_stiffness == k else c for c in run.fastenings)
    )


def _cell(run, k, factor, **changes):
    cells = tuple(replace(c, **changes) if (c.vertical_stiffness, c.K) == (k, factor) else c for c in run.table3)
    return replace(run, table3=cells)


def _length(run, factor, length, **changes):
    rows = tuple(replace(c, **changes) if (c.K, c.bar_length) == (factor, length) else c for c in run.bar_length)
    return replace(run, bar_length=rows)


def _beyond(run, *ids):
    return replace(run, comparisons={i: replace(c, within=c.id not in ids) for i, c in run.comparisons.items()})


def _mode_of(run, k, name, **changes):
    return _fc(run, k, **{name: replace(getattr(run.fastening(k), name), **changes)})


def _row_peaks(run, k, values):
    for factor, v in zip(_KS, values):
        run = _cell(run, k, factor, peak_frequency_hz=v)
    return run


#: (claim, part) → a hand-made change of the run that makes that part fail, and why it must.
BREAKERS = {
    ("F6", "printed_no_bars"): lambda r: _beyond(r, "natural:no_bars:carbody_bounce"),
    ("F6", "printed_spring"): lambda r: _beyond(r, "natural:spring:carbody_bending"),
    ("F6", "bounce_unchanged"): lambda r: replace(r, spring=replace(r.spring, bounce_hz=1.5)),  # +13 %
    ("F6", "bending_rises"): lambda r: replace(r, spring=replace(r.spring, bending_hz=7.9)),
    ("F7", "four_resonances"): lambda r: _fc(r, 1e6, resonances_bars=5),
    ("F7", "printed_fourth"): lambda r: _beyond(r, "fourth:kz=10000"),
    ("F7", "fourth_invisible"): lambda r: replace(
        r, fourth_resonance=(r.fourth_resonance[0], replace(r.fourth_resonance[1], gap_hz=6e-5))
    ),
    ("F7cd", "printed"): lambda r: _beyond(r, "natural:kz=1e+07:bars_bending"),
    # the carbody bending moves by 14 %, more than a tenth of the bars' bending's +108 %
    ("F7cd", "only_bars_move"): lambda r: _mode_of(r, 1e7, "carbody_bending", frequency_hz=16.0),
    ("F9", "counts"): lambda r: _fc(r, 1e11, resonances_carbody=3),
    ("F9", "bars_bending_above"): lambda r: _fc(r, 1e10, bars_modes_hz=(41.06, 90.0)),
    ("F9", "bars_bounce_above"): lambda r: _fc(r, 1e11, bars_modes_hz=(95.0, 5253.0)),
    ("U1", "bounce_unchanged"): lambda r: _fc(r, 1e8, carbody_bounce_hz=1.45),  # +9 %
    ("U1", "bars_rise"): lambda r: _fc(r, 1e9, bars_modes_hz=(11.0, 526.0)),
    ("(d)", "rising"): lambda r: _fc(r, 1e9, bars_modes_hz=(18.5, 150.0)),
    ("U2", "bars_bending_rises"): lambda r: _mode_of(r, 1e10, "bars_flexural", frequency_hz=10.0),
    # free–free bending 10.88 Hz forbids 8.48 m; 20 Hz is less than an octave above 13.61 Hz
    ("U2", "octave_not_needed"): lambda r: _length(r, 2.0, 8.48, bars_flexural=_mode(20.0)),
    # the bounce peak 1.6 dB above the spring model's
    ("F10ab", "coincides"): lambda r: _fc(
        r, 1e5, resonance_peaks_carbody=(_resonance(1.268, 2.45, 0.15),) + r.fastening(1e5).resonance_peaks_carbody[1:]
    ),
    # a resonance at 5 Hz that the spring model does not have, far from the bars' bounce at 0.72 Hz
    ("F10ab", "bars_bounce_extra"): lambda r: _fc(
        r, 1e4, resonance_peaks_carbody=r.fastening(1e4).resonance_peaks_carbody + (_resonance(5.0, 1.0, 0.05),)
    ),
    ("F10ab", "bars_much_more"): lambda r: _fc(r, 1e5, ratio_at_bars_bounce=8.0),
    ("F10ab", "bars_bending_poorly_damped"): lambda r: _mode_of(r, 1e4, "bars_bending", damping_ratio=0.02),
    ("F10cd", "bars_bounce_falls"): lambda r: _fc(
        r, 1e7, peaks_bars=(Peak(11.1, 40.0, "bars middle"), Peak(58.4, 0.15, "bars middle"))
    ),
    ("F10cd", "bars_bending_rises"): lambda r: _fc(
        r, 1e6, peaks_bars=(Peak(6.6, 19.0, "bars middle"), Peak(31.9, 0.0005, "bars middle"))
    ),
    ("F10cd", "less_then_more"): lambda r: _fc(r, 1e6, ratio_at_carbody_bending_peak=1.2),
    ("F10cd", "bending_above_spring"): lambda r: _mode_of(r, 1e7, "carbody_bending", peak_frequency_hz=14.1),
    # one peak between 10 and 20 Hz: "two peaks", "both lower" and "more at both" all need two
    ("F11ab", "two_peaks"): lambda r: _fc(r, 1e8, peaks_carbody=(_peak(1.282, 2.0), _peak(12.2, 14.0))),
    ("F11ab", "both_lower"): lambda r: _fc(
        r, 1e9, peaks_carbody=(_peak(1.282, 2.0), _peak(13.2, 18.0), _peak(18.5, 25.0))
    ),
    ("F11ab", "bars_more"): lambda r: _fc(r, 1e8, ratio_at_peaks=(3.0, 0.8, 3.0)),
    ("F11cd", "peak_counts"): lambda r: _fc(
        r, 1e11, resonance_peaks_carbody=r.fastening(1e11).resonance_peaks_carbody + (_resonance(60.0, 0.01, 0.1),)
    ),
    ("F11cd", "highest_is_bars_bounce"): lambda r: _mode_of(
        r, 1e10, "bars_bounce", frequency_hz=45.0, damped_frequency_hz=45.0
    ),
    ("F11cd", "slightly_lower"): lambda r: _cell(r, 1e10, INF, peak_frequency_hz=12.9),  # −8 % of 14.044
    ("F11cd", "printed_peak"): lambda r: _beyond(r, "fig11c:kz=1e+10,K=inf", "table3:kz=1e+10,K=inf"),
    ("F11cd", "bars_follow"): lambda r: _fc(r, 1e11, follow_deviation=0.2),
    ("F12", "bending_falls"): lambda r: _cell(r, 1e9, 1.0, peak_frequency_hz=20.0),
    ("F12", "bars_bounce_falls"): lambda r: _cell(r, 1e8, 2.0, bars_bounce_branch_hz=16.0),
    ("F12", "range_at_half"): lambda r: _cell(r, 1e11, 0.5, peak_frequency_hz=9.3),
    ("F12", "stiffest_same"): lambda r: _cell(r, 1e11, 5.0, peak_frequency_hz=12.4),  # 2 % above 12.16
    ("F12c", "above_bending"): lambda r: _cell(r, 1e8, INF, bars_bounce_branch_hz=12.0),  # below 12.20 Hz
    ("F12c", "beyond_30"): lambda r: _cell(r, 1e10, 2.0, bars_bounce_branch_hz=25.5),
    ("F13", "bars_bounce_falls"): lambda r: _length(r, 5.0, 8.48, bars_bounce_branch_hz=82.0),
    ("F13", "bending_rises"): lambda r: _length(r, 2.0, 8.48, peak_frequency_hz=12.9),
    ("F13", "printed_ends"): lambda r: _beyond(r, "bar_length:K=5,l=5.28"),
    ("A1", "raises"): lambda r: _length(r, 5.0, 7.68, peak_frequency_hz=12.5),
    # the bars' flexural mode below the carbody bending at the longest bars
    ("A1", "no_interference"): lambda r: _length(r, 2.0, 8.48, bars_flexural=_mode(9.4)),
    ("(a)", "bounce_seen"): lambda r: functools.reduce(
        lambda run, k: _fc(run, k, peaks_carbody=(_peak(1.282, 2.0),)), (1e4, 1e5, 1e6, 1e7, 1e10), r
    ),
    ("(a)", "independent_when_stiff"): lambda r: _fc(
        _mode_of(r, 1e11, "bars_bounce", frequency_hz=28.5, damped_frequency_hz=28.5),
        1e11,
        peaks_carbody=(_peak(1.282, 2.0), _peak(13.558, 15.0), _peak(28.5, 0.1)),
    ),
    ("(b)", "at_bounce"): lambda r: _fc(r, 1e7, ratio_at_bars_bounce=6.0),
    ("(b)", "at_bending"): lambda r: _fc(r, 1e4, ratio_at_bars_bending=0.04),
    ("(c)", "weak_not_cut"): lambda r: _fc(
        r, 1e7, bars_resonances=(BarsResonance(12.2, 6.4), BarsResonance(56.0, 9.1))
    ),
    ("(c)", "stiff_cut"): lambda r: _fc(r, 1e11, bars_resonances=(BarsResonance(28.5, 21.0),)),
    ("(e)", "falls"): lambda r: _cell(r, 1e10, 1.0, peak_frequency_hz=11.5),
    ("(e)", "stops_raising"): lambda r: _row_peaks(r, 1e9, (13.2, 13.0, 12.8, 12.5, 12.2)),
    ("(f)", "raises"): lambda r: _length(r, 5.0, 7.68, peak_frequency_hz=12.0),
    # 13.2 Hz at 8.48 m: a rise of 2.16 Hz recovers 87 % of the 2.48 Hz lost from K = ∞ to K = 2
    ("(f)", "makes_up"): lambda r: _length(r, 2.0, 8.48, peak_frequency_hz=13.2),
}
#: Parts that no run can pass together with the rest of the article (U1's second reading against
#: F6's rising bending): the change that makes them pass, and the verdict of the unchanged run.
MAKERS = {
    ("U1", "resonances_unchanged"): lambda r: functools.reduce(
        lambda run, k: _mode_of(run, k, "carbody_bending", frequency_hz=8.1),
        WEAK + STIFF,
        replace(r, spring=replace(r.spring, bending_hz=8.1)),
    ),
}


def _outcomes(identifier, run):
    return {(v.reading_id, p.id): p.passed for v in judge(identifier, run) for p in v.parts}


def test_every_part_has_a_hand_made_failure():
    claims = load_claims()
    every = {(i, p) for i in claims for p in claims[i].parts}
    assert every == set(BREAKERS) | set(MAKERS)


@pytest.mark.parametrize("identifier", list(load_claims()))
def test_every_verdict_holds_on_the_hand_made_run(identifier):
    run = hand_run()
    for (i, _), make in MAKERS.items():
        if i == identifier:
            assert not all(_outcomes(identifier, run).values())
            run = make(run)
    outcomes = _outcomes(identifier, run)
    assert all(outcomes.values()), outcomes
    assert {v.verdict for v in judge(identifier, run)} == {HOLDS}


@pytest.mark.parametrize(("identifier", "part"), list(BREAKERS))
def test_each_part_fails_on_its_hand_made_counterexample(identifier, part):
    run = hand_run()
    for (i, _), make in MAKERS.items():
        run = make(run) if i == identifier else run
    broken = BREAKERS[(identifier, part)](run)
    outcomes = _outcomes(identifier, broken)
    failed = {p for (_, p), ok in outcomes.items() if ok is False}
    assert part in failed, outcomes
    # the change is aimed: it breaks this part (and, at most, the parts that test the same numbers)
    assert failed <= {part} | SAME_NUMBERS.get((identifier, part), set()), failed
    assert HOLDS not in {v.verdict for v in judge(identifier, broken) if part in {p.id for p in v.parts}}


#: Parts that read the same numbers, so that one hand-made change fails both.
SAME_NUMBERS = {
    ("F11ab", "two_peaks"): {"both_lower", "bars_more"},
    ("U1", "bounce_unchanged"): {"resonances_unchanged"},  # the second reading reads the bounce too
}


# A real run: both models ----------------------------------------------------------------------------
def test_every_claim_is_judged_in_both_models_and_readings(result):
    claims = result.claims
    for i in IDENTIFIERS:
        for model in ("paper", "fe"):
            verdicts = [v for v in result.verdicts if v.identifier == i and v.model == model]
            assert [v.reading_id for v in verdicts] == [r.id for r in claims[i].readings]
            for v in verdicts:
                assert [p.id for p in v.parts] == [p.id for p in claims[i].parts_of(v.reading_id)]
                assert v.verdict == verdict_of(p.passed for p in v.parts)
    df = result.to_pandas()
    assert len(df) == 2 * sum(len(claims[i].readings) for i in claims) and set(df["model"]) == {"paper", "fe"}


def test_the_re_examined_readings_on_a_real_run(result):
    """The verdicts whose readings were re-examined, on this run's numbers."""
    for model in ("paper", "fe"):
        # U1 in both readings: the bounce stays, the bending does not (the bars raise it)
        assert result.verdict("U1", model, "bounce").part("bounce_unchanged").passed is True
        assert result.verdict("U1", model, "bounce_and_bending").part("resonances_unchanged").passed is False
    # F11cd: the article prints its own Table 3 cell as 13.51 (text) and 13.52 Hz; the model matches the table
    p = result.verdict("F11cd", "paper").part("printed_peak")
    assert p.cases == {FIG11C_PEAK.id: False, "table3:kz=1e+10,K=inf": True} and p.passed is True
    assert "disagreement within the article" in p.note
    # F13: of the four printed ends only (K = 5, 5.28 m) fails, and only it is listed as failing
    assert result.verdict("F13", "paper").part("printed_ends").failing == ("bar_length:K=5,l=5.28",)
    # F11ab in the converged model: one peak between 10 and 20 Hz, so "both lower" cannot pass
    fe = result.verdict("F11ab", "fe")
    assert all(len(v) == 1 for v in fe.part("two_peaks").numbers["peaks_hz"].values())
    assert fe.part("both_lower").passed is False and fe.part("bars_more").passed is False
    # (e) in the converged model: nothing to stop, so not fully judged rather than "holds"
    e = result.verdict("(e)", "fe")
    assert e.part("stops_raising").passed is None and e.verdict == NOT_FULLY_JUDGED
    # (c) on the bars' resonances: in the converged model the stiffest fastening leaves the bars'
    # middle many times the carbody's at the bars' flexural mode, in the band
    f, ratio = result.verdict("(c)", "fe").part("stiff_cut").numbers["largest_ratio"]["kz=1e+11"]
    flexural = result.data["fe"].fastening(1e11).bars_flexural
    assert f == pytest.approx(flexural.damped_frequency_hz, rel=1e-3) and ratio > 10
    assert result.verdict("(c)", "paper").part("stiff_cut").passed is True
    # A1 and F12c are judged in both models
    for i in ("A1", "F12c"):
        assert result.verdict(i, "paper").verdict == HOLDS
        assert result.verdict(i, "fe").verdict != HOLDS


# Apostol, Mazilu & Dumitriu 2025, Table 3 (damped carbody bending peak [Hz], printed to 0.01 Hz).
# Tolerance: half a unit of the last printed digit.
def test_table3_cells_at_their_printed_precision(result):
    # The article reads its Table 3 along the carbody-bending branch (the rows' branch columns).
    rows = {(r["vertical_stiffness"], r["K"]): r["branch_peak_frequency_hz"] for r in result.runs["paper"]["table3"]}
    unexplained = {(1e9, math.inf), (1e9, 5.0), (1e9, 1.0), (1e10, 5.0)}
    for pub in TABLE3:
        key = (pub.parameters["vertical_stiffness"], pub.parameters["K"])
        if key in TABLE3_NOTES or key in unexplained:
            continue
        assert rows[key] == pytest.approx(pub.value, abs=pub.tolerance_hz), key
    # Mixed carbody bending and bars' bounce: the article's 12.20 Hz is the lower peak, the one on the
    # carbody-bending branch followed along K (TABLE3_NOTES); the table holds the tracked branch's peak.
    assert rows[(1e8, math.inf)] == pytest.approx(12.20, abs=0.005)
    # Printed 10.07; the article's model gives 10.70: the two digits swapped (TABLE3_NOTES).
    assert rows[(1e8, 2.0)] == pytest.approx(10.70, abs=0.005)
    # Beyond the printed precision by 0.005–0.014 Hz, not explained (report notes say so, with the
    # read-outs tried: test_no_read_out_reproduces_table3); they are certified maxima: a 0.1 mHz
    # scan around each finds no higher value.
    for key in unexplained:
        v = update_vehicle(
            reference_vehicle(), {"fastening.vertical_stiffness": key[0], "fastening.longitudinal_factor": key[1]}
        )
        s = ModelChoice().build(v, "beam")
        f = rows[key] + np.arange(-0.05, 0.05, 1e-4)
        h = np.abs(frequency_response(s, np.r_[f, rows[key]], ["carbody centre"]).values[:, 0])
        assert h[-1] >= h[:-1].max() * (1 - 1e-12)  # the grid holds the peak itself, to rounding
        printed = next(p.value for p in TABLE3 if p.parameters == {"vertical_stiffness": key[0], "K": key[1]})
        assert abs(rows[key] - printed) < 0.02


# Table 3 read-outs: how the article may have obtained its numbers, each tried on all 20 cells.
def _cell_system(key):
    v = with_fastening(reference_vehicle(), vertical_stiffness=key[0], longitudinal_factor=key[1])
    return v, ModelChoice().build(v, "beam")


def _printed(read_out, value) -> Decimal:
    """``value`` [Hz] as printed to 0.01 Hz, in decimal arithmetic (a second method to the code's).

    The value is first written to 1 nHz, as text: a grid read-out is ``start + n step`` with
    ``start`` and ``step`` exact in 5 decimals, which binary floating point holds only to about
    1e-14 Hz (12.205 may be 12.204999999999998), and the grid means the decimal.  That text is
    then rounded half up or cut to two decimals, as the read-out says it was printed.
    """
    rounding = ROUND_HALF_UP if read_out["printing"] == "rounded" else ROUND_DOWN
    return Decimal(f"{value:.9f}").quantize(Decimal("0.01"), rounding=rounding)


def _symmetric_set(v, key, constants=None):
    """M, C, K, f0, f1 and the carbody-centre row of the symmetric set of docs/model.md (4 DOF)."""
    lam = free_free_roots(1)[0]
    cb, br, sus = v.carbody, v.bars, v.suspension
    l1, _ = v.support_positions
    ic, ib = modal_integrals(lam, cb.length), modal_integrals(lam, br.length)
    c = {
        "carbody modal mass": cb.mass / cb.length * ic["Y2"],
        "carbody modal stiffness": cb.bending_stiffness * ic["Ypp2"],
        "bar mass": br.mass,
        "bar axial stiffness": br.axial_stiffness,
        "bar modal mass": br.mass / br.length * ib["Y2"],
        "bar modal stiffness": br.youngs_modulus * br.second_moment * ib["Ypp2"],
    }
    c["carbody modal damping"] = cb.material_damping * c["carbody modal stiffness"]
    c["bar modal damping"] = br.material_damping * c["bar modal stiffness"]
    c.update(constants or {})
    kz, factor = key
    kt = kz * (v.fastening.width_ratio * br.diameter) ** 2 / 12
    ke = c["bar axial stiffness"] * (1 if math.isinf(factor) else factor / (factor + 2))
    e, b = mode_shape(lam, cb.length, sus.position_1), mode_shape(lam, cb.length, l1)
    bp = mode_shape(lam, cb.length, l1, 1)
    g, gp = mode_shape(lam, br.length, 0.0), mode_shape(lam, br.length, 0.0, 1)
    kzc, czc, h = sus.vertical_stiffness / 2, sus.vertical_damping / 2, br.lever_arm
    m = np.diag([cb.mass, c["carbody modal mass"], 2 * c["bar mass"], 2 * c["bar modal mass"]])
    k = np.array(
        [
            [4 * (kzc + kz), 4 * (e * kzc + b * kz), -4 * kz, -4 * g * kz],
            [
                0,
                c["carbody modal stiffness"]
                + 4 * e * e * kzc
                + 4 * b * b * kz
                + 4 * bp * bp * kt
                + 8 * bp * bp * h * h * ke,
                -4 * b * kz,
                -4 * (b * g * kz - bp * gp * kt),
            ],
            [0, 0, 4 * kz, 4 * g * kz],
            [0, 0, 0, 2 * c["bar modal stiffness"] + 4 * g * g * kz + 4 * gp * gp * kt],
        ]
    )
    k = np.triu(k) + np.triu(k, 1).T
    cc = np.zeros((4, 4))
    cc[0, 0], cc[0, 1], cc[1, 1] = 4 * czc, 4 * e * czc, c["carbody modal damping"] + 4 * e * e * czc
    cc[1, 0], cc[3, 3] = cc[0, 1], 2 * c["bar modal damping"]
    f0, f1 = np.array([4 * kzc, 4 * e * kzc, 0, 0]), np.array([4 * czc, 4 * e * czc, 0, 0])
    return m, cc, k, f0, f1, np.array([1, mode_shape(lam, cb.length, cb.length / 2), 0, 0]), c


def _peak_4dof(v, key, near, constants=None, hysteretic=False):
    m, c, k, f0, f1, row, p = _symmetric_set(v, key, constants)
    d = np.zeros((4, 4))
    if hysteretic:  # the beams' modal damping as loss factors at their own free bending frequencies
        for i, (beam, n) in ((1, ("carbody", 1)), (3, ("bar", 2))):
            cm = n * p[f"{beam} modal damping"]
            d[i, i] = cm * math.sqrt(p[f"{beam} modal stiffness"] / p[f"{beam} modal mass"])
            c[i, i] -= cm
    f = near + np.arange(-0.02, 0.02, 1e-5)
    w = 2 * np.pi * f[:, None, None]
    q = np.linalg.solve(k + 1j * w * c + 1j * d - w**2 * m, (f0 + 1j * w[..., 0] * f1)[..., None])[..., 0]
    return f[np.argmax(np.abs(q @ row))]


def test_no_read_out_reproduces_table3(result):
    """The claim of the report and of docs/article.md: no read-out tried reproduces all 20 cells."""
    read_outs = result.data["paper"].read_outs
    printed = {(p.parameters["vertical_stiffness"], p.parameters["K"]): p.value for p in TABLE3} | TABLE3_SWAPPED
    assert len(read_outs) == 12 + len(GRID_STEPS_HZ)
    for r in read_outs:
        assert set(r["values"]) == set(printed)
        shown = {key: _printed(r, v) for key, v in r["values"].items()}
        ok = [key for key in printed if shown[key] == Decimal(repr(printed[key]))]
        assert r["reproduced"] == len(ok) < 20, r["read_out"]
        misfit = abs(shown[r["worst_cell"]] - Decimal(repr(printed[r["worst_cell"]])))
        assert float(misfit) == pytest.approx(r["worst_misfit"], abs=1e-9)
        assert r["worst_misfit"] >= 0.01 - 1e-9
    # The exact read-out is the table itself: the 16 cells that reproduce and the 4 that do not.
    exact = read_outs[0]
    assert exact["values"] == {
        (r["vertical_stiffness"], r["K"]): r["branch_peak_frequency_hz"] for r in result.runs["paper"]["table3"]
    }
    assert exact["reproduced"] == 16
    # The notes of the four cells beyond the printed precision that nothing explains
    # (test_table3_cells_at_their_printed_precision), and only theirs, say that no read-out
    # reproduces all 20 cells; each of them is beyond the precision (Comparison.within).
    table3 = [c for c in result.comparisons if c.model == "paper" and c.source == "Table 3"]
    said = {c.id for c in table3 if f"None of {len(read_outs)} read-outs" in c.note}
    unexplained = {(1e9, math.inf), (1e9, 5.0), (1e9, 1.0), (1e10, 5.0)}
    assert said == {f"table3:kz={k:g},K={factor:g}" for k, factor in unexplained}
    assert said <= {c.id for c in table3 if c.within is False}


def test_table3_read_out_values_by_a_second_method(result):
    by = {r["read_out"].split(" (")[0]: r for r in result.data["paper"].read_outs}
    for key in [(1e8, math.inf), (1e9, math.inf), (1e10, 5.0), (1e11, 0.5)]:
        v, s = _cell_system(key)
        # Natural frequencies: eigenvalues of the first-order form and of (K, M), nearest the branch's peak.
        n = s.n_dof
        a = np.block(
            [
                [np.zeros((n, n)), np.eye(n)],
                [-np.linalg.solve(s.mass, s.stiffness), -np.linalg.solve(s.mass, s.damping)],
            ]
        )
        poles = eig(a, right=False)
        damped = by["damped natural frequency of the branch's mode"]["values"][key]
        assert np.min(np.abs(poles.imag / (2 * np.pi) - damped)) < 1e-7
        undamped = by["undamped natural frequency of the branch's mode"]["values"][key]
        assert np.min(np.abs(np.sqrt(eigh(s.stiffness, s.mass, eigvals_only=True)) / (2 * np.pi) - undamped)) < 1e-7
        # Peaks of other FRFs: no higher value on a 0.1 mHz scan around them (library FRFs, as a user gets them).
        for name, kw in [
            ("peak of the velocity FRF ω|H_c|", {"quantity": "velocity"}),
            ("peak of the acceleration FRF ω²|H_c|", {"quantity": "acceleration"}),
            ("peak of the bars' middle FRF |H(l/2)|", {"points": ["bars middle"]}),
            (
                "peak of the carbody centre per unit force there",
                {"excitation": s.force_excitation([s.points["carbody centre"]])},
            ),
        ]:
            peak = by[name]["values"][key]
            f = np.r_[peak + np.arange(-0.02, 0.02, 1e-4), peak]
            h = np.abs(frequency_response(s, f, **({"points": ["carbody centre"]} | kw)).values[:, 0])
            assert h[-1] >= h[:-1].max() * (1 - 1e-12), (name, key)
        # Grids: a grid point, the highest of its neighbours.
        for step in GRID_STEPS_HZ:
            r = next(r for r in by.values() if r["read_out"].startswith(f"|H_c(l_c/2)| on a {step:g} Hz grid"))
            start = float(r["read_out"].split(": ")[1].split(" Hz")[0])
            g = r["values"][key]
            assert abs((g - start) / step - round((g - start) / step)) < 1e-6
            h = np.abs(frequency_response(s, [g - step, g, g + step]).values[:, 0])
            assert h[1] >= h[[0, 2]].max()
        # Printed inputs and hysteretic damping: the 4-DOF symmetric set of docs/model.md, solved directly.
        near = by["exact peak of |H_c(l_c/2)|"]["values"][key]
        assert _peak_4dof(v, key, near) == pytest.approx(near, abs=2e-5)
        got = by["the article's printed modal constants, bar mass and E A / l as inputs"]["values"][key]
        assert _peak_4dof(v, key, near, PRINTED_CONSTANTS) == pytest.approx(got, abs=2e-5)
        got = by["hysteretic damping of the beams"]["values"][key]
        assert _peak_4dof(v, key, near, hysteretic=True) == pytest.approx(got, abs=2e-5)


def test_article_damping_constants_are_loss_factors():
    """The hysteretic read-out's loss factors: the article's c ω/k at each beam's own bending frequency."""
    p = PRINTED_CONSTANTS
    carbody = p["carbody modal damping"] * math.sqrt(p["carbody modal stiffness"] / p["carbody modal mass"])
    bar = p["bar modal damping"] * math.sqrt(p["bar modal stiffness"] / p["bar modal mass"])
    assert carbody / p["carbody modal stiffness"] == pytest.approx(0.030, abs=5e-5)
    assert bar / p["bar modal stiffness"] == pytest.approx(0.005, abs=5e-5)


def test_no_fine_grid_prints_the_cell_13_21():
    """(1 GN/m, K = inf), printed 13.21 Hz: on no grid finer than 0.018 Hz does the grid maximum print so."""
    _, s = _cell_system((1e9, math.inf))
    peak = carbody_bending_peak(s).frequency_hz  # 13.1957 Hz, the carbody bending's own peak here
    assert 13.195 < peak < 13.20
    for step in np.linspace(0.001, 0.018, 35):
        starts = step * np.arange(GRID_STARTS) / GRID_STARTS
        f = starts[:, None] + step * (np.floor((peak - starts) / step)[:, None] + np.arange(-3, 5))
        h = np.abs(frequency_response(s, f.ravel(), method="modal").values[:, 0]).reshape(f.shape)
        best = f[np.arange(len(starts)), np.argmax(h, axis=1)]
        assert np.all(np.floor(best * 100 + 0.5 + 1e-9) / 100 <= 13.20), step


def _script(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "docs" / f"{name}.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    return script


def test_docs_table_of_read_outs_is_the_computed_one(result):
    script = _script("table3_read_outs")
    page = (ROOT / "docs" / "article.md").read_text(encoding="utf-8")
    assert script.block(page) == script.table(result.data["paper"].read_outs)


def test_docs_claims_block_is_the_claims_file():
    script = _script("article_claims")
    page = (ROOT / "docs" / "article.md").read_text(encoding="utf-8")
    assert script.block(page) == script.text(), "run python docs/article_claims.py --write"
    claims = load_claims()
    for i in claims:  # every statement, reading and defence is on the page
        assert claims[i].statement in page and all(r.why in page for r in claims[i].readings)


def test_fastening_series_carbody_bending_is_the_tracked_branch(result):
    """The series' carbody-bending branch at 100 MN/m, K = inf, is Table 3's cell, reached along k_z."""
    for model in ("paper", "fe"):
        run = result.data[model]
        # two continuations, along k_z (the series) and along K (Table 3), end on the same branch
        assert run.fastening(1e8).branch_peak_hz == pytest.approx(
            run.cell(1e8, math.inf).branch_peak_frequency_hz, rel=1e-9
        )
        # and both name the same carbody bending by character; at fe the study's continuation runs on
        # the Craig–Bampton reduction of the mesh, the series' identity on the mesh itself: they agree
        # to the reduction's accuracy (2e-4, as in tests/test_track_designs.py)
        assert run.fastening(1e8).carbody_bending.peak_frequency_hz == pytest.approx(
            run.cell(1e8, math.inf).peak_frequency_hz, rel=1e-9 if model == "paper" else 2e-4
        )
    paper = result.data["paper"].fastening(1e8)
    # In the article's model that branch is the lower of the veering pair (Table 3: 12.20 Hz, printed
    # to 0.01 Hz); the mode with the largest carbody-bending share is the other, more than 2 Hz higher.
    assert paper.branch_peak_hz == pytest.approx(12.20, abs=0.005)
    assert paper.carbody_bending.frequency_hz > paper.branch_frequency_hz + 2.0
    assert paper.branch_share < 0.5 < paper.carbody_bending.share
    assert result.data["paper"].cell(1e8, math.inf).follows == "character"


def test_bar_length_end_values(result):
    rows = {(r["K"], r["bar_length"]): r["peak_frequency_hz"] for r in result.runs["paper"]["bar_length"]}
    # The text with Fig. 13: 11.04 → 11.84 Hz (K = 2), 12.16 → 13.14 Hz (K = 5), 0.01 Hz printed.
    for pub in BAR_LENGTH_ENDS:
        key = (pub.parameters["K"], pub.parameters["bar_length"])
        if key == (5.0, 5.28):  # the Table 3 cell (10 GN/m, K = 5), beyond precision as there
            continue
        assert rows[key] == pytest.approx(pub.value, abs=pub.tolerance_hz)


def test_comparisons_flag_and_explain_every_mismatch(result):
    for c in result.comparisons:
        if c.model == "paper":
            # Within the printed precision: the computed value lies within half a unit of the
            # article's last printed digit of the printed value (or of the bracket's ends), here
            # in exact decimal arithmetic on the two numbers written to 1 nHz.
            half = Decimal(5).scaleb(-c.decimals - 1)
            low, high = c.article if isinstance(c.article, tuple) else (c.article, c.article)
            computed = Decimal(f"{c.computed:.9f}")
            assert c.within is (Decimal(repr(low)) - half <= computed <= Decimal(repr(high)) + half), c
            if not c.within:
                assert c.note, c
    paper = [c for c in result.comparisons if c.model == "paper"]
    # 8 natural frequencies, 2 brackets, 20 Table 3 cells, 4 length ends, 13.51 Hz and 14.05 Hz.
    assert len(paper) == 36
    ids = [c.id for c in paper]
    assert len(set(ids)) == 36 and ids == [c.id for c in result.comparisons if c.model == "fe"]
    assert result.comparison(FIG11C_SPRING.id, "paper").computed == result.data["paper"].spring.peak_hz


def test_verdicts_follow_the_study_tables(result):
    """Re-derive decisive parts from the tables themselves."""
    for model in ("paper", "fe"):
        t3 = result.runs[model]["table3"]
        falls = all(
            all(np.diff([r["peak_frequency_hz"] for r in t3 if r["vertical_stiffness"] == k]) < 0)
            for k in {r["vertical_stiffness"] for r in t3}
        )
        assert result.verdict("F12", model).part("bending_falls").passed is falls
        assert result.verdict("(e)", model).part("falls").passed is falls
        bl = result.runs[model]["bar_length"]
        rises = all(all(np.diff([r["peak_frequency_hz"] for r in bl if r["K"] == k]) > 0) for k in (2.0, 5.0))
        assert result.verdict("(f)", model).part("raises").passed is rises
        assert result.verdict("F13", model).part("bending_rises").passed is rises
        assert result.verdict("A1", model).part("raises").passed is rises
        # F6 printed parts = the comparisons of the same numbers
        within = {c.id: c.within for c in result.comparisons if c.model == model}
        want = within["natural:no_bars:carbody_bounce"] and within["natural:no_bars:carbody_bending"]
        assert result.verdict("F6", model).part("printed_no_bars").passed is want


def test_octave_rule_judged_on_the_bars_flexural_mode(result):
    for model in ("paper", "fe"):
        rows = result.data[model].bar_length
        forbidden = [r for r in rows if r.free_free_bars_bending_hz < 2 * r.carbody_bending.frequency_hz]
        ok = all(r.bars_flexural.frequency_hz >= 2 * r.carbody_bending.frequency_hz for r in forbidden)
        # not judged where a forbidden length has no flexural mode between supports
        judged = forbidden and all(r.bars_flexural.found for r in forbidden)
        assert result.verdict("U2", model).part("octave_not_needed").passed is (ok if judged else None)


def test_bars_between_supports_bending_limits():
    """Weakly held bars: their free–free bending (analytic, ~28.08 Hz for the reference bars);
    stiffly held bars in the converged model: near the clamped–clamped frequency, which for a
    uniform beam equals the free–free one (the same roots of cos λ cosh λ = 1)."""
    v = reference_vehicle()
    br = v.bars
    f_ff = 4.730041**2 / br.length**2 * math.sqrt(br.youngs_modulus * br.second_moment / (br.mass / br.length))
    f_ff /= 2 * math.pi
    weak = ModelChoice("fe").build(
        with_fastening(v, vertical_stiffness=1e4, longitudinal_factor=math.inf), "beam", False
    )
    # The springs add 4 γ² k_z / (2 k_m) = 2.7e-3 to the modal stiffness (γ = −2.0356, k_m = 30.33 MN/m,
    # k_z = 10 kN/m): +1.4e-3 in frequency; 5e-3 leaves room for the FE mesh.
    assert bars_between_supports_bending(weak) == pytest.approx(f_ff, rel=5e-3)
    stiff = ModelChoice("fe").build(
        with_fastening(v, vertical_stiffness=1e12, longitudinal_factor=math.inf), "beam", False
    )
    # the carbody under the supports is not rigid, so only the order of magnitude is fixed
    assert 0.8 * f_ff < bars_between_supports_bending(stiff) < 1.2 * f_ff


# The report: one screen first, every number quoted once ---------------------------------------------
_NUMBER = re.compile(r"[+−-]?\d+(?:\.\d+)?(?= ?(?:Hz|%))")


def check_quotes(summary, claims) -> None:
    """Raise AssertionError where the summary quotes one quantity with two values, a relative
    difference that is not the one between the values quoted beside it, or a number in Hz or % that
    no quote accounts for."""
    printed = {}
    for q in summary.quotes:
        (number,) = _NUMBER.findall(q.text) or [q.text]  # a count is printed bare
        x = float(number.replace("−", "-"))
        decimals = len(number.split(".")[1]) if "." in number else 0
        if "/" in q.key:  # a relative difference "b/a" [%]
            continue
        if q.key in printed:
            y, d = printed[q.key]
            assert abs(x - y) <= 0.5 * 10.0 ** -min(d, decimals) + 1e-12, f"{q.key} quoted as {y} and {x}"
        printed[q.key] = (x, decimals)
    for q in summary.quotes:
        if "/" not in q.key:
            continue
        b, a = q.key.split("/")
        (xb, db), (xa, da) = printed[b], printed[a]
        pct = float(_NUMBER.findall(q.text)[0].replace("−", "-"))
        # the quoted values are rounded: their relative difference is known to this much, and the
        # percentage itself to half a unit
        slack = 100 * (xb / xa) * (0.5 * 10.0**-db / xb + 0.5 * 10.0**-da / xa) + 0.5
        assert abs(pct - 100 * (xb / xa - 1)) <= slack, f"{q.text} is not {xb} against {xa}"
    text = summary.text
    for c in claims:
        text = text.replace(claims[c].title, "")
    for q in summary.quotes:
        assert q.text in text, f"quote {q.text!r} ({q.key}) is not where the summary says"
        text = text.replace(q.text, "", 1)
    stray = _NUMBER.findall(text)
    assert not stray, f"numbers in the summary that no quote accounts for: {stray}"


def test_the_report_opens_with_one_screen_that_contradicts_nothing(result):
    from antibend.output.report import SUMMARY_LINES, report_markdown, report_summary

    summary = report_summary(result)
    text = report_markdown(result)
    head = text.split("\n---\n")[0].splitlines()
    assert len(head) <= SUMMARY_LINES and "## Summary" in head
    assert summary.text in text and text.index(summary.text) < text.index("## The article's statements, judged")
    for v in result.verdicts:  # the verdict table: every claim and reading, in both models
        assert f"| {v.name} | {v.title} |" in summary.text
    assert "**What does not, and why.**" in summary.text and "over-stiff" in summary.text
    check_quotes(summary, result.claims)
    keys = {q.key for q in summary.quotes}
    assert {"paper:table3:kz=1e+10,K=inf", "fe:table3:kz=1e+10,K=inf"} <= keys
    # one direction only, the detail tables': the converged model against the article's
    assert "paper:table3:kz=1e+10,K=inf/fe:table3:kz=1e+10,K=inf" not in keys
    (pct,) = [q for q in summary.quotes if q.key == "fe:table3:kz=1e+10,K=inf/paper:table3:kz=1e+10,K=inf"]
    row = next(line for line in text.splitlines() if line.startswith("| 1e+10 | inf |"))
    header = next(line for line in text.splitlines() if line.startswith("| k_z [N/m] | K |"))
    column = [c.strip() for c in header.split("|")].index("vs article's model")
    detail = float(row.split("|")[column].strip().rstrip("%"))  # the Table 3 detail's "vs article's model" [%]
    assert abs(float(pct.text.replace("−", "-").removesuffix(" %")) - detail) <= 0.5 + 0.005
    # the quoted values are this run's
    for q in summary.quotes:
        model, _, id = q.key.partition(":")
        if model in ("paper", "fe") and id in {c.id for c in result.comparisons}:
            assert q.value == result.comparison(id, model).computed


def test_the_quote_check_can_fail():
    from antibend.output.report import Quote, Summary

    claims = load_claims()
    ok = Summary(
        ("9.40 Hz against 12.00 Hz (−22 %)",),
        (Quote("a", 9.4, "9.40 Hz"), Quote("b", 12.0, "12.00 Hz"), Quote("a/b", -0.217, "−22 %")),
    )
    check_quotes(ok, claims)
    two_values = Summary(("9.40 Hz, later 12.00 Hz",), (Quote("a", 9.4, "9.40 Hz"), Quote("a", 12.0, "12.00 Hz")))
    with pytest.raises(AssertionError, match="quoted as"):
        check_quotes(two_values, claims)
    wrong_pct = Summary(
        ("9.40 Hz against 12.00 Hz (−8 %)",),
        (Quote("a", 9.4, "9.40 Hz"), Quote("b", 12.0, "12.00 Hz"), Quote("a/b", -0.08, "−8 %")),
    )
    with pytest.raises(AssertionError, match="is not"):
        check_quotes(wrong_pct, claims)
    stray = Summary(
        ("9.40 Hz against 12.00 Hz, that is −8 %",), (Quote("a", 9.4, "9.40 Hz"), Quote("b", 12.0, "12.00 Hz"))
    )
    with pytest.raises(AssertionError, match="no quote accounts for"):
        check_quotes(stray, claims)


def test_report_lists_only_the_failing_cases_and_says_not_judged(result):
    from antibend.output.report import report_markdown

    text = report_markdown(result)
    f13 = text[text.index("### F13") : text.index("### A1")]
    (line,) = [x for x in f13.splitlines() if "printed end values" in x and "article's model" not in x][:1]
    fails, _, passes = line.partition("; passes for ")
    assert "12.1682 against 12.16 Hz" in fails and "11.04 Hz" not in fails and "11.04 Hz" in passes
    e = text[text.index("### (e)") : text.index("### (f)")]
    assert "converged FE model: not fully judged" in e and "**not judged**" in e


def test_modified_vehicle_is_not_compared_with_the_article():
    v = update_vehicle(reference_vehicle(), {"bars.length": 6.08})
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        res = judge_all(v, {"paper": run_studies(v, ModelChoice())})
    assert res.changes == {"bars.length": (6.08, 5.28)}
    assert all(c.within is None for c in res.comparisons)
    assert "modified" in res.vehicle_summary
    # a printed number that cannot be judged leaves its part not judged, and its claim not "holds"
    f6 = res.verdict("F6", "paper")
    assert f6.part("printed_no_bars").passed is None and f6.verdict == NOT_FULLY_JUDGED
    from antibend.output.report import report_json, report_markdown

    doc = report_json(res)
    assert doc["vehicle"]["changed"] == {"bars.length": [6.08, 5.28]}
    assert {c["within_precision"] for c in doc["comparisons"]} == {None}  # none judged, in the record too
    text = report_markdown(res)
    assert "n/a (reference vehicle's number)" in text and "| no |" not in text  # and none shown as failing


def test_the_result_protocol(result, tmp_path):
    """Tables, labelled arrays, a figure and a short repr: the same numbers as the result's own."""
    import xarray as xr
    from matplotlib.figure import Figure

    from antibend.parameters import ParameterError, vehicle_summary

    fids = [m.fidelity for m in result.models]
    assert fids == ["paper", "fe"]
    frame = result.to_pandas()
    assert list(frame.columns) == [
        "identifier",
        "reading_id",
        "model",
        "verdict",
        "parts_passed",
        "parts_failed",
        "parts",
        "reading",
    ]
    assert list(zip(frame["identifier"], frame["model"], frame["verdict"])) == [
        (v.identifier, v.model, v.verdict) for v in result.verdicts
    ]
    assert frame.attrs["vehicle"] == vehicle_summary(result.vehicle)
    comparisons = result.comparisons_to_pandas()
    assert list(comparisons["computed"]) == [c.computed for c in result.comparisons]
    assert comparisons.attrs["model"] == frame.attrs["model"]

    ds = result.to_xarray()
    assert ds["computed"].dims == ("number", "model") and ds["verdict"].dims == ("claim", "model")
    assert list(ds["model"].values) == fids
    assert all("units" in ds[name].attrs for name in ds.data_vars)
    assert ds.attrs["vehicle"] == vehicle_summary(result.vehicle)
    assert all(isinstance(ds.attrs[k], str) for k in ("vehicle", "model", "models", "judged", "changes"))
    for m in result.models:
        assert m.description in ds.attrs["model"]
    for c in result.comparisons:
        cell = ds.sel(number=c.id, model=c.model)
        assert cell["computed"] == c.computed and cell["difference"] == c.difference
        assert int(cell["within_precision"]) == {True: 1, False: 0, None: -1}[c.within]
        assert str(cell["note"].values) == c.note and str(cell["quantity"].values) == c.quantity
        low, high = c.article if isinstance(c.article, tuple) else (c.article, c.article)
        assert (cell["article_low"], cell["article_high"]) == (low, high)
        assert np.isnan(cell["article"]) if isinstance(c.article, tuple) else cell["article"] == c.article
    assert ds.sizes["claim"] * len(fids) == len(result.verdicts)
    for v in result.verdicts:
        key = v.identifier if len(result.claims[v.identifier].readings) == 1 else f"{v.identifier}:{v.reading_id}"
        cell = ds.sel(claim=key, model=v.model)
        assert str(cell["verdict"].values) == v.verdict and str(cell["reading_id"].values) == v.reading_id
        assert int(cell["parts"]) == len(v.parts)
        assert int(cell["parts_passed"]) == sum(p.passed is True for p in v.parts)
    assert ds.sel(claim="U1:bounce", model="paper")["verdict"] == result.verdict("U1", "paper", "bounce").verdict
    ds.to_netcdf(tmp_path / "reproduce.nc", engine="scipy")
    with xr.open_dataset(tmp_path / "reproduce.nc", engine="scipy") as back:
        xr.testing.assert_equal(back.load(), ds)
        assert back.attrs == ds.attrs

    fig = result.plot()
    assert isinstance(fig, Figure) and fig.axes[0].lines
    assert result.plot("fig06").get_suptitle().startswith("Fig. 6")
    with pytest.raises(ParameterError, match="figure"):
        result.plot("fig99")
    text = repr(result)
    within = sum(c.within is True for c in result.comparisons if c.model == "paper")
    assert len(text) < 400 and text.count("\n") == 0 and f"paper {within}/{ds.sizes['number']}" in text
