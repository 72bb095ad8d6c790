"""Outputs of an uncertainty run: samples (netCDF), summary and Sobol' tables, plots, report."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from antibend.output.files import atomic_write
from antibend.output.tables import format_number, md_table
from antibend.uncertainty.propagation import CONFIDENCE_WARNING_WIDTH, UncertaintyResult

__all__ = [
    "OUTPUT_TITLES",
    "histogram_figure",
    "output_title",
    "report_markdown",
    "robust_fronts_figure",
    "robust_report",
    "sobol_figure",
    "write_robust_fronts",
    "write_uncertainty",
]


def _label(result: UncertaintyResult, name: str) -> str:
    unit = result.units.get(name, "")
    return f"{name} [{unit}]" if unit else name


#: What each output of an uncertainty run is, in words (comfort outputs: :func:`output_title`).
OUTPUT_TITLES = {
    "bending_frequency_hz": "carbody bending frequency",
    "peak_frequency_hz": "frequency of the carbody bending peak",
    "peak_magnitude": "|H_c(l_c/2)| at the carbody bending peak",
}
_PLACES = {"centre": "at the carbody centre", "front": "above the front bogie", "rear": "above the rear bogie"}


def output_title(name: str) -> str:
    """An uncertainty output in words: ``weighted_rms_centre_100kmh`` → ``a_w at the carbody centre, 100 km/h``.

    Parameters
    ----------
    name : str
        The output's name (a column of ``samples.nc``).

    Returns
    -------
    str
        Its title (the name itself if it is none of the known outputs).
    """
    if name in OUTPUT_TITLES:
        return OUTPUT_TITLES[name]
    parts = name.split("_")
    if len(parts) == 4 and parts[:2] == ["weighted", "rms"] and parts[3].endswith("kmh") and parts[2] in _PLACES:
        return f"a_w {_PLACES[parts[2]]}, {parts[3][:-3]} km/h"
    return name


def _produced_by(result: UncertaintyResult) -> str:
    """The vehicle, model and sampling of a run, for a figure's title."""
    a = result.attrs
    design = "Saltelli's Sobol' design" if result.method == "sobol" else "Monte Carlo"
    head = ", ".join(str(a[k]) for k in ("vehicle", "model") if k in a)
    return f"{head}: {len(result.inputs)} samples ({design}, seed {result.seed})"


def histogram_figure(result: UncertaintyResult):
    """One histogram per output, titled by the output, the deterministic (nominal) value dashed.

    Parameters
    ----------
    result : UncertaintyResult
        The propagation's samples.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    from matplotlib.figure import Figure as MplFigure

    from antibend.output.plots import fit_texts

    names = list(result.outputs)
    ncol = min(3, len(names))
    nrow = math.ceil(len(names) / ncol)
    mfig = MplFigure(figsize=(4.2 * ncol, 3.1 * nrow + 0.6), layout="constrained")
    axes = np.atleast_1d(mfig.subplots(nrow, ncol, squeeze=False)).ravel()
    for ax, name in zip(axes, names):
        y = result.outputs[name]
        y = y[np.isfinite(y)]
        ax.hist(y, bins=min(60, max(10, int(math.sqrt(len(y))))), color="C0", alpha=0.8)
        nominal = result.nominal.get(name)
        title = output_title(name)
        if nominal is not None and math.isfinite(nominal):
            ax.axvline(nominal, color="k", ls="--", lw=1.2)
            unit = result.units.get(name, "")
            title += f"\nnominal {nominal:.4g}{' ' + unit if unit and unit != '1' else ''} (dashed)"
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(_label(result, name), fontsize=9)
        ax.set_ylabel("samples")
        ax.grid(True, alpha=0.3)
    for ax in axes[len(names) :]:
        ax.set_visible(False)
    fit_texts(mfig, [mfig.suptitle(f"Distributions of the outputs — {_produced_by(result)}", fontsize=10)])
    return mfig


def sobol_figure(sobol):
    """Sobol' indices S1 and ST (with their confidence intervals) per input, one panel per output.

    The inputs are the rows (horizontal bars), so that their keys never overlap.

    Parameters
    ----------
    sobol : pandas.DataFrame
        The indices of :meth:`UncertaintyResult.sobol`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    from matplotlib.figure import Figure as MplFigure
    from matplotlib.patches import Patch

    from antibend.output.plots import fit_texts, outside_legend

    outputs = list(dict.fromkeys(sobol.output))
    keys = list(dict.fromkeys(sobol.key))
    ncol = min(3, len(outputs))
    nrow = math.ceil(len(outputs) / ncol)
    mfig = MplFigure(figsize=(2.2 + 3.2 * ncol, (0.45 * len(keys) + 1.1) * nrow + 0.9), layout="constrained")
    axes = mfig.subplots(nrow, ncol, squeeze=False, sharey=True)
    y = np.arange(len(keys))
    for i, ax in enumerate(axes.ravel()):
        if i >= len(outputs):
            ax.set_visible(False)
            continue
        name = outputs[i]
        f = sobol[sobol.output == name].set_index("key").reindex(keys)
        ax.barh(y - 0.2, f.S1, 0.4, xerr=f.S1_conf, color="C0", capsize=3)
        ax.barh(y + 0.2, f.ST, 0.4, xerr=f.ST_conf, color="C1", capsize=3)
        low = (f.S1 - f.S1_conf).to_numpy(float)
        low = low[np.isfinite(low)]  # an output that does not vary has no indices (NaN)
        ax.set_xlim(min(0.0, float(low.min()) if low.size else 0.0) - 0.02, 1.05)
        ax.set_yticks(y, keys, fontsize=8)
        ax.invert_yaxis()  # the first input on top
        title = output_title(name)
        ax.set_title(title if low.size else f"{title}: no indices (the output does not vary)", fontsize=9)
        ax.set_xlabel("Sobol' index")
        ax.grid(True, axis="x", alpha=0.3)
    handles = [Patch(color="C0", label="S1 (first order)"), Patch(color="C1", label="ST (total)")]
    outside_legend(mfig, handles, title="bars: the index; whiskers: its 95 % bootstrap interval")
    fit_texts(mfig, [mfig.suptitle("Sobol' indices of each output", fontsize=10)])
    return mfig


def _index(value: float, conf: float) -> str:
    """An index ± its half-width, or "not computed" for NaN."""
    if not np.isfinite(value):
        return "not computed"
    return f"{value:.3f} ± {conf:.3f}" if np.isfinite(conf) else f"{value:.3f}"


def _why_not_computed(result: UncertaintyResult, name: str) -> str:
    """Why an output has no Sobol' indices."""
    y = result.outputs[name]
    if result.method == "sobol" and len(result.base_points_kept(name)) < 2:
        return "fewer than two base points with a value and an identity that is not mixed"
    finite = y[np.isfinite(y)]
    if not finite.size or np.ptp(finite) == 0:
        return "the output does not vary"
    return "no finite index"


def report_markdown(result: UncertaintyResult, summary, sobol=None, convergence=None, messages=()) -> str:
    """``report.md``: what produced the run (vehicle, model, track, weighting, distributions, seed) and what it found.

    Parameters
    ----------
    result : UncertaintyResult
        The propagation's samples.
    summary : pandas.DataFrame
        :meth:`UncertaintyResult.summary` of ``result``.
    sobol : pandas.DataFrame, optional
        The indices of :meth:`UncertaintyResult.sobol`.
    convergence : pandas.DataFrame, optional
        The indices of :meth:`UncertaintyResult.convergence`.
    messages : sequence of str
        Warnings to list in the report.

    Returns
    -------
    str
        The Markdown text: the run's attributes, sampling and seed, the distributions,
        the outputs' summary and, where given or present, the Sobol' indices, their
        convergence, the carbody bending's identity counts, then the warnings.
    """
    lines = ["# Uncertainty propagation", ""]
    for key, value in result.attrs.items():
        lines.append(f"* {key}: {value}")
    n_rows = len(result.inputs)
    design = (
        f"Saltelli's Sobol' design, N = {result.samples} base samples, {n_rows} model evaluations"
        if result.method == "sobol"
        else f"Monte Carlo, {n_rows} samples"
    )
    lines += [f"* sampling: {design}", f"* seed: {result.seed}", "", "## Distributions", ""]
    lines.append(md_table(["key", "distribution"], [[f"`{d.key}`", f"`{d.text}`"] for d in result.distributions]))
    lines += ["", "## Outputs", ""]
    rows = []
    for r in summary.itertuples():
        nominal = result.nominal.get(r.output, float("nan"))
        rows.append(
            [r.output, result.units.get(r.output, "")]
            + [format_number(v, 5) for v in (nominal, r.mean, r.std, r.p05, r.p50, r.p95)]
        )
    lines.append(md_table(["output", "unit", "nominal", "mean", "std", "p05", "p50", "p95"], rows))
    if sobol is not None:
        lines += ["", "## Sobol' indices", ""]
        lines.append(
            "First-order S1 and total ST, ± the half-width of the 95 % bootstrap interval "
            "(SALib, Saltelli et al. 2010 and Jansen 1999 estimators)."
        )
        lines.append("")
        trows = [[r.output, f"`{r.key}`", _index(r.S1, r.S1_conf), _index(r.ST, r.ST_conf)] for r in sobol.itertuples()]
        lines.append(md_table(["output", "key", "S1", "ST"], trows))
        lines += ["", "Dominant input of each output (largest ST):", ""]
        for name, f in sobol.groupby("output", sort=False):
            f = f[np.isfinite(f.ST.to_numpy(float))]
            if not len(f):  # NaN indices name no input
                lines.append(f"* {name}: not computed ({_why_not_computed(result, name)})")
                continue
            top = f.sort_values("ST", ascending=False).iloc[0]
            lines.append(f"* {name}: `{top.key}` (ST = {top.ST:.3f}, S1 = {top.S1:.3f})")
    if convergence is not None and len(convergence):
        lines += ["", "## Convergence", ""]
        ns = sorted(set(convergence.base_samples))
        lines.append(
            "Indices on the nested designs of " + ", ".join(str(n) for n in ns) + " base samples; the largest "
            "change of any index between the last two, per output:"
        )
        lines.append("")
        if len(ns) >= 2:
            a = convergence[convergence.base_samples == ns[-2]].reset_index(drop=True)
            b = convergence[convergence.base_samples == ns[-1]].reset_index(drop=True)
            for name in dict.fromkeys(b.output):
                sel = b.output == name
                change = np.nanmax(np.abs(np.r_[(b.S1 - a.S1)[sel], (b.ST - a.ST)[sel]]))
                lines.append(f"* {name}: {change:.3f}")
    identity = [name for name in result.outputs if result.identity_of.get(name)]
    if identity:
        lines += ["", "## Identity of the carbody bending", ""]
        lines.append(
            "Each sample's carbody bending is the mode holding the largest carbody-bending kinetic-energy share. "
            "`followed` samples: the nominal's carbody bending, followed there by MAC continuation, is that mode; "
            "`re-assigned`: the followed mode is another one (a mode swap), and the value is the character's; "
            "`mixed`: no mode holds more than half of the character; `none`: no carbody bending. Mixed and none "
            "samples, and samples without a value, are excluded from the Sobol' indices (with the base point "
            "they belong to)."
        )
        lines.append("")
        irows = []
        for name in identity:
            c = result.identity_counts(name)
            kept = len(result.base_points_kept(name)) if result.method == "sobol" else None
            irows.append(
                [name, c["branch"], c["character"], c["mixed"], c["none"]]
                + ([f"{kept} of {result.samples}"] if kept is not None else [])
            )
        head = ["output", "followed", "re-assigned", "mixed (excluded)", "none (excluded)"]
        lines.append(md_table(head + (["Sobol' base points used"] if result.method == "sobol" else []), irows))
    lines += ["", "## Warnings", ""]
    if messages:
        lines += [f"* {m}" for m in messages]
    else:
        lines.append(
            "None: every output has a value for every sample"
            + (
                f" and every confidence interval is narrower than {CONFIDENCE_WARNING_WIDTH:g}."
                if sobol is not None
                else "."
            )
        )
    lines.append("")
    return "\n".join(lines)


def write_uncertainty(result: UncertaintyResult, folder, *, sobol=None, convergence=None, messages=()) -> list[Path]:
    """Write the samples, their summary and the Sobol' indices into ``folder``; the paths written.

    The files are ``samples.nc``, ``summary.csv``, ``sobol.csv`` (Sobol' design),
    ``convergence.csv``, ``histograms.png``, ``sobol.png`` and ``report.md``.

    Parameters
    ----------
    result : UncertaintyResult
        The propagation's samples.
    folder : str or pathlib.Path
        Output folder.
    sobol : pandas.DataFrame, optional
        The indices of :meth:`UncertaintyResult.sobol` (``sobol.csv``, ``sobol.png``).
    convergence : pandas.DataFrame, optional
        The indices of :meth:`UncertaintyResult.convergence` (``convergence.csv``).
    messages : sequence of str
        Warnings to list in the report.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from antibend.output.plots import save_png

    folder = Path(folder)
    summary = result.summary()
    written = [
        atomic_write(folder / "samples.nc", bytes(result.to_xarray().to_netcdf(path=None, engine="scipy"))),
        atomic_write(folder / "summary.csv", _with_units(summary, result).to_csv(index=False, float_format="%.10g")),
        save_png(histogram_figure(result), folder / "histograms.png"),
    ]
    if sobol is not None:
        written.append(atomic_write(folder / "sobol.csv", sobol.to_csv(index=False, float_format="%.6g")))
        written.append(save_png(sobol_figure(sobol), folder / "sobol.png"))
    if convergence is not None:
        written.append(atomic_write(folder / "convergence.csv", convergence.to_csv(index=False, float_format="%.6g")))
    written.append(atomic_write(folder / "report.md", report_markdown(result, summary, sobol, convergence, messages)))
    return written


def _with_units(summary, result):
    """The summary with a ``unit`` column after ``output`` (one row per output: a long table)."""
    table = summary.copy()
    table.insert(1, "unit", [result.units.get(name, "") for name in table.output])
    return table


def robust_fronts_figure(fronts, problem):
    """Nominal and robust fronts side by side: bars' mass against a_w, nominal and at the percentile.

    Parameters
    ----------
    fronts : pandas.DataFrame
        Designs of both fronts: columns ``front`` (``nominal`` or ``robust``), ``bars_mass_kg``,
        ``comfort_aw`` and the robust comfort column of ``problem``.
    problem : RobustDesignProblem
        The robust problem (its columns, percentile and description).

    Returns
    -------
    matplotlib.figure.Figure
        One panel: a_w [m/s²] against the bars' mass [kg] for each front present, nominal
        (solid) and at the percentile (dashed).
    """
    from matplotlib.figure import Figure as MplFigure

    column = problem.robust_columns["comfort"]
    description = problem.describe()
    mfig = MplFigure(figsize=(7.5, 5.0), layout="constrained")
    ax = mfig.subplots()
    styles = {"nominal": "C0", "robust": "C3"}
    for front, colour in styles.items():
        f = fronts[fronts.front == front].sort_values("bars_mass_kg")
        if not len(f):
            continue
        ax.plot(f.bars_mass_kg, f.comfort_aw, "o-", color=colour, ms=4, lw=1, label=f"{front} front: nominal a_w")
        ax.plot(
            f.bars_mass_kg,
            f[column],
            "s--",
            color=colour,
            ms=4,
            lw=1,
            label=f"{front} front: p{problem.percentile:g} a_w",
        )
    from antibend.output.plots import fit_texts, outside_legend

    ax.set_xlabel("bars' mass [kg]")
    ax.set_ylabel("a_w, largest over the speeds [m/s²]")
    ax.grid(True, alpha=0.3)
    outside_legend(mfig, ax.get_legend_handles_labels()[0])  # below the axes, never over a design
    title = f"Nominal and robust fronts — {description.get('vehicle', '')}, {description.get('model', '')}"
    title += f"\n{description.get('track', '')}; {description.get('weighting', '')}"
    fit_texts(mfig, [mfig.suptitle(title, fontsize=9)])
    return mfig


def robust_report(fronts, problem) -> str:
    """``robust.md``: what produced both fronts, their knees side by side, the percentiles, findings.

    Parameters
    ----------
    fronts : pandas.DataFrame
        Designs of both fronts (see :func:`robust_fronts_figure`), with a ``knee`` column.
    problem : RobustDesignProblem
        The robust problem.

    Returns
    -------
    str
        The Markdown text.
    """
    from antibend.output.design import empty_value_lines, key_names, position_text

    columns = problem.robust_columns
    aw, bend = columns["comfort"], columns["bending"]
    hi, lo = f"{problem.percentile:g}", f"{100 - problem.percentile:g}"
    keys = list(problem.keys)
    names = key_names(keys)
    lines = ["# Nominal and robust fronts", ""] + [f"* {k}: {v}" for k, v in problem.describe().items()]
    lines += [
        "",
        f"Each design is judged on the nominal vehicle and over the {problem.samples} common draws of the "
        f"uncertain parameters: the {hi}th percentile of a_w ({position_text(problem.position)}, the largest over "
        f"the speeds) and of the bars' mass, the {lo}th of the carbody bending frequency. The nominal front "
        "optimises the nominal values, the robust front the percentiles.",
        "",
        "## The two knees",
        "",
    ]
    knees = {f: fronts[(fronts.front == f) & fronts.knee] for f in ("nominal", "robust")}
    head = ["knee of the", *[names[k] for k in keys], "bars' mass [kg]", "a_w nominal [m/s²]"]
    head += [f"a_w p{hi} [m/s²]", "bending nominal [Hz]", f"bending p{lo} [Hz]"]
    rows = []
    for front, k in knees.items():
        if not len(k):
            continue
        r = k.iloc[0]
        rows.append(
            [f"{front} front", *[f"{r[key]:.4g}" for key in keys], f"{r.bars_mass_kg:.1f}", f"{r.comfort_aw:.4f}"]
            + [_fmt(r.get(aw), ".4f"), _fmt(r.carbody_bending_hz, ".3f"), _fmt(r.get(bend), ".3f")]
        )
    lines += [md_table(head, rows), "", "## Both fronts", ""]
    head = ["front", "designs", "bars' mass [kg]", "a_w nominal [m/s²]", f"a_w p{hi} [m/s²]"]
    head += [f"a_w p{hi} / nominal", f"bending p{lo} [Hz]"]
    rows = []
    for front in ("nominal", "robust"):
        f = fronts[fronts.front == front]
        if not len(f):
            continue
        ratio = (f[aw] / f.comfort_aw).to_numpy(float) if aw in f else np.array([np.nan])
        rows.append(
            [front, len(f), _span(f.bars_mass_kg, ".0f"), _span(f.comfort_aw, ".4f")]
            + [_span(f.get(aw), ".4f"), _span(ratio, ".3f"), _span(f.get(bend), ".2f")]
        )
    lines += [md_table(head, rows), "", "## Findings", ""]
    lines += [f"* {x}" for x in _robust_findings(knees, keys, aw, bend, hi, lo)]
    empty = empty_value_lines(fronts, [f"{r.front} design {i + 1:03d}" for i, r in _numbered(fronts)])
    if empty:
        lines += ["", "## Empty values of `fronts.csv`", "", *empty]
    lines += [
        "",
        "## Files",
        "",
        "`fronts.csv`: the designs of both fronts (`knee` marks each front's knee), each with its values on the "
        "nominal vehicle and over the common draws; `fronts.png` draws them; `robust/` holds the robust run's "
        "outputs as the folder holds the nominal run's.",
        "",
    ]
    return "\n".join(lines)


def _numbered(fronts):
    """``(number within its front, row)`` of every row of ``fronts``."""
    seen: dict[str, int] = {}
    for _, r in fronts.iterrows():
        i = seen.get(r.front, 0)
        seen[r.front] = i + 1
        yield i, r


def _fmt(x, spec: str) -> str:
    return "–" if x is None or not np.isfinite(float(x)) else format(float(x), spec)


def _span(values, spec: str) -> str:
    """``low–high`` of the finite ``values`` (``–`` if none)."""
    if values is None:
        return "–"
    a = np.asarray(values, float)
    a = a[np.isfinite(a)]
    if not a.size:
        return "–"
    return format(a.min(), spec) if a.min() == a.max() else f"{format(a.min(), spec)}–{format(a.max(), spec)}"


def _robust_findings(knees, keys, aw, bend, hi, lo) -> list[str]:
    """The robust knee against the nominal one, in sentences."""
    if not all(len(k) for k in knees.values()):
        return ["One of the fronts is empty: no knee to compare."]
    n, r = knees["nominal"].iloc[0], knees["robust"].iloc[0]
    out = []
    if aw in n and np.isfinite(n[aw]) and np.isfinite(r[aw]):
        out.append(
            f"Over the draws, the robust knee's a_w (p{hi}) is {r[aw]:.4f} m/s² against the nominal knee's "
            f"{n[aw]:.4f} m/s² ({r[aw] / n[aw] - 1:+.1%}), for {r.bars_mass_kg:.0f} against {n.bars_mass_kg:.0f} kg "
            "of bars."
        )
        out.append(
            f"The nominal knee, designed for the nominal vehicle, has a p{hi} a_w {n[aw] / n.comfort_aw - 1:+.1%} "
            f"above its nominal a_w ({n[aw]:.4f} against {n.comfort_aw:.4f} m/s²); the robust knee "
            f"{r[aw] / r.comfort_aw - 1:+.1%} ({r[aw]:.4f} against {r.comfort_aw:.4f} m/s²)."
        )
    if bend in n and np.isfinite(n[bend]) and np.isfinite(r[bend]):
        out.append(
            f"The carbody bending frequency falls to {n[bend]:.2f} Hz (nominal knee) and {r[bend]:.2f} Hz (robust "
            f"knee) at the p{lo} of the draws, from {n.carbody_bending_hz:.2f} and {r.carbody_bending_hz:.2f} Hz "
            "nominal."
        )
    if all(n[k] == r[k] for k in keys):
        out.append("The two knees are the same design: the uncertainty does not change the choice.")
    return out


def write_robust_fronts(fronts, problem, folder) -> list[Path]:
    """Write ``fronts.csv``, ``fronts.png`` and ``robust.md`` into ``folder``.

    ``fronts.csv`` holds both fronts, each design's nominal and robust columns (units in the
    column names, docs/outputs.md); ``robust.md`` what produced them, the two knees side by
    side, the percentiles of both fronts and the findings (:func:`robust_report`).

    Parameters
    ----------
    fronts : pandas.DataFrame
        Designs of both fronts (see :func:`robust_fronts_figure`), with a ``knee`` column.
    problem : RobustDesignProblem
        The robust problem, described in ``robust.md``.
    folder : str or pathlib.Path
        Output folder.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from antibend.output.design import csv_columns
    from antibend.output.plots import save_png

    folder = Path(folder)
    table = fronts.copy()
    table.columns = csv_columns(table.columns)
    return [
        atomic_write(folder / "fronts.csv", table.to_csv(index=False, float_format="%.8g")),
        save_png(robust_fronts_figure(fronts, problem), folder / "fronts.png"),
        atomic_write(folder / "robust.md", robust_report(fronts, problem)),
    ]
