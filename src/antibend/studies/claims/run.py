"""The numbers the article's statements are judged on, for one model: :class:`ArticleRun`.

:func:`article_run` computes them from one model's
:func:`~antibend.studies.article.run_studies` output; every verdict function
(:mod:`antibend.studies.claims.registry`) is a function of an :class:`ArticleRun` alone, so
it can be tried on hand-made numbers.  Every mode is read through an
:class:`~antibend.studies.claims.identity.IdentifiedMode`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from antibend.analysis.frf import frequency_response
from antibend.analysis.modes import natural_modes
from antibend.analysis.peaks import carbody_bending_peak, response_peaks
from antibend.analysis.results import ModeNotFound, Modes, Peak
from antibend.analysis.sweep.grid import GridAxis
from antibend.analysis.tracking import track_branches
from antibend.model.arrangements import ModelChoice
from antibend.model.system import System
from antibend.parameters import Vehicle, vehicle_changes
from antibend.studies.article import (
    BAR_LENGTH_FACTORS,
    BAR_LENGTH_FASTENING,
    BAR_LENGTHS,
    LONGITUDINAL_FACTORS,
    STIFF_FASTENINGS,
    WEAK_FASTENINGS,
    fastening_branch,
    with_bar_length,
    with_fastening,
)

from .data import load_claims
from .identity import IdentifiedMode, bars_flexural, bars_modes, by_character
from .numbers import compare_numbers
from .readouts import table3_read_outs
from .results import Comparison

__all__ = [
    "ArticleRun",
    "BarsResonance",
    "FasteningCase",
    "FourthResonance",
    "LengthCase",
    "ReferenceCase",
    "Resonance",
    "Table3Cell",
    "article_run",
]

_NAN = float("nan")


@dataclass(frozen=True)
class Resonance:
    """A peak of a damped FRF that belongs to a mode (it lies in the mode's half-power band).

    Attributes
    ----------
    frequency_hz : float
        Peak frequency [Hz].
    magnitude : float
        ``|H|`` there.
    band_hz : tuple of float
        The mode's half-power band ``f_d ∓ ζ f_n`` [Hz].
    """

    frequency_hz: float
    magnitude: float
    band_hz: tuple[float, float]

    def within(self, f_hz: float) -> bool:
        """Whether ``f_hz`` lies in :attr:`band_hz`.

        Parameters
        ----------
        f_hz : float
            A frequency [Hz].

        Returns
        -------
        bool
        """
        return bool(self.band_hz[0] <= f_hz <= self.band_hz[1])


@dataclass(frozen=True)
class BarsResonance:
    """One of the bars' resonances (a symmetric mode whose kinetic energy is mostly the bars').

    Attributes
    ----------
    frequency_hz : float
        Damped natural frequency [Hz].
    ratio : float
        ``|H(l/2)| / |H_c(l_c/2)|`` there [-].
    """

    frequency_hz: float
    ratio: float


@dataclass(frozen=True)
class ReferenceCase:
    """A reference case without bars as beams: no bars, or the spring model of the bars.

    Attributes
    ----------
    bars : str
        ``"none"`` or ``"spring"``.
    bounce_hz, pitch_hz, bending_hz : float
        Undamped carbody bounce, pitch and first bending frequencies [Hz].
    peak_hz, peak_magnitude : float
        The damped carbody bending peak of ``|H_c(l_c/2)|`` [Hz] and its magnitude.
    resonances : tuple of Resonance
        The resonance peaks of the damped ``|H_c(l_c/2)|`` in the article's band.
    """

    bars: str
    bounce_hz: float = _NAN
    pitch_hz: float = _NAN
    bending_hz: float = _NAN
    peak_hz: float = _NAN
    peak_magnitude: float = _NAN
    resonances: tuple[Resonance, ...] = ()


@dataclass(frozen=True)
class FasteningCase:
    """One vertical fastening stiffness of Figs. 7–11 (bars as beams, ``K = ∞``).

    Attributes
    ----------
    vertical_stiffness : float
        ``k_z`` [N/m].
    carbody_bounce_hz, carbody_pitch_hz : float
        Undamped carbody bounce and pitch [Hz].
    carbody_bending : IdentifiedMode
        The carbody bending (largest carbody-bending share), with its damped peak.
    branch_frequency_hz, branch_share, branch_peak_hz : float
        The carbody-bending branch of the series followed along ``k_z``
        (:func:`~antibend.studies.article.fastening_branch`): frequency [Hz], share [-], peak [Hz].
    bars_bounce, bars_bending, bars_flexural : IdentifiedMode
        The bars' bounce and bending (largest share of those characters) and their flexural
        mode between the supports (:func:`~antibend.studies.claims.identity.bars_flexural`).
    bars_modes_hz : tuple of float
        The bars' two lowest symmetric modes [Hz] (the undamped study's "bounce and bending").
    resonances_carbody, resonances_bars : int
        Resonances of the undamped ``|H_c(l_c/2)|`` and ``|H(l/2)|`` in the band.
    peaks_carbody, peaks_bars : tuple of Peak
        Every maximum of the damped ``|H_c(l_c/2)|`` and ``|H(l/2)|`` in the band.
    resonance_peaks_carbody : tuple of Resonance
        The maxima of the damped ``|H_c(l_c/2)|`` that lie in a symmetric mode's half-power band.
    ratio_at_bars_bounce, ratio_at_bars_bending, ratio_at_carbody_bending_peak : float
        ``|H(l/2)| / |H_c(l_c/2)|`` at the bars' bounce and bending (damped frequencies) and
        at the carbody bending peak [-].
    ratio_at_peaks : tuple of float
        The same ratio at each of ``peaks_carbody``.
    bars_resonances : tuple of BarsResonance
        The bars' resonances in the band, with the ratio at each.
    follow_deviation : float
        Largest ``|ratio − 1|`` up to the ``follow_up_to_hz`` threshold [-].
    ratio_rising : bool
        Whether the ratio rises strictly from ``more_from_hz`` to 0.9 times the carbody
        bending peak.
    """

    vertical_stiffness: float
    carbody_bounce_hz: float = _NAN
    carbody_pitch_hz: float = _NAN
    carbody_bending: IdentifiedMode = field(default_factory=IdentifiedMode)
    branch_frequency_hz: float = _NAN
    branch_share: float = _NAN
    branch_peak_hz: float = _NAN
    bars_bounce: IdentifiedMode = field(default_factory=IdentifiedMode)
    bars_bending: IdentifiedMode = field(default_factory=IdentifiedMode)
    bars_flexural: IdentifiedMode = field(default_factory=IdentifiedMode)
    bars_modes_hz: tuple[float, ...] = (_NAN, _NAN)
    resonances_carbody: int = 0
    resonances_bars: int = 0
    peaks_carbody: tuple[Peak, ...] = ()
    peaks_bars: tuple[Peak, ...] = ()
    resonance_peaks_carbody: tuple[Resonance, ...] = ()
    ratio_at_bars_bounce: float = _NAN
    ratio_at_bars_bending: float = _NAN
    ratio_at_carbody_bending_peak: float = _NAN
    ratio_at_peaks: tuple[float, ...] = ()
    bars_resonances: tuple[BarsResonance, ...] = ()
    follow_deviation: float = _NAN
    ratio_rising: bool = False


@dataclass(frozen=True)
class Table3Cell:
    """One cell of Table 3 (``k_z``, ``K``), as the longitudinal study gives it.

    Attributes
    ----------
    vertical_stiffness, K : float
        ``k_z`` [N/m] and ``K`` [-].
    peak_frequency_hz : float
        The study's carbody bending peak of ``|H_c(l_c/2)|`` [Hz] (the table's value).
    carbody_bending_share : float
        Carbody-bending share of that mode [-].
    other_peak_frequency_hz : float
        Where that mode is mixed, the other candidate's peak [Hz].
    mixed : bool
        Whether that mode is mixed (carbody-bending share at most one half).
    bars_bounce_branch_hz : float
        The bars' bounce followed along K from where it is least mixed (undamped frequency) [Hz].
    bars_bounce : IdentifiedMode
        The bars' bounce by character (largest bars-bounce share), undamped.
    branch_peak_frequency_hz : float
        The peak of the carbody-bending branch continued along K (the article's reading of its
        table through the veering) [Hz].
    follows : str
        How the branch stands to the carbody bending (:data:`~antibend.analysis.identity.FOLLOWS`).
    """

    vertical_stiffness: float
    K: float
    peak_frequency_hz: float = _NAN
    carbody_bending_share: float = _NAN
    other_peak_frequency_hz: float = _NAN
    mixed: bool = False
    bars_bounce_branch_hz: float = _NAN
    bars_bounce: IdentifiedMode = field(default_factory=IdentifiedMode)
    branch_peak_frequency_hz: float = _NAN
    follows: str = "branch"


@dataclass(frozen=True)
class LengthCase:
    """One case of the bar length study (``k_z`` = 10 GN/m, centred bars).

    Attributes
    ----------
    K, bar_length : float
        ``K`` [-] and the bar length [m].
    peak_frequency_hz : float
        The study's carbody bending peak [Hz].
    carbody_bending_share : float
        Carbody-bending share of the study's mode [-].
    mixed : bool
        Whether the study's mode is mixed.
    carbody_bending : IdentifiedMode
        The carbody bending by character (undamped).
    bars_bounce_branch_hz : float
        The bars' bounce followed along the length [Hz].
    bars_bounce, bars_flexural : IdentifiedMode
        The bars' bounce by character and their flexural mode between the supports (undamped).
    free_free_bars_bending_hz : float
        The bars' bending with no fastening at all (the octave rule's criterion) [Hz].
    branch_peak_frequency_hz : float
        The peak of the carbody-bending branch continued along the length [Hz].
    follows : str
        How the branch stands to the carbody bending (:data:`~antibend.analysis.identity.FOLLOWS`).
    """

    K: float
    bar_length: float
    peak_frequency_hz: float = _NAN
    carbody_bending_share: float = _NAN
    mixed: bool = False
    carbody_bending: IdentifiedMode = field(default_factory=IdentifiedMode)
    bars_bounce_branch_hz: float = _NAN
    bars_bounce: IdentifiedMode = field(default_factory=IdentifiedMode)
    bars_flexural: IdentifiedMode = field(default_factory=IdentifiedMode)
    free_free_bars_bending_hz: float = _NAN
    branch_peak_frequency_hz: float = _NAN
    follows: str = "branch"


@dataclass(frozen=True)
class FourthResonance:
    """The fourth resonance of the undamped ``|H_c(l_c/2)|`` at a weak fastening (Fig. 8).

    Attributes
    ----------
    vertical_stiffness : float
        ``k_z`` [N/m].
    pole_hz, gap_hz : float
        The pole [Hz] and its distance to the nearest zero [Hz].
    """

    vertical_stiffness: float
    pole_hz: float = _NAN
    gap_hz: float = _NAN


@dataclass(frozen=True)
class ArticleRun:
    """Every number the article's statements are judged on, in one model.

    Attributes
    ----------
    fidelity : str
        The model's fidelity (``"paper"``, ``"fe"``, …).
    reference : bool
        Whether the vehicle is the article's reference vehicle (printed numbers are judged).
    no_bars, spring : ReferenceCase
        The reference cases.
    fastenings : tuple of FasteningCase
        The eight fastenings of Figs. 7–11, weak then stiff.
    table3 : tuple of Table3Cell
        The 20 cells of Table 3.
    bar_length : tuple of LengthCase
        The ten cases of the length study.
    fourth_resonance : tuple of FourthResonance
        Fig. 8's two cases.
    comparisons : Mapping
        Comparison id → :class:`~antibend.studies.claims.Comparison` (this model's).
    read_outs : tuple of dict
        In the article's model on its reference vehicle,
        :func:`~antibend.studies.claims.table3_read_outs`; empty otherwise.
    model : ModelChoice or None
        The model.
    """

    fidelity: str
    reference: bool = True
    no_bars: ReferenceCase = field(default_factory=lambda: ReferenceCase("none"))
    spring: ReferenceCase = field(default_factory=lambda: ReferenceCase("spring"))
    fastenings: tuple[FasteningCase, ...] = ()
    table3: tuple[Table3Cell, ...] = ()
    bar_length: tuple[LengthCase, ...] = ()
    fourth_resonance: tuple[FourthResonance, ...] = ()
    comparisons: Mapping[str, Comparison] = field(default_factory=dict)
    read_outs: tuple = ()
    model: ModelChoice | None = None

    def fastening(self, vertical_stiffness: float) -> FasteningCase:
        """The case of ``k_z`` = ``vertical_stiffness`` [N/m].

        Parameters
        ----------
        vertical_stiffness : float
            ``k_z`` [N/m].

        Returns
        -------
        FasteningCase
        """
        return next(c for c in self.fastenings if c.vertical_stiffness == vertical_stiffness)

    def fastenings_in(self, stiffnesses) -> tuple[FasteningCase, ...]:
        """The cases of ``stiffnesses`` [N/m], in the run's order.

        Parameters
        ----------
        stiffnesses : sequence of float
            ``k_z`` values [N/m].

        Returns
        -------
        tuple of FasteningCase
        """
        return tuple(c for c in self.fastenings if c.vertical_stiffness in stiffnesses)

    def cell(self, vertical_stiffness: float, K: float) -> Table3Cell:
        """The Table 3 cell (``k_z`` [N/m], ``K`` [-]).

        Parameters
        ----------
        vertical_stiffness : float
            ``k_z`` [N/m].
        K : float
            Longitudinal factor [-].

        Returns
        -------
        Table3Cell
        """
        return next(c for c in self.table3 if c.vertical_stiffness == vertical_stiffness and c.K == K)

    def row(self, vertical_stiffness: float) -> tuple[Table3Cell, ...]:
        """The Table 3 row of ``k_z`` [N/m], ``K`` falling (∞ → 0.5).

        Parameters
        ----------
        vertical_stiffness : float
            ``k_z`` [N/m].

        Returns
        -------
        tuple of Table3Cell
        """
        return tuple(sorted((c for c in self.table3 if c.vertical_stiffness == vertical_stiffness), key=lambda c: -c.K))

    def lengths(self, K: float) -> tuple[LengthCase, ...]:
        """The length study at ``K``, lengths rising.

        Parameters
        ----------
        K : float
            Longitudinal factor [-].

        Returns
        -------
        tuple of LengthCase
        """
        return tuple(sorted((c for c in self.bar_length if c.K == K), key=lambda c: c.bar_length))


# Building an ArticleRun -----------------------------------------------------------------
def _freq(modes: Modes, label: str) -> float:
    return modes.frequency(label)


def _ratio(system: System, f_hz) -> np.ndarray:
    """``|H(l/2)| / |H_c(l_c/2)|`` at ``f_hz``."""
    r = frequency_response(system, np.atleast_1d(np.asarray(f_hz, float)), ["bars middle", "carbody centre"])
    return np.abs(r.values[:, 0]) / np.abs(r.values[:, 1])


def _bands(modes: Modes) -> list[tuple[float, float]]:
    """The half-power bands of the symmetric damped modes [Hz]."""
    return [
        IdentifiedMode(float(fn), float(fd), float(z) if math.isfinite(z) else 0.0).half_power_band_hz
        for fn, fd, z, sym in zip(
            modes.natural_frequency_hz, modes.damped_frequency_hz, modes.damping_ratio, modes.symmetry
        )
        if sym == "symmetric" and fd > 0
    ]


def _resonances(peaks, modes: Modes) -> tuple[Resonance, ...]:
    out = []
    for p in peaks:
        band = next((b for b in _bands(modes) if b[0] <= p.frequency_hz <= b[1]), None)
        if band is not None:
            out.append(Resonance(float(p.frequency_hz), float(p.magnitude), tuple(map(float, band))))
    return tuple(out)


def _with_peak(mode: IdentifiedMode, system: System, modes: Modes) -> IdentifiedMode:
    """``mode`` with its peak of ``|H_c(l_c/2)|`` (by index among ``modes``)."""
    i = int(np.argmin(np.abs(modes.natural_frequency_hz - mode.frequency_hz)))
    try:
        peak = carbody_bending_peak(system, i).frequency_hz
    except ModeNotFound:
        peak = _NAN
    return replace(mode, peak_frequency_hz=float(peak))


def _reference(model: ModelChoice, vehicle: Vehicle, bars: str, band) -> ReferenceCase:
    s = model.build(vehicle, bars)
    m = natural_modes(s.with_damping(False))
    p = carbody_bending_peak(s)
    md = natural_modes(s)
    return ReferenceCase(
        bars,
        _freq(m, "carbody bounce"),
        _freq(m, "carbody pitch"),
        _freq(m, "carbody bending"),
        float(p.frequency_hz),
        float(p.magnitude),
        _resonances(_peaks_in(s, "carbody centre", band), md),
    )


def _peaks_in(system, node: str, band) -> list:
    """The FRF peaks at ``node`` of ``system`` within ``band`` = (low, high) [Hz]."""
    return response_peaks(system, node, f_min=band[0], f_max=band[1])


def _fastening_case(model, vehicle, k, branch, values, band) -> FasteningCase:
    v = with_fastening(vehicle, vertical_stiffness=k, longitudinal_factor=math.inf)
    damped = model.build(v, "beam")
    undamped = damped.with_damping(False)
    md = natural_modes(damped)  # its undamped frequencies, shapes and labels are those of `undamped`
    b, i = branch
    bending = _with_peak(by_character(md, "carbody bending"), damped, md)
    bars_bounce, bars_bending = by_character(md, "bars bounce"), by_character(md, "bars bending")
    peaks_carbody = tuple(_peaks_in(damped, "carbody centre", band))
    bars_res = tuple(
        BarsResonance(float(fd), float(_ratio(damped, fd)[0]))
        for fd, sym, ke in zip(md.damped_frequency_hz, md.symmetry, md.kinetic_energy_fraction)
        if sym == "symmetric" and band[0] <= fd <= band[1] and ke.get("bars", 0.0) > 0.5
    )
    follow = _ratio(damped, np.geomspace(0.1, values["follow_up_to_hz"], 40))
    peak = bending.peak_frequency_hz
    more = _ratio(damped, np.linspace(values["more_from_hz"], 0.9 * peak, 20)) if math.isfinite(peak) else np.array([])

    def at(mode):
        return float(_ratio(damped, mode.damped_frequency_hz)[0]) if mode.found else _NAN

    return FasteningCase(
        vertical_stiffness=k,
        carbody_bounce_hz=_freq(md, "carbody bounce"),
        carbody_pitch_hz=_freq(md, "carbody pitch"),
        carbody_bending=bending,
        branch_frequency_hz=float(b.natural_frequency_hz[i]),
        branch_share=float(b.carbody_bending_share[i]),
        branch_peak_hz=float(b.peak_frequency_hz[i]),
        bars_bounce=bars_bounce,
        bars_bending=bars_bending,
        bars_flexural=bars_flexural(undamped, md),
        bars_modes_hz=bars_modes(md),
        resonances_carbody=len(_peaks_in(undamped, "carbody centre", band)),
        resonances_bars=len(_peaks_in(undamped, "bars middle", band)),
        peaks_carbody=peaks_carbody,
        peaks_bars=tuple(_peaks_in(damped, "bars middle", band)),
        resonance_peaks_carbody=_resonances(peaks_carbody, md),
        ratio_at_bars_bounce=at(bars_bounce),
        ratio_at_bars_bending=at(bars_bending),
        ratio_at_carbody_bending_peak=float(_ratio(damped, peak)[0]) if math.isfinite(peak) else _NAN,
        ratio_at_peaks=tuple(float(x) for x in _ratio(damped, [p.frequency_hz for p in peaks_carbody]))
        if peaks_carbody
        else (),
        bars_resonances=bars_res,
        follow_deviation=float(np.max(np.abs(follow - 1))),
        ratio_rising=bool(more.size and np.all(np.diff(more) > 0)),
    )


def _free_free_bars_bending(vehicle: Vehicle, model: ModelChoice) -> float:
    """The bars' bending with no fastening at all (the octave rule's criterion) [Hz]."""
    s = model.build(with_fastening(vehicle, vertical_stiffness=0.0, rotational_stiffness=None), "beam", False)
    return _freq(natural_modes(s), "bars bending")


def _bars_bounce_along(vehicle: Vehicle, key: str, values, across: str, others, model: ModelChoice) -> dict:
    """The bars' bounce followed as a branch along ``key`` at each of ``others`` (of ``across``).

    ``{(other, value): frequency [Hz]}``, the branch started where it is least mixed.
    """
    branches = track_branches(
        vehicle, key, values, [GridAxis(across, np.array(others))], model=model, start="bars bounce"
    )
    return {(o, float(x)): float(f) for o, b in zip(others, branches) for x, f in zip(b.values, b.natural_frequency_hz)}


def article_run(vehicle: Vehicle, studies: dict) -> ArticleRun:
    """The numbers the statements are judged on, for one model's :func:`run_studies` output.

    Parameters
    ----------
    vehicle : Vehicle
        Parameters of the run.
    studies : dict
        One model's :func:`~antibend.studies.article.run_studies` output (its ``model`` is the
        :class:`~antibend.model.arrangements.ModelChoice` the numbers are computed in).

    Returns
    -------
    ArticleRun
        The reference cases, the eight fastenings (the carbody bending of each read by
        character, the series' branch followed along ``k_z`` kept beside it), Table 3, the
        length study, Fig. 8's cases, every printed number beside the computed one and, in
        the article's model on its reference vehicle, the Table 3 read-outs
        (:func:`~antibend.studies.claims.table3_read_outs`).
    """
    model: ModelChoice = studies["model"]
    values = {name: t.value for name, t in load_claims().thresholds.items()}
    band = (values["band_low_hz"], values["band_high_hz"])
    reference = not vehicle_changes(vehicle)
    no_bars, spring = (_reference(model, vehicle, bars, band) for bars in ("none", "spring"))
    branch = {
        k: (b, i)
        for ks in (WEAK_FASTENINGS, STIFF_FASTENINGS)
        for b in (fastening_branch(vehicle, ks, model),)
        for i, k in enumerate(ks)
    }
    fastenings = tuple(
        _fastening_case(model, vehicle, k, branch[k], values, band) for k in WEAK_FASTENINGS + STIFF_FASTENINGS
    )
    # The bars' bounce followed as a branch (F12 along K, F13 along the length), from where it is least mixed.
    along_k = _bars_bounce_along(
        vehicle,
        "fastening.longitudinal_factor",
        LONGITUDINAL_FACTORS,
        "fastening.vertical_stiffness",
        STIFF_FASTENINGS,
        model,
    )
    table3 = []
    for r in studies["table3"]:
        kz, factor = r["vertical_stiffness"], r["K"]
        s = model.build(with_fastening(vehicle, vertical_stiffness=kz, longitudinal_factor=factor), "beam", False)
        table3.append(
            Table3Cell(
                kz,
                factor,
                float(r["peak_frequency_hz"]),
                float(r.get("carbody_bending_share", _NAN)),
                float(r.get("other_peak_frequency_hz", _NAN)),
                bool(r.get("mixed", False)),
                along_k.get((kz, factor), _NAN),
                by_character(natural_modes(s), "bars bounce"),
                float(r.get("branch_peak_frequency_hz", r["peak_frequency_hz"])),
                str(r.get("follows", "branch")),
            )
        )
    along_l = _bars_bounce_along(
        with_fastening(with_bar_length(vehicle, BAR_LENGTHS[0]), vertical_stiffness=BAR_LENGTH_FASTENING),
        "bars.length",
        BAR_LENGTHS,
        "fastening.longitudinal_factor",
        BAR_LENGTH_FACTORS,
        model,
    )
    lengths, free_free = [], {}
    for r in studies["bar_length"]:
        factor, length = r["K"], r["bar_length"]
        v = with_bar_length(
            with_fastening(vehicle, vertical_stiffness=BAR_LENGTH_FASTENING, longitudinal_factor=factor), length
        )
        s = model.build(v, "beam", False)
        m = natural_modes(s)
        if length not in free_free:
            free_free[length] = _free_free_bars_bending(with_bar_length(vehicle, length), model)
        lengths.append(
            LengthCase(
                factor,
                length,
                float(r["peak_frequency_hz"]),
                float(r.get("carbody_bending_share", _NAN)),
                bool(r.get("mixed", False)),
                by_character(m, "carbody bending"),
                along_l[(factor, length)],
                by_character(m, "bars bounce"),
                bars_flexural(s, m),
                free_free[length],
                float(r.get("branch_peak_frequency_hz", r["peak_frequency_hz"])),
                str(r.get("follows", "branch")),
            )
        )
    fourth = tuple(
        FourthResonance(r["vertical_stiffness"], r["pole_hz"], r["pole_zero_gap_hz"])
        for r in studies["fourth_resonance"]
    )
    read_outs = tuple(table3_read_outs(vehicle)) if model.fidelity == "paper" and reference else ()
    comparisons = compare_numbers(studies, spring, read_outs, reference)
    return ArticleRun(
        fidelity=model.fidelity,
        reference=reference,
        no_bars=no_bars,
        spring=spring,
        fastenings=fastenings,
        table3=tuple(table3),
        bar_length=tuple(lengths),
        fourth_resonance=fourth,
        comparisons={c.id: c for c in comparisons},
        read_outs=read_outs,
        model=model,
    )
