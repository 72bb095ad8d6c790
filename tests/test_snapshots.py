"""Every output of the main commands, unchanged: each case's files against its committed digest.

Each case of :data:`CASES` runs one command line in a child process (``processes.antibend``),
in a fresh folder with relative paths, and :func:`digest` summarises what it wrote (and its
exit status, stdout and stderr) as ``tests/snapshots/CASE.json``; ``tests/snapshots/make.py``
writes those files.  The test compares a new run's digest with the committed one: the list of
files, every name, header, label and the text around the numbers exactly; every number to
the case's relative tolerance (:func:`tolerance`), with the two allowances below.

How numbers are compared (:func:`_close`):

* an integer as printed (no point, no exponent) exactly: counts, seeds, sizes, indices;
* a decimal number ``b`` as printed, against ``a``: ``|a - b| <= u + rtol * max(|b|, scale)``.
  ``u`` is the mean of the two numbers' units of the last printed digit (the CSVs keep 10 to 12
  significant digits, a column's most, as trailing zeros are dropped; the reports 3 to 5, each
  number its own; JSON, TOML and netCDF every digit, u = 0): two values within ``rtol`` print
  the same digits, or digits one unit apart when the value lies at a rounding boundary, and
  the test accepts exactly those.
  ``scale`` is the largest magnitude among the numbers of the same column (CSV), variable
  (netCDF) or list (JSON), the number itself elsewhere: an eigensolver's error is relative to
  the largest eigenvalue, not to each, and a value that is a difference of larger ones (a phase
  near zero, a Sobol' index near zero, a correlation) carries the error of those.

The tolerance (:func:`tolerance`), from the solvers each case runs:

* Eigen-solves.  LAPACK's ``geev`` is backward stable: every pole of the 2n × 2n state matrix
  moves by about ``p(n) eps |s_max|``, taken here with ``p(n) = 2n``, i.e. a relative error
  ``2n eps f_max / f`` of a mode at ``f``; near a resonance of damping ratio ``zeta`` an FRF,
  and so a PSD, an ``a_w``, a peak read from it, moves by that over ``zeta``.  The bound takes
  the lowest mode and the lightest damping up to 100 Hz of each model of the case (carbody
  alone and full vehicle): ``2n eps f_max / (f_min zeta_min)``, 1.1e-8 for the article's model
  (n = 10 with the vehicle, f_max / f_min = 1400, zeta_min 5.8e-4) and 2.0e-8 for the
  converged one (n = 32, f_max / f_min = 4000, zeta_min 2.9e-3).  The Newton
  refinement of the batched poles (``analysis.poles``, settled at ``SETTLED = 1e-14``) and the
  peaks' and read-outs' ``brentq`` (``xtol`` 1e-13 to 1e-15 relative) stop far below that.
  Seeded draws (the track, Saltelli's design, the bootstrap, NSGA-II) repeat exactly.
* The fit (calibrate).  ``calibration.fit._solve`` stops ``least_squares`` at
  ``xtol = ftol = gtol = 1e-12`` (:data:`FIT_FTOL`).  Near the minimum the cost is
  ``F* + |J dx|^2 / 2``, and ``ftol`` stops it once a step gains less than ``ftol F``: then
  ``|J dx| <= sqrt(ftol) |r|`` and each estimate is within ``sqrt(ftol) sqrt(dof) sigma_i``
  of the minimum (``sigma_i`` its standard error, ``|r|^2 = dof s^2``).  The bound adds that,
  relative to each estimate, read from the committed ``estimates.csv`` (the intervals are
  ``± 1.96 sigma``): 8.2e-8 for the example's 2368 residuals (sigma up to 1.7e-3 of the
  estimate), 9.9e-8 with the eigen-solve bound of its 20-element model.

Two runs on this machine give the same digests to the last printed digit (comfort, design,
uncertainty and calibrate compared with rtol = 0), so the tolerance is the room a refactoring
has to reorder the arithmetic, not room for noise.

A case slower than about 10 s here is marked slow.  Run times of the commands on this
two-core machine (quiet, and shared with other work): comfort 6 to 10 s, design 6 to 8 s,
uncertainty 10 to 13 s, calibrate 10 to 28 s, reproduce 52 to 60 s: reproduce always runs the
converged finite-element model, at its default mesh, beside the article's, and has no smaller
case.

What varies from run to run is masked before anything is digested, in one place: :data:`MASKS`.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
import shutil
import struct
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from processes import antibend

ROOT = Path(__file__).resolve().parent.parent
SNAPSHOTS = Path(__file__).resolve().parent / "snapshots"
EXAMPLE_DATA = ROOT / "examples" / "data"

#: ``ftol`` of the fit's ``least_squares`` (``antibend.calibration.fit._solve``).
FIT_FTOL = 1e-12
#: Top of the band whose lightest damping the eigen-solve bound takes [Hz] (the comfort band).
BAND_HZ = 100.0
#: CSVs with more data rows than this are digested by blocks of :data:`BLOCK_ROWS` rows (below).
MAX_ROWS = 5000
BLOCK_ROWS = 100


@dataclass(frozen=True)
class Case:
    """One command line, the inputs copied beside it, and the models whose solves it runs."""

    name: str
    argv: tuple[str, ...]
    models: tuple[tuple[str, int | None], ...]
    inputs: tuple[Path, ...] = ()
    fit: bool = False
    slow: bool = False


_UNCERTAIN = ("fastening.vertical_stiffness=loguniform:1e8:1e11", "fastening.longitudinal_factor=uniform:0.5:5")
_UNCERTAIN += ("carbody.mass=normal:34000:1500",)
_FIT = ("fastening.vertical_stiffness", "carbody.material_damping", "suspension.vertical_damping")

#: The cases: the sizes of the commands' own tests (tests/test_cli.py, test_comfort.py,
#: test_design.py, test_uncertainty.py, test_calibration.py).  Every output goes to ``out``.
CASES = (
    Case(
        "reproduce",
        ("reproduce", "--quiet", "--out", "out"),
        models=(("paper", None), ("fe", None)),
        slow=True,
    ),
    Case(
        "comfort",
        ("comfort", "--speeds", "90,150", "--track", "ore-high", "--fidelity", "paper", "--time-domain")
        + ("--duration", "10", "--quiet", "--out", "out"),
        models=(("paper", None),),
    ),
    Case(
        "design",
        ("design", "--vary", "bars.length=4:9", "--vary", "bars.diameter=0.08:0.25", "--track", "ore-low")
        + ("--speeds", "100,180", "--fidelity", "paper", "--population", "8", "--generations", "2")
        + ("--quiet", "--out", "out"),
        models=(("paper", None),),
    ),
    Case(
        "uncertainty",
        ("uncertainty", *[a for d in _UNCERTAIN for a in ("--dist", d)], "--samples", "32", "--seed", "3")
        + ("--fidelity", "paper", "--quiet", "--out", "out"),
        models=(("paper", None),),
        slow=True,
    ),
    Case(
        "calibrate",
        ("calibrate", "--measured", "synthetic_carbody.uff", "--f-min", "0.5", "--fidelity", "fe")
        + ("--elements", "20", *[f"--fit={k}" for k in _FIT], "--quiet", "--out", "out"),
        models=(("fe", 20),),
        inputs=(EXAMPLE_DATA / "synthetic_carbody.uff", EXAMPLE_DATA / "synthetic_carbody_layout.toml"),
        fit=True,
        slow=True,
    ),
)


# What varies from run to run ----------------------------------------------------------------
#: ``(pattern, replacement, reason)``, applied to every text (file, stdout, stderr) before it is
#: digested.  ``{run}`` and ``{repo}`` stand for the run's folder and the repository.
MASKS = (
    ("{run}", "<run>", "the run's folder is a new temporary each time (the cases give relative paths)"),
    ("{repo}", "<repo>", "the repository's absolute path depends on the checkout"),
    (r" in \d+(?:\.\d+)? s\b", " in <seconds> s", "the elapsed wall-clock time that stdout reports"),
)


def _mask(text: str, run: Path) -> str:
    for pattern, replacement, _ in MASKS:
        if pattern in ("{run}", "{repo}"):
            path = str(run if pattern == "{run}" else ROOT)
            text = text.replace(path, replacement)
        else:
            text = re.sub(pattern, replacement, text)
    return text


# Digests ------------------------------------------------------------------------------------
#: A number as printed, not inside a word (``fig06`` and ``F6`` are names, not numbers).
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+(?:\.\d+)?|\.\d+)(?:[eE][-+]?\d+)?(?![\w.]*[A-Za-z_])")
PLACEHOLDER = "<n>"


def split_numbers(text: str) -> dict:
    """A text as its words with every number a placeholder, and the numbers as printed."""
    return {"text": NUMBER.sub(PLACEHOLDER, text), "numbers": NUMBER.findall(text)}


def join_numbers(split: dict) -> str:
    """The text of :func:`split_numbers` again."""
    parts = split["text"].split(PLACEHOLDER)
    return "".join(p + n for p, n in zip(parts, [*split["numbers"], ""]))


def _number(cell: str) -> float | None:
    try:
        return float(cell)
    except ValueError:
        return None


def _csv(text: str) -> dict:
    lines = text.splitlines()
    comments = [line for line in lines if line.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(line for line in lines if not line.startswith("#")))))
    header, rows = (rows[0], rows[1:]) if rows else ([], [])
    out = {"kind": "csv", "comments": [split_numbers(c) for c in comments], "header": header}
    if len(rows) <= MAX_ROWS:
        return out | {"rows": rows}
    # A long table (the article's figures: up to 96 000 rows): the label columns whole (as runs
    # of equal values), each numeric column as the mean of each block of BLOCK_ROWS rows, the
    # first and last rows whole.  A change of one cell by 100 rtol of its
    # magnitude still shows.
    columns = list(zip(*rows))
    numeric = [all(_number(c) is not None for c in col) for col in columns]
    blocks = {}
    for name, col, is_number in zip(header, columns, numeric):
        if is_number:
            x = np.array([float(c) for c in col])
            pad = -len(x) % BLOCK_ROWS
            mean = np.nanmean(np.pad(x, (0, pad), constant_values=np.nan).reshape(-1, BLOCK_ROWS), axis=1)
            blocks[name] = {"mean": [repr(float(v)) for v in mean]}
        else:
            runs = []
            for c in col:
                if runs and runs[-1][0] == c:
                    runs[-1][1] += 1
                else:
                    runs.append([c, 1])
            blocks[name] = {"runs": runs}
    return out | {"n_rows": len(rows), "first": rows[0], "last": rows[-1], "blocks": blocks}


def _plain(value):
    """netCDF values and attributes as JSON (numbers as repr: every digit kept)."""
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _netcdf(path: Path, run: Path) -> dict:
    import xarray as xr

    with xr.open_dataset(path) as ds:

        def variable(v):
            return {
                "dims": list(v.dims),
                "dtype": str(v.dtype),
                "attrs": {k: _plain(a) for k, a in v.attrs.items()},
                "values": _plain(v.values),
            }

        return {
            "kind": "netcdf",
            "dims": {k: int(n) for k, n in ds.sizes.items()},
            "attrs": {k: _mask(a, run) if isinstance(a, str) else _plain(a) for k, a in ds.attrs.items()},
            "coords": {k: variable(v) for k, v in ds.coords.items()},
            "data_vars": {k: variable(v) for k, v in ds.data_vars.items()},
        }


def _image(path: Path) -> dict:
    data = path.read_bytes()
    suffix = path.suffix.lower()
    if suffix == ".png":
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR", path
        width, height = struct.unpack(">II", data[16:24])
        size = [width, height]
    elif suffix == ".svg":
        head = data[:2000].decode("utf-8", "replace")
        size = [re.search(rf'\b{a}="([^"]+)"', head).group(1) for a in ("width", "height")]
    else:  # .pdf: the first page's MediaBox
        box = re.search(rb"/MediaBox\s*\[([^\]]+)\]", data).group(1).split()
        size = [b.decode() for b in box]
    return {"kind": "image", "format": suffix[1:], "size": size}


def _json_numbers(value):
    """A parsed JSON document with its numbers as repr (compared by :func:`_close`)."""
    if isinstance(value, dict):
        return {k: _json_numbers(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_numbers(v) for v in value]
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    return repr(value)


def digest_file(path: Path, run: Path) -> dict:
    """One output file's digest: its kind and a summary of its content (figures: their size only)."""
    suffix = path.suffix.lower()
    if suffix in (".png", ".svg", ".pdf"):
        return _image(path)
    if suffix == ".nc":
        return _netcdf(path, run)
    text = _mask(path.read_text(encoding="utf-8"), run)
    if suffix == ".csv":
        return _csv(text)
    if suffix == ".json":
        return {"kind": "json", "content": _json_numbers(json.loads(text))}
    if suffix == ".toml":
        comments = [line for line in text.splitlines() if line.lstrip().startswith("#")]
        parsed = tomllib.loads(text, parse_float=str)
        return {"kind": "toml", "comments": [split_numbers(c) for c in comments], "content": _json_numbers(parsed)}
    if suffix in (".md", ".txt"):
        return {"kind": "text"} | split_numbers(text)
    raise AssertionError(f"{path.name}: no digest for {suffix!r} files: add one to tests/test_snapshots.py")


def run_case(case: Case, folder: Path) -> dict:
    """Run ``case`` in ``folder`` and digest its exit status, stdout, stderr and every file it wrote."""
    folder.mkdir(parents=True, exist_ok=True)
    for source in case.inputs:
        shutil.copy(source, folder / source.name)
    proc = antibend(*case.argv, cwd=folder)
    stdout, stderr = proc.communicate(timeout=600)
    files = sorted(p for p in (folder / "out").rglob("*") if p.is_file())
    return {
        "argv": list(case.argv),
        "returncode": proc.returncode,
        "stdout": split_numbers(_mask(stdout, folder)),
        "stderr": split_numbers(_mask(stderr, folder)),
        "files": {p.relative_to(folder / "out").as_posix(): digest_file(p, folder) for p in files},
    }


def snapshot_path(case: Case) -> Path:
    return SNAPSHOTS / f"{case.name}.json"


# Comparison ---------------------------------------------------------------------------------
def _unit(s: str) -> float:
    """The unit of the last printed digit of a decimal number as printed (``9.92e+01``: 0.01 × 10)."""
    mantissa, _, exponent = s.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 10.0 ** (int(exponent or 0) - decimals)


def _is_integer(s: str) -> bool:
    return re.fullmatch(r"[-+]?\d+", s.strip()) is not None


def _significant(s: str) -> int:
    """Significant digits of a decimal number as printed."""
    mantissa = s.lower().partition("e")[0].lstrip("+-").replace(".", "").lstrip("0")
    return max(len(mantissa), 1)


def _close(a: str, b: str, rtol: float, scale: float = 0.0, digits: int | None = None) -> bool:
    """Whether ``a`` (new) agrees with ``b`` (committed), both numbers as printed (module docstring).

    ``digits``: the significant digits the writer prints (a CSV column's most; a shorter cell
    had trailing zeros dropped); 0 for a full-precision ``repr`` (JSON, TOML, netCDF); None:
    each number's own (a report's).
    """
    if _is_integer(a) and _is_integer(b):
        return int(a) == int(b)
    x, y = float(a), float(b)
    if math.isnan(x) or math.isnan(y) or math.isinf(x) or math.isinf(y):
        return str(x) == str(y)

    def unit(s: str, v: float) -> float:
        if digits == 0 or _is_integer(s) or v == 0:
            return 0.0 if digits == 0 or _is_integer(s) else _unit(s)
        if digits is None:
            return _unit(s)
        return 10.0 ** (math.floor(math.log10(abs(v))) - digits + 1)

    return abs(x - y) <= (unit(a, x) + unit(b, y)) / 2 + rtol * max(abs(y), scale)


class Differences:
    """The differences found, each as a path into the digest and what differs."""

    def __init__(self, rtol: float):
        self.rtol, self.found = rtol, []

    def add(self, where: str, message: str):
        self.found.append(f"{where}: {message}")

    def numbers(self, where, new, old, scales=None, digits=None):
        if len(new) != len(old):
            return self.add(where, f"{len(new)} numbers against {len(old)}")
        for i, (a, b) in enumerate(zip(new, old)):
            scale = 0.0 if scales is None else scales[i]
            if not _close(a, b, self.rtol, scale, digits):
                self.add(f"{where}[{i}]", f"{a} against {b} (rtol {self.rtol:.2g})")

    def text(self, where, new: dict, old: dict):
        if new["text"] != old["text"]:
            return self.add(where, f"text differs:\n--- committed\n{old['text']}\n--- new\n{new['text']}")
        self.numbers(where, new["numbers"], old["numbers"])

    def string(self, where, new: str, old: str):
        """A label or a sentence: its words exactly, its numbers to the tolerance."""
        self.text(where, split_numbers(new), split_numbers(old))

    def value(self, where, new, old, scale=0.0):
        """Two parsed values (JSON, TOML, netCDF): structure exactly, numbers (as repr) to the tolerance."""
        if isinstance(old, dict) and isinstance(new, dict):
            if list(new) != list(old):
                return self.add(where, f"keys {list(new)} against {list(old)}")
            for k in old:
                self.value(f"{where}.{k}", new[k], old[k])
        elif isinstance(old, list) and isinstance(new, list):
            if len(new) != len(old):
                return self.add(where, f"{len(new)} items against {len(old)}")
            numbers = [abs(float(v)) for v in old if isinstance(v, str) and _number(v) is not None]
            scale = max([n for n in numbers if math.isfinite(n)], default=0.0)
            for i, (a, b) in enumerate(zip(new, old)):
                self.value(f"{where}[{i}]", a, b, scale)
        elif isinstance(old, str) and isinstance(new, str):
            if _number(old) is not None and _number(new) is not None:
                if not _close(new, old, self.rtol, scale, digits=0):
                    self.add(where, f"{new} against {old} (rtol {self.rtol:.2g})")
            else:
                self.string(where, new, old)
        elif new != old:
            self.add(where, f"{new!r} against {old!r}")

    def csv(self, where, new: dict, old: dict):
        if new["header"] != old["header"]:
            return self.add(where, f"header {new['header']} against {old['header']}")
        self.value(f"{where} comments", new["comments"], old["comments"])
        if set(new) != set(old):
            return self.add(where, f"{new.get('n_rows', len(new.get('rows', [])))} rows against committed")
        if "rows" in old:
            if len(new["rows"]) != len(old["rows"]):
                return self.add(where, f"{len(new['rows'])} rows against {len(old['rows'])}")
            scales, digits = [], []
            for col in zip(*old["rows"]) if old["rows"] else []:
                finite = [abs(v) for v in map(_number, col) if v is not None and math.isfinite(v)]
                scales.append(max(finite, default=0.0))
                digits.append(max((_significant(c) for c in col if _number(c) is not None), default=1))
            for i, (a, b) in enumerate(zip(new["rows"], old["rows"])):
                if len(a) != len(b):
                    self.add(f"{where} row {i}", f"{len(a)} cells against {len(b)}")
                    continue
                for name, x, y, s, d in zip(old["header"], a, b, scales, digits):
                    if _number(x) is not None and _number(y) is not None:
                        if not _close(x, y, self.rtol, s, d):
                            self.add(f"{where} row {i} {name}", f"{x} against {y} (rtol {self.rtol:.2g})")
                    else:
                        self.string(f"{where} row {i} {name}", x, y)
        else:
            self.value(
                where,
                {k: new[k] for k in ("n_rows", "first", "last")},
                {k: old[k] for k in ("n_rows", "first", "last")},
            )
            for name in old["header"]:
                a, b = new["blocks"][name], old["blocks"][name]
                if "runs" in b:
                    if a != b:
                        self.add(f"{where} {name}", "the label column differs")
                    continue
                scale = max((abs(float(v)) for v in b["mean"] if math.isfinite(float(v))), default=0.0)
                self.numbers(f"{where} {name} block means", a["mean"], b["mean"], [scale] * len(b["mean"]), 0)

    def file(self, where, new: dict, old: dict):
        if new["kind"] != old["kind"]:
            return self.add(where, f"a {new['kind']} file against a {old['kind']} one")
        kind = old["kind"]
        if kind == "csv":
            self.csv(where, new, old)
        elif kind == "text":
            self.text(where, new, old)
        elif kind == "netcdf":
            for part in ("dims", "attrs", "coords"):
                self.value(f"{where} {part}", new[part], old[part])
            if list(new["data_vars"]) != list(old["data_vars"]):
                return self.add(where, f"variables {list(new['data_vars'])} against {list(old['data_vars'])}")
            for name, var in old["data_vars"].items():
                self.value(f"{where} {name}", new["data_vars"][name], var)
        elif new != old:  # json, toml, image: their whole digest
            self.value(where, new, old)


def compare(new: dict, old: dict, rtol: float) -> list[str]:
    """The differences between a run's digest and the committed one (empty: the same)."""
    diff = Differences(rtol)
    for key in ("argv", "returncode"):
        if new[key] != old[key]:
            diff.add(key, f"{new[key]!r} against {old[key]!r}")
    diff.text("stdout", new["stdout"], old["stdout"])
    diff.text("stderr", new["stderr"], old["stderr"])
    if list(new["files"]) != list(old["files"]):
        missing, extra = sorted(set(old["files"]) - set(new["files"])), sorted(set(new["files"]) - set(old["files"]))
        diff.add("files", f"missing {missing}, new {extra}")
    for name, old_file in old["files"].items():
        if name in new["files"]:
            diff.file(name, new["files"][name], old_file)
    return diff.found


# The tolerance ------------------------------------------------------------------------------
def eigen_rtol(fidelity: str, elements: int | None) -> float:
    """``2n eps f_max / (f_min zeta_min)`` of the reference vehicle's model (module docstring)."""
    from antibend.analysis import natural_modes
    from antibend.analysis.sweep.plan import system_builder
    from antibend.model import ModelChoice
    from antibend.parameters import reference_vehicle

    model = ModelChoice(fidelity, elements=elements) if elements else ModelChoice(fidelity)
    bounds = []
    for full_vehicle in (False, True):
        modes = natural_modes(system_builder(reference_vehicle(), "beam", model, full_vehicle=full_vehicle)({}))
        f, zeta = modes.natural_frequency_hz, modes.damping_ratio
        n = len(f)
        bounds.append(2 * n * np.finfo(float).eps * f.max() / f.min() / zeta[f <= BAND_HZ].min())
    return float(max(bounds))


def fit_rtol(committed: dict) -> float:
    """``sqrt(ftol dof)`` standard errors, relative to the estimates of the committed fit (module docstring)."""
    est = committed["files"]["estimates.csv"]
    col = {name: i for i, name in enumerate(est["header"])}
    (m,) = re.findall(r"\| residuals \| (\d+) \|", join_numbers(committed["files"]["report.md"]))
    dof = int(m) - len(est["rows"])
    rel = [
        (float(r[col["ci_high"]]) - float(r[col["ci_low"]])) / (2 * 1.96 * abs(float(r[col["estimate"]])))
        for r in est["rows"]
    ]
    return math.sqrt(FIT_FTOL * dof) * max(rel)


def tolerance(case: Case, committed: dict) -> float:
    """The case's relative tolerance: its models' eigen-solve bound, and the fit's where it fits."""
    rtol = max(eigen_rtol(f, e) for f, e in case.models)
    return rtol + (fit_rtol(committed) if case.fit else 0.0)


# The test -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "case", [pytest.param(c, id=c.name, marks=[pytest.mark.slow] if c.slow else []) for c in CASES]
)
def test_outputs_match_their_snapshot(case, tmp_path):
    path = snapshot_path(case)
    assert path.exists(), f"no snapshot for {case.name}: python tests/snapshots/make.py {case.name}"
    committed = json.loads(path.read_text())
    new = run_case(case, tmp_path)
    rtol = tolerance(case, committed)
    found = compare(new, committed, rtol)
    shown = "\n".join(found[:30]) + (f"\n... and {len(found) - 30} more" if len(found) > 30 else "")
    assert not found, f"{case.name}: {len(found)} differences from {path.name} (rtol {rtol:.2g}):\n{shown}"


def test_the_comparison_finds_a_change_and_allows_rounding():
    """The comparison itself: a last-digit flip at rounding passes, a change beyond it does not."""
    assert _close("0.942", "0.941", 1e-9) and not _close("0.943", "0.941", 1e-9)
    assert _close("1.00000000001", "1.000000000000", 1e-9) and not _close("1.000001", "1.000000000000", 1e-9)
    assert not _close("7", "6", 1e-3)  # an integer as printed: exactly
    assert _close("1e-20", "-1e-20", 1e-9, scale=1.0) and not _close("1e-20", "-1e-20", 1e-9, digits=0)
    assert not _close("0.500000000003", "0.5", 1e-13, digits=12)  # "0.5": a 12-digit column's trailing zeros dropped
    old = {"kind": "text"} | split_numbers("fig06: peak 9.9201 Hz at 1e+10 N/m")
    assert old["text"] == "fig06: peak <n> Hz at <n> N/m" and old["numbers"] == ["9.9201", "1e+10"]
    d = Differences(1e-9)
    d.file("r.md", {"kind": "text"} | split_numbers("fig06: peak 9.9203 Hz at 1e+10 N/m"), old)
    d.file("r.md", {"kind": "text"} | split_numbers("fig07: peak 9.9201 Hz at 1e+10 N/m"), old)
    assert len(d.found) == 2


if __name__ == "__main__":
    sys.exit("run tests/snapshots/make.py to write the snapshots, pytest to check them")
