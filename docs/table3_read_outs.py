"""Why four cells of the article's Table 3 do not reproduce: the read-outs tried, with their numbers.

Run from the repository root::

    python docs/table3_read_outs.py               # print the table of read-outs (a few seconds)
    python docs/table3_read_outs.py --write       # rewrite its block in docs/article.md
    python docs/table3_read_outs.py --check       # exit 1 if docs/article.md differs
    python docs/table3_read_outs.py --exhaustive  # also every linspace/logspace grid (a minute)

The table comes from :func:`antibend.studies.claims.table3_read_outs` (the article's model, its
reference vehicle): each way the article may have computed or read its peaks, tried on all 20
cells, with the number of cells it reproduces at their printed precision and its worst cell.
``tests/test_claims.py`` renders the same table and fails when the block in docs/article.md differs.

``--exhaustive`` widens the grid read-out to the grids a plotting script would use: every
``linspace(low, high, n)`` and ``logspace(log10 low, log10 high, n)`` of the listed ends whose
step near the peaks is 1 mHz to 0.1 Hz, each printed rounded and truncated, and prints the grids
that reproduce the most cells.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
PAGE = ROOT / "docs" / "article.md"
BEGIN, END = "<!-- generated: table3-read-outs -->", "<!-- end generated -->"
#: Ends of the exhaustive grids [Hz].
LOWS, HIGHS = (0.0, 0.01, 0.05, 0.1, 0.5, 1.0), (20.0, 25.0, 30.0, 40.0, 50.0, 100.0)


def _stiffness(k: float) -> str:
    return f"{k / 1e9:g} GN/m" if k >= 1e9 else f"{k / 1e6:g} MN/m"


def table(read_outs: list[dict]) -> str:
    """The Markdown table of :func:`~antibend.studies.claims.table3_read_outs` (docs/article.md)."""
    lines = [
        "| read-out | printed | cells reproduced | worst cell | its value [Hz] | prints as | article |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in read_outs:
        kz, factor = r["worst_cell"]
        cell = f"{_stiffness(kz)}, K = {'∞' if math.isinf(factor) else format(factor, 'g')}"
        lines.append(
            f"| {r['read_out'].replace('|', '&#124;')} | {r['printing']} | {r['reproduced']} of 20 | {cell} | "
            f"{r['worst_value']:.4f} | {r['worst_shown']:.2f} | {r['worst_printed']:.2f} |"
        )
    return "\n".join(lines)


def block(text: str) -> str:
    """The generated block of ``text`` (docs/article.md), without its markers."""
    start, end = text.index(BEGIN) + len(BEGIN), text.index(END, text.index(BEGIN))
    return text[start:end].strip()


def _exhaustive(vehicle) -> None:
    from antibend.analysis.modal import pole_residue
    from antibend.analysis.sweep.grid import GridAxis
    from antibend.analysis.tracking import track_branches
    from antibend.model.arrangements import ModelChoice
    from antibend.studies.article import LONGITUDINAL_FACTORS, STIFF_FASTENINGS, with_fastening
    from antibend.studies.published import TABLE3, TABLE3_SWAPPED

    printed = {(p.parameters["vertical_stiffness"], p.parameters["K"]): p.value for p in TABLE3} | TABLE3_SWAPPED
    branches = track_branches(
        vehicle,
        "fastening.longitudinal_factor",
        LONGITUDINAL_FACTORS,
        [GridAxis("fastening.vertical_stiffness", np.array(STIFF_FASTENINGS))],
    )
    keys, forms, peaks = [], [], []
    for kz, b in zip(STIFF_FASTENINGS, branches):
        for i, factor in enumerate(b.values):
            s = ModelChoice().build(with_fastening(vehicle, vertical_stiffness=kz, longitudinal_factor=factor), "beam")
            form = pole_residue(s, s.output_rows([s.points["carbody centre"]]), np.ones(s.n_inputs))
            keys.append((kz, float(factor)))
            forms.append((form.poles, form.residues[:, 0]))
            peaks.append(float(b.peak_frequency_hz[i]))
    target = np.array([printed[k] for k in keys])

    def magnitude(j, f):
        s, h = 2j * np.pi * f, np.zeros(f.shape, complex)
        for pole, residue in zip(*forms[j]):
            h += residue / (s - pole)
        return np.abs(h)

    def best_points(nearest):
        """Grid maximum near each peak; ``nearest(j)`` gives the (n_grids, 8) grid points around peak j."""
        out = []
        for j in range(len(keys)):
            f = nearest(j)
            out.append(f[np.arange(len(f)), np.argmax(magnitude(j, f), axis=1)])
        return np.array(out).T  # (n_grids, 20)

    found = []
    offsets = np.arange(-1, 3)  # the grid points bracketing each peak and one more on each side
    for kind in ("linspace", "logspace"):
        for low in LOWS:
            for high in HIGHS:
                if kind == "logspace" and low == 0.0:
                    continue
                if kind == "linspace":
                    n = np.arange(int((high - low) / 0.1) + 1, int((high - low) / 0.001) + 2)
                    step = (high - low) / (n - 1)
                    values = best_points(
                        lambda j, low=low, step=step: (
                            low + step[:, None] * (np.floor((peaks[j] - low) / step)[:, None] + offsets)
                        )
                    )
                else:
                    span = math.log(high / low)
                    n = np.arange(int(span * 9 / 0.1) + 1, int(span * 14 / 0.001) + 2)
                    r = span / (n - 1)
                    values = best_points(
                        lambda j, low=low, r=r: (
                            low * np.exp(r[:, None] * (np.floor(np.log(peaks[j] / low) / r)[:, None] + offsets))
                        )
                    )
                for printing, add in (("rounded", 0.5), ("truncated", 0.0)):
                    shown = np.floor(values * 100 + add + 1e-9) / 100
                    good = (np.abs(shown - target) < 1e-6).sum(1)
                    i = int(np.argmax(good))
                    found.append((int(good[i]), kind, low, high, int(n[i]), printing))
                print(
                    f"  {kind}({low:g}, {high:g}, n): {len(n)} grids, at most {found[-2][0]} (rounded) and "
                    f"{found[-1][0]} (truncated) cells of 20",
                    flush=True,
                )
    found.sort(reverse=True)
    print(f"\n{len(found)} grid families searched (every n); the most cells any grid reproduces:")
    for good, kind, low, high, n, printing in found[:5]:
        print(f"  {good} of 20: {kind}({low:g}, {high:g}, {n}), {printing}")
    print(f"grids reproducing all 20 cells: {sum(f[0] == 20 for f in found)}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--write", action="store_true", help="rewrite the block in docs/article.md")
    parser.add_argument("--check", action="store_true", help="exit 1 if docs/article.md differs")
    parser.add_argument("--exhaustive", action="store_true", help="also search every linspace/logspace grid")
    args = parser.parse_args(argv)
    from antibend.parameters import reference_vehicle
    from antibend.studies.claims import table3_read_outs

    vehicle = reference_vehicle()
    text = table(table3_read_outs(vehicle))
    print(text)
    page = PAGE.read_text(encoding="utf-8")
    if args.check and block(page) != text:
        print("docs/article.md differs from the computed table", file=sys.stderr)
        return 1
    if args.write:
        start, end = page.index(BEGIN) + len(BEGIN), page.index(END, page.index(BEGIN))
        PAGE.write_text(page[:start] + "\n" + text + "\n" + page[end:], encoding="utf-8")
    if args.exhaustive:
        _exhaustive(vehicle)
    return 0


if __name__ == "__main__":
    sys.exit(main())
