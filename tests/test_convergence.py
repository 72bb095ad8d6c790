"""Convergence of the carbody bending frequency, and ``antibend convergence``."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from antibend.cli import main
from antibend.parameters.presets import reference_vehicle
from antibend.studies.convergence import (
    CONVERGENCE_STUDIES,
    case_summary,
    convergence_study,
    observed_order,
    study_cases,
)


@pytest.fixture(autouse=True, scope="module")
def _one_blas_thread():
    with threadpool_limits(1):
        yield


def test_observed_order_of_a_power_law():
    h = np.array([1.0, 0.5, 0.25, 0.125])
    assert observed_order(h, 3.0 * h**4) == pytest.approx(4.0, rel=1e-12)
    assert observed_order([1, 2, 4], [1.0, 0.5, 0.25]) == pytest.approx(-1.0, rel=1e-12)
    assert math.isnan(observed_order([1.0, 2.0], [0.0, math.nan]))


def test_study_cases_cover_every_configuration_once():
    cases = study_cases(reference_vehicle())
    keys = [(c.bars, c.vehicle) for c in cases]
    assert len(set(keys)) == len(keys)
    # 3 reference cases; 8 k_z at K = inf (one is the built-in fastening); the 20 of Table 3
    # (its K = inf row already listed); the 10 of the length study (l = 5.28 m already listed).
    assert len(cases) == 3 + 7 + 16 + 8
    assert {c.study for c in cases} == set(CONVERGENCE_STUDIES)


def test_fe_order_is_four_and_modal_model_converges_slowly():
    cases = study_cases(reference_vehicle(), ["reference"])
    result = convergence_study(reference_vehicle(), cases, modes=(1, 5, 9, 17))
    summary = {s["case"]: s for s in case_summary(result)}
    for s in summary.values():
        # Strang & Fix §6.3: O(h^4) for cubic Hermite elements with nodes at the loads.
        assert s["fe_order"] == pytest.approx(4.0, abs=0.5)
        assert abs(s["default_error"]) < 1e-4
    # With bars, the article's one-mode model is over-stiff by more than 30 % ...
    assert summary["spring model"]["paper_error"] > 0.3
    assert summary["bars as beams, built-in fastening"]["paper_error"] > 0.3
    # ... and the modal model converges algebraically (order about 1), not like the mesh.
    assert 0.5 < summary["spring model"]["modal_order"] < 2.0
    # Without bars one mode is already close (the suspension forces are the only loads).
    assert abs(summary["no bars"]["paper_error"]) < 1e-4


@pytest.mark.slow
def test_carbody_bending_is_found_by_its_shape_where_the_label_changes_identity():
    """Longest bars (8.48 m, K = 2): the carbody bending veers with the bars' bounce.

    The modal models' bases are nested (N free–free modes per beam are the first N of the
    next), so by Rayleigh–Ritz every eigenvalue of a fixed rank falls with N towards the
    converged one, which it never passes (Courant–Fischer): the same mode, found by its shape,
    converges monotonically from above; the lowest mode labelled carbody bending does not.
    """
    from antibend.model.arrangements import build_system
    from antibend.studies.convergence import MODES, mode_frequencies

    case = next(c for c in study_cases(reference_vehicle(), ["bar length"]) if c.name.endswith("K = 2, l = 8.48 m"))
    result = convergence_study(reference_vehicle(), [case], elements=(8, 16))
    rows = [r for r in result.records() if r["mode"] == "carbody bending"]
    # every resolution has one mode so close to the reference's shape (MAC > 1/2: no tie)
    assert all(r["mac"] > 0.5 for r in rows)
    assert all(r["mac"] > 0.999 for r in rows if r["model"] == "fe")
    modal = sorted((r for r in rows if r["model"] == "modal"), key=lambda r: r["modes"])
    f = np.array([r["frequency_hz"] for r in modal])
    assert [r["modes"] for r in modal] == list(MODES)
    assert np.all(np.diff(f) < 0) and np.all(f > modal[0]["reference_hz"] * (1 - 1e-7))
    assert np.all(np.diff([r["mac"] for r in modal]) > 0)  # the shape converges too
    labelled = [
        mode_frequencies(build_system(case.vehicle, "beam", "modal", modes=n))["carbody bending"] for n in MODES
    ]
    assert not np.all(np.diff(labelled) < 0)  # the label jumps to the other branch on the way
    assert labelled[-1] == pytest.approx(f[-1], rel=1e-12)  # and agrees once converged enough


def test_cli_convergence_writes_its_files(tmp_path, capsys):
    out = tmp_path / "conv"
    assert main(["convergence", "--out", str(out), "--study", "reference"]) == 0
    for name in ("convergence.csv", "orders.csv", "summary.csv", "convergence.png", "convergence.md"):
        assert (out / name).stat().st_size > 0
    with open(out / "summary.csv") as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    assert [r["case"] for r in rows] == ["no bars", "spring model", "bars as beams, built-in fastening"]
    # The findings as fields of summary.csv: the default mesh within the 0.01 % target in every case,
    # and the finite elements' observed order near the cubic Hermite element's 4 for a frequency
    # (the eigenvalue error of elements of degree 3 in a 4th-order problem: h^(2 (3 + 1 - 2)) = h^4);
    # the fit over the coarse meshes is pre-asymptotic by some tenths (3.59-4.04 in the three cases).
    default = [abs(float(r["default_error"])) for r in rows]
    orders = [float(r["fe_order"]) for r in rows]
    assert max(default) <= 1e-4, default
    assert all(3.5 < q < 4.5 for q in orders), orders
    assert "## Findings" in (out / "convergence.md").read_text()
    assert (out / "convergence.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_convergence_bad_output_is_one_line(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["convergence", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_odd_mode_counts_suffice_only_for_symmetric_cases():
    from dataclasses import replace

    from antibend.model.arrangements import build_system
    from antibend.studies.convergence import MODES_ASYMMETRIC, ConvergenceCase, mode_frequencies

    v = reference_vehicle()
    f = [mode_frequencies(build_system(v, "beam", "modal", modes=n))["carbody bending"] for n in (1, 2)]
    assert f[1] == pytest.approx(f[0], rel=1e-12)  # an antisymmetric mode does not couple
    shifted = replace(v, bars=replace(v.bars, centre_position=10.0))
    f = [mode_frequencies(build_system(shifted, "beam", "modal", modes=n))["carbody bending"] for n in (1, 2)]
    assert f[1] < f[0] * (1 - 1e-3)
    result = convergence_study(shifted, [ConvergenceCase("shifted", "reference", "beam", shifted)], elements=(8, 16))
    assert result.modes == MODES_ASYMMETRIC


def test_convergence_module_is_numeric_core():
    import subprocess
    import sys

    code = (
        "import sys, antibend.studies.convergence\n"
        "print(','.join(m for m in ('matplotlib', 'click', 'pandas', 'tomli_w') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == ""
