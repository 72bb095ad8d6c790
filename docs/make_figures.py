"""Make the figures in docs/ and every number the README quotes from the article and comfort studies.

Run from the repository root (about two minutes on a quiet 2-core machine)::

    python docs/make_figures.py            # rewrite docs/*.png and the README's generated blocks
    python docs/make_figures.py --check    # only compare: exit 1 if the README differs

It runs ``antibend reproduce`` (the reference vehicle, the article's model and the converged
FE model) and the ``antibend comfort`` command the README shows, copies the reproduce figure the
README shows into ``docs/``, and rewrites each README block between ``<!-- generated: NAME -->`` and
``<!-- end generated -->`` from their outputs (``reproduce.json``, ``table3*.csv``,
``comfort.csv``).  ``tests/test_readme.py`` runs the same commands and fails when a block
differs.  The README's benchmark table is not produced here: it comes from a run of
``benchmarks/run.py``, which takes minutes and needs a quiet machine; ``docs/comfort_speed.png``
is drawn by the README's own Python example.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
#: The figures of ``antibend reproduce`` copied into docs/ (the README shows them).
FIGURES = ("fig10.png",)
#: The comfort command the README shows (its table is made from its comfort.csv).
COMFORT_ARGS = [
    "comfort",
    "--speeds",
    "80:200:13",
    "--track",
    "ore-high",
    "--fidelity",
    "fe",
    "--time-domain",
    "--duration",
    "300",
]
BLOCK = re.compile(r"(<!-- generated: (?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- end generated -->)", re.S)


def _fmt_case(c: dict) -> str:
    return f"{c['quantity']}, {c['case']}"


def reproduce_blocks(folder: Path) -> dict[str, str]:
    """README blocks from an ``antibend reproduce`` output folder."""
    doc = json.loads((folder / "reproduce.json").read_text())
    comps = doc["comparisons"]
    models = list(doc["models"])
    by = {(c["source"], c["quantity"], c["case"], c["model"]): c for c in comps}
    main = [c for c in comps if c["model"] == models[0]]

    def value(c, digits=None):
        d = digits if digits is not None else 4
        return f"{c['computed']:.{d}f}"

    rows = ["| number the article prints | source | article [Hz] | article's model [Hz] | converged FE [Hz] |"]
    rows.append("|---|---|---|---|---|")
    for c in main:
        art = c["article"]
        art = f"{art[0]} – {art[1]}" if isinstance(art, list) else f"{art}"
        fe = by.get((c["source"], c["quantity"], c["case"], models[-1])) if len(models) > 1 else None
        mark = "" if c["within_precision"] else " ✗"
        rows.append(
            f"| {_fmt_case(c)} | {c['source']} | {art} | {value(c)}{mark} | {value(fe) if fe else ''} |".replace(
                "|H_c(l_c/2)|", "\\|H_c(l_c/2)\\|"
            )
        )
    n_in = sum(bool(c["within_precision"]) for c in main)
    rows.append("")
    rows.append(
        f"{n_in} of {len(main)} printed numbers are reproduced to their printed precision by the article's "
        "model (✗: beyond it; `report.md` gives the reason for each, where known)."
    )
    verdicts = {(v["identifier"], v["model"]): v["verdict"] for v in doc["verdicts"]}
    ids = list(dict.fromkeys(v["identifier"] for v in doc["verdicts"]))
    vrows = ["| statement | article's model | converged FE model |", "|---|---|---|"]
    vrows += [f"| {i} | {verdicts[(i, models[0])]} | {verdicts.get((i, models[-1]), '')} |" for i in ids]
    t3 = {}
    for sfx, model in (("", models[0]), ("_fe", models[-1])):
        with open(folder / f"table3{sfx}.csv") as fh:
            for r in csv.DictReader(fh):
                t3[(float(r["vertical_stiffness"]), r["K"], model)] = float(r["peak_frequency_hz"])
    trows = ["| k_z | K | article [Hz] | article's model [Hz] | converged FE [Hz] |", "|---|---|---|---|---|"]
    for kz, k in ((1e8, "inf"), (1e8, "5"), (1e8, "2"), (1e10, "inf"), (1e10, "2"), (1e10, "0.5")):
        case = f"k_z = {kz:g} N/m, K = {k}"
        art = by[("Table 3", "carbody bending peak", case, models[0])]["article"]
        trows.append(f"| {kz:g} N/m | {k} | {art:.2f} | {t3[(kz, k, models[0])]:.4f} | {t3[(kz, k, models[-1])]:.4f} |")
    return {"reproduce-numbers": "\n".join(rows), "verdicts": "\n".join(vrows), "table3-excerpt": "\n".join(trows)}


def comfort_block(folder: Path) -> str:
    """The README's comfort table from a ``comfort.csv``: a_w / N_MVZ at 80, 160, 200 km/h."""
    with open(folder / "comfort.csv") as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    get = {(float(r["speed_kmh"]), r["bars"], r["position"]): r for r in rows}
    speeds = (80.0, 160.0, 200.0)
    bars = [b for b in dict.fromkeys(r["bars"] for r in rows)]
    none, fitted = bars[0], bars[-1]
    head = ["position"] + [f"{s:g} km/h, {'no bars' if b == none else 'bars'}" for s in speeds for b in (none, fitted)]
    out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for pos in ("centre", "front", "rear"):
        cells = []
        for s in speeds:
            for b in (none, fitted):
                r = get[(s, b, pos)]
                cells.append(f"{float(r['weighted_rms']):.3f} / {float(r['n_mvz']):.2f}")
        out.append(f"| {pos} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def readme_blocks(text: str) -> dict[str, str]:
    """The generated blocks of a README text, by name."""
    return {m["name"]: m["body"].rstrip("\n") for m in BLOCK.finditer(text)}


def replace_blocks(text: str, blocks: dict[str, str]) -> str:
    """``text`` with each generated block's body replaced by ``blocks[name]`` (others kept)."""

    def sub(m):
        body = blocks.get(m["name"], m["body"].rstrip("\n"))
        return f"{m.group(1)}{body}\n{m.group(4)}"

    return BLOCK.sub(sub, text)


def run(argv: list[str]) -> None:
    from antibend.cli import main

    code = main(argv)
    if code != 0:
        raise SystemExit(f"antibend {' '.join(argv)} failed with status {code}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="compare only; exit 1 if the README differs")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        run(["reproduce", "--out", str(tmp / "reproduce")])
        run([*COMFORT_ARGS, "--out", str(tmp / "comfort")])
        blocks = reproduce_blocks(tmp / "reproduce") | {"comfort-table": comfort_block(tmp / "comfort")}
        text = README.read_text(encoding="utf-8")
        new = replace_blocks(text, blocks)
        if args.check:
            differ = [k for k, v in readme_blocks(text).items() if blocks.get(k, v) != v]
            print("README up to date" if not differ else f"README blocks differ: {', '.join(differ)}")
            return 1 if differ else 0
        for name in FIGURES:
            shutil.copyfile(tmp / "reproduce" / name, ROOT / "docs" / name)
        README.write_text(new, encoding="utf-8")
        print(f"wrote {', '.join(FIGURES)} into docs/ and {len(blocks)} README blocks")
    return 0


if __name__ == "__main__":
    sys.exit(main())
