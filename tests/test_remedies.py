"""``antibend remedies``: the remedies compared, their outputs, the ranking re-checked from the CSV."""

import json

import numpy as np
import pandas as pd
import pytest

from antibend.analysis.sweep.plan import system_builder
from antibend.cli import main
from antibend.model import ModelChoice
from antibend.parameters import reference_vehicle, update_vehicle
from antibend.ride.batched import comfort_frequencies
from antibend.ride.comfort import sperling_index, weighted_rms
from antibend.ride.random_response import random_response, wheelset_transfer
from antibend.ride.track import get_track
from antibend.studies.remedies import REMEDIES, rank

SPEEDS = "100,160"
ARGS = ["--fidelity", "paper", "--track", "ore-low", "--speeds", SPEEDS, "--equipment-mass", "3400"]


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("remedies") / "out"
    assert main(["remedies", *ARGS, "--out", str(folder)]) == 0
    return folder


def _csv(folder):
    return pd.read_csv(folder / "remedies.csv", comment="#")


def _ranking_table(report: str) -> list[list[str]]:
    """The rows of the report's ranking table (after the header and separator)."""
    section = report.split("## Ranking", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| ")]
    return [[c.strip() for c in line.strip("|").split("|")] for line in rows[1:]]


@pytest.mark.slow
def test_the_outputs_name_their_setting_and_hold_every_remedy(outputs):
    assert {p.name for p in outputs.iterdir()} == {"remedies.csv", "remedies.png", "tuning.json", "report.md"}
    head = (outputs / "remedies.csv").read_text().splitlines()[:3]
    assert head[0].startswith("# vehicle: apostol-mazilu-dumitriu")
    assert "fidelity paper" in head[1] and "track: ore-low" in head[1] and "weighting: wb-en12299" in head[1]
    assert "equipment" in head[2] and "3400 kg" in head[2]
    frame = _csv(outputs)
    assert tuple(frame.columns) == (
        "remedy",
        "speed_kmh",
        "position",
        "weighted_rms",
        "sperling_wz",
        "carbody_bending_hz",
        "added_mass_kg",
    )
    assert list(dict.fromkeys(frame["remedy"])) == list(REMEDIES)
    assert len(frame) == len(REMEDIES) * 2 * 3
    assert np.all(np.isfinite(frame[["weighted_rms", "sperling_wz", "carbody_bending_hz"]].to_numpy()))
    report = (outputs / "report.md").read_text()
    for word in ("apostol-mazilu-dumitriu", "article's model", "ore-low", "wb-en12299", "Where each fails"):
        assert word in report
    doc = json.loads((outputs / "tuning.json").read_text())
    assert doc["track"].startswith("ore-low") and doc["fidelity"] == "paper"
    # the stiffer carbody reaches the bars' bending frequency (interpolated in two batched grids)
    bending = frame.groupby("remedy")["carbody_bending_hz"].first()
    assert bending["stiffer-carbody"] == pytest.approx(bending["bars"], rel=1e-3)
    # added masses: the two bars (the article's 941 kg each, printed to 1 kg: 1882 ± 1 kg), the
    # equipment's 3400 kg, both together
    mass = frame.groupby("remedy")["added_mass_kg"].first()
    assert mass["bars"] == pytest.approx(2 * 941.0, abs=1.0) and mass["equipment-tuned"] == 3400.0
    assert mass["bars+equipment-tuned"] == pytest.approx(mass["bars"] + 3400.0, rel=1e-12)
    assert mass["stiffer-carbody"] == 0 and mass["damping-optimised"] == 0 and mass["none"] == 0


@pytest.mark.slow
def test_the_reports_ranking_follows_from_the_csv(outputs):
    # Re-derived from remedies.csv alone: each remedy's worst a_w over speeds and positions, its added
    # mass and its reduction against no remedy; the report's table must list them in its stated order
    # (mass-adding remedies by reduction per tonne, largest first; then the others by worst a_w).
    frame = _csv(outputs)
    worst = frame.groupby("remedy")["weighted_rms"].max()
    mass = frame.groupby("remedy")["added_mass_kg"].first()
    table = _ranking_table((outputs / "report.md").read_text())
    assert [int(r[0]) for r in table] == list(range(1, len(REMEDIES)))
    names = [r[1] for r in table]
    assert set(names) == set(REMEDIES) - {"none"}
    per_tonne, plain = [], []
    for name, row in zip(names, table):
        reduction = worst["none"] - worst[name]
        # printed to 5 decimals: equal within half a unit of the last digit
        assert float(row[2]) == pytest.approx(worst[name], abs=5e-6)
        assert float(row[3]) == pytest.approx(reduction, abs=5e-6)
        assert float(row[4]) == pytest.approx(mass[name], abs=0.5)
        if mass[name] > 0:
            assert not plain, "a remedy adding mass after one adding none"
            per_tonne.append(reduction / (mass[name] / 1000))
            assert float(row[5]) == pytest.approx(per_tonne[-1], abs=5e-6)
        else:
            plain.append(worst[name])
    assert per_tonne == sorted(per_tonne, reverse=True) and plain == sorted(plain)
    # the lowest worst case: tuning.json's worst_aw per remedy against the CSV's (printed there to
    # 12 significant digits: within 5e-12 relative), and the report names that remedy in bold
    lowest = worst.idxmin()
    remedies = json.loads((outputs / "tuning.json").read_text())["remedies"]
    assert {name: r["worst_aw"] for name, r in remedies.items()} == pytest.approx(worst.to_dict(), rel=1e-11)
    assert min(remedies, key=lambda name: remedies[name]["worst_aw"]) == lowest
    assert f"**{lowest}**" in (outputs / "report.md").read_text()


@pytest.mark.slow
def test_the_batched_rows_equal_the_single_design_path(outputs):
    # Second method: the remedy's vehicle built alone, its wheelset transfer, random response and
    # weightings on the same grid (tests/test_batched_comfort.py): a_w to rounding; Sperling's index
    # to the band edges' treatment (sperling_index joins 0.5 and 30 Hz to the grid, the batched
    # weighting stops at the grid point inside): a part of one grid step's share of the integral,
    # 0.35 % of a^2 at most, so 0.3 x 0.35 % = 1e-3 of Wz = (2e4 a^2)^(1/6.67).
    frame = _csv(outputs)
    doc = json.loads((outputs / "tuning.json").read_text())
    changes = doc["remedies"]["equipment-fixed-point"]["changes"]
    vehicle = update_vehicle(reference_vehicle(), changes)
    f = comfort_frequencies()
    system = system_builder(vehicle, "none", ModelChoice("paper"), full_vehicle=True)({})
    outputs_ = ["carbody centre", "carbody above front bogie", "carbody above rear bogie"]
    transfer = wheelset_transfer(system, f, outputs_)
    rows = frame[frame["remedy"] == "equipment-fixed-point"]
    track = get_track("ore-low")
    for v in (100.0, 160.0):
        r = random_response(transfer, track, v / 3.6)
        want_aw = weighted_rms(f, r.psd, "wb-en12299")
        want_wz = sperling_index(f, r.psd)
        got = rows[rows["speed_kmh"] == v].set_index("position")
        np.testing.assert_allclose(got.loc[["centre", "front", "rear"], "weighted_rms"], want_aw, rtol=1e-9)
        np.testing.assert_allclose(got.loc[["centre", "front", "rear"], "sperling_wz"], want_wz, rtol=1e-3)


@pytest.mark.slow
def test_the_design_command_finds_no_better_mounts_than_the_tuned_ones(outputs, tmp_path):
    # The same objective (worst a_w over the speeds and the three positions, the same batched
    # engine and grid) optimised by `antibend design` over the equipment's mount keys, within the
    # search's window: no design it evaluates may beat the remedies' optimum by more than the
    # search's bound on the minimum between its grid points.
    doc = json.loads((outputs / "tuning.json").read_text())
    search = doc["searches"]["bars+equipment-tuned"]
    k, c = search["best"]["equipment.mount_stiffness"], search["best"]["equipment.mount_damping"]
    common = [a for a in ARGS if a not in ("--equipment-mass", "3400")]
    argv = ["design", *common, "--set", "equipment.mass=3400", "--set", f"equipment.mount_stiffness={k!r}"]
    argv += ["--set", f"equipment.mount_damping={c!r}", "--population", "8", "--generations", "3", "--seed", "3"]
    argv += ["--vary", f"equipment.mount_stiffness={k / 1.5!r}:{k * 1.5!r}"]
    argv += ["--vary", f"equipment.mount_damping={c / 2!r}:{c * 2!r}", "--out", str(tmp_path / "d")]
    assert main(argv) == 0
    history = pd.read_csv(tmp_path / "d" / "history.csv", comment="#")
    assert history["comfort_aw_m_per_s2"].min() >= search["worst_aw"] - search["grid_bound"] - 1e-12
    assert history["equipment.mount_stiffness_n_per_m"].nunique() > 8  # continuous: a scaling key, not a lattice


def test_rank_orders_by_reduction_per_tonne_then_by_worst_case():
    ranked = rank({"none": (1.0, 0.0), "a": (0.9, 2000.0), "b": (0.8, 1000.0), "c": (0.7, 0.0), "d": (0.75, 0.0)})
    assert [r["remedy"] for r in ranked] == ["b", "a", "c", "d"]
    assert ranked[0]["reduction_per_tonne"] == pytest.approx(0.2) and ranked[2]["reduction_per_tonne"] is None


def _one_line(capsys, argv, *words):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, (w, err)


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--equipment-mass", "-5"], ["--equipment-mass"]),
        (["--equipment-mass", "nan"], ["--equipment-mass"]),
        (["--weighting", "wd"], ["--weighting", "vertical"]),
        (["--weighting", "wb"], ["--weighting"]),
        (["--track", "ore"], ["--track"]),
        (["--speeds", "0,100"], ["--speeds"]),
        (["--position", "middle"], ["--position"]),
        (["--bars-config", "/nonexistent/bars.toml"], ["--bars-config", "file not found"]),
        (["--set", "equipment.mass=-1"], ["equipment.mass"]),
        (["--set", "equipment.position=40"], ["equipment.position", "on the carbody"]),
    ],
)
def test_bad_remedies_options_are_one_line_before_any_computing(capsys, tmp_path, extra, words):
    argv = ["remedies", *ARGS, "--out", str(tmp_path / "o")]
    _one_line(capsys, [*argv, *extra], *words)
    assert not (tmp_path / "o").exists()


def test_a_vehicle_with_several_items_is_one_line(capsys, tmp_path):
    path = tmp_path / "v.toml"
    path.write_text('[[equipment]]\nname = "a"\nmass = 1000.0\n\n[[equipment]]\nname = "b"\nmass = 2000.0\n')
    argv = ["remedies", *ARGS, "--config", str(path), "--out", str(tmp_path / "o")]
    _one_line(capsys, argv, "--config", "one equipment item")
    assert not (tmp_path / "o").exists()


def test_a_vehicle_without_equipment_needs_its_mass(capsys, tmp_path):
    """No default mass: the vehicle's equipment is its own, and the ranking depends on it."""
    argv = ["remedies", *[a for a in ARGS if a not in ("--equipment-mass", "3400")], "--out", str(tmp_path / "o")]
    _one_line(capsys, argv, "--equipment-mass", "carries none")
    assert not (tmp_path / "o").exists()
