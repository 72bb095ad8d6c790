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
    assert doc["bars"] == "beam" and doc["fidelity"] == "paper"
    fields = {"natural_frequency_hz", "damped_frequency_hz", "damping_ratio", "symmetry", "label"}
    fields |= {"mixed", "carbody_bending_share", "energy_shares"}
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
        rows = list(csv.reader(fh))
    assert rows[0] == [
        "frequency_hz",
        "abs carbody centre",
        "abs bars:2.64",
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


def test_reproduce_writes_every_output(capsys, tmp_path):
    code, _, err = run(capsys, "reproduce", "--out", str(tmp_path))
    assert code == 0, err
    for n in (6, 7, 8, 9, 10, 11, 12, 13):
        assert (tmp_path / f"fig{n:02d}.png").stat().st_size > 1000
        assert (tmp_path / f"fig{n:02d}.csv").exists()
    with (tmp_path / "table3.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["vertical_stiffness", "K", "peak_frequency_hz"] and len(rows) == 21
    assert sum(r[1] == "inf" for r in rows[1:]) == 4
    with (tmp_path / "bar_length.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["K", "bar_length", "peak_frequency_hz"] and len(rows) == 11
    report = (tmp_path / "report.md").read_text()
    assert "8.058" in report and "14.05" in report
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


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
