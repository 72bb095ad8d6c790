"""``antibend reproduce``: run every study of the article and write its outputs.

Writes, into one folder, a PNG per figure of the article (Figs. 6–13), the data
behind each as CSV, ``table3.csv``, ``bar_length.csv`` and ``report.md`` with
every computed value beside the article's published one where it is known.
Each file is written atomically.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from antibend.analysis.modes import natural_modes
from antibend.model.arrangements import ModelChoice
from antibend.output.files import atomic_write, ensure_writable_dir
from antibend.output.tables import csv_text, figure_csv, md_table
from antibend.parameters import Vehicle
from antibend.studies.article import (
    BARELY_SHARE,
    SATURATION_GAP,
    STRONG_LOSS_SHARE,
    Figure,
    evaluate_conclusions,
    run_studies,
)

#: The converged model every run is compared with: finite elements, default mesh.
CONVERGED = ModelChoice("fe")

__all__ = ["report_markdown", "reproduce"]


def overlay_figure(fig: Figure, other: Figure, other_label: str):
    """Draw ``fig`` and, dashed in the same colours, the curves of ``other`` (same panels)."""
    from antibend.output.plots import plot_study_figure

    mfig = plot_study_figure(fig)
    for ax, (title, curves) in zip(mfig.axes, fig.panels.items()):
        colours = {c.label: line.get_color() for c, line in zip(curves, ax.get_lines())}
        for curve in other.panels.get(title, []):
            r = curve.response
            ax.semilogy(
                r.frequency_hz, np.abs(r.values[:, 0]), "--", lw=0.9, color=colours.get(curve.label, "grey"), alpha=0.9
            )
        ax.plot([], [], "k--", lw=0.9, label=other_label)
        ax.legend(fontsize=7)
    return mfig


def _table_csv(rows, keys) -> str:
    return csv_text(keys, [tuple(r[k] for k in keys) for r in rows])


def reproduce(
    vehicle: Vehicle,
    out_dir,
    model: ModelChoice = ModelChoice(),
    progress: Callable[[str], None] | None = None,
    converged: ModelChoice | None = CONVERGED,
) -> dict:
    """Run the studies of the article (its Section 4) and write every output into ``out_dir``.

    Parameters
    ----------
    vehicle : Vehicle
        Parameters.
    out_dir : path
        Output folder (created).
    model : ModelChoice
        The model of the main outputs (default: the article's).
    progress : callable, optional
        Called with a short message per step.
    converged : ModelChoice or None
        The converged model run beside it (default: finite elements, default
        mesh); None, or the same as ``model``, skips it.  Its tables go to
        ``*_fe.csv``, its curves are drawn dashed over the figures, and the
        article's conclusions are judged in both.

    Returns
    -------
    dict
        ``checks``, ``figures``, ``fourth_resonance``, ``table3``, ``bar_length``,
        ``conclusion_data`` of ``model``; ``converged`` (the same for the
        converged model, or None) and ``conclusions``.
    """
    from threadpoolctl import threadpool_limits

    from antibend.output.plots import plot_study_figure, save_png

    out = ensure_writable_dir(out_dir)
    say = progress or (lambda msg: None)
    if converged == model:
        converged = None
    with threadpool_limits(1):  # small dense matrices: BLAS threads only contend
        result = run_studies(vehicle, model, say)
        result["converged"] = run_studies(vehicle, converged, say) if converged else None
        say("modes of the built-in vehicle")
        result["modes"] = {
            (m, bars): natural_modes(m.build(vehicle, bars))
            for m in filter(None, (model, converged))
            for bars in ("none", "spring", "beam")
        }
    models = {model.description: result["conclusion_data"]}
    if converged:
        models[converged.description] = result["converged"]["conclusion_data"]
    result["conclusions"] = evaluate_conclusions(models)

    say("writing figures")
    conv = result["converged"]
    other = {f.name: f for f in conv["figures"]} if conv else {}
    suffix = f"_{converged.fidelity}" if converged else ""
    for fig in result["figures"]:
        atomic_write(out / f"{fig.name}.csv", figure_csv(fig))
        if fig.name in other:
            atomic_write(out / f"{fig.name}{suffix}.csv", figure_csv(other[fig.name]))
        if fig.name in other and fig.name != "fig08":
            mfig = overlay_figure(fig, other[fig.name], f"dashed: {converged.description}")
        else:
            mfig = plot_study_figure(fig)
        save_png(mfig, out / f"{fig.name}.png")
    if "fig08" in other:  # a µHz zoom about the article model's pole: the FE pole lies elsewhere
        save_png(plot_study_figure(other["fig08"]), out / f"fig08{suffix}.png")
    runs = [("", result)] + ([(suffix, conv)] if conv else [])
    for sfx, run in runs:
        atomic_write(
            out / f"table3{sfx}.csv", _table_csv(run["table3"], ("vertical_stiffness", "K", "peak_frequency_hz"))
        )
        atomic_write(
            out / f"bar_length{sfx}.csv", _table_csv(run["bar_length"], ("K", "bar_length", "peak_frequency_hz"))
        )
    atomic_write(out / "report.md", report_markdown(vehicle, model, result))
    return result


def _pct(a: float, b: float) -> str:
    """Relative difference ``b / a - 1`` as a signed percentage."""
    return f"{b / a - 1:+.2%}"


def _modes_table(modes, f_max: float | None) -> str:
    if f_max is None:
        return modes.table()
    keep = int(sum(f <= f_max for f in modes.natural_frequency_hz))
    lines = modes.table().splitlines()
    return "\n".join(lines[: 2 + keep] + [f"({len(modes) - keep} modes above {f_max:g} Hz not listed)"])


def _conclusions_section(result: dict) -> list[str]:
    names = list(result["conclusions"][0]["models"]) if result["conclusions"] else []
    parts = [
        "## The article's conclusions, model by model",
        "",
        "Each conclusion below is the article's conclusion *as restated here* from its studies (the "
        "article does not number them). Each is judged, with the numbers of this run, in "
        + " and in ".join(f"*{n}*" for n in names)
        + ". Peak frequencies are the damped carbody bending peaks of |H_c(l_c/2)| (Table 3 and the "
        "length study); (b) uses undamped natural frequencies and resonances (Figs. 7 and 9). Words are "
        f'turned into tests as follows: "barely stiffens" = a rise below {BARELY_SHARE:.0%} of the spring '
        f'model\'s; "strongly lowers" = the bars keep less than {STRONG_LOSS_SHARE:.0%} of their K = inf rise '
        f'at K = 0.5; "saturating toward the spring model" = increasing, with shrinking steps, ending within '
        f"{SATURATION_GAP:.0%} of it. *partly* means the test passes for some but not all of the cases.",
        "",
        md_table(("", "conclusion (as restated here)", *names), []).split("\n")[0],
        "|" + "|".join("---" for _ in range(2 + len(names))) + "|",
    ]
    for c in result["conclusions"]:
        parts.append(
            f"| ({c['letter']}) | {c['statement']} | " + " | ".join(c["models"][n]["verdict"] for n in names) + " |"
        )
    parts.append("")
    for c in result["conclusions"]:
        parts += [f"### ({c['letter']}) {c['statement']}", ""]
        for n in names:
            m = c["models"][n]
            parts.append(f"* **{n}: {m['verdict']}.** {m['evidence']}.")
        parts.append("")
    if len(names) == 2:
        same = [c["letter"] for c in result["conclusions"] if len({m["verdict"] for m in c["models"].values()}) == 1]
        differ = [c["letter"] for c in result["conclusions"] if c["letter"] not in same]
        parts += [
            f"Same verdict in both models: {', '.join(f'({x})' for x in same) or 'none'}; "
            f"different: {', '.join(f'({x})' for x in differ) or 'none'}.",
            "",
        ]
    return parts


def report_markdown(vehicle: Vehicle, model: ModelChoice, result: dict) -> str:
    """The Markdown report of a :func:`reproduce` run."""
    conv = result.get("converged")
    cname = conv["model"].description if conv else None
    parts = [
        "# antibend reproduce: the carbody – anti-bending bars studies",
        "",
        f"Vehicle: `{vehicle.name}`. Beam model: {model.description}."
        + (f" Converged model beside it: {cname}." if conv else ""),
        "Source: Apostol, Mazilu & Dumitriu, *Study on the dynamic response of the "
        "carbody–anti-bending bars system*. Article values are those it prints; an empty "
        "article cell means the article gives no number for it here. Every other number was "
        "computed in this run.",
        "",
        "## Published natural frequencies (undamped)",
        "",
    ]
    rows = []
    conv_checks = conv["checks"] if conv else [None] * len(result["checks"])
    for r, rc in zip(result["checks"], conv_checks):
        diff = r["computed_hz"] - r["published_hz"]
        tol = 0.5 * 10.0 ** -r["decimals"]
        row = [
            r["case"],
            r["mode"],
            f"{r['computed_hz']:.{r['decimals'] + 2}f}",
            f"{r['published_hz']:.{r['decimals']}f}",
            f"{diff:+.2g}",
            "yes" if abs(diff) <= tol else "no",
        ]
        if conv:
            row += [f"{rc['computed_hz']:.{r['decimals'] + 2}f}", _pct(r["computed_hz"], rc["computed_hz"])]
        rows.append(row)
    header = ["case", "mode", "computed [Hz]", "article [Hz]", "difference [Hz]", "within printed precision"]
    if conv:
        header += ["converged [Hz]", "converged vs computed"]
    parts += [md_table(header, rows), "", "## Modes of the built-in vehicle", ""]
    for m in filter(None, (model, conv["model"] if conv else None)):
        for bars in ("none", "spring", "beam"):
            modes = result["modes"][(m, bars)]
            f_max = 100.0 if m.fidelity == "fe" else None
            parts += [f"`--bars {bars}`, {m.description}:", "", "```", _modes_table(modes, f_max), "```", ""]
    parts += [
        "## Fig. 8: the fourth resonance for weak fastenings",
        "",
        "The carbody-centre FRF has a zero within micro-hertz of the fourth resonance (the bars' "
        "bending barely moves the carbody), so a grid scan needs a sub-µHz step to see the peak. "
        "Here the pole is the exact natural frequency and the zero is found by root-finding.",
        "",
    ]
    fourth = [(model.description, r) for r in result["fourth_resonance"]]
    fourth += [(cname, r) for r in conv["fourth_resonance"]] if conv else []
    parts += [
        md_table(
            ("model", "k_z [N/m]", "pole [Hz]", "zero [Hz]", "pole–zero gap [µHz]"),
            [
                (
                    name,
                    r["vertical_stiffness"],
                    f"{r['pole_hz']:.9f}",
                    "" if r["zero_hz"] is None else f"{r['zero_hz']:.9f}",
                    r["pole_zero_gap_hz"] * 1e6,
                )
                for name, r in fourth
            ],
        ),
        "",
        "## Table 3: carbody bending peak of |H_c(l_c/2)| (with damping)",
        "",
        "Peak frequencies are roots of d|H|/df (exact to ~1e-12), not grid values. Where the "
        "carbody bending and the bars' bounce mix (k_z = 100 MN/m) the peak taken is the one of "
        "the mode whose kinetic energy is mostly the carbody's.",
        "",
    ]

    def side_by_side(rows, conv_rows, keys):
        out = []
        for i, r in enumerate(rows):
            row = [r[k] for k in keys] + [f"{r['peak_frequency_hz']:.4f}"]
            if conv_rows:
                c = conv_rows[i]
                row += [f"{c['peak_frequency_hz']:.4f}", _pct(r["peak_frequency_hz"], c["peak_frequency_hz"])]
            out.append(row + [""])
        return out

    tail = ["converged [Hz]", "converged vs computed"] if conv else []
    parts += [
        md_table(
            ("k_z [N/m]", "K", "computed [Hz]", *tail, "article [Hz]"),
            side_by_side(result["table3"], conv["table3"] if conv else None, ("vertical_stiffness", "K")),
        ),
        "",
        "## Bar length study (k_z = 10 GN/m, with damping)",
        "",
        md_table(
            ("K", "bar length [m]", "computed [Hz]", *tail, "article [Hz]"),
            side_by_side(result["bar_length"], conv["bar_length"] if conv else None, ("K", "bar_length")),
        ),
        "",
    ]
    parts += _conclusions_section(result)
    parts += ["## Figures", ""]
    suffix = f"_{conv['model'].fidelity}" if conv else ""
    for f in result["figures"]:
        extra = ""
        if conv and f.name == "fig08":
            extra = f"; the converged model's zoom: `fig08{suffix}.png` (fig08{suffix}.csv)"
        elif conv:
            extra = f"; dashed: {cname} (fig{f.name[3:]}{suffix}.csv)"
        parts.append(f"* `{f.name}.png` ({f.name}.csv): {f.title}{extra}")
    if conv:
        parts += ["", f"Tables of the converged model: `table3{suffix}.csv`, `bar_length{suffix}.csv`."]
    return "\n".join(parts) + "\n"
