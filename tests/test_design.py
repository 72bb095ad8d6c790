"""Scattered-design engine and the design optimiser."""

import json

import numpy as np
import pytest

from antibend.analysis import natural_modes
from antibend.analysis.sweep import evaluate_designs, fit_factor_model, parse_grid, sweep
from antibend.analysis.sweep.plan import system_builder
from antibend.model import ModelChoice
from antibend.parameters import ParameterError, reference_vehicle


def test_scattered_designs_equal_the_grid_sweep():
    # Second method: the grid engine (per-value builds of the factors) on the same designs.
    grid = sweep(
        reference_vehicle(),
        [
            parse_grid("fastening.vertical_stiffness=1e6:1e10:5:log"),
            parse_grid("fastening.longitudinal_factor=0.5:5:4"),
        ],
        "beam",
        ModelChoice("paper"),
    )
    kz, kf = np.meshgrid(grid.axes[0].values, grid.axes[1].values, indexing="ij")
    order = np.random.default_rng(0).permutation(kz.size)
    values = {"fastening.vertical_stiffness": kz.ravel()[order], "fastening.longitudinal_factor": kf.ravel()[order]}
    res = evaluate_designs(reference_vehicle(), values, "beam", ModelChoice("paper"))
    np.testing.assert_allclose(
        res.natural_frequency_hz, grid.natural_frequency_hz.reshape(kz.size, -1)[order], rtol=1e-9
    )
    np.testing.assert_allclose(res.peak_frequency_hz, grid.peak_frequency_hz.ravel()[order], rtol=1e-9)
    labels = np.asarray(res.labels, dtype=object)[res.mode_label]
    np.testing.assert_array_equal(labels, grid.label_of(...).reshape(kz.size, -1)[order])


@pytest.mark.slow
def test_scattered_fe_designs_equal_the_single_design_modes():
    rng = np.random.default_rng(5)
    n = 8
    values = {
        "bars.length": rng.choice([4.5, 7.0], n),
        "bars.diameter": rng.choice([0.1, 0.2], n),
        "bars.lever_arm": rng.uniform(0.8, 1.5, n),
        "fastening.vertical_stiffness": 10 ** rng.uniform(6, 10, n),
        "fastening.longitudinal_factor": rng.uniform(0.5, 5, n),
    }
    res = evaluate_designs(reference_vehicle(), values, "beam", ModelChoice("fe"))
    build = system_builder(reference_vehicle(), "beam", ModelChoice("fe"))
    bending = res.frequency_of("carbody bending")
    for i in (0, 3, 7):
        modes = natural_modes(build({k: float(v[i]) for k, v in values.items()}))
        want = modes.natural_frequency_hz[list(modes.label).index("carbody bending")]
        assert bending[i] == pytest.approx(want, rel=1e-9)
        np.testing.assert_allclose(res.natural_frequency_hz[i], modes.natural_frequency_hz[:12], rtol=1e-9)


def test_factor_models_are_the_simplest_rationals():
    build = system_builder(reference_vehicle(), "beam", ModelChoice("paper"))
    kz = fit_factor_model(build, "fastening.vertical_stiffness", (1e6, 1e10))
    kf = fit_factor_model(build, "fastening.longitudinal_factor", (0.5, 5.0))
    # k_z enters linearly; k_e = (EA/l) K/(K + 2) is rational of degree (1, 1) in K.
    assert np.count_nonzero(kz.denominator[:, 1:]) == 0 and kz.numerator[:, 2:].max() == 0
    assert np.count_nonzero(kf.denominator[:, 1]) > 0
    x = np.random.default_rng(1).uniform(0.5, 5.0, 50)
    axial = np.flatnonzero(kf.denominator[:, 1])
    np.testing.assert_allclose(kf(x)[:, axial[0]], x / (x + 2), rtol=1e-10)
    # A length changes the parts' shape: no factor model.
    assert fit_factor_model(build, "bars.length", (4.0, 9.0)) is None


def test_bad_design_values_are_refused():
    with pytest.raises(ParameterError, match="bars.lenght.*bars.length"):
        evaluate_designs(reference_vehicle(), {"bars.lenght": [5.0]})
    with pytest.raises(ParameterError, match="same length"):
        evaluate_designs(reference_vehicle(), {"bars.length": [5.0, 6.0], "bars.lever_arm": [1.0]})


# The design problem and optimiser -------------------------------------------------------
from antibend.cli import main  # noqa: E402
from antibend.design import DesignProblem, non_dominated, optimise, parse_vary  # noqa: E402

PAPER = ModelChoice("paper")


def _problem(**kw):
    args = dict(
        objectives=("comfort", "mass"),
        track="ore-low",
        speeds_kmh=[100.0, 160.0],
        position="centre",
        model=PAPER,
    )
    args.update(kw)
    variables = args.pop("variables", [parse_vary("bars.length=4:9"), parse_vary("bars.diameter=0.08:0.25")])
    return DesignProblem(reference_vehicle(), variables, **args)


def test_non_dominated_against_a_pairwise_definition():
    f = np.random.default_rng(2).uniform(size=(60, 2))
    got = set(non_dominated(f).tolist())
    want = {i for i in range(60) if not any(np.all(f[j] <= f[i]) and np.any(f[j] < f[i]) for j in range(60))}
    assert got == want


@pytest.mark.slow
def test_front_matches_the_brute_force_grid_within_its_resolution():
    problem = _problem()
    n = 25
    lg, dg = np.meshgrid(np.linspace(4, 9, n), np.linspace(0.08, 0.25, n), indexing="ij")
    grid = problem.evaluate(np.column_stack([lg.ravel(), dg.ravel()]))
    f_grid = grid.objectives
    # Resolution: the largest change of each objective between neighbouring grid designs.
    cube = f_grid.reshape(n, n, 2)
    delta = np.maximum(np.abs(np.diff(cube, axis=0)).max(axis=(0, 1)), np.abs(np.diff(cube, axis=1)).max(axis=(0, 1)))
    # The front of the grid's feasible designs (the bars' strength constraints are on by default).
    ok = grid.feasible
    assert ok.any()
    grid_front = f_grid[ok][non_dominated(f_grid[ok])]
    run = optimise(problem, population=24, generations=25, seed=3)
    front = run.history.objectives[run.front]
    # No grid design beats a reported one by more than the resolution in both objectives...
    for p in front:
        assert not np.any(np.all(grid_front < p - delta, axis=1))
    # ...and every grid front design is matched by a reported one within the resolution.
    for g in grid_front:
        assert np.any(np.all(front <= g + delta, axis=1))


def test_the_octave_rule_is_on_by_default_where_the_model_resolves_the_bars_flexure():
    """On with beam bars at fe (every design's flexure resolved), off with springs and in the
    article's model, where the reference's stiff fastenings leave no flexure of the bars to judge."""
    fe, paper = ModelChoice("fe"), ModelChoice("paper")
    assert _problem(model=fe).octave_rule and "octave_margin_hz" in _problem(model=fe).constraint_names
    assert not _problem().octave_rule and not _problem(bars="spring", model=fe).octave_rule
    assert not _problem(model=fe, octave_rule=False).octave_rule
    x = np.array([[5.28, 0.17], [9.0, 0.08]])
    assert np.isnan(_problem(model=paper, octave_rule=True).evaluate(x).columns["bars_bending_hz"]).all()
    assert np.isfinite(_problem(model=fe).evaluate(x).columns["bars_bending_hz"]).all()


def test_same_seed_same_front_and_another_seed_differs():
    problem = _problem(speeds_kmh=[120.0])
    a = optimise(problem, population=8, generations=3, seed=11).to_pandas()
    b = optimise(problem, population=8, generations=3, seed=11).to_pandas()
    c = optimise(problem, population=8, generations=3, seed=12).to_pandas()
    assert a.equals(b)
    assert not a.equals(c)


def _assert_margin(margin, high, low):
    """``margin == high - low`` for columns read from ``pareto.csv``.

    pandas writes the floats by their shortest repr, which reads back exactly; what is left is the
    rounding of the code's subtraction and of this one, and of the factor 2 or the conversion to Hz
    on either side: a few units of eps on the terms, 4 eps (|high| + |low|) (a relative tolerance
    on the margin alone would fail where the margin is near 0, where the constraint binds). A
    margin is empty (NaN) exactly where one of its terms is (no such mode).
    """
    margin, high, low = (np.asarray(x, float) for x in (margin, high, low))
    want = high - low
    assert np.array_equal(np.isnan(margin), np.isnan(want)), (margin, want)
    bound = 4 * np.finfo(float).eps * (np.abs(high) + np.abs(low))
    known = ~np.isnan(want)
    assert np.all(np.abs(margin - want)[known] <= bound[known]), (margin, want)


def _read_csv(path):
    import pandas as pd

    return pd.read_csv(path, comment="#")


@pytest.mark.slow
def test_default_run_is_fe_and_every_design_rechecks_one_by_one(tmp_path):
    from antibend.parameters.config import load_vehicle
    from antibend.ride.batched import comfort_frequencies
    from antibend.ride.comfort import weighted_rms
    from antibend.ride.random_response import random_response, wheelset_transfer
    from antibend.ride.track import get_track

    out = tmp_path / "d"
    argv = ["design", "--vary", "bars.length=4:9", "--vary", "bars.diameter=0.08:0.25", "--track", "ore-low"]
    argv += ["--speeds", "100,180", "--population", "6", "--generations", "2", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    header = (out / "pareto.csv").read_text().splitlines()
    assert "# fidelity: fe" in header
    assert any(line.startswith("# model: finite elements") and "reduced" in line for line in header)
    front = _read_csv(out / "pareto.csv")
    assert {"bars_mass_kg", "comfort_aw_m_per_s2", "carbody_bending_hz", "bars_bending_hz"} <= set(front)
    assert {"bars.length_m", "bars.diameter_m", "geometry_margin_m"} <= set(front)  # every column with its unit
    # The octave rule is on by default with beam bars: its margin is a column and a constraint of
    # the run (summary.json), and a feasible front keeps the bars' flexure at least twice the
    # carbody bending.
    summary = json.loads((out / "summary.json").read_text())
    assert summary["description"]["octave_rule"] == "True" and "octave_margin_hz" in summary["knee_margins"]
    assert "octave_margin_hz" in front and summary["feasible_found"]
    assert (front["bars_bending_hz"] >= 2 * front["carbody_bending_hz"]).all()
    _assert_margin(front["octave_margin_hz"], front["bars_bending_hz"], 2 * front["carbody_bending_hz"])
    assert len(_read_csv(out / "history.csv")) >= len(front)
    assert (out / "pareto.png").stat().st_size > 0 and "Comfort against speed" in (out / "report.md").read_text()
    base = reference_vehicle()
    fe = ModelChoice("fe")
    vehicle_build = system_builder(base, "beam", fe, full_vehicle=True)
    carbody_build = system_builder(base, "beam", fe)
    f, track = comfort_frequencies(), get_track("ore-low")
    outputs = ["carbody centre", "carbody above front bogie", "carbody above rear bogie"]
    for _, row in front.iterrows():
        vehicle = load_vehicle(out / "designs" / f"{int(row['design']):03d}.toml")
        values = {"bars.length": vehicle.bars.length, "bars.diameter": vehicle.bars.diameter}
        assert values == {"bars.length": row["bars.length_m"], "bars.diameter": row["bars.diameter_m"]}
        assert 2 * vehicle.bars.mass == pytest.approx(row["bars_mass_kg"], rel=1e-12)
        transfer = wheelset_transfer(vehicle_build(values), f, outputs)
        a_w = max(
            weighted_rms(f, random_response(transfer, track, v / 3.6).psd, "wb-en12299").max() for v in (100, 180)
        )
        assert a_w == pytest.approx(row["comfort_aw_m_per_s2"], rel=1e-9)
        # One design at a time (natural_modes): the same identities as the batch's.
        modes = natural_modes(carbody_build(values))
        assert modes.frequency("carbody bending") == pytest.approx(row["carbody_bending_hz"], rel=1e-9)
        assert float(modes.identity("carbody bending").share) == pytest.approx(row["carbody_bending_share"], rel=1e-9)
        assert modes.frequency("bars flexure") == pytest.approx(row["bars_bending_hz"], rel=1e-9)
        assert float(modes.identity("bars flexure").share) == pytest.approx(row["bars_bending_share"], rel=1e-9)
        assert row["geometry_margin_m"] >= 0


def test_summary_json_is_the_front_and_report_as_data(tmp_path, capsys):
    import json

    out = tmp_path / "d"
    argv = ["design", "--vary", "bars.length=4:9", "--vary", "bars.diameter=0.08:0.25", "--track", "ore-low"]
    argv += ["--speeds", "100,180", "--fidelity", "paper", "--population", "8", "--generations", "2", "--quiet"]
    assert main([*argv, "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    front = _read_csv(out / "pareto.csv")
    assert summary["front_size"] == len(front) and summary["keys"] == ["bars.length", "bars.diameter"]
    rows = summary["rows"]
    assert rows["heaviest"]["bars_mass_kg"] == pytest.approx(front.bars_mass_kg.max(), rel=1e-12)
    assert rows["lightest"]["bars_mass_kg"] == pytest.approx(front.bars_mass_kg.min(), rel=1e-12)
    # each row's largest a_w is its comfort objective, found at the speed and position it names
    for r in rows.values():
        a = np.array(r["comfort"])
        assert a.max() == pytest.approx(r["comfort_aw"], rel=1e-12)
        i, j = np.unravel_index(a.argmax(), a.shape)
        assert (summary["speeds_kmh"][i], summary["positions"][j]) == (r["worst_speed_kmh"], r["worst_position"])
    # the report's table is made from the same rows
    report = (out / "report.md").read_text()
    assert f"| reference bars | 5.28 | 0.17 | {rows['reference']['bars_mass_kg']:.1f} |" in report


def test_unmet_constraint_ends_normally_with_the_least_violating_designs(tmp_path, capsys):
    out = tmp_path / "d"
    argv = ["design", "--vary", "bars.diameter=0.08:0.25", "--vary", "bars.lever_arm=0.8:1.5", "--track", "ore-low"]
    argv += ["--speeds", "120", "--fidelity", "paper", "--min-bending-frequency", "40", "--octave-rule"]
    argv += ["--population", "6", "--generations", "2", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    assert "meets the constraints" in capsys.readouterr().out
    assert not json.loads((out / "summary.json").read_text())["feasible_found"]
    front = _read_csv(out / "pareto.csv")
    assert 1 <= len(front) <= 5
    assert np.all(front["bending_margin_hz"] < 0)
    assert "least-violating" in (out / "report.md").read_text()
    # The margins are the constraints' definitions: the bending above 40 Hz, the bars' above twice it.
    _assert_margin(front["bending_margin_hz"], front["carbody_bending_hz"], 40.0)
    _assert_margin(front["octave_margin_hz"], front["bars_bending_hz"], 2 * front["carbody_bending_hz"])


BASE = ["design", "--track", "ore-low", "--speeds", "80:200:7", "--fidelity", "paper"]


@pytest.mark.parametrize(
    ("extra", "flag", "hint"),
    [
        (["--vary", "bars.lenght=4:9"], "--vary", "bars.length"),
        (["--vary", "bars.length=9:4"], "--vary", "LOW < HIGH"),
        (["--vary", "bars.diameter=-0.1:0.2"], "--vary", "from 0.005 to 2"),
        (["--vary", "bars.length=4:40"], "--vary", "not allowed"),
        (["--vary", "bars.length=4:9", "--vary", "bars.length=5:6"], "--vary", "once"),
        (["--vary", "bars.length=4:9", "--objective", "comfrt"], "--objective", "comfort"),
        (["--vary", "bars.length=4:9", "--position", "middle"], "--position", "centre"),
        (["--vary", "bars.length=4:9", "--track", "ore-lw"], "--track", "ore-low"),
        (["--vary", "bars.length=4:9", "--weighting", "wb"], "--weighting", "wb-"),
        (["--vary", "bars.length=4:9", "--speeds", "80:200:0"], "--speeds", "N must be a whole number from 1"),
        (["--vary", "bars.length=4:9", "--population", "2"], "--population", "from 4 to 10000"),
        (["--vary", "bars.length=4:9", "--generations", "0"], "--generations", ">= 1"),
        (["--vary", "bars.length=4:9", "--bars", "spring", "--octave-rule"], "--octave-rule", "beam"),
    ],
)
def test_bad_input_is_one_line_and_exit_2_before_computing(tmp_path, capsys, extra, flag, hint):
    out = tmp_path / "d"
    assert main([*BASE, *extra, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and flag in err and hint in err
    assert not out.exists()


@pytest.mark.slow
def test_scheduler_run_equals_the_local_run():
    distributed = pytest.importorskip("distributed")
    problem = _problem(speeds_kmh=[120.0])
    local = optimise(problem, population=8, generations=2, seed=5).to_pandas()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as c:
        remote = optimise(problem, population=8, generations=2, seed=5, scheduler=c.scheduler_address).to_pandas()
    assert local.equals(remote)


def test_designs_off_the_carbody_are_infeasible_not_errors():
    problem = _problem(
        variables=[parse_vary("bars.length=4:20"), parse_vary("bars.centre_position=3:23")], speeds_kmh=[120.0]
    )
    x = np.array([[20.0, 3.0], [5.0, 13.2], [4.0, 22.5]])
    ev = problem.evaluate(x)
    # Supports at centre ± l/2 on a 26.4 m carbody: margins min(l_2, l_c - l_1).
    np.testing.assert_allclose(ev.columns["geometry_margin_m"], [-7.0, 10.7, 1.9], rtol=1e-12)
    assert ev.feasible.tolist() == [False, True, True]
    assert np.isnan(ev.columns["comfort_aw"][0]) and np.all(np.isfinite(ev.columns["comfort_aw"][1:]))
    run = optimise(problem, population=8, generations=2, seed=2)
    assert run.feasible_found and np.all(run.to_pandas()["geometry_margin_m"] >= 0)


@pytest.mark.parametrize(
    "vary",
    [
        "bars.length=4:9",
        "bars.diameter=0.08:0.25",
        "bars.lever_arm=0.8:1.5",
        "bars.centre_position=10:16",
        "fastening.vertical_stiffness=1e8:1e11",
        "fastening.longitudinal_factor=0.5:5",
    ],
)
def test_each_key_the_issue_names_can_be_varied_on_the_reference_vehicle(vary):
    problem = _problem(variables=[parse_vary(vary), parse_vary("bars.density=7000:8000")], speeds_kmh=[120.0])
    run = optimise(problem, population=6, generations=2, seed=1)
    front = run.history.objectives[run.front]
    assert run.feasible_found and len(front) and np.all(np.isfinite(front))
    reference, no_bars = problem.reference(), problem.no_bars()
    assert np.isfinite(reference["comfort_aw"]) and np.isfinite(no_bars["comfort_aw"])


@pytest.mark.parametrize("others", [[], ["bars.diameter=0.08:0.25"]])
def test_rigid_reference_fastenings_with_the_longitudinal_factor_varied(others):
    # The reference vehicle's K is infinite (rigid fastenings), outside any finite bounds of
    # the factor fits: its reference and no-bars rows come from the vehicle itself, and agree
    # with the single-design path (natural_modes of the built system, the comfort loop).
    from antibend.ride.batched import comfort_frequencies
    from antibend.ride.comfort import weighted_rms
    from antibend.ride.random_response import random_response, wheelset_transfer
    from antibend.ride.track import get_track

    variables = [parse_vary("fastening.longitudinal_factor=1:20")] + [parse_vary(v) for v in others]
    problem = _problem(variables=variables, speeds_kmh=[120.0])
    base = reference_vehicle()
    assert base.fastening.longitudinal_factor == np.inf
    f, track = comfort_frequencies(), get_track("ore-low")
    for bars, row in (("beam", problem.reference()), ("none", problem.no_bars())):
        transfer = wheelset_transfer(system_builder(base, bars, PAPER, full_vehicle=True)({}), f, ["carbody centre"])
        a_w = weighted_rms(f, random_response(transfer, track, 120 / 3.6).psd, "wb-en12299").max()
        assert row["comfort_aw"] == pytest.approx(a_w, rel=1e-9)
        modes = natural_modes(system_builder(base, bars, PAPER)({}))
        bending = modes.natural_frequency_hz[list(modes.label).index("carbody bending")]
        assert row["carbody_bending_hz"] == pytest.approx(bending, rel=1e-9)
    run = optimise(problem, population=8, generations=2, seed=4)
    assert run.feasible_found and len(run.front) >= 1


@pytest.mark.slow
def test_design_files_are_accepted_by_comfort_and_reproduce(tmp_path):
    out = tmp_path / "d"
    argv = ["design", "--vary", "bars.length=4:9", "--vary", "fastening.vertical_stiffness=1e6:1e10"]
    argv += ["--track", "ore-low", "--speeds", "120", "--fidelity", "paper", "--population", "4"]
    argv += ["--generations", "1", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    toml = sorted((out / "designs").glob("*.toml"))[0]
    row = _read_csv(out / "pareto.csv").iloc[0]
    from antibend.parameters.config import load_vehicle

    vehicle = load_vehicle(toml)
    assert vehicle.bars.length == row["bars.length_m"]
    assert vehicle.fastening.vertical_stiffness == row["fastening.vertical_stiffness_n_per_m"]
    assert (
        main(
            [
                "comfort",
                "--config",
                str(toml),
                "--speeds",
                "120",
                "--track",
                "ore-low",
                "--fidelity",
                "paper",
                "--out",
                str(tmp_path / "c"),
            ]
        )
        == 0
    )
    assert main(["reproduce", "--config", str(toml), "--out", str(tmp_path / "r")]) == 0


def test_the_report_follows_the_position_given_and_states_its_findings(tmp_path, capsys):
    from antibend.cli import main

    out = tmp_path / "d"
    argv = ["design", "--vary", "bars.diameter=0.08:0.25", "--track", "ore-low", "--speeds", "120"]
    argv += ["--position", "centre", "--fidelity", "paper", "--population", "4", "--generations", "1", "--quiet"]
    assert main([*argv, "--out", str(out)]) == 0
    capsys.readouterr()
    summary = __import__("json").loads((out / "summary.json").read_text())
    # the run holds the one position asked for: every row's a_w is at the centre, one per speed
    assert summary["positions"] == ["centre"] and summary["speeds_kmh"] == [120.0]
    for row in summary["rows"].values():
        assert row["worst_position"] == "centre" and np.shape(row["comfort"]) == (1, 1)
    report = (out / "report.md").read_text()
    assert "centre, front, rear" not in report and "worst" not in report.split("## Findings")[1]
    findings = report.split("## Findings\n\n")[1].split("\n\n")[0].splitlines()
    ref = summary["rows"]["reference"]
    # the sentences carry the summary's numbers, and speak of the one position asked for
    assert findings[0].startswith("* The knee of the front (bars.diameter = ")
    assert f"{ref['comfort_aw']:.4f} m/s²" in findings[0]
    assert any(
        f.startswith("* At the carbody centre, the reference bars' largest a_w is at 120 km/h") for f in findings
    )


def test_every_empty_value_of_a_front_is_explained():
    from types import SimpleNamespace

    import pandas as pd

    from antibend.output.design import missing_values
    from antibend.output.uncertainty import robust_report

    frame = pd.DataFrame(
        {
            "bars.length": [5.0, 6.0, 7.0],
            "bars_mass_kg": [1.0, 2.0, 3.0],
            "comfort_aw": [0.1, 0.1, 0.1],
            "carbody_bending_hz": [10.0, np.nan, np.nan],
        }
    )
    lines = missing_values(SimpleNamespace(to_pandas=lambda: frame))
    assert lines[1] == "## Empty values of the front"
    (line,) = lines[3:]
    assert line.startswith("* `carbody_bending_hz` is empty for designs 002, 003: no mode of the design is labelled")
    assert missing_values(SimpleNamespace(to_pandas=lambda: frame.iloc[:1])) == []  # nothing empty: no section
    # robust.md: the percentile columns of fronts.csv, named as in the file
    fronts = pd.concat([frame.assign(front="nominal"), frame.assign(front="robust")], ignore_index=True)
    fronts["knee"] = [True, False, False, False, True, False]
    fronts["comfort_aw_p95"] = [0.11, 0.12, np.nan, 0.11, 0.12, 0.13]
    fronts["carbody_bending_hz_p5"] = [9.0, np.nan, np.nan, 9.0, np.nan, np.nan]
    problem = SimpleNamespace(
        robust_columns={"comfort": "comfort_aw_p95", "bending": "carbody_bending_hz_p5", "mass": "bars_mass_kg_p95"},
        percentile=95.0,
        keys=("bars.length",),
        samples=8,
        position="centre",
        describe=lambda: {"vehicle": "apostol-mazilu-dumitriu"},
    )
    report = robust_report(fronts, problem)
    assert "| nominal front | 5 | 1.0 | 0.1000 | 0.1100 | 10.000 | 9.000 |" in report
    assert "| robust front | 6 | 2.0 | 0.1000 | 0.1200 | – | – |" in report
    assert "* `comfort_aw_m_per_s2_p95` is empty for nominal design 003: a percentile over the draws" in report
    assert "`carbody_bending_hz_p5` is empty for nominal design 002, nominal design 003, robust design 002" in report
    assert "p95 a_w +10.0% above its nominal a_w (0.1100 against 0.1000 m/s²)" in report


def test_progress_is_a_line_per_generation_into_a_log(tmp_path, capsys):
    # stderr captured (not a terminal): one line per generation, as a redirected log would get
    from antibend.cli import main

    argv = ["design", "--vary", "bars.diameter=0.08:0.25", "--track", "ore-low", "--speeds", "120"]
    argv += ["--fidelity", "paper", "--population", "4", "--generations", "2", "--out", str(tmp_path / "d")]
    assert main(argv) == 0
    lines = capsys.readouterr().err.splitlines()
    assert [line.split(",")[0] for line in lines] == [
        "antibend design: 1/2 generations (50 %)",
        "antibend design: 2/2 generations (100 %)",
    ]
    assert lines[-1].endswith(": generation 2 of 2")
    assert main([*argv[:-1], str(tmp_path / "e"), "--quiet"]) == 0
    assert capsys.readouterr().err == ""
