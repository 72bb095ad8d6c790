"""``antibend reproduce``: run every study of the article and write its outputs.

Writes, into one folder, a PNG per figure of the article (Figs. 6–13), the data
behind each as CSV, ``table3.csv``, ``bar_length.csv`` and ``report.md`` with
every computed value beside the article's published one where it is known.
Each file is written atomically.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable

import numpy as np

from ._io import atomic_write, ensure_writable_dir
from .analysis import natural_modes
from .parameters import Vehicle
from .studies import (
    STIFF_FASTENINGS,
    WEAK_FASTENINGS,
    Figure,
    ModelChoice,
    bar_length_study,
    fastening_series,
    fourth_resonance_zoom,
    longitudinal_study,
    natural_frequency_checks,
    reference_figure,
)

__all__ = ["csv_text", "figure_csv", "format_number", "report_markdown", "reproduce"]


def format_number(x, digits: int = 6) -> str:
    """A float for CSV/Markdown: ``inf`` for infinity, empty for None."""
    if x is None:
        return ""
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}g}" if isinstance(x, float) else str(x)


def csv_text(header, rows) -> str:
    """CSV text of ``rows`` (sequences) under ``header``."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([format_number(v, 12) if isinstance(v, float) else v for v in r])
    return buf.getvalue()


def figure_csv(fig: Figure) -> str:
    """Long-format CSV of a figure: ``panel,curve,frequency_hz,magnitude``."""
    rows = []
    for panel, curves in fig.panels.items():
        for c in curves:
            for f, h in zip(c.response.frequency_hz, np.abs(c.response.values[:, 0])):
                rows.append((panel, c.label, float(f), float(h)))
    return csv_text(("panel", "curve", "frequency_hz", "magnitude"), rows)


def _md_table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(format_number(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def reproduce(
    vehicle: Vehicle,
    out_dir,
    model: ModelChoice = ModelChoice(),
    progress: Callable[[str], None] | None = None,
) -> dict:
    """Run the studies of ``shared/spec/model.md`` §7 and write every output into ``out_dir``."""
    from .plotting import plot_study_figure, save_png

    out = ensure_writable_dir(out_dir)
    say = progress or (lambda msg: None)
    result: dict = {}
    say("natural frequencies")
    result["checks"] = natural_frequency_checks(vehicle, model)
    say("reference cases and fastening series")
    figures = [
        reference_figure(vehicle, model),
        fastening_series(vehicle, WEAK_FASTENINGS, damped=False, name="fig07", model=model),
        fastening_series(vehicle, STIFF_FASTENINGS, damped=False, name="fig09", model=model),
        fastening_series(vehicle, WEAK_FASTENINGS, damped=True, name="fig10", model=model),
        fastening_series(vehicle, STIFF_FASTENINGS, damped=True, name="fig11", model=model),
    ]
    say("fourth resonance")
    fig8, result["fourth_resonance"] = fourth_resonance_zoom(vehicle, model)
    say("longitudinal fastening study (Table 3)")
    fig12, result["table3"] = longitudinal_study(vehicle, model)
    say("bar length study")
    fig13, result["bar_length"] = bar_length_study(vehicle, model)
    figures += [fig8, fig12, fig13]
    figures.sort(key=lambda f: f.name)
    result["figures"] = figures

    say("writing figures")
    for fig in figures:
        atomic_write(out / f"{fig.name}.csv", figure_csv(fig))
        save_png(plot_study_figure(fig), out / f"{fig.name}.png")
    atomic_write(
        out / "table3.csv",
        csv_text(
            ("vertical_stiffness", "K", "peak_frequency_hz"),
            [(r["vertical_stiffness"], r["K"], r["peak_frequency_hz"]) for r in result["table3"]],
        ),
    )
    atomic_write(
        out / "bar_length.csv",
        csv_text(
            ("K", "bar_length", "peak_frequency_hz"),
            [(r["K"], r["bar_length"], r["peak_frequency_hz"]) for r in result["bar_length"]],
        ),
    )
    atomic_write(out / "report.md", report_markdown(vehicle, model, result))
    return result


def report_markdown(vehicle: Vehicle, model: ModelChoice, result: dict) -> str:
    """The Markdown report of a :func:`reproduce` run."""
    parts = [
        "# antibend reproduce: the carbody – anti-bending bars studies",
        "",
        f"Vehicle: `{vehicle.name}`. Beam model: {model.description}.",
        "Source: Apostol, Mazilu & Dumitriu, *Study on the dynamic response of the "
        "carbody–anti-bending bars system*. Article values are those it prints; an empty "
        "article cell means the article gives no number for it here. Every other number was "
        "computed in this run.",
        "",
        "## Published natural frequencies (undamped)",
        "",
    ]
    rows = []
    for r in result["checks"]:
        diff = r["computed_hz"] - r["published_hz"]
        tol = 0.5 * 10.0 ** -r["decimals"]
        rows.append(
            (
                r["case"],
                r["mode"],
                f"{r['computed_hz']:.{r['decimals'] + 2}f}",
                f"{r['published_hz']:.{r['decimals']}f}",
                f"{diff:+.2g}",
                "yes" if abs(diff) <= tol else "no",
            )
        )
    parts += [
        _md_table(
            ("case", "mode", "computed [Hz]", "article [Hz]", "difference [Hz]", "within printed precision"), rows
        ),
        "",
        "## Modes of the built-in vehicle",
        "",
    ]
    for bars in ("none", "spring", "beam"):
        m = natural_modes(model.build(vehicle, bars))
        parts += [f"`--bars {bars}`:", "", "```", m.table(), "```", ""]
    parts += [
        "## Fig. 8: the fourth resonance for weak fastenings",
        "",
        "The carbody-centre FRF has a zero within micro-hertz of the fourth resonance (the bars' "
        "bending barely moves the carbody), so a grid scan needs a sub-µHz step to see the peak. "
        "Here the pole is the exact natural frequency and the zero is found by root-finding.",
        "",
        _md_table(
            ("k_z [N/m]", "pole [Hz]", "zero [Hz]", "pole–zero gap [µHz]"),
            [
                (r["vertical_stiffness"], f"{r['pole_hz']:.9f}", f"{r['zero_hz']:.9f}", r["pole_zero_gap_hz"] * 1e6)
                for r in result["fourth_resonance"]
            ],
        ),
        "",
        "## Table 3: carbody bending peak of |H_c(l_c/2)| (with damping)",
        "",
        "Peak frequencies are roots of d|H|/df (exact to ~1e-12), not grid values. Where the "
        "carbody bending and the bars' bounce mix (k_z = 100 MN/m) the peak taken is the one of "
        "the mode whose kinetic energy is mostly the carbody's.",
        "",
        _md_table(
            ("k_z [N/m]", "K", "computed [Hz]", "article [Hz]"),
            [(r["vertical_stiffness"], r["K"], f"{r['peak_frequency_hz']:.4f}", "") for r in result["table3"]],
        ),
        "",
        "## Bar length study (k_z = 10 GN/m, with damping)",
        "",
        _md_table(
            ("K", "bar length [m]", "computed [Hz]", "article [Hz]"),
            [(r["K"], r["bar_length"], f"{r['peak_frequency_hz']:.4f}", "") for r in result["bar_length"]],
        ),
        "",
        "## Figures",
        "",
    ]
    parts += [f"* `{f.name}.png` ({f.name}.csv): {f.title}" for f in result["figures"]]
    return "\n".join(parts) + "\n"
