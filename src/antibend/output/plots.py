"""Plots of study figures and FRFs (matplotlib's object API, no global state)."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from antibend.output.files import atomic_write
from antibend.studies.article import Figure

__all__ = ["figure_to_png", "plot_study_figure", "save_png"]

#: Reference curves are drawn in black so that the study curves keep their colours across panels.
_REFERENCE_STYLES = {"no bars": {"color": "k", "ls": "--"}, "spring model": {"color": "k", "ls": ":"}}


def plot_study_figure(fig: Figure, *, log_x: bool = False):
    """Draw a study :class:`~antibend.studies.article.Figure`: one panel per entry, log amplitude axis.

    Parameters
    ----------
    fig : Figure
        A study figure (:class:`antibend.studies.article.Figure`).
    log_x : bool
        Logarithmic frequency axis.
    """
    from matplotlib.figure import Figure as MplFigure

    n = len(fig.panels)
    mfig = MplFigure(figsize=(7.5, 3.2 * n), layout="constrained")
    axes = mfig.subplots(n, 1, squeeze=False)[:, 0]
    for ax, (title, curves) in zip(axes, fig.panels.items()):
        f_all = np.concatenate([c.response.frequency_hz for c in curves])
        centre = 0.5 * (f_all.min() + f_all.max())
        # A window narrower than 1e-4 of its centre is drawn in µHz about the centre.
        zoom = (f_all.max() - f_all.min()) < 1e-4 * centre
        study_curves = [c for c in curves if c.label not in _REFERENCE_STYLES]
        colours = {c.label: f"C{i}" for i, c in enumerate(study_curves)}
        for curve in curves:
            r = curve.response
            mag = np.abs(r.values[:, 0])
            f = (r.frequency_hz - centre) * 1e6 if zoom else r.frequency_hz
            (ax.loglog if log_x and not zoom else ax.semilogy)(
                f,
                mag,
                label=curve.label,
                lw=1.0,
                **_REFERENCE_STYLES.get(curve.label, {"color": colours.get(curve.label)}),
            )
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(f"frequency − {centre:.9f} Hz [µHz]" if zoom else "frequency [Hz]")
        ax.set_ylabel("|H| [m/m]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    mfig.suptitle(fig.title, fontsize=11)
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
