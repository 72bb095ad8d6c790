"""Plots of study figures and FRFs (matplotlib's object API, no global state).

A study figure is drawn as the article lays it out (one panel per case); the colour of
a curve says what it is (carbody centre, bars middle, a reference case, a value of K or
of the bar length) and its line style which model computed it: solid for the main
model, dashed for the converged one drawn over it.  The reference cases are drawn in
black and grey, never dashed in the main model, so no converged curve shares their style.
One legend per figure explains both.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from antibend.output.files import atomic_write
from antibend.studies.article import Figure

__all__ = ["CURVE_COLOURS", "figure_to_png", "plot_study_figure", "save_png"]

#: Colours of the named curves; other curves take the colour cycle in order.
CURVE_COLOURS = {
    "carbody centre": "C0",
    "bars middle": "C3",
    "no bars": "k",
    "spring model": "0.55",
}
#: Line style of the main model and of the converged model drawn over it.
MAIN_STYLE, OVERLAY_STYLE = "-", "--"


def _colours(fig: Figure) -> dict[str, str]:
    labels = [c.label for curves in fig.panels.values() for c in curves]
    cycle = [f"C{i}" for i in (0, 1, 2, 4, 5, 6, 8, 9)]
    out, i = {}, 0
    for label in dict.fromkeys(labels):
        if label in CURVE_COLOURS:
            out[label] = CURVE_COLOURS[label]
        else:
            out[label] = cycle[i % len(cycle)]
            i += 1
    return out


def plot_study_figure(
    fig: Figure,
    *,
    other: Figure | None = None,
    names: tuple[str, str] = ("article's model", "converged model"),
    subtitle: str = "",
    title_model: str | None = None,
    log_x: bool | None = None,
):
    """Draw a study :class:`~antibend.studies.article.Figure`, optionally with a second model over it.

    Parameters
    ----------
    fig : Figure
        The main model's figure.
    other : Figure, optional
        The same figure from the converged model (same panels and curve labels), drawn dashed.
    names : (str, str)
        Names of the main and of the other model, for the legend.
    subtitle : str
        Second title line (the vehicle, see :func:`antibend.parameters.vehicle_summary`).
    title_model : str, optional
        For a figure of one model that is not the article's: its name, put in the title.
    log_x : bool, optional
        Logarithmic frequency axis (default: for curves spanning two decades up to 100 Hz or more,
        as the article's 0.1–100 Hz figures; its 0–30 Hz figures are linear).
    """
    from matplotlib.figure import Figure as MplFigure
    from matplotlib.lines import Line2D

    n = len(fig.panels)
    cols = 2 if n >= 4 else 1
    rows = -(-n // cols)
    height = 3.0 * rows + 1.0
    mfig = MplFigure(figsize=(6.0 * cols, height))  # fixed margins: a constrained layout costs more than the drawing
    mfig.subplots_adjust(
        left=0.08 if cols == 2 else 0.12,
        right=0.98,
        top=1 - 0.75 / height,
        bottom=1.15 / height,
        hspace=0.45,
        wspace=0.18,
    )
    axes = mfig.subplots(rows, cols, squeeze=False).ravel()
    colours = _colours(fig)
    for ax, (title, curves) in zip(axes, fig.panels.items()):
        f_all = np.concatenate([c.response.frequency_hz for c in curves])
        centre = 0.5 * (f_all.min() + f_all.max())
        # A window narrower than 1e-4 of its centre is drawn in µHz about the centre.
        zoom = (f_all.max() - f_all.min()) < 1e-4 * centre
        log = log_x if log_x is not None else 0 < f_all.min() <= 0.01 * f_all.max() and f_all.max() >= 100
        layers = [(curves, MAIN_STYLE, 1.1)]
        if other is not None and title in other.panels:
            layers.append((other.panels[title], OVERLAY_STYLE, 1.0))
        for layer, style, lw in layers:
            for curve in layer:
                r = curve.response
                f = (r.frequency_hz - centre) * 1e6 if zoom else r.frequency_hz
                (ax.loglog if log and not zoom else ax.semilogy)(
                    f, np.abs(r.values[:, 0]), ls=style, lw=lw, color=colours.get(curve.label, "C7")
                )
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(f"frequency − {centre:.9f} Hz [µHz]" if zoom else "frequency [Hz]")
        ax.set_ylabel("|H| [m/m]")
        ax.grid(True, which="major", alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    handles = [Line2D([], [], color=c, lw=1.5, label=label) for label, c in colours.items()]
    if other is not None:
        handles += [
            Line2D([], [], color="0.3", ls=MAIN_STYLE, label=names[0]),
            Line2D([], [], color="0.3", ls=OVERLAY_STYLE, label=names[1]),
        ]
    if len(handles) > 1:
        mfig.legend(handles=handles, loc="lower center", ncols=min(len(handles), 5), fontsize=8, frameon=False)
    title = fig.title if title_model is None else f"{title_model} — {fig.title}"
    mfig.suptitle(title + (f"\n{subtitle}" if subtitle else ""), fontsize=10)
    return mfig


def figure_to_png(mfig, dpi: int = 110) -> bytes:
    """Render a matplotlib figure to PNG bytes.

    Parameters
    ----------
    mfig : matplotlib.figure.Figure
        The figure.
    dpi : int
        Resolution [dots per inch].
    """
    buf = io.BytesIO()
    mfig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def save_png(mfig, path: str | Path, dpi: int = 110) -> Path:
    """Save a matplotlib figure as PNG, atomically.

    Parameters
    ----------
    mfig : matplotlib.figure.Figure
        The figure.
    path : str or path-like
        PNG file to write.
    dpi : int
        Resolution [dots per inch].
    """
    return atomic_write(path, figure_to_png(mfig, dpi))
