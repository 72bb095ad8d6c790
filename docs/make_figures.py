"""Make the figures in docs/ and every number the README quotes from the article and comfort studies.

Run from the repository root (about four minutes on a quiet 2-core machine)::

    python docs/make_figures.py            # rewrite docs/*.png and the README's generated blocks
    python docs/make_figures.py --check    # only compare: exit 1 if the README differs

It runs ``antibend reproduce`` (the reference vehicle, the article's model and the converged
FE model) and the ``antibend comfort``, ``antibend design`` and ``antibend uncertainty`` commands
the README shows, copies the reproduce figure and the design front the README shows into
``docs/``, and rewrites each README block between ``<!-- generated: NAME -->`` and
``<!-- end generated -->`` from their outputs (``reproduce.json``, ``table3*.csv``,
``comfort.csv``, the design's ``summary.json`` and ``pareto.csv``, the uncertainty run's
``summary.csv``, ``sobol.csv``, ``convergence.csv`` and ``samples.nc``).
``tests/test_readme.py`` runs the same commands and fails when a block differs.  The README's benchmark table is not produced here: it comes from a run of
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

import numpy as np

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
        rows = list(csv.DictReader(fh))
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


#: The design command the README shows (its table and findings come from its summary.json).
DESIGN_ARGS = [
    "design",
    "--vary",
    "bars.length=4:9",
    "--vary",
    "bars.diameter=0.08:0.25",
    "--track",
    "ore-low",
    "--speeds",
    "80:200:7",
]
#: The uncertainty command the README shows (its table and findings come from its outputs).
UNCERTAINTY_ARGS = [
    "uncertainty",
    "--fidelity",
    "fe",
    "--dist",
    "fastening.vertical_stiffness=loguniform:1e8:1e11",
    "--dist",
    "fastening.longitudinal_factor=uniform:0.5:5",
    "--dist",
    "carbody.mass=normal:34000:1500",
    "--dist",
    "carbody.material_damping=uniform:4e-4:8e-4",
    "--track",
    "ore-high",
    "--speeds",
    "80,160,200",
    "--samples",
    "512",
    "--quiet",
]
#: Short names of the uncertain keys in the README.
SHORT = {
    "fastening.vertical_stiffness": "k_z",
    "fastening.longitudinal_factor": "K",
    "carbody.mass": "mass",
    "carbody.material_damping": "damping",
}


def command_text(args: list[str], out: str) -> str:
    """The command line of ``args`` as the README shows it (one line, ``--out`` last)."""
    return " ".join(["antibend", *args, "--out", out])


def design_blocks(folder: Path) -> dict[str, str]:
    """README blocks from an ``antibend design`` output folder (its ``summary.json`` and ``pareto.csv``)."""
    from antibend.output.design import design_table

    doc = json.loads((folder / "summary.json").read_text())
    rows = doc["rows"]
    table = design_table(
        doc,
        ("knee", "reference", "no_bars"),
        names={"reference": "the article's reference bars"},
        key_names={"bars.length": "l [m]", "bars.diameter": "d [m]"},
    )
    lead = f"From its `report.md` ({doc['evaluated']} designs evaluated, {doc['front_size']} on the front):"
    with open(folder / "pareto.csv", newline="") as fh:
        front = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    ref, none = rows["reference"], rows["no_bars"]
    better = [
        f
        for f in front
        if float(f["bars_mass_kg"]) <= ref["bars_mass_kg"] and float(f["comfort_aw"]) <= ref["comfort_aw"]
    ]
    pos, speed = ref["worst_position"], ref["worst_speed_kmh"]
    i, j = doc["speeds_kmh"].index(speed), doc["positions"].index(pos)
    gain_worst = 1 - ref["comfort"][i][j] / none["comfort"][i][j]
    k = doc["positions"].index("centre")
    gain_centre = 1 - ref["comfort"][i][k] / none["comfort"][i][k]
    place = {"centre": "at the carbody centre", "front": "above the front bogie", "rear": "above the rear bogie"}
    heavy, light = rows["heaviest"], rows["lightest"]
    if better:
        best = min(better, key=lambda f: float(f["bars_mass_kg"]))
        text = (
            "What it means for the article's reference bars: they are dominated. Bars of "
            f"{float(best['bars.length']):.2f} m and {float(best['bars.diameter']) * 1000:.0f} mm give at least the "
            f"same worst-case comfort ({float(best['comfort_aw']):.4f} against {ref['comfort_aw']:.4f} m/s²) for "
            f"{float(best['bars_mass_kg']) / ref['bars_mass_kg']:.0%} of the mass "
            f"({float(best['bars_mass_kg']):.0f} against {ref['bars_mass_kg']:.0f} kg)"
        )
    else:
        text = "What it means for the article's reference bars: no design of the front beats them in both objectives"
    text += (
        f". The reference bars' worst case is {place[pos]} at {speed:g} km/h, where they lower a_w by "
        f"{gain_worst:.0%} against no bars ({gain_centre:.0%} at the carbody centre at that speed). Along the "
        f"front, the heaviest design ({heavy['bars_mass_kg'] / 1000:.1f} t of bars) reaches "
        f"{heavy['comfort_aw']:.4f} m/s² and the lightest ({light['bars_mass_kg']:.0f} kg) "
        f"{light['comfort_aw']:.4f} m/s², against {none['comfort_aw']:.4f} m/s² without bars."
    )
    return {"design-table": f"{lead}\n\n{table}", "design-findings": text}


def uncertainty_blocks(folder: Path) -> dict[str, str]:
    """README blocks from an ``antibend uncertainty`` output folder (summary, Sobol' indices, samples)."""
    import xarray as xr

    with open(folder / "summary.csv", newline="") as fh:
        summary = {r["output"]: {k: float(v) for k, v in r.items() if k != "output"} for r in csv.DictReader(fh)}
    with open(folder / "sobol.csv", newline="") as fh:
        sobol = list(csv.DictReader(fh))
    with open(folder / "convergence.csv", newline="") as fh:
        conv = list(csv.DictReader(fh))
    ds = xr.load_dataset(folder / "samples.nc")
    st = {(r["output"], r["key"]): float(r["ST"]) for r in sobol}
    keys = list(dict.fromkeys(r["key"] for r in sobol))

    def largest(output):
        ranked = sorted(keys, key=lambda k: -st[(output, k)])
        return ", ".join(f"{SHORT[k]} {st[(output, k)]:.2f}" for k in ranked[:3] if st[(output, k)] >= 0.02)

    speeds = [s.strip() for s in ds.attrs["speeds_kmh"].split(",")]
    outputs = [("bending frequency [Hz]", "bending_frequency_hz", 2)]
    outputs += [(f"a_w at {v} km/h [m/s²]", f"weighted_rms_centre_{v}kmh", 3) for v in speeds]
    track = ds.attrs["track"].split(":")[1].strip().replace(" level", "").split(" (")[0]
    head = f"| output (carbody centre, {track}, `{ds.attrs['weighting'].split(':')[0]}`) "
    lines = [head + "| nominal (K = ∞) | mean | 90 % range | largest ST |", "|---|---|---|---|---|"]
    for name, out, d in outputs:
        s = summary[out]
        nominal = float(ds[out].attrs["nominal"])
        lines.append(
            f"| {name} | {nominal:.{d}f} | {s['mean']:.{d}f} | {s['p05']:.{d}f}–{s['p95']:.{d}f} | {largest(out)} |"
        )
    # How far the indices moved between the last two base-sample sizes, and the intervals' half-widths.
    sizes = sorted({int(r["base_samples"]) for r in conv})
    last = {
        (r["key"], r["output"]): (float(r["S1"]), float(r["ST"])) for r in conv if int(r["base_samples"]) == sizes[-1]
    }
    prev = {
        (r["key"], r["output"]): (float(r["S1"]), float(r["ST"])) for r in conv if int(r["base_samples"]) == sizes[-2]
    }
    moved = max(max(abs(a - b) for a, b in zip(last[k], prev[k])) for k in last)
    conf = [float(r[c]) for r in sobol for c in ("S1_conf", "ST_conf") if float(r["ST"]) >= 0.02]
    n = ds.sizes["sample"]
    table = "\n".join(lines) + (
        f"\n\n({n} evaluations, seed {ds.attrs['seed']}; the indices move by at most {moved:.2f} between "
        f"{sizes[-2]} and {sizes[-1]} base samples, and the intervals of the indices above 0.02 are "
        f"±{min(conf):.2f}–{max(conf):.2f}.)"
    )
    f = ds["bending_frequency_hz"].values
    nominal = float(ds["bending_frequency_hz"].attrs["nominal"])
    b = summary["bending_frequency_hz"]
    mass = ds["carbody.mass"].values
    above = f > nominal
    lighter = float(np.mean(mass[above] < float(np.mean(mass)))) if above.any() else float("nan")
    kz, big_k = "fastening.vertical_stiffness", "fastening.longitudinal_factor"
    aw_k = max(st[(out, big_k)] for _, out, _ in outputs[1:])
    top_bending = max(keys, key=lambda k: st[("bending_frequency_hz", k)])
    damping = "carbody.material_damping"
    findings = (
        f"The longitudinal fastening factor `K` and the carbody mass decide the bending frequency between them "
        f"(ST {st[('bending_frequency_hz', big_k)]:.2f} and {st[('bending_frequency_hz', 'carbody.mass')]:.2f}); "
        f"the vertical fastening stiffness, sampled over three decades, has ST "
        f"{st[('bending_frequency_hz', kz)]:.2f}, and the structural damping "
        f"{st[('bending_frequency_hz', damping)]:.2f} (it sets the peak's height: ST "
        f"{st[('peak_magnitude', damping)]:.2f}). For the article's conclusions:\n\n"
    )
    e_holds = top_bending == big_k and b["mean"] < nominal
    findings += (
        f"* **(e)** {'is borne out, and it is the dominant uncertainty' if e_holds else 'is not borne out here'}: "
        f"`K` has the largest total index of the bending frequency ({st[('bending_frequency_hz', big_k)]:.2f}) "
        f"and up to {aw_k:.2f} of a_w at the centre. The mean bending frequency lies {nominal - b['mean']:.2f} Hz "
        f"below the rigid-fastening value ({b['mean']:.2f} against {nominal:.2f} Hz) and one car in twenty loses "
        f"more than {nominal - b['p05']:.2f} Hz; of the samples above {nominal:.2f} Hz, {lighter:.0%} have a "
        f"carbody lighter than the mean. All samples lie between {f.min():.2f} and {f.max():.2f} Hz"
    )
    if f.max() < 12.0:
        findings += (
            ", inside the 6–12 Hz band: at the converged fidelity the bars do not lift the bending out of it even "
            "when rigidly fastened, and the longitudinal elasticity keeps it deeper inside."
        )
    else:
        findings += "."
    findings += (
        f"\n* **(f)** a longer bar therefore has to win back about {nominal - b['mean']:.2f} Hz on average and about "
        f"{nominal - b['p05']:.2f} Hz for the worst car in twenty; since `k_z` hardly matters (ST "
        f"{st[('bending_frequency_hz', kz)]:.2f}), the spread of `K` is what the length must cover, and a design "
        "judged at `K = ∞` overstates its bending frequency by that much — which `antibend design --robust` "
        "accounts for."
    )
    return {"uncertainty-table": table, "uncertainty-findings": findings}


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
        run([*DESIGN_ARGS, "--quiet", "--out", str(tmp / "design")])
        run([*UNCERTAINTY_ARGS, "--out", str(tmp / "uncertainty")])
        blocks = reproduce_blocks(tmp / "reproduce") | {"comfort-table": comfort_block(tmp / "comfort")}
        blocks |= design_blocks(tmp / "design") | uncertainty_blocks(tmp / "uncertainty")
        text = README.read_text(encoding="utf-8")
        new = replace_blocks(text, blocks)
        if args.check:
            differ = [k for k, v in readme_blocks(text).items() if blocks.get(k, v) != v]
            print("README up to date" if not differ else f"README blocks differ: {', '.join(differ)}")
            return 1 if differ else 0
        for name in FIGURES:
            shutil.copyfile(tmp / "reproduce" / name, ROOT / "docs" / name)
        shutil.copyfile(tmp / "design" / "pareto.png", ROOT / "docs" / "design_pareto.png")
        README.write_text(new, encoding="utf-8")
        print(f"wrote {', '.join(FIGURES)} into docs/ and {len(blocks)} README blocks")
    return 0


if __name__ == "__main__":
    sys.exit(main())
