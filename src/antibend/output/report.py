"""The outputs of ``antibend reproduce``: the article's figures, tables, record and report.

:func:`write` writes, into one folder, a PNG per figure of the article (Figs. 6–13) with the data
behind each as CSV, ``table3.csv``, ``bar_length.csv`` (and the converged model's
``*_fe.csv``), ``reproduce.json`` (the vehicle, the models, every comparison and
verdict) and ``report.md``, which sets every number the article prints beside the
computed one and judges each of its statements by identifier in both models
(:mod:`antibend.studies.claims`), from a :func:`antibend.studies.reproduce.run` result.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from antibend.model.arrangements import ModelChoice
from antibend.output.files import atomic_write, ensure_writable_dir
from antibend.output.tables import csv_text, figure_csv, md_table
from antibend.parameters import base_preset, check_choice, format_quantity, vehicle_record
from antibend.studies.article import BAR_LENGTH_COLUMNS, TABLE3_COLUMNS
from antibend.studies.claims import ReproduceResult
from antibend.studies.published import DISAGREEMENTS, FIG11C_SPRING, TABLE3_SWAPPED, case_key
from antibend.studies.reproduce import CONVERGED

__all__ = [
    "CONVERGED",
    "SUMMARY_LINES",
    "Quote",
    "Summary",
    "case_label",
    "claims_markdown",
    "report_json",
    "report_markdown",
    "report_summary",
    "study_figure",
    "write",
]


def _table_csv(rows, keys, header) -> str:
    return csv_text(header, [tuple(r[k] for k in keys) for r in rows])


def write(result: ReproduceResult, folder) -> list[Path]:
    """Write every output of a reproduce run into ``folder``.

    A PNG per figure of the article (Figs. 6–13), drawn in the main model with the converged
    model's curves dashed over them, the data behind each as CSV (the converged model's as
    ``*_fe.csv``), ``table3.csv``, ``bar_length.csv``, ``reproduce.json`` and ``report.md``.

    Parameters
    ----------
    result : ReproduceResult
        The run (:func:`antibend.studies.reproduce.run`).
    folder : str or Path
        The output folder (created; use a staged folder for an atomic set of files).

    Returns
    -------
    list of Path
        The files written.
    """
    from antibend.output.plots import plot_study_figure, save_png

    out = ensure_writable_dir(folder, "folder")
    models = result.models
    runs = result.runs
    model, converged = models[0], (models[1] if len(models) > 1 else None)
    main, conv = runs[model.fidelity], runs.get(converged.fidelity) if converged else None
    other = {f.name: f for f in conv["figures"]} if conv else {}
    suffix = f"_{converged.fidelity}" if converged else ""
    names = {m.fidelity: _model_name(m) for m in models}
    subtitle = result.vehicle_summary
    written = []
    for fig in main["figures"]:
        written.append(atomic_write(out / f"{fig.name}.csv", figure_csv(fig)))
        if fig.name in other:
            written.append(atomic_write(out / f"{fig.name}{suffix}.csv", figure_csv(other[fig.name])))
        written.append(save_png(study_figure(result, fig.name), out / f"{fig.name}.png"))
    if "fig08" in other:  # a µHz zoom about the article model's pole: the FE pole lies elsewhere
        written.append(
            save_png(
                plot_study_figure(other["fig08"], subtitle=subtitle, title_model=names[converged.fidelity]),
                out / f"fig08{suffix}.png",
            )
        )
    for fid, run in runs.items():
        sfx = "" if fid == model.fidelity else suffix
        # the keys' columns with their units (docs/outputs.md), then the study's own columns
        header = ("vertical_stiffness_n_per_m", "K", *TABLE3_COLUMNS[2:])
        written.append(atomic_write(out / f"table3{sfx}.csv", _table_csv(run["table3"], TABLE3_COLUMNS, header)))
        header = ("K", "bar_length_m", *BAR_LENGTH_COLUMNS[2:])
        written.append(
            atomic_write(out / f"bar_length{sfx}.csv", _table_csv(run["bar_length"], BAR_LENGTH_COLUMNS, header))
        )
    written.append(atomic_write(out / "reproduce.json", json.dumps(report_json(result), indent=2) + "\n"))
    written.append(atomic_write(out / "report.md", report_markdown(result, result.modes or None)))
    return written


def study_figure(result: ReproduceResult, figure: str = "fig10"):
    """A figure of the article as :func:`write` draws it: the main model, the converged one dashed over it.

    Fig. 8 (a µHz zoom about the article model's pole) is drawn in the main model alone: the
    converged model's pole lies elsewhere (:func:`write` draws its zoom apart).

    Parameters
    ----------
    result : ReproduceResult
        The run (:func:`antibend.studies.reproduce.run`).
    figure : str
        The figure's file stem (``"fig06"`` … ``"fig13"``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (``FIGURE.png`` of :func:`write`).

    Raises
    ------
    ParameterError
        ``figure`` is not one of the run's figures.
    """
    from antibend.output.plots import plot_study_figure

    models = result.models
    model, converged = models[0], (models[1] if len(models) > 1 else None)
    figures = {f.name: f for f in result.runs[model.fidelity]["figures"]}
    fig = figures[check_choice("figure", figure, list(figures))]
    other = {f.name: f for f in result.runs[converged.fidelity]["figures"]} if converged else {}
    return plot_study_figure(
        fig,
        other=other.get(fig.name) if fig.name != "fig08" else None,
        names=(_model_name(model), _model_name(converged) if converged else ""),
        subtitle=result.vehicle_summary,
    )


def _model_name(m: ModelChoice) -> str:
    return (
        "article's model"
        if m.fidelity == "paper"
        else f"converged {m.fidelity.upper()} model"
        if m.fidelity == "fe"
        else m.description
    )


def _json_number(x):
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    if isinstance(x, tuple):
        return [_json_number(v) for v in x]
    if isinstance(x, dict):
        return {str(k): _json_number(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_json_number(v) for v in x]
    return x


def report_json(result: ReproduceResult) -> dict:
    """The machine-readable record of a run: vehicle, models, comparisons and verdicts.

    Numbers are keyed by stable identifiers (the claims file's); their display labels are
    given apart (``labels``), so that a changed label changes nothing a reader of the
    record looks up.

    Parameters
    ----------
    result : ReproduceResult
        The run (:func:`antibend.studies.reproduce.run`).

    Returns
    -------
    dict
        JSON-ready (non-finite numbers as text).
    """
    return {
        "vehicle": vehicle_record(result.vehicle),
        "models": {m.fidelity: m.description for m in result.models},
        "comparisons": [
            {
                "id": c.id,
                "quantity": c.quantity,
                "source": c.source,
                "case": c.case,
                "model": c.model,
                "article": _json_number(c.article),
                "computed": c.computed,
                "difference": c.difference,
                "within_precision": c.within,
                "note": c.note,
            }
            for c in result.comparisons
        ],
        "verdicts": [
            {
                "identifier": v.identifier,
                "reading_id": v.reading_id,
                "reading_label": v.reading_label,
                "model": v.model,
                "verdict": v.verdict,
                "title": v.title,
                "reading": v.reading,
                "parts": [
                    {
                        "id": p.id,
                        "test": p.test,
                        "passed": p.passed,
                        "numbers": _json_number(dict(p.numbers)),
                        "labels": dict(p.labels),
                        "cases": dict(p.cases),
                        "note": p.note,
                    }
                    for p in v.parts
                ],
            }
            for v in result.verdicts
        ],
    }


# Case keys and numbers as text ---------------------------------------------------------------
def case_label(key: str) -> str:
    """A case key (``"kz=1e+08,K=inf"``, ``"K=2,l=8.48"``) as text (``"100 MN/m, K = ∞"``).

    Parameters
    ----------
    key : str
        A case key (:func:`antibend.studies.published.case_key`); other text is returned as it is.

    Returns
    -------
    str
    """
    named = {"spring": "spring model", "no_bars": "no bars"}
    if key in named:
        return named[key]
    out = []
    for item in key.split(","):
        name, _, value = item.partition("=")
        if not _ or name not in ("kz", "K", "l"):
            return key
        x = float(value)
        out.append(
            format_quantity(x, "N/m")
            if name == "kz"
            else f"K = {'∞' if math.isinf(x) else format(x, 'g')}"
            if name == "K"
            else f"l = {x:g} m"
        )
    return ", ".join(out)


def _fmt(x) -> str:
    """Numbers of a verdict as short text."""
    if isinstance(x, bool) or x is None:
        return {True: "yes", False: "no", None: "–"}[x]
    if isinstance(x, float):
        if not math.isfinite(x):
            return "∞" if x == math.inf else str(x)
        return f"{x:.6g}"
    if isinstance(x, tuple | list):
        return "(" + ", ".join(_fmt(v) for v in x) + ")"
    if isinstance(x, dict):
        return "; ".join(f"{case_label(str(k))}: {_fmt(v)}" for k, v in x.items())
    return str(x)


def _case_text(key: str, comparisons: dict) -> str:
    c = comparisons.get(key)
    if c is None:
        return case_label(key)
    art = (
        f"{c.article[0]:.{c.decimals}f} – {c.article[1]:.{c.decimals}f}"
        if isinstance(c.article, tuple)
        else f"{c.article:.{c.decimals}f}"
    )
    return f"{c.quantity}, {c.source}, {c.case}: {c.computed:.{c.decimals + 2}f} against {art} Hz"


def _part_line(p, comparisons: dict) -> str:
    line = f"  * {p.test} — **{p.status}**"
    if p.passed is False and p.failing:
        line += "; fails for " + "; ".join(_case_text(k, comparisons) for k in p.failing)
        if 0 < len(p.passing) <= 3:
            line += "; passes for " + "; ".join(_case_text(k, comparisons) for k in p.passing)
        elif p.passing:
            line += f"; passes for the other {len(p.passing)}"
    elif p.cases and any(k in comparisons for k in p.cases):
        line += ": " + "; ".join(_case_text(k, comparisons) + ("" if ok else " (beyond)") for k, ok in p.cases.items())
    if p.numbers:
        line += ". " + ". ".join(f"{p.labels.get(k, k)}: {_fmt(v)}" for k, v in p.numbers.items())
    if p.note:
        line += f". *{p.note[0].upper()}{p.note[1:]}*"
    return line + "."


# The summary: one screen, every number quoted once -----------------------------------------------
@dataclass(frozen=True)
class Quote:
    """A number quoted in the report's summary, with the quantity it stands for.

    Attributes
    ----------
    key : str
        Stable identifier of the quantity (e.g. ``"fe:table3:kz=1e+10,K=inf"``; a relative
        difference ``"<b>/<a>"``).
    value : float
        Its value (unrounded).
    text : str
        As printed (e.g. ``"9.90 Hz"``, ``"+37 %"``).
    """

    key: str
    value: float
    text: str


@dataclass(frozen=True)
class Summary:
    """The first screen of ``report.md`` and the numbers it quotes.

    Attributes
    ----------
    lines : tuple of str
        The lines (at most :data:`SUMMARY_LINES`).
    quotes : tuple of Quote
        Every number the lines quote, by quantity.
    """

    lines: tuple[str, ...]
    quotes: tuple[Quote, ...]

    @property
    def text(self) -> str:
        """The lines as one text."""
        return "\n".join(self.lines)


#: Most lines of the summary (one screen).
SUMMARY_LINES = 60


class _Quoter:
    """Formats the summary's numbers and remembers what each stands for."""

    def __init__(self):
        self.quotes: list[Quote] = []
        self.values: dict[str, float] = {}

    def hz(self, key: str, value: float, digits: int = 2) -> str:
        text = f"{value:.{digits}f} Hz"
        self.quotes.append(Quote(key, float(value), text))
        self.values.setdefault(key, float(value))
        return text

    def count(self, key: str, value: int) -> str:
        self.quotes.append(Quote(key, float(value), str(value)))
        return str(value)

    def pct(self, key_a: str, key_b: str) -> str:
        """``b`` relative to ``a`` (both quoted before), e.g. ``"+37 %"``."""
        value = self.values[key_b] / self.values[key_a] - 1
        text = f"{100 * value:+.0f} %".replace("-", "−")
        self.quotes.append(Quote(f"{key_b}/{key_a}", value, text))
        return text


def _short_reasons(result, fid: str, q: _Quoter) -> list[str]:
    swapped = {f"table3:{case_key(*k)}": v for k, v in TABLE3_SWAPPED.items()}
    disagreeing = {i: d for d in DISAGREEMENTS for i in d.ids}
    rows = [c for c in result.comparisons if c.model == fid and c.within is False]
    out, unexplained = [], []
    for c in rows:
        where = f"{c.source}, {case_label(c.id.split(':')[1])}"
        if "not explained" in c.note:
            unexplained.append(c)
            continue
        printed = (
            q.hz(f"article:{c.id}", c.article, c.decimals)
            if not isinstance(c.article, tuple)
            else f"{q.hz(f'article:{c.id}:low', c.article[0], c.decimals)} – "
            f"{q.hz(f'article:{c.id}:high', c.article[1], c.decimals)}"
        )
        if c.id in swapped:
            out.append(
                f"* {where}: printed {printed}, computed {q.hz(f'{fid}:{c.id}', c.computed)}: the digits "
                "probably swapped (the computed value fits the row)."
            )
        elif c.id in disagreeing:
            (other,) = [i for i in disagreeing[c.id].ids if i != c.id]
            o = result.comparison(other, fid)
            out.append(
                f"* {where}: printed {printed}, computed {q.hz(f'{fid}:{c.id}', c.computed, 3)}; the article's "
                f"{o.source} prints {q.hz(f'article:{o.id}', o.article, o.decimals)} for the same case, which the "
                "model " + ("reproduces" if o.within else "does not reproduce either") + ": a disagreement within "
                "the article."
            )
        elif c.id == FIG11C_SPRING.id:
            spring = result.comparison("natural:spring:carbody_bending", fid)
            out.append(
                f"* {where}: {printed} is the spring model's undamped bending "
                f"({q.hz(f'{fid}:{spring.id}', spring.computed, 3)}) quoted again; its damped peak is "
                f"{q.hz(f'{fid}:{c.id}', c.computed, 3)}."
            )
        else:
            out.append(f"* {where}: printed {printed}, computed {q.hz(f'{fid}:{c.id}', c.computed, 3)}: {c.note}.")
    if unexplained:
        gaps = sorted(abs(c.difference) for c in unexplained)
        cases = ", ".join(f"{c.source} ({case_label(c.id.split(':')[1])})" for c in unexplained)
        low = q.hz(f"{fid}:unexplained:smallest", gaps[0], 3)
        out.append(
            f"* {cases}: {low} to {q.hz(f'{fid}:unexplained:largest', gaps[-1], 3)} from the printed values, "
            "**not explained**: the computed peaks are certified maxima and no read-out tried on all 20 cells of "
            "Table 3 reproduces them all (below, and the package's `docs/article.md`)."
        )
    return out


def report_summary(result: ReproduceResult) -> Summary:
    """The first screen of ``report.md``: what reproduces, what does not and why, the verdicts.

    Every number it quotes is recorded as a :class:`Quote` under the quantity it stands for,
    so that a reader (or a test) can check that no quantity is quoted with two values and
    that every relative difference is the one between the values quoted beside it.

    Parameters
    ----------
    result : ReproduceResult
        The run (:func:`antibend.studies.reproduce.run`).

    Returns
    -------
    Summary
        At most :data:`SUMMARY_LINES` lines.
    """
    q = _Quoter()
    models = result.models
    main = models[0].fidelity
    conv = models[1].fidelity if len(models) > 1 else None
    lines = ["## Summary", ""]
    rows = [c for c in result.comparisons if c.model == main]
    if result.changes:
        lines += [
            "**What reproduces.** This vehicle is not the article's reference vehicle, so the article's printed "
            "numbers are shown below for orientation and not judged; the statements are judged on this vehicle's "
            "numbers.",
            "",
        ]
    else:
        n_in = sum(bool(c.within) for c in rows)
        lines += [
            f"**What reproduces.** The {_model_name(models[0])} reproduces {q.count(f'{main}:within', n_in)} of the "
            f"{q.count('printed', len(rows))} numbers the article prints to their printed precision. The others:",
            "",
            *_short_reasons(result, main, q),
            "",
        ]
    if conv:
        run_p, run_c = result.data[main], result.data[conv]

        def versus(key, converged: float, article: float, digits: int = 2) -> str:
            # the converged value against the article model's, and the difference relative to the
            # latter: the direction of the detail tables' "vs article's model" column
            a = q.hz(f"{conv}:{key}", converged, digits)
            b = q.hz(f"{main}:{key}", article, digits)
            return f"{a} against {b} ({q.pct(f'{main}:{key}', f'{conv}:{key}')})"

        def printed(id):
            return versus(id, result.comparison(id, conv).computed, result.comparison(id, main).computed)

        none_id = "natural:no_bars:carbody_bending"
        agree = f"{q.hz(f'{conv}:{none_id}', result.comparison(none_id, conv).computed, 4)} against "
        agree += q.hz(f"{main}:{none_id}", result.comparison(none_id, main).computed, 4)
        lowest = versus(
            "bars_lowest:kz=1e+10", run_c.fastening(1e10).bars_modes_hz[0], run_p.fastening(1e10).bars_modes_hz[0]
        )
        differ = [
            v.name
            for v in result.verdicts
            if v.model == main and v.verdict != result.verdict(v.identifier, conv, v.reading_id).verdict
        ]
        lines += [
            f"**What does not, and why.** The article keeps one bending mode per beam; the {_model_name(models[1])} "
            "has as many bending shapes as its mesh allows (below, converged against the article's model). "
            f"Without bars the two agree (carbody bending {agree}). With the bars the one-mode model is "
            "over-stiff: the carbody bending of the spring model is "
            f"{printed('natural:spring:carbody_bending')}, with the bars as beams (10 GN/m, K = ∞, damped peak) "
            f"{printed('table3:kz=1e+10,K=inf')}, and the bars' lowest mode at 10 GN/m {lowest}. The bars act "
            "on the carbody through "
            "forces and moments concentrated at their two supports, which excite its higher bending modes; a "
            "single free–free bending shape cannot take the curvature they impose between the supports, and a "
            "Rayleigh–Ritz estimate with too few shapes lies above the true frequency. The stiffly held bars bow "
            "between their supports, a shape their one free–free bending mode cannot take either. Verdicts that "
            "differ between the models: " + (", ".join(differ) or "none") + ".",
            "",
        ]
    head = ("", "statement", *(_model_name(m) for m in models))
    table = [
        (v.name, v.title, *(result.verdict(v.identifier, m.fidelity, v.reading_id).verdict for m in models))
        for v in result.verdicts
        if v.model == main
    ]
    lines += [
        "**The verdicts** (*holds*: every test passes; *partly*: some do; *does not hold*: none does; *not fully "
        "judged*: every judged test passes, some could not be judged). Each statement, its reading and its tests "
        "are below; why each reading is the article's is in the package's `docs/article.md`.",
        "",
        *md_table(head, table).splitlines(),
    ]
    return Summary(tuple(lines), tuple(q.quotes))


# The detail --------------------------------------------------------------------------------------
def _yes_no(within) -> str:
    return "n/a (reference vehicle's number)" if within is None else ("yes" if within else "no")


def _comparison_section(result: ReproduceResult) -> list[str]:
    parts = [
        "## Every number the article prints, beside the computed one",
        "",
        "The article's values are those it prints; a value is *within printed precision* when it differs "
        "by at most half a unit of the last printed digit (for a bracket: lies inside it). The peaks are "
        "exact maxima of |H_c(l_c/2)| (roots of d|H|/df), the natural frequencies exact eigenvalues.",
        "",
    ]
    if result.changes:
        parts += [
            f"**These numbers belong to the article's reference vehicle** (preset `{base_preset(result.vehicle)}`); "
            "this run's vehicle differs from it, so they are shown for orientation and not judged.",
            "",
        ]
    for m in result.models:
        rows = [c for c in result.comparisons if c.model == m.fidelity]
        parts += [f"### {m.description}", ""]
        table = []
        for c in rows:
            art = (
                f"{c.article[0]:.{c.decimals}f} – {c.article[1]:.{c.decimals}f}"
                if isinstance(c.article, tuple)
                else f"{c.article:.{c.decimals}f}"
            )
            table.append(
                (
                    c.quantity,
                    c.source,
                    c.case,
                    f"{c.computed:.{c.decimals + 2}f}",
                    art,
                    f"{c.difference:+.{c.decimals + 1}f}",
                    _yes_no(c.within),
                    c.note,
                )
            )
        parts += [
            md_table(
                (
                    "quantity",
                    "source",
                    "case",
                    "computed [Hz]",
                    "article [Hz]",
                    "difference [Hz]",
                    "within printed precision",
                    "note",
                ),
                table,
            ),
            "",
        ]
        n_in = sum(bool(c.within) for c in rows)
        parts += [f"{n_in} of {len(rows)} within the printed precision.", ""]
    return parts


def _statements_section(result: ReproduceResult) -> list[str]:
    models = result.models
    comparisons = {m.fidelity: {c.id: c for c in result.comparisons if c.model == m.fidelity} for m in models}
    parts = [
        "## The article's statements, judged",
        "",
        "Each statement of the article's Section 4 (F6–F13, U1, U2, F12c), its abstract (A1) and each of its "
        "numbered conclusions (Section 5, (a)–(f)) is given in paraphrase under its identifier, turned into tests "
        "on this run's numbers (one sentence says how, one why), and judged in "
        + " and in ".join(f"the {_model_name(m)}" for m in models)
        + ". A statement the article's words allow to be read two ways is judged in both. Only the cases that "
        "fail are listed under *fails*.",
        "",
    ]
    for identifier in result.claims:
        claim = result.claims[identifier]
        parts += [f"### {identifier}: {claim.title}", "", f"*The article* ({claim.source}): {claim.statement}", ""]
        for reading in claim.readings:
            name = f" ({reading.label})" if reading.label else ""
            parts += [f"*Tested as{name}:* {reading.text}", "", f"*Why:* {reading.why}", ""]
            for m in models:
                v = result.verdict(identifier, m.fidelity, reading.id)
                parts.append(f"* **{_model_name(m)}{name}: {v.verdict}.**")
                parts += [_part_line(p, comparisons[m.fidelity]) for p in v.parts]
            parts.append("")
    return parts


def _modes_table(modes, f_max: float | None) -> str:
    if f_max is None:
        return modes.table()
    keep = int(sum(f <= f_max for f in modes.natural_frequency_hz))
    lines = modes.table().splitlines()
    return "\n".join(lines[: 2 + keep] + [f"({len(modes) - keep} modes above {f_max:g} Hz not listed)"])


def _branch_cells(r: dict) -> list[str]:
    other = r.get("other_peak_frequency_hz", math.nan)
    branch = r.get("branch_peak_frequency_hz", math.nan)
    return [
        f"{r.get('carbody_bending_share', math.nan):.3f}",
        "" if not math.isfinite(other) else f"{other:.4f}",
        r.get("follows", ""),
        "" if r.get("follows") == "branch" or not math.isfinite(branch) else f"{branch:.4f}",
    ]


def _conv_cell(r: dict) -> str:
    """The converged model's carbody bending peak, with its branch's where the branch lost the character."""
    text = f"{r['peak_frequency_hz']:.4f}"
    if r.get("follows", "branch") != "branch":
        text += f" ({r['follows']}; branch {r['branch_peak_frequency_hz']:.4f}, share {r['branch_carbody_bending_share']:.2f})"
    return text


def _pct(a: float, b: float) -> str:
    return f"{b / a - 1:+.2%}"


def _peak_rows(study: str, keys: tuple, main: dict, conv: dict | None, pub: dict, fidelity: str, missing: str):
    """Rows of a peak table (Table 3, the length study): the case, the main model's peak and branch,
    the converged model's beside it (``conv``), and the article's value (``missing`` where it has none).
    """
    rows = []
    for i, r in enumerate(main[study]):
        c = pub.get((f"{study}:{case_key(**{k: r[k] for k in keys})}", fidelity))
        row = [*(r[k] for k in keys), f"{r['peak_frequency_hz']:.4f}", *_branch_cells(r)]
        if conv:
            rc = conv[study][i]
            row += [_conv_cell(rc), _pct(r["peak_frequency_hz"], rc["peak_frequency_hz"])]
        rows.append(row + [f"{c.article:.2f}" if c else missing])
    return rows


def report_markdown(result: ReproduceResult, modes: dict | None = None) -> str:
    """The Markdown report of a reproduce run (:func:`antibend.studies.reproduce.run`).

    It opens with one screen (:func:`report_summary`: what reproduces, what does not and
    why, the verdict table) and keeps the detail below: every printed number beside the
    computed one, every statement with its readings and tests, Table 3, the length study,
    Fig. 8, the modes and the figures.

    Parameters
    ----------
    result : ReproduceResult
        The run (:func:`antibend.studies.reproduce.run`).
    modes : dict, optional
        ``(fidelity, bars)`` → :class:`~antibend.analysis.results.Modes` of the vehicle,
        for the table of its modes (None: no such table).

    Returns
    -------
    str
        The report.
    """
    models = result.models
    runs = result.runs
    main = runs[models[0].fidelity]
    conv = runs[models[1].fidelity] if len(models) > 1 else None
    parts = [
        "# antibend reproduce: the carbody – anti-bending bars studies",
        "",
        f"Vehicle: `{result.vehicle_summary}`. Models: "
        + "; ".join(f"{_model_name(m)} — {m.description}" for m in models)
        + ". Source: Apostol, Mazilu & Dumitriu, *Study on the dynamic response of the carbody–anti-bending bars "
        "system*, Technologies 2025, 13(1), 31. Article values are the numbers it prints; every other number "
        "was computed in this run.",
        "",
    ]
    if result.changes:
        parts += [
            "**Modified vehicle.** The article's numbers belong to its reference vehicle; this vehicle changes "
            + ", ".join(f"`{k}` = {_fmt(v)} (preset {_fmt(r)})" for k, (v, r) in result.changes.items())
            + ". The comparisons are shown, not judged; the statements are judged on this vehicle's numbers.",
            "",
        ]
    parts += [*report_summary(result).lines, "", "---", ""]
    parts += _statements_section(result)
    parts += _comparison_section(result)
    parts += [
        "## Table 3: carbody bending peak of |H_c(l_c/2)| (with damping)",
        "",
        "Each peak is that of the mode holding the largest carbody-bending kinetic-energy share, with its "
        "share and, where no mode holds more than one half, the other candidate's peak. The carbody-bending "
        "branch is also followed along K for each k_z by MAC continuation (refined where the MAC drops); "
        "`follows` says whether that branch holds the character (`branch`) or has lost it to another mode "
        "(`character`: the branch's own peak is then given, and it is the article's reading of its Table 3 "
        "through the veering at 100 MN/m). Peak frequencies are roots of d|H|/df, not grid values; the "
        "article's value is beside each.",
        "",
    ]
    pub = {(c.id, c.model): c for c in result.comparisons}
    tail = [f"{_model_name(models[1])} [Hz]", "vs article's model"] if conv else []
    rows = _peak_rows("table3", ("vertical_stiffness", "K"), main, conv, pub, models[0].fidelity, "")
    head = (
        f"{_model_name(models[0])} [Hz]",
        "carbody bending share",
        "other mixed peak [Hz]",
        "follows",
        "branch peak [Hz]",
    )
    parts += [md_table(("k_z [N/m]", "K", *head, *tail, "article [Hz]"), rows), ""]
    parts += [
        "## Bar length study (k_z = 10 GN/m, with damping)",
        "",
        "The carbody bending of each length (the mode holding most of the character), and the carbody-bending "
        "branch followed along the length for each K, as for Table 3.",
        "",
    ]
    rows = _peak_rows("bar_length", ("K", "bar_length"), main, conv, pub, models[0].fidelity, "(only plotted)")
    parts += [md_table(("K", "bar length [m]", *head, *tail, "article [Hz]"), rows), ""]
    parts += [
        "## Fig. 8: the fourth resonance for weak fastenings",
        "",
        "The carbody-centre FRF has a zero within micro-hertz of the fourth resonance (the bars' bending barely "
        "moves the carbody), so a grid scan needs a fine step to see the peak. Here the pole is the exact "
        "natural frequency and the zero is found by root-finding.",
        "",
        md_table(
            ("model", "k_z [N/m]", "pole [Hz]", "zero [Hz]", "pole–zero gap [µHz]"),
            [
                (
                    _model_name(m),
                    r["vertical_stiffness"],
                    f"{r['pole_hz']:.9f}",
                    "" if r["zero_hz"] is None else f"{r['zero_hz']:.9f}",
                    r["pole_zero_gap_hz"] * 1e6,
                )
                for m in models
                for r in runs[m.fidelity]["fourth_resonance"]
            ],
        ),
        "",
    ]
    if modes:
        parts += ["## Modes of this run's vehicle", ""]
        for m in models:
            for bars in ("none", "spring", "beam"):
                f_max = 100.0 if m.fidelity == "fe" else None
                parts += [
                    f"`--bars {bars}`, {m.description}:",
                    "",
                    "```",
                    _modes_table(modes[(m.fidelity, bars)], f_max),
                    "```",
                    "",
                ]
    parts += ["## Figures", ""]
    suffix = f"_{models[1].fidelity}" if conv else ""
    for f in main["figures"]:
        extra = ""
        if conv and f.name == "fig08":
            extra = f"; the {_model_name(models[1])}'s zoom: `fig08{suffix}.png` (fig08{suffix}.csv)"
        elif conv:
            extra = f"; dashed: {_model_name(models[1])} ({f.name}{suffix}.csv)"
        parts.append(f"* `{f.name}.png` ({f.name}.csv): {f.title}{extra}")
    if conv:
        parts += ["", f"Tables of the {_model_name(models[1])}: `table3{suffix}.csv`, `bar_length{suffix}.csv`."]
    parts += ["", "Everything above, machine-readable: `reproduce.json`."]
    return "\n".join(parts) + "\n"


def _escape(cell: str) -> str:
    return cell.replace("|", "&#124;")


def claims_markdown(claims) -> str:
    """The claims data as Markdown: each statement, its readings and their defence, and the thresholds.

    ``docs/article.md`` holds this text between its ``claims`` markers
    (``python docs/article_claims.py --write``; ``tests/test_claims.py`` checks it).

    Parameters
    ----------
    claims : Claims
        :func:`~antibend.studies.claims.load_claims`.

    Returns
    -------
    str
    """
    out = [
        "| words of the article | reading | threshold |",
        "|---|---|---|",
        *(
            f"| {_escape(t.words)} | {_escape(t.reading)} | `{name}` = {t.value:g} |"
            for name, t in claims.thresholds.items()
        ),
        "",
    ]
    for identifier in claims:
        c = claims[identifier]
        out += [f"**{identifier}** — {c.title} ({c.source}). *{c.statement}*", ""]
        for r in c.readings:
            name = f" ({r.label})" if r.label else ""
            out += [f"* *Reading{name}:* {r.text} *Why:* {r.why}"]
            out += [f"  * `{p.id}`: {p.test}" for p in c.parts_of(r.id)]
        out.append("")
    return "\n".join(out).rstrip() + "\n"
