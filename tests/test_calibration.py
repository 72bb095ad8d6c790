"""Calibration: measured-data readers, the fits and their confidence intervals, the command."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from antibend.analysis.modes import natural_modes
from antibend.calibration import (
    Layout,
    calibrate,
    identify_modes,
    parse_fit,
    read_csv,
    read_layout,
    read_measured,
    read_uff,
    synthetic_test,
    write_uff,
)
from antibend.calibration.model import TestSetup as Setup
from antibend.cli import main
from antibend.model.arrangements import ModelChoice
from antibend.parameters import ParameterError, load_vehicle, update_vehicle

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
LAYOUT = Layout({1: "carbody:2.0", 2: "carbody:8.0", 3: "carbody centre", 11: "bars middle"}, "force", 3)
PAPER = ModelChoice("paper")
FREQ = np.round(np.arange(1, 301) * 0.1, 10)
KEYS = ("fastening.vertical_stiffness", "carbody.material_damping", "suspension.vertical_damping")
TRUTH = {KEYS[0]: 8e9, KEYS[1]: 7.0e-4, KEYS[2]: 30e3}


@pytest.fixture(scope="module")
def truth(vehicle):
    return update_vehicle(vehicle, TRUTH)


def _setup(data, model=PAPER):
    return Setup(data.band(0.5, 30), LAYOUT, "beam", model)


def _true(keys=KEYS):
    return np.array([TRUTH[k] for k in keys])


def test_noise_free_data_give_the_parameters_to_1e_6(vehicle, truth):
    data = synthetic_test(truth, LAYOUT, FREQ, model=PAPER)
    result = calibrate(_setup(data), vehicle, KEYS)
    assert result.converged, result.message
    np.testing.assert_allclose(result.estimate, _true(), rtol=1e-6)
    assert result.inseparable == ()


COVERAGE_DRAWS = 300


@pytest.mark.slow
def test_95_percent_intervals_cover_the_truth_in_95_percent_of_independent_noise_draws(vehicle, truth):
    """The intervals mean what they say: over independent noise draws (1 % relative noise, no
    coherence in the data: the per-frequency noise model estimated from the data alone), the
    95 % intervals of the three keys cover the truth in 95 ± 3 % of the 3 x 300 intervals
    (pooled: binomial standard error <= 0.8 % for 900 independent intervals, about 1 % as the
    keys of one draw are correlated, so 3 % is three of them) and each key in 95 ± 5 % of its
    300 (standard error 1.26 %: four).  The article's one-mode model at 0.25 Hz steps keeps
    each draw a real calibration of three parameters at a tenth of a second."""
    layout = Layout({1: "carbody:2.0", 3: "carbody centre", 11: "bars middle"}, "force", 3)
    frequency = np.arange(0.5, 30.0 + 1e-9, 0.25)
    covered = np.zeros((COVERAGE_DRAWS, len(KEYS)), bool)
    for seed in range(COVERAGE_DRAWS):
        data = synthetic_test(truth, layout, frequency, noise=0.01, seed=seed, model=PAPER)
        data = dataclasses.replace(data, coherence=None)
        result = calibrate(Setup(data, layout, "beam", PAPER), vehicle, KEYS, identify=False)
        assert result.converged, result.message
        covered[seed] = (result.ci_low <= _true()) & (_true() <= result.ci_high)
    pooled, per_key = covered.mean(), covered.mean(axis=0)
    assert abs(pooled - 0.95) <= 0.03, (pooled, dict(zip(KEYS, per_key)))
    assert np.all(np.abs(per_key - 0.95) <= 0.05), dict(zip(KEYS, per_key))


def test_a_start_a_decade_off_converges_or_says_it_did_not(vehicle, truth):
    data = synthetic_test(truth, LAYOUT, FREQ, model=PAPER)
    start = update_vehicle(vehicle, {KEYS[0]: 8e8})
    result = calibrate(_setup(data), start, [f"{KEYS[0]}=1e8:1e11", KEYS[1], KEYS[2]], max_evaluations=60)
    # a resonance that misses the measured one by more than its bandwidth leaves the residuals
    # flat in k_z: the fit may stall; what it may not do is claim convergence somewhere wrong
    if result.converged:
        np.testing.assert_allclose(result.estimate, _true(), rtol=1e-4)
    else:
        assert "maximum number" in result.message or "bound" in result.message


def test_parameters_that_the_data_cannot_separate_are_named(vehicle, truth):
    """A key the carbody – bars model does not depend on (the full vehicle's bogie mass) is named;
    the structural damping beside it is not."""
    data = synthetic_test(truth, LAYOUT, FREQ, model=PAPER)
    # the bogie section does not enter the carbody–bars model at all: zero sensitivity
    result = calibrate(_setup(data), vehicle, [KEYS[1], "bogie.mass"], max_evaluations=30)
    assert "bogie.mass" in result.inseparable
    assert KEYS[1] not in result.inseparable


def test_uff_round_trip_ascii_and_binary(tmp_path, truth):
    data = synthetic_test(truth, LAYOUT, FREQ, noise=0.02, seed=3, model=PAPER, frf_type="mobility")
    for binary in (False, True):
        path = write_uff(data, tmp_path / f"test{int(binary)}.uff", header=("SYNTHETIC",), binary=binary)
        back = read_uff(path)
        # ASCII data carry 12 significant digits (pyuff's E20.12), binary full doubles
        np.testing.assert_allclose(back.values, data.values, rtol=1e-11 if not binary else 0)
        np.testing.assert_allclose(back.frequency_hz, data.frequency_hz, rtol=1e-5)
        np.testing.assert_allclose(back.coherence, data.coherence, rtol=1e-11)
        assert back.quantities == ("velocity",) * 4 and back.input_kind == "force"
        assert back.response_nodes == (1, 2, 3, 11) and back.reference_nodes == (3,) * 4
        assert back.header[0] == "SYNTHETIC"


def _uff_record(**changes):
    import pyuff

    rec = pyuff.prepare_58(
        func_type=4,
        rsp_node=1,
        rsp_dir=3,
        ref_node=3,
        ref_dir=3,
        abscissa_spacing=1,
        abscissa_spec_data_type=18,
        ordinate_spec_data_type=8,
        orddenom_spec_data_type=13,
        ordinate_axis_units_lab="mm",
        orddenom_axis_units_lab="kN",
        data=np.array([1.0 + 1.0j, 2.0, 3.0]),
        x=np.array([1.0, 2.0, 3.0]),
    )
    rec.update(changes)
    return rec


def _write_records(path, records):
    import pyuff

    uff = pyuff.UFF(str(path))
    uff.write_sets(records, mode="add")
    return path


def test_units_and_directions_are_honoured(tmp_path):
    # mm per kN is 1e-6 m/N; a -Z response flips the sign
    data = read_uff(_write_records(tmp_path / "a.uff", [_uff_record(), _uff_record(rsp_node=2, rsp_dir=-3)]))
    np.testing.assert_allclose(data.values[:, 0], 1e-6 * np.array([1 + 1j, 2, 3]))
    np.testing.assert_allclose(data.values[:, 1], -1e-6 * np.array([1 + 1j, 2, 3]))
    assert data.frf_type(0) == "receptance"


@pytest.mark.parametrize(
    ("change", "message", "record"),
    [
        ({"func_type": 1}, "function type must be 4", 6),
        ({"rsp_dir": 1}, "vertical motion only", 6),
        ({"ordinate_axis_units_lab": "furlong"}, "not a known displacement unit", 9),
        ({"ordinate_spec_data_type": 9}, "ordinate data type", 9),
    ],
)
def test_unsupported_records_are_one_line_naming_the_record(tmp_path, capsys, change, message, record):
    path = _write_records(tmp_path / "bad.uff", [_uff_record(), _uff_record(rsp_node=2, **change)])
    with pytest.raises(ParameterError, match=message) as err:
        read_uff(path)
    # the second dataset starts on line 17 (the first has 13 header lines, 2 data lines, 1 delimiter)
    assert f"bad.uff dataset 2 (line 17), record {record}" in str(err.value)
    layout = tmp_path / "bad_layout.toml"
    layout.write_text(
        '[nodes]\n1 = "carbody:2.0"\n2 = "carbody:4.0"\n3 = "carbody centre"\n[excitation]\ntype = "force"\nnode = 3\n'
    )
    assert main(["calibrate", "--measured", str(path), "--fit", KEYS[0], "--out", str(tmp_path / "o")]) == 2
    err_text = capsys.readouterr().err
    assert err_text.count("\n") == 1 and "dataset 2" in err_text


def test_malformed_file_and_missing_node_are_one_line(tmp_path, capsys):
    bad = tmp_path / "junk.uff"
    bad.write_text("    -1\n    58\nthis is not a dataset\n    -1\n")
    layout = tmp_path / "layout.toml"
    layout.write_text('[nodes]\n3 = "carbody centre"\n[excitation]\ntype = "force"\nnode = 3\n')
    args = ["calibrate", "--layout", str(layout), "--fit", KEYS[0], "--out", str(tmp_path / "o")]
    assert main(["calibrate", "--measured", str(bad), *args[1:]]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    good = _write_records(tmp_path / "one.uff", [_uff_record()])  # response node 1: not in the layout
    assert main(["calibrate", "--measured", str(good), *args[1:]]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "node is not in the layout" in err and "FRF 1" in err


def test_csv_form_matches_uff(tmp_path, truth):
    data = synthetic_test(truth, LAYOUT, FREQ[:20], model=PAPER, frf_type="accelerance")
    cols = {"frequency_hz": data.frequency_hz}
    for i, (r, q) in enumerate(zip(data.response_nodes, data.reference_nodes)):
        cols[f"re {r}:+Z/{q}:+Z"] = data.values[:, i].real
        cols[f"im {r}:+Z/{q}:+Z"] = data.values[:, i].imag
    import pandas as pd

    path = tmp_path / "m.csv"
    path.write_text("# quantity = accelerance\n" + pd.DataFrame(cols).to_csv(index=False, float_format="%.17g"))
    back = read_csv(path)
    # 17 significant digits read back every double exactly: the same numbers, not close ones
    np.testing.assert_array_equal(back.values, data.values)
    assert back.quantities == data.quantities


def test_layout_in_the_documented_form(tmp_path):
    path = tmp_path / "layout.toml"
    path.write_text(
        '[nodes]\n1 = "carbody:2.0"\n3 = "carbody centre"\n11 = "bars middle"\n[excitation]\ntype = "force"\nnode = 3\n'
    )
    lay = read_layout(path)
    assert lay.nodes == {1: "carbody:2.0", 3: "carbody centre", 11: "bars middle"}
    assert (lay.excitation, lay.excitation_node) == ("force", 3)
    path.write_text('[nodes]\n1 = "carbody:2.0"\n[excitation]\ntype = "hammer"\nnode = 1\n')
    with pytest.raises(ParameterError, match="type"):
        read_layout(path)


def test_modal_path_recovers_the_models_own_modes_to_0_1_percent(truth):
    """Above the heavily damped rigid-body modes (ζ ≈ 0.1, which LSCF at 0.1 Hz resolution does
    not resolve), the carbody bending and bars bounce poles are identified to 0.1 %."""
    data = synthetic_test(truth, LAYOUT, FREQ, model=ModelChoice("fe", elements=10))
    setup = Setup(data.band(5.0, 30.0), LAYOUT, "beam", ModelChoice("fe", elements=10))
    model = setup.modes([truth])
    wanted = model.excited[0] & (model.frequency_hz[0] > 5) & (model.frequency_hz[0] < 30)
    ident = identify_modes(setup, model.frequency_hz[0][wanted])
    # the lightly damped carbody bending and bars bounce modes must be among those found
    assert len(ident.frequency_hz) >= 2
    for f, z in zip(ident.frequency_hz, ident.damping_ratio):
        j = np.argmin(np.abs(model.frequency_hz[0] - f))
        assert f == pytest.approx(model.frequency_hz[0, j], rel=1e-3)
        assert z == pytest.approx(model.damping_ratio[0, j], rel=1e-3)


def test_lscf_refuses_a_grid_shorter_than_its_order(truth):
    """Five lines from 0 Hz hold fewer correlation lags than an order-20 LSCF fits (2 · 20 + 1)."""
    coarse = np.linspace(0.0, 8.0, 5)
    data = synthetic_test(truth, LAYOUT, coarse[1:], model=PAPER)
    setup = Setup(data, LAYOUT, "beam", PAPER)
    with pytest.raises(ParameterError, match="needs a grid of at least 42 lines"):
        identify_modes(setup, [8.0])


def test_modal_fit_is_close_and_its_intervals_cover(vehicle, truth):
    model = ModelChoice("fe", elements=10)
    data = synthetic_test(truth, LAYOUT, FREQ, model=model)
    result = calibrate(_setup(data, model), vehicle, KEYS, method="modal")
    assert result.converged, result.message
    assert np.all((result.ci_low <= _true()) & (_true() <= result.ci_high))
    np.testing.assert_allclose(result.estimate, _true(), rtol=0.05)


@pytest.mark.slow
def test_calibrate_command_on_the_example_dataset(tmp_path, capsys):
    out = tmp_path / "cal"
    argv = ["calibrate", "--measured", str(EXAMPLES / "data" / "synthetic_carbody.uff"), "--f-min", "0.5"]
    argv += ["--fidelity", "fe", "--elements", "20", "--out", str(out)]
    argv += [f"--fit={k}" for k in KEYS]
    assert main(argv) == 0
    names = {p.name for p in out.iterdir()}
    assert {"calibrated.toml", "estimates.csv", "frf_before_after.png", "report.md", "modes.csv"} <= names
    import pandas as pd

    est = pd.read_csv(out / "estimates.csv")
    assert list(est.columns) == ["key", "initial", "estimate", "ci_low", "ci_high", "unit"]
    # the example's noise is 1 %: the estimates lie within 1 % of the truth it was made with
    np.testing.assert_allclose(est["estimate"], _true(), rtol=1e-2)
    calibrated = load_vehicle(out / "calibrated.toml")
    # estimates.csv prints 10 significant digits (%.10g): within 5e-10 of the full estimate
    assert calibrated.fastening.vertical_stiffness == pytest.approx(est["estimate"][0], rel=5e-10)
    report = (out / "report.md").read_text()
    assert "synthetic_carbody.uff" in report and "finite elements" in report and "SYNTHETIC" in report
    assert main(["modes", "--config", str(out / "calibrated.toml")]) == 0


def test_example_script_writes_the_committed_dataset(tmp_path):
    """The committed dataset is what the documented script makes (same seed, same numbers)."""
    import subprocess
    import sys

    subprocess.run([sys.executable, str(EXAMPLES / "make_synthetic_test.py"), str(tmp_path)], check=True)
    made = read_uff(tmp_path / "synthetic_carbody.uff")
    committed = read_uff(EXAMPLES / "data" / "synthetic_carbody.uff")
    # Two builds' FRFs differ by the eigensolver's bound; each file then rounds them to E20.12's
    # 12 significant digits (within 5e-12 relative each): 1e-11 more between the two files.
    np.testing.assert_allclose(made.values, committed.values, rtol=_eigensolver_rtol() + 1e-11)
    layout = (tmp_path / "synthetic_carbody_layout.toml").read_text()
    assert layout == (EXAMPLES / "data" / "synthetic_carbody_layout.toml").read_text()
    assert "SYNTHETIC" in committed.header[0] and "seed 2026" in " ".join(committed.header)


def _eigensolver_rtol() -> float:
    """How closely two LAPACK builds can agree on the example's FRFs (a first-order bound).

    The FRFs are modal sums over the poles of the balanced state matrix of the example's
    model; a backward-stable eigensolver gives each pole an absolute error of about
    ``eps * |s_max|``, i.e. a relative error ``eps * f_max / f`` of the pole at ``f``, and
    near a resonance of damping ratio ``zeta`` the FRF moves by that over ``zeta``.  The
    bound takes the lowest pole and the lightest damping in the band (0.1-30 Hz).
    """
    from antibend.calibration.synthetic import EXAMPLE_MODEL, EXAMPLE_TRUTH
    from antibend.parameters import reference_vehicle

    modes = natural_modes(EXAMPLE_MODEL.build(update_vehicle(reference_vehicle(), EXAMPLE_TRUTH), "beam"))
    f, zeta = modes.natural_frequency_hz, modes.damping_ratio
    return float(np.finfo(float).eps * f.max() / f.min() / zeta[f <= 30.0].min())


def test_bad_fit_arguments_are_one_line(tmp_path, capsys):
    base = ["calibrate", "--measured", str(EXAMPLES / "data" / "synthetic_carbody.uff"), "--out", str(tmp_path / "o")]
    for fit in ("fastening.vertical_stifness", "carbody.mass=5:1", "carbody.mass=a:b"):
        assert main([*base, "--fit", fit]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "--fit" in err
    assert not (tmp_path / "o").exists()


def test_base_excitation_rig_with_bogie_inputs(vehicle, truth):
    """A base-excitation rig: FRFs per unit bogie displacement, fitted like the hammer test."""
    layout = Layout({1: "carbody:2.0", 3: "carbody centre", 11: "bars middle", 50: "carbody:22.7"}, "bogies", 50)
    data = synthetic_test(truth, layout, FREQ, response_nodes=(1, 3, 11), frf_type="transmissibility", model=PAPER)
    assert data.input_kind == "displacement"
    # at 0 Hz in phase the carbody follows the bogies rigidly: transmissibility 1
    low = synthetic_test(truth, layout, [1e-6], response_nodes=(1, 3, 11), frf_type="transmissibility", model=PAPER)
    np.testing.assert_allclose(low.values, 1.0, rtol=1e-9)
    result = calibrate(Setup(data.band(0.5, 30), layout, "beam", PAPER), vehicle, KEYS)
    assert result.converged, result.message
    np.testing.assert_allclose(result.estimate, _true(), rtol=1e-6)


def test_reader_errors_name_their_arguments_and_the_command_its_options(tmp_path, capsys):
    missing = tmp_path / "none.uff"
    with pytest.raises(ParameterError) as measured:
        read_measured(missing)
    with pytest.raises(ParameterError) as layout:
        read_layout(tmp_path / "none.toml")
    assert measured.value.key == layout.value.key == "path"
    data = read_uff(EXAMPLES / "data" / "synthetic_carbody.uff")
    with pytest.raises(ParameterError) as band:
        data.band(1e6, 2e6)
    assert band.value.key == "f_min/f_max"
    base = ["calibrate", "--fit", KEYS[0], "--out", str(tmp_path / "o")]
    good = str(EXAMPLES / "data" / "synthetic_carbody.uff")
    for argv, flag, library in (
        (
            ["--measured", str(missing), "--layout", str(EXAMPLES / "data" / "synthetic_carbody_layout.toml")],
            "--measured",
            measured,
        ),
        (["--measured", good, "--layout", str(tmp_path / "none.toml")], "--layout", layout),
        (["--measured", good, "--f-min", "1e6", "--f-max", "2e6"], "--f-min/--f-max", band),
    ):
        assert main([*base, *argv]) == 2
        expected = f"{flag} = {library.value.value!r}: {library.value.allowed}"
        assert capsys.readouterr().err == f"antibend: error: {expected}\n"


# Judging the fit ------------------------------------------------------------------------------

CENTRE_LAYOUT = Layout({1: "carbody:2.0", 3: "carbody centre", 11: "bars middle"}, "force", 3)


def _write_layout(path):
    path.write_text(
        '[nodes]\n1 = "carbody:2.0"\n3 = "carbody centre"\n11 = "bars middle"\n[excitation]\ntype = "force"\nnode = 3\n'
    )
    return path


def test_a_good_fit_is_accepted_with_its_checks(vehicle, truth):
    data = synthetic_test(truth, CENTRE_LAYOUT, FREQ, noise=0.01, seed=4, model=PAPER)
    result = calibrate(Setup(data.band(0.5, 30), CENTRE_LAYOUT, "beam", PAPER), vehicle, KEYS)
    q = result.quality
    assert result.accepted and q.reasons == () and q.summary().startswith("accepted")
    # residuals of noise alone over a noise model estimated from the same data: about 1 (the
    # local differences err high by up to a quarter near the resonances, never low by much)
    assert 0.7 < q.normalised_residual < 1.2 < q.normalised_residual_initial
    assert q.at_bound == q.beyond_bound == () and 1 <= q.condition_number < 100
    # the carbody bending mode (13.5 Hz in the article's model, the band's one lightly damped
    # mode) is identified and paired with the fitted model's
    assert q.modes is not None and len(q.modes.mac) >= 1
    assert np.all(q.modes.mac > 0.99) and np.all(np.abs(q.modes.frequency_error) < 1e-3)


def test_data_of_another_structure_are_rejected(vehicle, truth):
    """Every frequency of the data five times higher: no parameter within a decade makes the
    model's modes those of the data, and the fit says so instead of "converged"."""
    data = synthetic_test(truth, CENTRE_LAYOUT, FREQ, noise=0.01, seed=4, model=PAPER)
    other = dataclasses.replace(data, frequency_hz=5 * data.frequency_hz).band(2.5, 150)
    result = calibrate(Setup(other, CENTRE_LAYOUT, "beam", PAPER), vehicle, KEYS)
    q = result.quality
    assert not result.accepted
    assert q.normalised_residual > 10 * q.criteria.max_residual
    assert any("does not explain the data" in r for r in q.reasons)


def test_an_estimate_on_its_bound_is_rejected(vehicle, truth):
    """Bounds that end below the truth (8e9 N/m): the estimate stops on the upper bound."""
    data = synthetic_test(truth, CENTRE_LAYOUT, FREQ, noise=0.01, seed=4, model=PAPER)
    setup = Setup(data.band(0.5, 30), CENTRE_LAYOUT, "beam", PAPER)
    result = calibrate(setup, vehicle, [f"{KEYS[0]}=1e9:4e9", KEYS[1], KEYS[2]], identify=False)
    assert not result.accepted and not result.converged
    assert result.quality.at_bound == (KEYS[0],)
    assert result.quality.reasons[0].startswith(f"{KEYS[0]} = 4e+09 N/m is on its upper bound")


def test_thresholds_are_the_users(vehicle, truth):
    from antibend.calibration.quality import Criteria

    data = synthetic_test(truth, CENTRE_LAYOUT, FREQ, noise=0.01, seed=4, model=PAPER)
    setup = Setup(data.band(0.5, 30), CENTRE_LAYOUT, "beam", PAPER)
    strict = calibrate(setup, vehicle, KEYS[1:], criteria=Criteria(max_residual=0.5), identify=False)
    assert not strict.accepted and "limit 0.5" in strict.quality.reasons[0]
    for bad in ({"max_residual": 0.0}, {"min_mac": 1.5}, {"max_frequency_error": math.nan}, {"max_condition": 1}):
        with pytest.raises(ParameterError) as err:
            Criteria(**bad)
        assert err.value.key == next(iter(bad))


def _example_cli(tmp_path, data, name="m.uff"):
    path = write_uff(data, tmp_path / name)
    _write_layout(tmp_path / (Path(name).stem + "_layout.toml"))
    return ["calibrate", "--fidelity", "paper", "--quiet", "--measured", str(path), "--out", str(tmp_path / "out")]


def test_command_exit_status_and_report_say_accepted_or_rejected(tmp_path, capsys, truth):
    data = synthetic_test(truth, CENTRE_LAYOUT, FREQ, noise=0.01, seed=4, model=PAPER)
    argv = _example_cli(tmp_path, data.band(0.5, 30)) + [f"--fit={k}" for k in KEYS]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.startswith("fit accepted: ") and "converged" not in out
    assert (tmp_path / "out" / "report.md").read_text().startswith("# Calibration accepted\n")
    other = dataclasses.replace(data, frequency_hz=5 * data.frequency_hz).band(2.5, 150)
    argv = _example_cli(tmp_path, other, "x5.uff") + [f"--fit={k}" for k in KEYS]
    assert main(argv) == 3  # FIT_REJECTED: distinct from bad input's 2
    captured = capsys.readouterr()
    assert captured.out.startswith("fit rejected: ")
    assert captured.err.count("\n") == 1 and captured.err.startswith("antibend calibrate: fit rejected: ")
    report = (tmp_path / "out" / "report.md").read_text().splitlines()
    assert report[0] == "# Calibration REJECTED" and report[4].startswith("* ")
    # a fit stopped by its evaluation limit is not "converged"
    argv = _example_cli(tmp_path, data.band(0.5, 30)) + [f"--fit={k}" for k in KEYS] + ["--max-evaluations", "2"]
    assert main(argv) == 3
    captured = capsys.readouterr()
    assert "converged" not in captured.out.replace("without converging", "")
    assert "evaluation limit" in (tmp_path / "out" / "report.md").read_text()


def test_a_key_that_starts_at_infinity_needs_bounds(capsys, tmp_path):
    base = ["calibrate", "--measured", str(EXAMPLES / "data" / "synthetic_carbody.uff"), "--out", str(tmp_path / "o")]
    assert main([*base, "--fit", "fastening.longitudinal_factor"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--fit" in err and "starts at inf" in err
    assert not (tmp_path / "o").exists()


# The noise model -----------------------------------------------------------------------------


def test_the_noise_model_follows_a_variance_that_changes_along_the_band():
    """A smooth FRF with relative noise rising from 1 % to 3 %: the estimate follows it.  Each
    frequency's estimate is a median over 101 correlated differences (a relative standard error
    of about 25 %), so 90 % of them lie within a factor 2 and their median within 20 %."""
    from antibend.calibration.measured import MeasuredFRF
    from antibend.calibration.noise import noise_model

    rng = np.random.default_rng(11)
    f = np.linspace(1.0, 100.0, 2000)
    sd = 0.01 + 0.02 * (f - 1) / 99
    h = (1 + 0.5j) * np.exp(1j * f / 30) / (1 + f / 50)
    noisy = h * (1 + sd * (rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)) / np.sqrt(2))
    model = noise_model(MeasuredFRF(f, noisy[:, None], (1,), (1,), ("displacement",), "force"))
    ratio = model.variance[:, 0] / (sd**2 / 2)  # per part: half the complex variance
    assert abs(np.median(ratio) - 1) < 0.2
    assert np.mean((ratio > 0.5) & (ratio < 2)) > 0.9
    assert model.sources == ("differences",)


def test_repeated_measurements_are_averaged_and_give_the_variance(tmp_path, truth):
    import pyuff

    clean = synthetic_test(truth, CENTRE_LAYOUT, FREQ[:60], model=PAPER)
    records = []
    for seed in range(4):
        noisy = synthetic_test(truth, CENTRE_LAYOUT, FREQ[:60], noise=0.02, seed=seed, model=PAPER)
        for i in range(noisy.n_frf):
            records.append(
                pyuff.prepare_58(
                    func_type=4,
                    rsp_node=noisy.response_nodes[i],
                    rsp_dir=3,
                    ref_node=3,
                    ref_dir=3,
                    abscissa_spacing=1,
                    abscissa_spec_data_type=18,
                    ordinate_spec_data_type=12,
                    orddenom_spec_data_type=13,
                    data=noisy.values[:, i],
                    x=noisy.frequency_hz,
                )
            )
    data = read_uff(_write_records(tmp_path / "repeats.uff", records))
    assert data.repeats == (4, 4, 4) and data.values.shape == (60, 3)
    # the mean of four draws of 2 % noise is off by about 1 %
    assert np.median(np.abs(data.values / clean.values - 1)) < 0.02
    from antibend.calibration.noise import noise_model

    model = noise_model(data)
    assert model.sources == ("repeated measurements",) * 3
    # variance of the mean of 4, per part: 0.02**2 / 2 / 4; pooled over 60 frequencies x 3 dof
    np.testing.assert_allclose(np.median(model.variance, axis=0), 0.02**2 / 8, rtol=0.3)


# Measured files read completely or refused ----------------------------------------------------


def _one_line(capsys, argv, *words):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, (w, err)
    return err


def _calibrate_argv(tmp_path, measured):
    layout = _write_layout(tmp_path / "layout.toml")
    return [
        "calibrate",
        "--measured",
        str(measured),
        "--layout",
        str(layout),
        "--fit",
        KEYS[1],
        "--out",
        str(tmp_path / "o"),
    ]


def test_a_file_cut_inside_a_dataset_is_refused_naming_it(tmp_path, capsys):
    lines = (EXAMPLES / "data" / "synthetic_carbody.uff").read_text().splitlines(keepends=True)
    cut = tmp_path / "cut.uff"
    cut.write_text("".join(lines[:300]))  # datasets of 163 and 89 lines: line 300 is inside the third
    with pytest.raises(ParameterError) as err:
        read_uff(cut)
    assert err.value.key == "cut.uff dataset 3 (line 254)" and "ends inside this dataset" in err.value.allowed
    _one_line(capsys, _calibrate_argv(tmp_path, cut), "cut.uff dataset 3", "cut file")
    assert not (tmp_path / "o").exists()


def test_a_dataset_that_lost_points_is_refused(tmp_path):
    lines = (EXAMPLES / "data" / "synthetic_carbody.uff").read_text().splitlines(keepends=True)
    edited = tmp_path / "edited.uff"
    edited.write_text("".join(lines[:20] + lines[30:]))  # ten data lines of the first dataset removed
    with pytest.raises(ParameterError, match="280 of 300 points") as err:
        read_uff(edited)
    assert err.value.key == "edited.uff dataset 1 (line 1), record 12"


def test_another_dataset_type_is_refused(tmp_path):
    text = (EXAMPLES / "data" / "synthetic_carbody.uff").read_text().splitlines(keepends=True)
    text[1] = "    55" + text[1][6:]
    path = tmp_path / "t55.uff"
    path.write_text("".join(text))
    with pytest.raises(ParameterError, match="must be dataset 58") as err:
        read_uff(path)
    assert err.value.key == "t55.uff dataset 1 (line 1)" and err.value.value == "type 55"


def test_real_ordinates_need_magnitude_only_and_then_fit_magnitudes(tmp_path, vehicle, truth):
    data = synthetic_test(truth, CENTRE_LAYOUT, FREQ, noise=0.01, seed=2, model=PAPER).band(0.5, 30)
    import pyuff

    records = [
        pyuff.prepare_58(
            func_type=4,
            rsp_node=data.response_nodes[i],
            rsp_dir=3,
            ref_node=3,
            ref_dir=3,
            abscissa_spacing=0,
            abscissa_spec_data_type=18,
            ordinate_spec_data_type=12,
            orddenom_spec_data_type=13,
            data=np.abs(data.values[:, i]),
            x=data.frequency_hz,
        )
        for i in range(data.n_frf)
    ]
    path = _write_records(tmp_path / "mag.uff", records)
    with pytest.raises(ParameterError, match="an FRF must be complex") as err:
        read_uff(path)
    assert err.value.key == "mag.uff dataset 1 (line 1), record 7"
    mags = read_uff(path, magnitude_only=True)
    assert mags.magnitude_only and np.all(np.isreal(mags.values))
    np.testing.assert_allclose(mags.values.real, np.abs(data.values), rtol=1e-11)  # E20.12 in the file
    result = calibrate(Setup(mags, CENTRE_LAYOUT, "beam", PAPER), vehicle, KEYS)
    assert result.accepted, result.quality.reasons
    # within twice the 95 % half-width (four standard errors: a miss once in 10^4 draws)
    half = (np.log(result.ci_high) - np.log(result.ci_low)) / 2
    assert np.all(np.abs(np.log(result.estimate / _true())) < 2 * half)
    assert result.quality.modes is None and "complex" in result.quality.modes_note


@pytest.mark.parametrize(
    ("change", "where", "message"),
    [
        # uneven complex abscissae: one point a line, the third on line 16 (14 is the first data line)
        ({"x": np.array([1.0, 3.0, 2.0]), "abscissa_spacing": 0}, "record 12 (line 16)", "finite and increasing"),
        ({"nan": True}, "record 12 (line 14)", "must be finite"),
        ({"abscissa_inc": -1.0}, "record 7", "increment > 0"),
    ],
)
def test_non_increasing_or_non_finite_data_are_refused_naming_the_record(tmp_path, change, where, message):
    path = _write_records(tmp_path / "bad.uff", [_uff_record(**{k: v for k, v in change.items() if k != "nan"})])
    text = path.read_text().splitlines(keepends=True)
    if "nan" in change:  # pyuff writes a NaN as 0: the file is edited, as a faulty exporter would write it
        text[13] = text[13].replace("1.00000000000e+00", "nan".rjust(17), 1)
    if "abscissa_inc" in change:  # record 7's increment: pyuff writes that of the abscissae it is given
        text[8] = text[8].replace(" 1.00000e+00  0.00000e+00", "-1.00000e+00  0.00000e+00")
    path.write_text("".join(text))
    with pytest.raises(ParameterError, match=message) as err:
        read_uff(path)
    assert err.value.key.startswith(f"bad.uff dataset 1 (line 1), {where}"), err.value.key


def _csv(path, rows, header="frequency_hz,re 3:+Z/3:+Z,im 3:+Z/3:+Z"):
    path.write_text("# quantity = accelerance\n" + header + "\n" + "".join(r + "\n" for r in rows))
    return path


@pytest.mark.parametrize(
    ("rows", "words"),
    [
        ([], ("holds 0 data rows",)),
        (["1.0,1e-3,1e-4"], ("holds 1 data row:", "at least 3")),
        (["1.0,1e-3,1e-4", "2.0,x,1e-4", "3.0,1e-3,1e-4"], ("line 4, column re 3:+Z/3:+Z", "finite number")),
        (["1.0,1e-3,1e-4", "2.0,nan,1e-4", "3.0,1e-3,1e-4"], ("line 4", "finite number")),
        (["1.0,1e-3,1e-4", "3.0,1e-3,1e-4", "2.0,1e-3,1e-4"], ("line 5, column frequency_hz", "must increase")),
        (["1.0,1e-3", "2.0,1e-3,1e-4", "3.0,1e-3,1e-4"], ("line 3", "every row needs 3")),
    ],
)
def test_csv_data_are_read_completely_or_refused(tmp_path, capsys, rows, words):
    path = _csv(tmp_path / "m.csv", rows)
    with pytest.raises(ParameterError):
        read_csv(path)
    err = _one_line(capsys, _calibrate_argv(tmp_path, path), *words)
    assert "--f-min" not in err  # the file's fault, not an option's


def test_csv_columns_are_checked(tmp_path):
    rows = ["1.0,1e-3,1e-4", "2.0,1e-3,1e-4", "3.0,1e-3,1e-4"]
    with pytest.raises(ParameterError, match="a column name may appear once"):
        read_csv(_csv(tmp_path / "d.csv", rows, "frequency_hz,re 3:+Z/3:+Z,re 3:+Z/3:+Z"))
    with pytest.raises(ParameterError, match="read only when asked"):
        read_csv(_csv(tmp_path / "m.csv", rows, "frequency_hz,mag 3:+Z/3:+Z,coh 3:+Z/3:+Z"))
    mags = read_csv(tmp_path / "m.csv", magnitude_only=True)
    assert mags.magnitude_only and mags.values.shape == (3, 1)
    # one FRF in two directions: refused, not one of them kept
    for header in ("re 3:+Z/3:+Z,re 3:-Z/3:+Z", "re 3:+Z/3:+Z,im 3:-Z/3:+Z"):
        with pytest.raises(ParameterError, match="another column of its own in other directions"):
            read_csv(_csv(tmp_path / "s.csv", [r + ",1e-4" for r in rows], f"frequency_hz,{header},im 3:+Z/3:+Z"))
    # the same FRF written with both signs flipped is the same FRF
    flipped = read_csv(_csv(tmp_path / "f.csv", rows, "frequency_hz,re 3:-Z/3:-Z,im 3:-Z/3:-Z"))
    assert np.array_equal(flipped.values, read_csv(_csv(tmp_path / "p.csv", rows)).values)


def test_an_excitation_without_its_node_says_what_the_node_is(tmp_path, capsys):
    layout = tmp_path / "rig.toml"
    layout.write_text('[nodes]\n3 = "carbody centre"\n[excitation]\ntype = "bogies"\n')
    with pytest.raises(ParameterError) as err:
        read_layout(layout)
    assert "None" not in str(err.value) and "bogie sensor" in str(err.value)


def test_library_arguments_of_the_wrong_type_are_named(vehicle, truth):
    data = synthetic_test(truth, CENTRE_LAYOUT, FREQ[:30], model=PAPER)
    setup = Setup(data, CENTRE_LAYOUT, "beam", PAPER)
    for bad, name in (({"carbody": 1}, "vehicle"), (b"vehicle", "vehicle")):
        with pytest.raises(TypeError, match=name):
            calibrate(setup, bad, [KEYS[1]])
    with pytest.raises(TypeError, match="setup"):
        calibrate([data], vehicle, [KEYS[1]])
    with pytest.raises(TypeError, match="parameters"):
        calibrate(setup, vehicle, [3.0])
    for bad in (b"m.uff", ["m.uff"], {"path": "m.uff"}):
        with pytest.raises(TypeError, match="path"):
            read_measured(bad)


def test_the_study_protocol(tmp_path, vehicle, truth):
    """A calibration study's table, labelled arrays, figure and repr: the same numbers as its own."""
    import xarray as xr
    from matplotlib.figure import Figure

    from antibend.calibration.study import run
    from antibend.parameters import vehicle_summary

    data = synthetic_test(truth, CENTRE_LAYOUT, FREQ, noise=0.01, seed=4, model=PAPER)
    path = write_uff(data.band(0.5, 30), tmp_path / "m.uff")
    _write_layout(tmp_path / "m_layout.toml")
    study = run(vehicle, path, [parse_fit(k) for k in KEYS], model=PAPER)
    result, meas = study.result, study.setup.measured

    frame = study.to_pandas()
    assert list(frame.columns) == ["key", "initial", "estimate", "ci_low", "ci_high", "unit"]
    assert list(frame["key"]) == list(result.keys) and list(frame["estimate"]) == list(result.estimate)
    assert frame.attrs["vehicle"] == vehicle_summary(vehicle) and frame.attrs["verdict"] == "accepted"

    ds = study.to_xarray()
    assert ds["estimate"].dims == ("parameter",) and ds["measured"].dims == ("frequency_hz", "frf")
    assert list(ds["parameter"].values) == list(result.keys) and list(ds["unit"].values) == list(result.units)
    assert list(ds["frf"].values) == list(meas.labels)
    for name in ("initial", "estimate", "ci_low", "ci_high"):
        np.testing.assert_array_equal(ds[name], getattr(result, name))
    np.testing.assert_array_equal(ds["bound_low"], result.bounds[:, 0])
    np.testing.assert_array_equal(ds["correlation"], result.correlation)
    np.testing.assert_array_equal(ds["frequency_hz"], meas.frequency_hz)
    np.testing.assert_array_equal(ds["measured"], np.abs(meas.values))
    np.testing.assert_array_equal(ds["measured_phase"], np.degrees(np.angle(meas.values)))
    before, after = study.setup.frfs([result.initial_vehicle, result.vehicle])
    np.testing.assert_allclose(ds["model_after"], np.abs(after), rtol=1e-12)
    np.testing.assert_allclose(ds["model_before"], np.abs(before), rtol=1e-12)
    assert all("units" in ds[name].attrs for name in ds.data_vars)
    assert ds["measured"].attrs["units"] == "(m/s^2)/N" and ds["frequency_hz"].attrs["units"] == "Hz"
    assert ds["estimate"].attrs["units"] == "; ".join(result.units)
    assert ds.attrs["vehicle"] == vehicle_summary(vehicle)
    assert ds.attrs["calibrated_vehicle"] == vehicle_summary(result.vehicle)
    assert ds.attrs["model"] == f"bars=beam, {PAPER.description}"
    assert ds.attrs["measured"] == str(path) and ds.attrs["verdict"] == result.quality.verdict
    assert ds.attrs["quality"] == result.quality.summary() and ds.attrs["data"].startswith("3 FRFs (accelerance)")
    assert all(isinstance(v, str) for v in ds.attrs.values())
    ds.to_netcdf(tmp_path / "calibration.nc", engine="scipy")
    with xr.open_dataset(tmp_path / "calibration.nc", engine="scipy") as back:
        xr.testing.assert_equal(back.load(), ds)
        assert back.attrs == ds.attrs

    fig = study.plot()
    assert isinstance(fig, Figure) and len(fig.axes) == meas.n_frf and len(fig.axes[0].lines) == 3
    text = repr(study)
    assert len(text) < 400 and "\n" not in text and "accepted" in text


def test_a_bound_given_alone_is_kept_and_the_other_is_a_decade_from_the_start():
    from antibend.calibration.fit import FitParameter

    assert FitParameter(KEYS[0], high=5e10).bounds(1e9) == (1e8, 5e10)
    assert FitParameter(KEYS[0], low=5e8).bounds(1e9) == (5e8, 1e10)
    assert FitParameter(KEYS[0], low=1e7, high=1e8).bounds(1e9) == (1e7, 1e8)  # both given: the start is not read
    with pytest.raises(ParameterError, match="are empty"):
        FitParameter(KEYS[0], low=1e11).bounds(1e9)
