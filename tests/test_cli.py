"""The CLI through main(argv): outputs, and one-line errors with exit status 2."""

import csv
import json
import os

import pytest

from antibend.cli import main
from antibend.output.files import atomic_write


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_modes_json_fields(capsys):
    code, out, _ = run(capsys, "modes", "--json")
    assert code == 0
    doc = json.loads(out)
    assert doc["bars"] == "beam" and doc["fidelity"] == "fe"  # the converged model by default
    fields = {"natural_frequency_hz", "damped_frequency_hz", "damping_ratio", "symmetry", "label"}
    fields |= {"mixed", "carbody_bending_share", "energy_shares", "overdamped"}
    assert all(set(m) == fields for m in doc["modes"])
    # Each mode's kinetic-energy shares sum to one (those below 1e-6 are left out of the JSON).
    assert all(abs(sum(m["energy_shares"].values()) - 1) < 1e-4 for m in doc["modes"])
    assert doc["mixed_threshold"] == 0.5
    assert [m["label"] for m in doc["modes"]][:3] == ["carbody bounce", "carbody pitch", "carbody bending"]
    assert {m["symmetry"] for m in doc["modes"]} == {"symmetric", "antisymmetric"}


def test_modes_table_and_overrides(capsys):
    code, out, _ = run(capsys, "modes", "--bars", "none", "--set", "carbody.mass=30000")
    assert code == 0 and "carbody bending" in out
    code, out2, _ = run(capsys, "modes", "--bars", "none")
    assert out != out2


def test_frf_writes_csv_and_png(capsys, tmp_path):
    out, png = tmp_path / "h.csv", tmp_path / "h.png"
    code, _, err = run(
        capsys,
        "frf",
        "--fidelity",
        "paper",
        "--point",
        "carbody centre",
        "--point",
        "bars:2.64",
        "--n",
        "50",
        "--out",
        str(out),
        "--png",
        str(png),
    )
    assert code == 0, err
    with out.open() as fh:
        lines = fh.read().splitlines()
    assert lines[0] == "# vehicle: apostol-mazilu-dumitriu" and lines[1].startswith("# model: bars=beam")
    rows = list(csv.reader(line for line in lines if not line.startswith("#")))
    assert rows[0] == [
        "frequency_hz",
        "abs_m_per_m carbody centre",
        "abs_m_per_m bars:2.64",
        "phase_deg carbody centre",
        "phase_deg bars:2.64",
    ]
    assert len(rows) == 51
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_config_file_and_params_save(capsys, tmp_path):
    path = tmp_path / "v.toml"
    assert run(capsys, "params", "--set", "bars.length=6.08", "--save", str(path))[0] == 0
    code, out, _ = run(capsys, "params", "--config", str(path))
    assert code == 0 and "6.08" in out


def test_reproduce_writes_every_output(capsys, tmp_path, monkeypatch):
    import antibend.output.plots as plots

    problems, save = {}, plots.save_png

    def check(fig, path, dpi=plots.DPI):  # every figure of the article: no text clipped or overlapping
        problems[os.path.basename(path)] = plots.text_problems(fig)
        return save(fig, path, dpi)

    monkeypatch.setattr(plots, "save_png", check)
    code, _, err = run(capsys, "reproduce", "--out", str(tmp_path))
    assert code == 0, err
    assert {f"fig{n:02d}.png" for n in range(6, 14)} | {"fig08_fe.png"} <= set(problems)
    assert {name: p for name, p in problems.items() if p} == {}
    for n in (6, 7, 8, 9, 10, 11, 12, 13):
        assert (tmp_path / f"fig{n:02d}.png").stat().st_size > 1000
        assert (tmp_path / f"fig{n:02d}.csv").exists()
    from antibend.studies.article import BAR_LENGTH_COLUMNS, TABLE3_COLUMNS

    with (tmp_path / "table3.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == ("vertical_stiffness_n_per_m", "K", *TABLE3_COLUMNS[2:]) and len(rows) == 20
    assert sum(r["K"] == "inf" for r in rows) == 4
    # The veering cell (100 MN/m, K = inf): the branch the article reads (12.20 Hz) holds under half
    # of the carbody bending; the row's carbody bending is the mode holding most of it, and says so.
    (cell,) = [r for r in rows if float(r["vertical_stiffness_n_per_m"]) == 1e8 and r["K"] == "inf"]
    assert cell["follows"] == "character" and round(float(cell["branch_peak_frequency_hz"]), 2) == 12.20
    assert float(cell["carbody_bending_share"]) > 0.5 > float(cell["branch_carbody_bending_share"])
    assert {r["follows"] for r in rows if r is not cell} == {"branch"}
    with (tmp_path / "bar_length.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == ("K", "bar_length_m", *BAR_LENGTH_COLUMNS[2:]) and len(rows) == 10
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
    doc = json.loads((tmp_path / "reproduce.json").read_text())
    # the carbody bending without bars (8.058 Hz) and with the spring model (14.05 Hz) as the article
    # prints them, from reproduce.json's comparisons, and quoted in the report; Fig. 11c quotes the
    # spring model's 14.05 Hz again as a peak, which the damped peak is not (it lies lower)
    numbers = {(c["id"], c["model"]): c for c in doc["comparisons"]}
    for key, printed in (("natural:no_bars:carbody_bending", "8.058"), ("natural:spring:carbody_bending", "14.05")):
        c = numbers[(key, "paper")]
        assert c["article"] == float(printed) and c["within_precision"] is True
        assert f"{c['computed']:.{len(printed.split('.')[1])}f}" == printed
        assert printed in (tmp_path / "report.md").read_text()
    peak = numbers[("fig11c:spring", "paper")]
    assert peak["article"] == 14.05 and peak["within_precision"] is False
    assert peak["computed"] < numbers[("natural:spring:carbody_bending", "paper")]["computed"] and peak["note"]
    assert doc["vehicle"] == {"name": "apostol-mazilu-dumitriu", "preset": "apostol-mazilu-dumitriu", "changed": {}}
    assert {v["identifier"] for v in doc["verdicts"]} >= {"F6", "U2", "(a)", "(f)"}
    assert {v["model"] for v in doc["verdicts"]} == {"paper", "fe"}
    # The README quotes this run's numbers (docs/make_figures.py); a stale README fails here.
    import importlib.util
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    spec = importlib.util.spec_from_file_location("make_figures", root / "docs" / "make_figures.py")
    mf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mf)
    quoted = mf.quoted_blocks()
    for name, body in mf.reproduce_blocks(tmp_path).items():
        assert quoted[name] == body, f"block {name!r} is stale: run python docs/make_figures.py"
    # The README's bullets follow the verdicts: a changed verdict drops the sentence that explained it.
    (e_fe,) = [v for v in doc["verdicts"] if (v["identifier"], v["model"]) == ("(e)", "fe")]
    e_fe["verdict"], e_fe["parts"][1]["passed"] = "partly", False
    (tmp_path / "reproduce.json").write_text(json.dumps(doc))
    bullets = mf.survival_block(tmp_path).replace("\n  ", " ").splitlines()
    (e,) = [b for b in bullets if b.startswith("* **(e)**")]
    assert e.startswith(
        "* **(e)** holds in the article's model and holds only partly in the converged one: in the converged"
    )
    assert f"“{e_fe['parts'][1]['test']}” fails" in e and "nothing for the elasticity to stop" not in e


def test_a_modified_vehicle_is_named_in_every_output(capsys, tmp_path):
    change = ("--set", "bars.length=6.08")
    code, out, _ = run(capsys, "modes", *change)
    assert code == 0 and out.splitlines()[0].startswith(
        "apostol-mazilu-dumitriu, modified: bars.length = 6.08 (preset 5.28)"
    )
    doc = json.loads(run(capsys, "modes", "--json", *change)[1])
    assert doc["vehicle"]["changed"] == {"bars.length": [6.08, 5.28]}
    assert run(capsys, "frf", *change, "--n", "5", "--out", str(tmp_path / "h.csv"))[0] == 0
    assert "bars.length = 6.08 (preset 5.28)" in (tmp_path / "h.csv").read_text().splitlines()[0]
    # params --save keeps the changes, and a run from the saved file names them again
    path = tmp_path / "v.toml"
    assert run(capsys, "params", *change, "--save", str(path))[0] == 0
    assert "#   bars.length = 6.08 (preset 5.28)" in path.read_text()
    # ... and names it as modified: the file never reads as the preset itself
    assert 'name = "apostol-mazilu-dumitriu, modified"' in path.read_text().splitlines()
    doc = json.loads(run(capsys, "modes", "--json", "--config", str(path))[1])
    assert doc["vehicle"] == {
        "name": "apostol-mazilu-dumitriu, modified",
        "preset": "apostol-mazilu-dumitriu",
        "changed": {"bars.length": [6.08, 5.28]},
    }
    code, out, _ = run(capsys, "modes", "--fidelity", "paper", "--config", str(path))
    assert out.splitlines()[0].startswith("apostol-mazilu-dumitriu, modified: bars.length = 6.08 (preset 5.28):")
    # the unmodified preset keeps its own name
    assert run(capsys, "params", "--save", str(tmp_path / "w.toml"))[0] == 0
    assert 'name = "apostol-mazilu-dumitriu"' in (tmp_path / "w.toml").read_text().splitlines()


def _comment_lines(path):
    with open(path, encoding="utf-8") as fh:
        return [line.rstrip("\n") for line in fh if line.startswith("#")]


@pytest.mark.slow
@pytest.mark.parametrize("changed", [True, False], ids=["modified", "preset"])
def test_comfort_sweep_and_convergence_name_their_vehicle(capsys, tmp_path, monkeypatch, changed):
    """Every output of comfort, sweep and convergence names the vehicle and what it changes."""
    xr = pytest.importorskip("xarray")
    import antibend.output.plots as plots

    change = ["--set", "bars.diameter=0.1"] if changed else []
    preset = "apostol-mazilu-dumitriu"
    named = f"{preset}, modified: bars.diameter = 0.1 (preset 0.17)" if changed else preset
    titles = {}
    save_png = plots.save_png

    def keep_title(fig, path):  # the PNGs' titles, read before they are drawn
        titles[os.path.basename(path)] = fig.get_suptitle()
        return save_png(fig, path)

    monkeypatch.setattr(plots, "save_png", keep_title)

    def check_line(line):
        assert line == f"# vehicle: {named}"
        assert ("modified" in line) is changed  # the preset alone: its name, no changes

    # comfort: CSV header, JSON settings, report and both figures
    out = tmp_path / "comfort"
    argv = ["comfort", "--speeds", "100", "--track", "ore-low", "--bars", "beam", "--fidelity", "paper", *change]
    argv += ["--out", str(out)]
    assert run(capsys, *argv)[0] == 0
    check_line(_comment_lines(out / "comfort.csv")[0])
    settings = json.loads((out / "comfort.json").read_text())
    assert settings["vehicle"] == named
    assert settings["vehicle_record"] == {
        "name": preset,
        "preset": preset,
        "changed": {"bars.diameter": [0.1, 0.17]} if changed else {},
    }
    assert f"* vehicle: {named};" in (out / "report.md").read_text()
    for png in ("comfort_speed.png", "psd_centre.png"):
        assert titles[png].splitlines()[0] == f"{named}, {settings['model']}"
    # sweep: netCDF attributes and CSV header
    grid = ["--grid", "fastening.vertical_stiffness=1e6:1e8:2:log", "--fidelity", "paper", "--quiet", *change]
    assert run(capsys, "sweep", *grid, "--out", str(tmp_path / "s.nc"))[0] == 0
    with xr.open_dataset(tmp_path / "s.nc", engine="scipy") as ds:
        attrs = dict(ds.attrs)
    assert attrs["vehicle"] == named and attrs["preset"] == preset
    assert json.loads(attrs["vehicle_changed"]) == ({"bars.diameter": [0.1, 0.17]} if changed else {})
    assert run(capsys, "sweep", *grid, "--out", str(tmp_path / "s.csv"))[0] == 0
    lines = _comment_lines(tmp_path / "s.csv")
    check_line(lines[0])
    assert lines[1].startswith("# model: bars=beam, ") and "fastening.vertical_stiffness=1e6:1e8:2:log" in lines[1]
    # convergence: its three CSVs, figure and report
    out = tmp_path / "conv"
    assert run(capsys, "convergence", "--study", "reference", *change, "--out", str(out))[0] == 0
    for name in ("convergence.csv", "orders.csv", "summary.csv"):
        check_line(_comment_lines(out / name)[0])
    assert titles["convergence.png"].splitlines()[-1] == named
    assert f"Vehicle: `{named}`." in (out / "convergence.md").read_text()


ERRORS = [
    (["modes", "--set", "carbody.mass=0"], "carbody.mass"),
    (["modes", "--set", "carbody.mass=-3"], "carbody.mass"),
    (["modes", "--set", "carbody.length=nan"], "carbody.length"),
    (["modes", "--set", "carbody.bending_stiffness=inf"], "carbody.bending_stiffness"),
    (["modes", "--set", "bars.length=0"], "bars.length"),
    (["modes", "--set", "fastening.vertical_stiffness=-1"], "fastening.vertical_stiffness"),
    (["modes", "--set", "suspension.vertical_stiffness=0"], "suspension.vertical_stiffness"),
    (["modes", "--set", "bars.centre_position=2"], "bars.centre_position"),
    (["modes", "--set", "suspension.position_1=27"], "suspension.position_1"),
    (["modes", "--set", "bars.length=27"], "bars.length"),
    (["modes", "--set", "fastening.vertical_stifness=1"], "did you mean fastening.vertical_stiffness"),
    (["modes", "--set", "carbody.mass=heavy"], "must be a number"),
    (["modes", "--set", "carbody.mass"], "SECTION.KEY=VALUE"),
    (["modes", "--config", "/nonexistent/v.toml"], "file not found"),
    (["modes", "--bars", "rods"], "rods"),
    (["modes", "--preset", "nope"], "preset"),
    (["modes", "--fidelity", "modal", "--modes", "0"], "--modes"),
    (["frf", "--f-min", "10", "--f-max", "1", "--out", "x.csv"], "reversed"),
    (["frf", "--f-min", "5", "--f-max", "5", "--out", "x.csv"], "empty"),
    (["frf", "--point", "roof:3", "--out", "x.csv"], "--point"),
    (["frf", "--point", "carbody:99", "--out", "x.csv"], "must lie on the carbody"),
    (["frf", "--excitation", "sideways", "--out", "x.csv"], "--excitation"),
    (["nosuchcommand"], "nosuchcommand"),
]


@pytest.mark.parametrize(("argv", "needle"), ERRORS)
def test_errors_are_one_line(capsys, tmp_path, argv, needle):
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        code, out, err = run(capsys, *argv)
    finally:
        os.chdir(cwd)
    assert code == 2
    assert needle in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_zero_vertical_fastening_is_accepted(capsys):
    assert run(capsys, "modes", "--set", "fastening.vertical_stiffness=0")[0] == 0


def test_malformed_toml(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[carbody\n")
    code, _, err = run(capsys, "modes", "--config", str(bad))
    assert code == 2 and "not valid TOML" in err and err.count("\n") == 1


def test_unwritable_output_folder(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run(capsys, "reproduce", "--out", str(blocker / "sub"))
    assert code == 2 and "--out" in err and err.count("\n") == 1
    code, _, err = run(capsys, "frf", "--out", str(blocker / "h.csv"))
    assert code == 2 and err.count("\n") == 1
    assert blocker.read_text() == "x"


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path):
    target = tmp_path / "a.txt"
    target.write_text("old")

    with pytest.raises(TypeError):
        atomic_write(target, object())  # not str/bytes: the write fails midway
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_study_outside_its_range_is_one_line(capsys, tmp_path):
    """Bars so heavy that the weak-fastening series has no fourth resonance: a clear error, no files."""
    out = tmp_path / "out"
    code, _, err = run(
        capsys, "reproduce", "--out", str(out), "--set", "bars.density=1e6", "--set", "bars.diameter=0.5"
    )
    errors = [line for line in err.splitlines() if "error" in line]
    assert code == 2 and len(errors) == 1 and "fourth resonance" in errors[0] and "Traceback" not in err
    assert not out.exists()  # staged: a failed run creates nothing


def test_atomic_write_gives_the_usual_file_mode(tmp_path):
    mask = os.umask(0o022)
    try:
        path = atomic_write(tmp_path / "m.txt", "x")
    finally:
        os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o644


def test_help_imports_neither_scipy_nor_matplotlib():
    # `antibend --help` and every `antibend COMMAND --help` answer without loading the numerics
    # (each command module imports them when it runs): a fresh interpreter, as the console script.
    import subprocess
    import sys

    from antibend.cli.common import COMMANDS

    code = (
        "import sys\n"
        "from antibend.cli import main\n"
        "for argv in [['--help']] + [[c, '--help'] for c in sys.argv[1:]]:\n"
        "    assert main(argv) == 0, argv\n"
        "    loaded = sorted(m for m in sys.modules if m.split('.')[0] in ('scipy', 'matplotlib'))\n"
        "    assert not loaded, (argv, loaded[:5])\n"
    )
    done = subprocess.run([sys.executable, "-c", code, *COMMANDS], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    for name in COMMANDS:
        assert f"  {name} " in done.stdout  # every registered command is listed by `antibend --help`


def test_every_command_is_registered_once_and_resolves():
    import importlib
    import pkgutil

    import click

    import antibend.cli
    from antibend.cli.common import COMMANDS, cli

    found = {}
    for info in pkgutil.iter_modules(antibend.cli.__path__):
        module = importlib.import_module(f"antibend.cli.{info.name}")
        for value in vars(module).values():
            if isinstance(value, click.Command) and value is not cli:
                found[value.name] = info.name
    assert found == COMMANDS
    assert all(cli.get_command(None, name).name == name for name in COMMANDS)


def test_progress_into_a_pipe_is_one_flushed_line_per_stage():
    import io

    from antibend.cli.common import Progress

    stream = io.StringIO()
    with Progress("design", 3, unit="generation", stream=stream, interval=3600) as p:
        for g in range(1, 4):
            p.update(1, f"generation {g} of 3")
    lines = stream.getvalue().splitlines()
    assert len(lines) == 3 and lines[0].startswith("antibend design: 1/3 generations (33 %), ")
    assert lines[-1].endswith(": generation 3 of 3")
    # Between stages, counted steps give at most one line per interval (and one at the end).
    stream = io.StringIO()
    with Progress("sweep", 1000, unit="design", stream=stream, interval=3600) as p:
        for _ in range(10):
            p.update(100)
    (line,) = stream.getvalue().splitlines()
    assert line.startswith("antibend sweep: 1000/1000 designs (100 %), ")
    stream = io.StringIO()
    with Progress("sweep", 10, stream=stream, quiet=True) as p:
        p.update(10, "done")
    assert stream.getvalue() == ""


def test_quiet_collapses_the_warnings_into_one_line(capsys):
    from antibend.cli.common import report_warnings

    report_warnings("uncertainty", ["a", "b", "a"], quiet=False)
    assert capsys.readouterr().err.splitlines() == [
        "antibend uncertainty: warning: a (×2)",
        "antibend uncertainty: warning: b",
    ]
    report_warnings("uncertainty", ["a", "b", "a"], quiet=True, where="out/report.md")
    assert capsys.readouterr().err.splitlines() == [
        "antibend uncertainty: 3 warnings, each in out/report.md (not shown: --quiet)"
    ]


def test_modes_are_listed_up_to_f_max_with_the_overdamped_marked(capsys):
    # the converged model has ~100 modes; by default those of the comfort band (to 100 Hz) are listed
    from antibend.ride.random_response import DEFAULT_BAND_HZ

    doc = json.loads(run(capsys, "modes", "--json")[1])
    assert doc["f_max_hz"] == DEFAULT_BAND_HZ[1] == 100.0
    assert all(m["natural_frequency_hz"] <= 100.0 for m in doc["modes"]) and doc["modes_above_f_max"] > 50
    wide = json.loads(run(capsys, "modes", "--json", "--f-max", "1000")[1])
    assert len(wide["modes"]) + wide["modes_above_f_max"] == len(doc["modes"]) + doc["modes_above_f_max"]
    # an overdamped mode (damping ratio above 1: two real poles) is marked, in the JSON and the table
    over = [m for m in wide["modes"] if m["overdamped"]]
    assert over and all(m["damping_ratio"] > 1 for m in over)
    assert all(not m["overdamped"] for m in wide["modes"] if m["damping_ratio"] is not None and m["damping_ratio"] <= 1)
    table = run(capsys, "modes", "--f-max", "1000")[1]
    assert table.count(" overdamped ") == len(over)
    lines = run(capsys, "modes")[1].splitlines()
    assert any(line.startswith(f"({doc['modes_above_f_max']} more modes above 100 Hz") for line in lines)
