"""The studies of the article (its Section 4; docs/model.md), at any fidelity.

Each function returns plain data — :class:`Figure` objects holding labelled
:class:`~antibend.analysis.results.FrequencyResponse` curves, and table rows — that
:mod:`antibend.output.plots` draws and :mod:`antibend.output.report` writes.  Nothing here
plots or writes files.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import brentq

from antibend.analysis.frf import crowded_frequencies, frequency_response
from antibend.analysis.modes import natural_modes
from antibend.analysis.peaks import carbody_bending_peak, response_peaks
from antibend.analysis.results import FrequencyResponse, ModeNotFound
from antibend.model.arrangements import ModelChoice
from antibend.model.system import System
from antibend.parameters import Vehicle
from antibend.studies.published import PUBLISHED_FREQUENCIES

__all__ = [
    "BAR_LENGTHS",
    "CONCLUSIONS",
    "Curve",
    "Figure",
    "LONGITUDINAL_FACTORS",
    "STIFF_FASTENINGS",
    "WEAK_FASTENINGS",
    "bar_length_study",
    "bending_frequency",
    "conclusion_data",
    "evaluate_conclusions",
    "fastening_series",
    "fourth_resonance_zoom",
    "longitudinal_study",
    "natural_frequency_checks",
    "reference_figure",
    "run_studies",
    "with_fastening",
]

#: Study 2: the weak and the stiff vertical fastenings [N/m].
WEAK_FASTENINGS = (1e4, 1e5, 1e6, 1e7)
STIFF_FASTENINGS = (1e8, 1e9, 1e10, 1e11)
#: Study 4: longitudinal fastening factors K [-].
LONGITUDINAL_FACTORS = (math.inf, 5.0, 2.0, 1.0, 0.5)
#: Study 5: bar lengths [m] and factors K [-], at k_z = 10 GN/m.
BAR_LENGTHS = (5.28, 6.08, 6.88, 7.68, 8.48)
BAR_LENGTH_FACTORS = (2.0, 5.0)
BAR_LENGTH_FASTENING = 10e9


@dataclass(frozen=True)
class Curve:
    """One FRF curve of a figure, with the parameters that define it."""

    label: str
    response: FrequencyResponse
    parameters: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Figure:
    """A figure of the article: panels of curves on a log amplitude axis.

    Attributes
    ----------
    name : str
        File stem, e.g. ``"fig07"``.
    title : str
        Title.
    panels : dict
        Panel title → list of :class:`Curve` (all with the same output).
    """

    name: str
    title: str
    panels: dict[str, list[Curve]]


def with_fastening(vehicle: Vehicle, **changes) -> Vehicle:
    """``vehicle`` with fields of its fastening replaced."""
    return replace(vehicle, fastening=replace(vehicle.fastening, **changes))


def _format_stiffness(k: float) -> str:
    for unit, scale in (("GN/m", 1e9), ("MN/m", 1e6), ("kN/m", 1e3)):
        if k >= scale:
            return f"{k / scale:g} {unit}"
    return f"{k:g} N/m"


def _format_factor(factor: float) -> str:
    return "inf" if math.isinf(factor) else f"{factor:g}"


def resonance_grid(systems, f_min: float, f_max: float, n: int = 4000) -> np.ndarray:
    """A log grid with extra points crowding every natural frequency of ``systems``.

    Undamped FRFs are infinite at their poles; the crowding (relative offsets
    1e-2 … 1e-8) makes each spike visible on a plot at any scale.
    """
    offsets = np.concatenate([-np.logspace(-2, -8, 13), np.logspace(-8, -2, 13)])
    fd = np.concatenate([natural_modes(s).damped_frequency_hz for s in systems])
    return crowded_frequencies(f_min, f_max, fd, 0.0, n=n, offsets=offsets, min_width=1.0)


def _curves(systems: dict[str, System], f, point: str, params: dict[str, dict]) -> list[Curve]:
    return [Curve(label, frequency_response(s, f, [point]), params.get(label, {})) for label, s in systems.items()]


def reference_systems(vehicle: Vehicle, model: ModelChoice, damped: bool) -> dict[str, System]:
    """The two reference cases: no bars and the spring model of the bars."""
    return {
        "no bars": model.build(vehicle, "none", damped),
        "spring model": model.build(vehicle, "spring", damped),
    }


def reference_figure(vehicle: Vehicle, model: ModelChoice = ModelChoice()) -> Figure:
    """Study 1 (the article's Fig. 6): the undamped reference cases, 0.1–100 Hz."""
    systems = reference_systems(vehicle, model, damped=False)
    f = resonance_grid(systems.values(), 0.1, 100.0)
    return Figure(
        "fig06",
        "Reference cases without damping: |H_c(l_c/2)|",
        {"carbody centre": _curves(systems, f, "carbody centre", {})},
    )


def fastening_series(
    vehicle: Vehicle, stiffnesses, *, damped: bool, name: str, model: ModelChoice = ModelChoice()
) -> Figure:
    """Studies 2 and 3 (Figs. 7, 9, 10, 11): bars as beams, ``K = inf``, over ``k_z``."""
    base = with_fastening(vehicle, longitudinal_factor=math.inf)
    systems = {
        f"k_z = {_format_stiffness(k)}": model.build(with_fastening(base, vertical_stiffness=k), "beam", damped)
        for k in stiffnesses
    }
    params = {label: {"vertical_stiffness": k} for label, k in zip(systems, stiffnesses)}
    refs = reference_systems(vehicle, model, damped) if damped else {}
    f = resonance_grid([*systems.values(), *refs.values()], 0.1, 100.0) if not damped else np.geomspace(0.1, 100, 6000)
    state = "with" if damped else "without"
    return Figure(
        name,
        f"Bars as beams, K = inf, {state} damping",
        {
            "carbody centre": _curves(refs, f, "carbody centre", {}) + _curves(systems, f, "carbody centre", params),
            "bars middle": _curves(systems, f, "bars middle", params),
        },
    )


def antiresonance_near(system: System, f_pole: float, point: str = "carbody centre") -> float | None:
    """The zero of an undamped, real FRF closest above or below the pole ``f_pole`` [Hz].

    Sign changes of ``H`` are bracketed on log-spaced offsets 1e-13 … 1e-1 on each
    side of the pole; a bracket whose root has a larger ``|H|`` than its ends holds
    the pole itself (``f_pole`` comes from an eigen-solver, exact only to rounding)
    and is skipped.  Returns the root nearest the pole, or None.
    """

    def h(f):
        return float(np.real(frequency_response(system, [f], [point]).values[0, 0]))

    rels = np.logspace(-13, -1, 49)
    found = []
    for sign in (1, -1):
        f = f_pole * (1 + sign * rels)
        v = [h(x) for x in f]
        for i in range(len(f) - 1):
            if np.sign(v[i]) != np.sign(v[i + 1]):
                lo, hi = min(f[i], f[i + 1]), max(f[i], f[i + 1])
                z = brentq(h, lo, hi, xtol=1e-15 * f_pole, rtol=4 * np.finfo(float).eps)
                if abs(h(z)) < min(abs(v[i]), abs(v[i + 1])):
                    found.append(z)
                    break
    return min(found, key=lambda z: abs(z - f_pole)) if found else None


def fourth_resonance_zoom(vehicle: Vehicle, model: ModelChoice = ModelChoice()) -> tuple[Figure, list[dict]]:
    """Study 2, Fig. 8: the fourth symmetric resonance for the two weakest fastenings.

    The carbody-centre FRF has a zero within a few µHz of this pole (the bars'
    bending barely moves the carbody), which is why the article needed a 0.1 µHz
    step.  Here the pole is the exact natural frequency and the zero is found by
    root-finding; each panel spans a few pole–zero distances around them.
    """
    panels, rows = {}, []
    for k in WEAK_FASTENINGS[:2]:
        system = model.build(with_fastening(vehicle, vertical_stiffness=k, longitudinal_factor=math.inf), "beam", False)
        peaks = response_peaks(system, "carbody centre", f_min=0.1, f_max=1000.0)
        if len(peaks) < 4:
            raise ModeNotFound(
                f"Fig. 8 needs a fourth resonance of |H_c(l_c/2)| at k_z = {k:g} N/m; "
                f"these parameters give {len(peaks)} below 1 kHz"
            )
        pole = peaks[3].frequency_hz
        zero = antiresonance_near(system, pole)
        gap = abs(zero - pole) if zero is not None else 1e-6 * pole
        f = np.unique(np.concatenate([pole + gap * np.linspace(-4, 4, 2001), [pole + gap * 1e-6, pole - gap * 1e-6]]))
        label = f"k_z = {_format_stiffness(k)}"
        panels[label] = [Curve(label, frequency_response(system, f, ["carbody centre"]), {"vertical_stiffness": k})]
        rows.append({"vertical_stiffness": k, "pole_hz": pole, "zero_hz": zero, "pole_zero_gap_hz": gap})
    return Figure("fig08", "Fourth resonance of |H_c(l_c/2)|, weak fastenings, no damping", panels), rows


def longitudinal_study(vehicle: Vehicle, model: ModelChoice = ModelChoice()) -> tuple[Figure, list[dict]]:
    """Study 4 (Fig. 12 and Table 3): ``k_z`` × ``K`` with damping, 0–30 Hz."""
    f = np.linspace(0.05, 30.0, 3000)
    panels, rows = {}, []
    for k in STIFF_FASTENINGS:
        curves = []
        for factor in LONGITUDINAL_FACTORS:
            system = model.build(with_fastening(vehicle, vertical_stiffness=k, longitudinal_factor=factor), "beam")
            params = {"vertical_stiffness": k, "K": factor}
            curves.append(
                Curve(f"K = {_format_factor(factor)}", frequency_response(system, f, ["carbody centre"]), params)
            )
            rows.append(
                {"vertical_stiffness": k, "K": factor, "peak_frequency_hz": carbody_bending_peak(system).frequency_hz}
            )
        panels[f"k_z = {_format_stiffness(k)}"] = curves
    return Figure("fig12", "Longitudinal fastening elasticity, with damping: |H_c(l_c/2)|", panels), rows


def bar_length_study(vehicle: Vehicle, model: ModelChoice = ModelChoice()) -> tuple[Figure, list[dict]]:
    """Study 5 (Fig. 13): centred bars of five lengths, ``k_z`` = 10 GN/m, ``K`` ∈ {2, 5}."""
    f = np.linspace(0.05, 30.0, 3000)
    panels, rows = {}, []
    for factor in BAR_LENGTH_FACTORS:
        curves = []
        for length in BAR_LENGTHS:
            v = with_fastening(vehicle, vertical_stiffness=BAR_LENGTH_FASTENING, longitudinal_factor=factor)
            v = replace(v, bars=replace(v.bars, length=length, centre_position=None))
            system = model.build(v, "beam")
            params = {"K": factor, "bar_length": length}
            curves.append(Curve(f"l = {length:g} m", frequency_response(system, f, ["carbody centre"]), params))
            rows.append(
                {"K": factor, "bar_length": length, "peak_frequency_hz": carbody_bending_peak(system).frequency_hz}
            )
        panels[f"K = {_format_factor(factor)}"] = curves
    return Figure("fig13", "Bar length, k_z = 10 GN/m, with damping: |H_c(l_c/2)|", panels), rows


def natural_frequency_checks(vehicle: Vehicle, model: ModelChoice = ModelChoice()) -> list[dict]:
    """The undamped natural frequencies the article publishes, computed beside its values."""
    rows = []
    for pub in PUBLISHED_FREQUENCIES:
        v = (
            vehicle
            if pub.vertical_stiffness is None
            else with_fastening(vehicle, vertical_stiffness=pub.vertical_stiffness, longitudinal_factor=math.inf)
        )
        modes = natural_modes(model.build(v, pub.bars, damped=False))
        rows.append(
            {
                "case": pub.case,
                "mode": pub.mode,
                "computed_hz": float(modes.natural_frequency_hz[modes.find(pub.mode)]),
                "published_hz": pub.frequency_hz,
                "decimals": pub.decimals,
            }
        )
    return rows


# The article's conclusions ------------------------------------------------------------
#: The article's conclusions (a)–(f), as restated here from its studies (the article
#: does not number them; docs/model.md lists the studies they rest on).
CONCLUSIONS = {
    "a": "The bars raise the carbody bending frequency (they stiffen the carbody).",
    "b": "With weak vertical fastening (k_z <= 10 MN/m) the bars act as dynamic absorbers and add "
    "resonances, but barely stiffen the carbody.",
    "c": "Stiffer vertical fastening increases the bending frequency, saturating toward the spring model.",
    "d": "The bars-as-beams model predicts a lower bending frequency than the spring model (the bars' own "
    "elasticity and inertia).",
    "e": "Longitudinal fastening elasticity (smaller K) strongly lowers the bending frequency, i.e. the bars' "
    "effectiveness.",
    "f": "Longer bars raise the bending frequency.",
}
#: Thresholds that turn the words of the conclusions into tests: "barely stiffens" is a
#: rise below this share of the spring model's rise; "strongly lowers" leaves the bars
#: less than this share of their K = inf rise at the softest K; "toward the spring model"
#: ends within this relative distance of it.
BARELY_SHARE = 0.1
STRONG_LOSS_SHARE = 0.5
SATURATION_GAP = 0.05


def bending_frequency(system: System) -> float:
    """Undamped natural frequency of the lowest mode labelled ``carbody bending`` [Hz]."""
    modes = natural_modes(system.with_damping(False))
    return float(modes.natural_frequency_hz[modes.find("carbody bending")])


def conclusion_data(vehicle: Vehicle, model: ModelChoice, table3: list[dict], bar_length: list[dict]) -> dict:
    """The numbers the conclusions (a)–(f) are judged on, for one model.

    Parameters
    ----------
    vehicle : Vehicle
        Parameters.
    model : ModelChoice
        Beam model.
    table3, bar_length : list of dict
        The rows of :func:`longitudinal_study` and :func:`bar_length_study` for ``model``.

    Returns
    -------
    dict
        ``none_peak_hz``, ``spring_peak_hz`` (damped carbody bending peaks of the
        reference cases), ``none_hz``, ``spring_hz`` (their undamped natural
        frequencies), ``spring_resonances`` (undamped peaks of ``|H_c(l_c/2)|`` in
        0.1–100 Hz), ``series`` (per ``k_z`` at ``K = inf``: ``bending_hz``,
        ``resonances``), and the two tables.
    """
    refs = {bars: model.build(vehicle, bars) for bars in ("none", "spring")}
    data = {
        "model": model.description,
        "none_peak_hz": carbody_bending_peak(refs["none"]).frequency_hz,
        "spring_peak_hz": carbody_bending_peak(refs["spring"]).frequency_hz,
        "none_hz": bending_frequency(refs["none"]),
        "spring_hz": bending_frequency(refs["spring"]),
        "spring_resonances": len(response_peaks(refs["spring"].with_damping(False), "carbody centre", f_min=0.1)),
        "series": [],
        "table3": table3,
        "bar_length": bar_length,
    }
    for k in WEAK_FASTENINGS + STIFF_FASTENINGS:
        s = model.build(with_fastening(vehicle, vertical_stiffness=k, longitudinal_factor=math.inf), "beam", False)
        data["series"].append(
            {
                "vertical_stiffness": k,
                "bending_hz": bending_frequency(s),
                "resonances": len(response_peaks(s, "carbody centre", f_min=0.1)),
            }
        )
    return data


def _hz(x: float) -> str:
    return f"{x:.3f} Hz"


def _verdict(passed: list[bool]) -> str:
    return "holds" if all(passed) else ("partly" if any(passed) else "does not hold")


def _conclusion(letter: str, d: dict) -> tuple[str, str]:
    """(verdict, evidence) of one conclusion for one model's data ``d``."""
    none, spring = d["none_peak_hz"], d["spring_peak_hz"]
    t3 = d["table3"]
    kinf = sorted((r for r in t3 if math.isinf(r["K"])), key=lambda r: r["vertical_stiffness"])
    if letter == "a":
        rows = t3 + d["bar_length"]
        low = min(rows, key=lambda r: r["peak_frequency_hz"])
        passed = [r["peak_frequency_hz"] > none for r in rows]
        ref = [r for r in kinf if r["vertical_stiffness"] == BAR_LENGTH_FASTENING]
        text = f"no bars {_hz(none)}; "
        if ref:
            f = ref[0]["peak_frequency_hz"]
            text += f"bars as beams, k_z = 10 GN/m, K = inf: {_hz(f)} ({f / none - 1:+.1%}); "
        text += (
            f"lowest of the {len(rows)} bar cases (Table 3, length study) {_hz(low['peak_frequency_hz'])} "
            f"({low['peak_frequency_hz'] / none - 1:+.1%}); above the no-bars value in {sum(passed)} of {len(rows)}"
        )
        return _verdict(passed), text
    if letter == "b":
        weak = [r for r in d["series"] if r["vertical_stiffness"] in WEAK_FASTENINGS]
        rise = d["spring_hz"] - d["none_hz"]
        share = [(r["bending_hz"] - d["none_hz"]) / rise for r in weak]
        adds = [r["resonances"] > d["spring_resonances"] for r in weak]
        barely = [s < BARELY_SHARE for s in share]
        text = (
            f"resonances of |H_c(l_c/2)| in 0.1–100 Hz (undamped): spring model {d['spring_resonances']}, "
            + ", ".join(f"k_z = {_format_stiffness(r['vertical_stiffness'])}: {r['resonances']}" for r in weak)
            + f"; rise of the bending frequency as a share of the spring model's ({_hz(d['none_hz'])} → "
            f"{_hz(d['spring_hz'])}): "
            + ", ".join(f"{s:.0%}" for s in share)
            + f' ("barely" read as < {BARELY_SHARE:.0%}; the absorber action is judged by the added '
            "resonances only)"
        )
        return _verdict([a and b for a, b in zip(adds, barely)]), text
    if letter == "c":
        f = [r["peak_frequency_hz"] for r in kinf]
        steps = np.diff(f)
        increasing = bool(np.all(steps > 0))
        saturating = bool(len(steps) >= 2 and abs(steps[-1]) < abs(steps[0]))
        gap = f[-1] / spring - 1
        text = (
            "Table 3, K = inf: "
            + ", ".join(f"{_format_stiffness(r['vertical_stiffness'])}: {r['peak_frequency_hz']:.3f}" for r in kinf)
            + f" Hz; increasing: {'yes' if increasing else 'no'}; steps "
            + ", ".join(f"{s:+.3f}" for s in steps)
            + f" Hz; stiffest {gap:+.1%} from the spring model ({_hz(spring)})"
        )
        passed = [increasing, saturating, abs(gap) < SATURATION_GAP]
        return ("holds" if all(passed) else "partly" if increasing else "does not hold"), text
    if letter == "d":
        below = [r["peak_frequency_hz"] < spring for r in kinf]
        text = (
            f"spring model {_hz(spring)}; bars as beams, K = inf: "
            + ", ".join(
                f"{_format_stiffness(r['vertical_stiffness'])}: {r['peak_frequency_hz'] / spring - 1:+.1%}"
                for r in kinf
            )
            + f"; below the spring model in {sum(below)} of {len(below)}"
        )
        return _verdict(below), text
    if letter == "e":
        passed, parts = [], []
        for k in sorted({r["vertical_stiffness"] for r in t3}):
            rows = sorted((r for r in t3 if r["vertical_stiffness"] == k), key=lambda r: -r["K"])
            f = np.array([r["peak_frequency_hz"] for r in rows])
            kept = (f[-1] - none) / (f[0] - none)
            monotone = bool(np.all(np.diff(f) < 0))
            passed.append(monotone and kept < STRONG_LOSS_SHARE)
            parts.append(
                f"{_format_stiffness(k)}: {f[0]:.3f} → {f[-1]:.3f} Hz (K = inf → {rows[-1]['K']:g}), keeps {kept:.0%} "
                f"of the rise{'' if monotone else ', not monotone in K'}"
            )
        text = "; ".join(parts) + f' ("strongly" read as keeping < {STRONG_LOSS_SHARE:.0%})'
        return _verdict(passed), text
    if letter == "f":
        passed, parts = [], []
        for factor in sorted({r["K"] for r in d["bar_length"]}):
            rows = sorted((r for r in d["bar_length"] if r["K"] == factor), key=lambda r: r["bar_length"])
            f = np.array([r["peak_frequency_hz"] for r in rows])
            passed.append(bool(np.all(np.diff(f) > 0)))
            parts.append(
                f"K = {factor:g}: "
                + ", ".join(f"{r['bar_length']:g} m {r['peak_frequency_hz']:.3f}" for r in rows)
                + " Hz"
            )
        return _verdict(passed), "; ".join(parts)
    raise KeyError(letter)


def evaluate_conclusions(data: dict[str, dict]) -> list[dict]:
    """Judge the conclusions (a)–(f) on each model's :func:`conclusion_data`.

    Parameters
    ----------
    data : dict
        Model name → :func:`conclusion_data` of that model.

    Returns
    -------
    list of dict
        Per conclusion: ``letter``, ``statement``, and per model name a dict with
        ``verdict`` (``"holds"``, ``"partly"``, ``"does not hold"``) and ``evidence``
        (the numbers, as text).
    """
    out = []
    for letter, statement in CONCLUSIONS.items():
        row = {"letter": letter, "statement": statement, "models": {}}
        for name, d in data.items():
            verdict, evidence = _conclusion(letter, d)
            row["models"][name] = {"verdict": verdict, "evidence": evidence}
        out.append(row)
    return out


def run_studies(vehicle: Vehicle, model: ModelChoice, say=lambda message: None) -> dict:
    """Every study of the article (its Section 4) for one model (no files)."""
    result: dict = {"model": model}
    say(f"natural frequencies ({model.fidelity})")
    result["checks"] = natural_frequency_checks(vehicle, model)
    say(f"reference cases and fastening series ({model.fidelity})")
    figures = [
        reference_figure(vehicle, model),
        fastening_series(vehicle, WEAK_FASTENINGS, damped=False, name="fig07", model=model),
        fastening_series(vehicle, STIFF_FASTENINGS, damped=False, name="fig09", model=model),
        fastening_series(vehicle, WEAK_FASTENINGS, damped=True, name="fig10", model=model),
        fastening_series(vehicle, STIFF_FASTENINGS, damped=True, name="fig11", model=model),
    ]
    say(f"fourth resonance ({model.fidelity})")
    fig8, result["fourth_resonance"] = fourth_resonance_zoom(vehicle, model)
    say(f"longitudinal fastening study, Table 3 ({model.fidelity})")
    fig12, result["table3"] = longitudinal_study(vehicle, model)
    say(f"bar length study ({model.fidelity})")
    fig13, result["bar_length"] = bar_length_study(vehicle, model)
    figures += [fig8, fig12, fig13]
    figures.sort(key=lambda f: f.name)
    result["figures"] = figures
    result["conclusion_data"] = conclusion_data(vehicle, model, result["table3"], result["bar_length"])
    return result
