"""Numbers as text: CSV and Markdown tables."""

from __future__ import annotations

import csv
import io
import math

import numpy as np

from antibend.studies.article import Figure

__all__ = ["csv_text", "figure_csv", "format_number", "md_table"]


def format_number(x, digits: int = 6) -> str:
    """A float for CSV/Markdown: ``inf`` for infinity, empty for None.

    Parameters
    ----------
    x : float or None
        The value.
    digits : int
        Significant digits [-].
    """
    if x is None:
        return ""
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}g}" if isinstance(x, float) else str(x)


def csv_text(header, rows) -> str:
    """CSV text of ``rows`` (sequences) under ``header``.

    Parameters
    ----------
    header : sequence of str
        Column names.
    rows : iterable of sequence
        One sequence of values per row (floats by :func:`format_number`).
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([format_number(v, 12) if isinstance(v, float) else v for v in r])
    return buf.getvalue()


def figure_csv(fig: Figure) -> str:
    """Long-format CSV of a figure: ``panel,curve,frequency_hz,magnitude``.

    Parameters
    ----------
    fig : Figure
        A study figure (:class:`antibend.studies.article.Figure`).
    """
    import pandas as pd

    frames = [
        pd.DataFrame(
            {
                "panel": panel,
                "curve": c.label,
                "frequency_hz": c.response.frequency_hz,
                "magnitude": np.abs(c.response.values[:, 0]),
            }
        )
        for panel, curves in fig.panels.items()
        for c in curves
    ]
    return pd.concat(frames).to_csv(index=False, float_format="%.12g", lineterminator="\n")


def md_table(header, rows) -> str:
    """A Markdown table of ``rows`` (sequences) under ``header`` (floats by :func:`format_number`).

    Parameters
    ----------
    header : sequence of str
        Column names.
    rows : iterable of sequence
        One sequence of values per row.
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(format_number(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)
