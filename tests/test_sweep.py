"""Batched sweeps against single-design runs; the reduced-order FE model; outputs and CLI errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antibend.analysis.modes import natural_modes
from antibend.analysis.peaks import carbody_bending_peak
from antibend.analysis.results import ModeNotFound
from antibend.analysis.sweep import parse_grid, plan_sweep, run_sweep, sweep
from antibend.cli import main
from antibend.model.arrangements import ModelChoice, build_system
from antibend.model.reduction import reduce_system
from antibend.parameters import ParameterError
from antibend.parameters.config import update_vehicle
from antibend.parameters.presets import reference_vehicle
from antibend.studies.article import with_fastening

GRID_KZ_MAX = 1e11
GRID = [
    f"fastening.vertical_stiffness=1e4:{GRID_KZ_MAX:g}:6:log",
    "fastening.longitudinal_factor=0.5:5:3",
    "bars.length=5.28:8.48:3",
]


@pytest.fixture(scope="module")
def vehicle():
    return reference_vehicle()


@pytest.fixture(scope="module")
def result(vehicle):
    return sweep(vehicle, GRID, chunk=7)  # a small chunk: several chunks per shape combination


def _design(result, idx):
    return {a.key: float(a.values[i]) for a, i in zip(result.axes, idx)}


def _sample(result, n=8):
    rng = np.random.default_rng(2024)
    picks = {tuple(0 for _ in result.axes), tuple(a.size - 1 for a in result.axes)}
    while len(picks) < n:
        picks.add(tuple(int(rng.integers(a.size)) for a in result.axes))
    return sorted(picks)


def test_stiffness_axes_scale_and_length_axis_changes_shape(vehicle):
    plan = plan_sweep(vehicle, [parse_grid(g) for g in GRID])
    assert [plan.axes[i].key for i in plan.scaling_axes] == [
        "fastening.vertical_stiffness",
        "fastening.longitudinal_factor",
    ]
    assert [plan.axes[i].key for i in plan.shape_axes] == ["bars.length"]


def test_blocks_follow_the_symmetry_of_the_design(vehicle):
    """Symmetric bars: the symmetric (4) and antisymmetric (2) motions are solved apart; bars
    off centre couple them, and the one block still gives the single-design modes."""
    grid = [parse_grid("fastening.vertical_stiffness=1e8:1e10:3:log")]
    plan = plan_sweep(vehicle, grid)
    assert sorted(len(b.coords) for b in plan.blocks[0]) == [2, 4]
    assert len(plan.kinds) < len(build_system(vehicle, "beam").terms())  # the two fastenings are one part
    shifted = update_vehicle(vehicle, {"bars.centre_position": 11.0})
    assert [len(b.coords) for b in plan_sweep(shifted, grid).blocks[0]] == [6]
    res = sweep(shifted, grid)
    for i, kz in enumerate(res.axes[0].values):
        system = build_system(with_fastening(shifted, vertical_stiffness=kz), "beam")
        modes = natural_modes(system)
        np.testing.assert_allclose(res.natural_frequency_hz[i], modes.natural_frequency_hz, rtol=1e-9)
        np.testing.assert_allclose(res.damping_ratio[i], modes.damping_ratio, rtol=1e-8)
        assert list(res.label_of(i)) == list(modes.label)
        assert res.peak_frequency_hz[i] == pytest.approx(carbody_bending_peak(system).frequency_hz, rel=1e-10)


@pytest.mark.parametrize("fidelity", ["paper", "modal", "fe", "rom"])
def test_shape_projectors_give_the_shape_energies(vehicle, fidelity):
    """The sweep labels modes by ``(P φ)²``: each body's projector must give its shape components' energies."""
    if fidelity == "rom":
        system = reduce_system(build_system(vehicle, "beam", "fe"))
    else:
        system = build_system(vehicle, "beam", fidelity, **({"modes": 3} if fidelity == "modal" else {}))
    rng = np.random.default_rng(7)
    for body in system.free_bodies:
        for _ in range(3):
            phi = rng.standard_normal(body.n_dof)
            energies = [c.kinetic_energy for c in body.shape_components(phi)]
            np.testing.assert_allclose(
                (body.shape_projector() @ phi) ** 2, energies, rtol=1e-10, atol=1e-12 * max(energies)
            )


def test_parts_sum_to_the_matrices(vehicle):
    s = build_system(vehicle, "beam", "modal", modes=2)
    n = s.n_dof
    for kind, ref in (("mass", s.mass), ("damping", s.damping), ("stiffness", s.stiffness)):
        total = sum(v for k, _, v in s.terms() if k == kind)
        np.testing.assert_array_equal(total[:n, :n], ref)
    np.testing.assert_array_equal(-sum(v for k, _, v in s.terms() if k == "stiffness")[:n, n:], s.input_stiffness)


def test_sweep_equals_single_design_runs(vehicle, result):
    assert result.natural_frequency_hz.shape == (6, 3, 3, 6)
    for idx in _sample(result):
        system = build_system(update_vehicle(vehicle, _design(result, idx)), "beam")
        modes = natural_modes(system)
        # One implementation (Rayleigh-refined eigh, balanced state, pairing) on matrices assembled two
        # ways: the sweep's scaled parts and the builder's sum differ by rounding, eps × the stiffest
        # fastening over the suspension (the terms that cancel in a low mode's K φ): ~2e-11 here.
        rtol = np.finfo(float).eps * GRID_KZ_MAX / vehicle.suspension.vertical_stiffness
        np.testing.assert_allclose(result.natural_frequency_hz[idx], modes.natural_frequency_hz, rtol=rtol)
        np.testing.assert_allclose(result.damped_frequency_hz[idx], modes.damped_frequency_hz, rtol=rtol)
        # zeta = -Re s/|s|: the same absolute error (relative to |s|), not relative to a small zeta.
        np.testing.assert_allclose(result.damping_ratio[idx], modes.damping_ratio, rtol=0, atol=rtol)
        assert list(result.label_of(idx)) == list(modes.label)
        np.testing.assert_allclose(result.carbody_bending_share[idx], modes.carbody_bending_share, atol=1e-10)
        np.testing.assert_array_equal(result.mixed[idx], modes.mixed)
        peak = carbody_bending_peak(system)
        assert result.peak_frequency_hz[idx] == pytest.approx(peak.frequency_hz, rel=1e-10)
        assert result.peak_magnitude[idx] == pytest.approx(peak.magnitude, rel=1e-9)


@pytest.mark.parametrize(
    "grid",
    [
        ("bars.diameter=0.1:0.3:11", "fastening.vertical_stiffness=1e8:1e11:4:log"),
        ("carbody.mass=2e4:5e4:4", "fastening.vertical_stiffness=1e8:1e11:3:log"),
    ],
)
def test_mass_scaling_axes_keep_labels_and_peaks(vehicle, grid):
    """Keys that scale a body's mass change which body holds a mode's energy: labels and the
    bending peak must follow every design, not the base design's masses."""
    res = sweep(vehicle, list(grid))
    for i, a in enumerate(res.axes[0].values):
        for j, b in enumerate(res.axes[1].values):
            system = build_system(update_vehicle(vehicle, {res.axes[0].key: a, res.axes[1].key: b}), "beam")
            assert list(res.label_of((i, j))) == list(natural_modes(system).label)
            assert res.peak_frequency_hz[i, j] == pytest.approx(carbody_bending_peak(system).frequency_hz, rel=1e-10)


def test_table3_designs(vehicle):
    """The 20 designs of the article's Table 3 as one sweep, against carbody_bending_peak."""
    res = sweep(vehicle, ["fastening.vertical_stiffness=1e8:1e11:4:log", "fastening.longitudinal_factor=0.5:5:4"])
    for i, kz in enumerate(res.axes[0].values):
        for j, factor in enumerate(res.axes[1].values):
            system = build_system(with_fastening(vehicle, vertical_stiffness=kz, longitudinal_factor=factor), "beam")
            assert res.peak_frequency_hz[i, j] == pytest.approx(carbody_bending_peak(system).frequency_hz, rel=1e-10)


def test_undamped_sweep_peaks_are_the_poles(vehicle):
    res = sweep(vehicle, ["fastening.vertical_stiffness=1e6:1e10:3:log"], damped=False)
    for i, kz in enumerate(res.axes[0].values):
        system = build_system(with_fastening(vehicle, vertical_stiffness=kz), "beam", damped=False)
        peak = carbody_bending_peak(system)
        assert res.peak_frequency_hz[i] == pytest.approx(peak.frequency_hz, rel=1e-9)
        assert math.isinf(res.peak_magnitude[i])
        np.testing.assert_allclose(res.damping_ratio[i], 0.0)


@pytest.mark.parametrize("bars", ["none", "spring"])
def test_other_bars_variants(vehicle, bars):
    res = sweep(vehicle, ["suspension.vertical_stiffness=0.6e6:2.4e6:3", "carbody.bending_stiffness=2e9:4e9:2"], bars)
    for idx in _sample(res, 4):
        system = build_system(update_vehicle(vehicle, _design(res, idx)), bars)
        np.testing.assert_allclose(res.natural_frequency_hz[idx], natural_modes(system).natural_frequency_hz, rtol=1e-9)
        assert res.peak_frequency_hz[idx] == pytest.approx(carbody_bending_peak(system).frequency_hz, rel=1e-10)


@pytest.mark.parametrize(
    ("kz", "factor", "bars"),
    [(1e4, math.inf, "beam"), (1e7, 0.5, "beam"), (1e10, 2.0, "beam"), (1e11, math.inf, "beam"), (1e10, 1.0, "none")],
)
def test_reduced_fe_keeps_the_carbody_bending_frequency(vehicle, kz, factor, bars):
    """Craig–Bampton against the full FE model (default mesh): within 0.05 % (issue target)."""
    full = build_system(with_fastening(vehicle, vertical_stiffness=kz, longitudinal_factor=factor), bars, "fe")
    reduced = reduce_system(full)
    assert reduced.n_dof < full.n_dof / 2
    mf, mr = natural_modes(full), natural_modes(reduced)
    f_full = mf.natural_frequency_hz[mf.find("carbody bending")]
    f_red = mr.natural_frequency_hz[mr.find("carbody bending")]
    assert abs(f_red / f_full - 1) < 5e-4
    # A Ritz reduction can only raise the frequencies (Rayleigh–Ritz bound), up to eigen-solver rounding.
    low = mf.natural_frequency_hz < 100
    assert np.all(mr.natural_frequency_hz[: low.sum()] >= mf.natural_frequency_hz[low] * (1 - 1e-8))


def test_reduced_fe_is_exact_in_statics(vehicle):
    """Constraint modes make the reduction exact at 0 Hz (H = 1 under a symmetric bogie motion)."""
    from antibend.analysis.frf import frequency_response

    reduced = reduce_system(build_system(vehicle, "beam", "fe"))
    h = frequency_response(reduced, [0.0], ["carbody centre", "bars middle"]).values[0]
    np.testing.assert_allclose(h, 1.0, rtol=1e-9)


def test_fe_sweep_equals_reduced_single_runs(vehicle):
    res = sweep(vehicle, ["fastening.vertical_stiffness=1e6:1e10:2:log"], model=ModelChoice("fe", elements=12))
    for i, kz in enumerate(res.axes[0].values):
        full = build_system(with_fastening(vehicle, vertical_stiffness=kz), "beam", "fe", elements=12)
        red = reduce_system(full)
        modes = natural_modes(red)
        n = res.natural_frequency_hz.shape[-1]
        np.testing.assert_allclose(res.natural_frequency_hz[i], modes.natural_frequency_hz[:n], rtol=1e-8)
        assert res.peak_frequency_hz[i] == pytest.approx(carbody_bending_peak(red).frequency_hz, rel=1e-9)
        bending = carbody_bending_peak(full).frequency_hz
        assert res.peak_frequency_hz[i] == pytest.approx(bending, rel=5e-4)


def test_dask_local_cluster_gives_the_same_numbers(vehicle):
    distributed = pytest.importorskip("distributed")
    plan = plan_sweep(vehicle, [parse_grid(g) for g in GRID[:2]])
    local = run_sweep(plan, chunk=5)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as c:
        remote = run_sweep(plan, chunk=5, scheduler=c.scheduler_address)
    for name in ("natural_frequency_hz", "damping_ratio", "peak_frequency_hz", "mode_label"):
        np.testing.assert_array_equal(getattr(remote, name), getattr(local, name))


@pytest.mark.parametrize("suffix", [".nc", ".csv"])
def test_cli_writes_files_that_load_back(tmp_path, capsys, suffix):
    xr = pytest.importorskip("xarray")
    out = tmp_path / f"grid{suffix}"
    code = main(
        [
            "sweep",
            "--grid",
            "fastening.vertical_stiffness=1e6:1e10:3:log",
            "--grid",
            "fastening.longitudinal_factor=1:5:2",
            "--fidelity",
            "paper",
            "--out",
            str(out),
            "--quiet",
        ]
    )
    assert code == 0, capsys.readouterr().err
    if suffix == ".nc":
        ds = xr.open_dataset(out, engine="scipy")
        ds.load()
        ds.close()
    else:
        import pandas as pd

        frame = pd.read_csv(out, comment="#")  # every column with its unit (docs/outputs.md)
        assert {"fastening.vertical_stiffness_n_per_m", "peak_magnitude_m_per_m", "damping_ratio"} <= set(frame)
        frame.columns = [c.removesuffix("_n_per_m").removesuffix("_m_per_m") for c in frame.columns]
        ds = frame.set_index(["fastening.vertical_stiffness", "fastening.longitudinal_factor", "mode"]).to_xarray()
    assert ds["natural_frequency_hz"].dims == ("fastening.vertical_stiffness", "fastening.longitudinal_factor", "mode")
    assert ds["natural_frequency_hz"].shape == (3, 2, 6)
    assert np.all(np.diff(ds["natural_frequency_hz"].values, axis=-1) > 0)  # modes ascending
    np.testing.assert_allclose(ds["fastening.vertical_stiffness"].values, [1e6, 1e8, 1e10])
    system = build_system(with_fastening(reference_vehicle(), vertical_stiffness=1e8, longitudinal_factor=5.0))
    peak = ds["peak_frequency_hz"].values[1, 1]
    if suffix == ".csv":
        peak = peak[0]
    assert peak == pytest.approx(carbody_bending_peak(system).frequency_hz, rel=1e-9)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--grid", "fastening.vertical_stifness=1:2:3"], "did you mean fastening.vertical_stiffness"),
        (["--grid", "fastening.vertical_stiffness=a:2:3"], "START and STOP must be numbers"),
        (["--grid", "fastening.vertical_stiffness=1e6:1e7:0"], "N must be a whole number >= 1"),
        (["--grid", "fastening.vertical_stiffness=1e6:1e7:2.5"], "N must be a whole number >= 1"),
        (["--grid", "fastening.vertical_stiffness=0:1e7:3:log"], "log grid needs START > 0"),
        (["--grid", "fastening.vertical_stiffness=1e6:1e7:3:lin"], "must be KEY=START:STOP:N"),
        (["--grid", "fastening.vertical_stiffness"], "must be KEY=START:STOP:N"),
        (["--grid", "fastening.vertical_stiffness=1e6:inf:3"], "finite"),
        (["--grid", "bars.length=5:30:3"], "bars.length"),
        (["--grid", "fastening.vertical_stiffness=1:2:2", "--grid", "fastening.vertical_stiffness=1:2:2"], "one axis"),
    ],
)
def test_cli_errors_are_one_line(tmp_path, capsys, args, message):
    out = tmp_path / "s.nc"
    assert main(["sweep", *args, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()


def test_cli_rejects_unknown_format(tmp_path, capsys):
    assert main(["sweep", "--grid", "fastening.vertical_stiffness=1:2:2", "--out", str(tmp_path / "s.txt")]) == 2
    assert ".nc" in capsys.readouterr().err


def test_parse_grid_values():
    np.testing.assert_allclose(parse_grid("bars.length=5:6:3").values, [5.0, 5.5, 6.0])
    np.testing.assert_allclose(parse_grid("fastening.vertical_stiffness=1e6:1e8:3:log").values, [1e6, 1e7, 1e8])
    np.testing.assert_allclose(parse_grid("bars.length=5:6:1").values, [5.0])
    with pytest.raises(ParameterError):
        parse_grid("nosuch.key=1:2:3")


def test_cli_names_a_missing_extra(tmp_path, capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed now raises ImportError
    out = str(tmp_path / "s.nc")
    argv = ["sweep", "--grid", "fastening.vertical_stiffness=1:2:2", "--scheduler", "tcp://127.0.0.1:1", "--out", out]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err == (
        "antibend: error: --scheduler needs the optional package distributed: "
        'pip install -e ".[sweep]" in the antibend clone\n'
    )


def test_fe_sweep_over_bar_length_keeps_one_size(vehicle):
    """A longer bar has more FE nodes; the reduced model keeps the base design's mode counts."""
    from antibend.model.reduction import fixed_interface_counts

    res = sweep(vehicle, ["bars.length=5:8.5:3"], model=ModelChoice("fe", elements=12))
    counts = fixed_interface_counts(reduce_system(build_system(vehicle, "beam", "fe", elements=12)))
    for i, length in enumerate(res.axes[0].values):
        full = build_system(update_vehicle(vehicle, {"bars.length": float(length)}), "beam", "fe", elements=12)
        red = reduce_system(full, n_modes=counts)
        n = res.natural_frequency_hz.shape[-1]
        np.testing.assert_allclose(res.natural_frequency_hz[i], natural_modes(red).natural_frequency_hz[:n], rtol=1e-8)
        assert res.peak_frequency_hz[i] == pytest.approx(carbody_bending_peak(full).frequency_hz, rel=5e-4)


def test_cli_unreachable_scheduler_is_one_line(tmp_path, capsys):
    pytest.importorskip("distributed")
    args = ["sweep", "--grid", "fastening.vertical_stiffness=1e6:1e7:2", "--out", str(tmp_path / "s.nc"), "--quiet"]
    assert main([*args, "--scheduler", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err
    assert "--scheduler" in err and err.count("\n") == 1
    assert not (tmp_path / "s.nc").exists()


def test_overdamped_modes_as_natural_modes(vehicle):
    """A suspension damping that overdamps the carbody bounce: two real poles, one mode."""
    res = sweep(vehicle, ["suspension.vertical_damping=3e4:3e6:4:log"], bars="none")
    for i, c in enumerate(res.axes[0].values):
        modes = natural_modes(build_system(update_vehicle(vehicle, {"suspension.vertical_damping": float(c)}), "none"))
        np.testing.assert_allclose(res.damping_ratio[i], modes.damping_ratio, rtol=1e-8)
        np.testing.assert_allclose(res.damped_frequency_hz[i], modes.damped_frequency_hz, rtol=1e-8, atol=1e-12)
    assert np.any(res.damping_ratio > 1)  # the test reaches the overdamped case


def test_damped_sweep_with_a_free_body_is_a_one_line_error(capsys, tmp_path):
    code = main(
        ["sweep", "--grid", "fastening.vertical_stiffness=0:1e7:3", "--out", str(tmp_path / "s.csv"), "--quiet"]
    )
    err = capsys.readouterr().err
    assert code == 2 and "free body" in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())


def _brent_bending_peak(system):
    """The carbody bending peak by a second method: every maximum of |H_c| by Brent's method on
    d|H|²/dω over a pole-dense grid (response_peaks), the nearest to the mode's damped frequency
    within PEAK_WINDOW half-bandwidths; None if there is none."""
    from antibend.analysis.peaks import PEAK_WINDOW, response_peaks

    modes = natural_modes(system)
    i = modes.find("carbody bending")
    fd, zeta = modes.damped_frequency_hz[i], modes.damping_ratio[i]
    half = fd * zeta / np.sqrt(1 - zeta**2)
    peaks = response_peaks(system, "carbody centre", f_min=0.1, f_max=max(100.0, 2 * fd))
    near = [p for p in peaks if abs(p.frequency_hz - fd) <= PEAK_WINDOW * half + 1e-12 * fd]
    return min(near, key=lambda p: abs(p.frequency_hz - fd)) if near else None


def test_heavily_damped_bending_peak_is_not_taken_from_another_mode(vehicle, monkeypatch):
    """With heavy structural damping the bending maximum may vanish; the bounce peak must never stand
    in, and where Newton from the pole fails the bracketing scan must still find what Brent finds."""
    import antibend.analysis.peaks as peaks_module

    bracketed = []
    original = peaks_module._bracketed_peak

    def counting(poles, residues, w0, width):
        bracketed.append(len(w0))
        return original(poles, residues, w0, width)

    monkeypatch.setattr(peaks_module, "_bracketed_peak", counting)
    v = update_vehicle(vehicle, {"carbody.material_damping": 0.0187})
    res = sweep(v, ["fastening.vertical_stiffness=1e7:1e10:25:log"])
    assert sum(bracketed) > 0  # the grid reaches designs where Newton alone fails
    found = 0
    for i, kz in enumerate(res.axes[0].values):
        system = build_system(with_fastening(v, vertical_stiffness=kz), "beam")
        got = res.peak_frequency_hz[i]
        ref = _brent_bending_peak(system)
        if ref is None:
            assert np.isnan(got), kz
            with pytest.raises(ModeNotFound):
                carbody_bending_peak(system)
            continue
        assert got == pytest.approx(ref.frequency_hz, rel=1e-10), kz
        assert res.peak_magnitude[i] == pytest.approx(ref.magnitude, rel=1e-12), kz
        found += 1
    assert 0 < found < res.axes[0].size  # both outcomes occur on this grid


def test_library_errors_name_their_arguments_and_the_command_its_options(tmp_path, capsys):
    """parse_grid names its ``text``, plan_sweep and sweep their ``axes``, run_sweep its ``plan``;
    the command names --grid, with the same value and the same reason."""
    vehicle = reference_vehicle()
    text = "fastening.vertical_stiffness=1e6:1e7:0"
    with pytest.raises(ParameterError) as parsed:
        parse_grid(text)
    assert parsed.value.key == "text"
    with pytest.raises(ParameterError) as wrapped:
        sweep(vehicle, [text])
    assert (wrapped.value.key, wrapped.value.value, wrapped.value.allowed) == ("axes", text, parsed.value.allowed)
    axis = parse_grid("bars.length=4:5:2")
    with pytest.raises(ParameterError) as dup:
        plan_sweep(vehicle, [axis, axis])
    assert dup.value.key == "axes"
    free = plan_sweep(vehicle, [parse_grid("fastening.vertical_stiffness=0:1e7:2")])
    with pytest.raises(ParameterError) as held:
        run_sweep(free)
    assert held.value.key == "plan" and "free body" in held.value.value
    for library, argv in ((parsed, ["--grid", text]), (dup, ["--grid", "bars.length=4:5:2"] * 2)):
        assert main(["sweep", *argv, "--out", str(tmp_path / "s.nc"), "--quiet"]) == 2
        expected = f"--grid = {library.value.value!r}: {library.value.allowed}"
        assert capsys.readouterr().err == f"antibend: error: {expected}\n"


def test_the_array_store_fills_a_batch_piece_by_piece():
    from antibend.analysis.sweep.store import ArrayStore

    store = ArrayStore((2, 3))
    store.put((1, slice(0, 2)), {"f": np.array([[1.0], [2.0]]), "label": np.array([4, 5], np.int16)})
    store.put((0, slice(2, 3)), {"f": np.array([[3.0]]), "label": np.array([6], np.int16)})
    # pieces land where they go; what no piece filled is NaN (floats) or 0 (integers), dtypes kept
    np.testing.assert_array_equal(store["f"][..., 0], [[np.nan, np.nan, 3.0], [1.0, 2.0, np.nan]])
    assert store["label"].dtype == np.int16 and store["label"].tolist() == [[0, 0, 6], [4, 5, 0]]
    store.widen("f", 3)
    assert store["f"].shape == (2, 3, 3) and store["f"][1, 0].tolist() == [1.0, 0.0, 0.0]


# The study's result protocol: to_pandas, to_xarray, plot, repr --------------------------------
STUDY_GRID = [
    "fastening.vertical_stiffness=1e6:1e10:4:log",
    "fastening.longitudinal_factor=1:5:3",
    "bars.length=5.28:8.48:2",
]
#: Variables without a unit: CF flags (``flag_values``), the 0/1 ``mixed`` and the 1-based mode indices.
UNITLESS = {"mixed", "carbody_bending_mode", "bars_bounce_mode", "bars_flexure_mode"}


@pytest.fixture(scope="module")
def study(vehicle):
    from antibend.studies.sweep import run

    return run(vehicle, STUDY_GRID, model=ModelChoice("paper"))


def test_sweep_study_frame_is_one_row_per_design_and_mode(study):
    r = study.result
    keys = [a.key for a in r.axes]
    frame = study.to_pandas()
    assert list(frame.columns[:4]) == [*keys, "mode"]
    assert {"natural_frequency_hz", "peak_frequency_hz", "peak_magnitude", "carbody_bending_frequency_hz"} <= set(frame)
    assert len(frame) == r.natural_frequency_hz.size == 4 * 3 * 2 * r.natural_frequency_hz.shape[-1]
    # rows in grid order, the mode varying fastest
    np.testing.assert_array_equal(frame["natural_frequency_hz"], r.natural_frequency_hz.ravel())
    np.testing.assert_array_equal(frame["damping_ratio"], r.damping_ratio.ravel())
    n_modes = r.natural_frequency_hz.shape[-1]
    np.testing.assert_array_equal(frame["peak_frequency_hz"], np.repeat(r.peak_frequency_hz.ravel(), n_modes))
    grid = np.meshgrid(*[a.values for a in r.axes], indexing="ij")
    for key, values in zip(keys, grid):
        np.testing.assert_array_equal(frame[key], np.repeat(values.ravel(), n_modes))
    assert frame.attrs["vehicle"] == study.to_xarray().attrs["vehicle"]
    assert frame.attrs["grid"] == study.grid and frame.attrs["damped"] == "True"


def test_sweep_study_dataset_carries_its_units_and_metadata_and_round_trips(study, tmp_path):
    xr = pytest.importorskip("xarray")
    from antibend.parameters import vehicle_summary

    r = study.result
    ds = study.to_xarray()
    keys = [a.key for a in r.axes]
    assert ds["natural_frequency_hz"].dims == (*keys, "mode")
    assert ds["peak_magnitude"].dims == tuple(keys)
    for a in r.axes:
        np.testing.assert_array_equal(ds[a.key].values, a.values)
    np.testing.assert_array_equal(ds["mode"].values, np.arange(1, r.natural_frequency_hz.shape[-1] + 1))
    np.testing.assert_array_equal(ds["natural_frequency_hz"].values, r.natural_frequency_hz)
    np.testing.assert_array_equal(ds["peak_magnitude"].values, r.peak_magnitude)
    np.testing.assert_array_equal(ds["carbody_bending_frequency_hz"].values, r.identity.carbody_bending.frequency_hz)
    unitless = {n for n, v in ds.data_vars.items() if "units" not in v.attrs and "flag_values" not in v.attrs}
    assert unitless == UNITLESS
    assert ds["natural_frequency_hz"].attrs["units"] == "Hz" and ds["peak_magnitude"].attrs["units"] == "m/m"
    assert ds.attrs["vehicle"] == vehicle_summary(study.vehicle)
    assert ds.attrs["model"] == ModelChoice("paper").description
    assert (ds.attrs["damped"], ds.attrs["grid"], ds.attrs["bars"]) == ("True", " ".join(STUDY_GRID), "beam")
    assert all(isinstance(v, str) for v in ds.attrs.values())
    path = tmp_path / "study.nc"
    ds.to_netcdf(path, engine="scipy")
    with xr.open_dataset(path, engine="scipy") as back:
        np.testing.assert_array_equal(back["natural_frequency_hz"].values, r.natural_frequency_hz)
        np.testing.assert_array_equal(back["peak_frequency_hz"].values, r.peak_frequency_hz)
        assert back.attrs == ds.attrs


def test_sweep_study_plots_a_map_over_two_axes_and_a_line_over_one(vehicle, study):
    from matplotlib.figure import Figure

    from antibend.output.plots import text_problems
    from antibend.studies.sweep import run

    fig = study.plot()
    assert isinstance(fig, Figure) and text_problems(fig) == []
    ax = fig.axes[0]
    (mesh,) = ax.collections
    # the carbody bending frequency over (factor, stiffness), the bar length at its first value
    expected = study.result.identity.carbody_bending.frequency_hz[:, :, 0].T
    np.testing.assert_array_equal(np.ma.filled(mesh.get_array(), np.nan).reshape(expected.shape), expected)
    assert (ax.get_xscale(), ax.get_yscale()) == ("log", "linear")
    assert "bars.length = 5.28" in fig.texts[0].get_text()
    fig = study.plot("peak_magnitude", at={"bars.length": 8.0})
    expected = study.result.peak_magnitude[:, :, 1].T
    np.testing.assert_array_equal(fig.axes[0].collections[0].get_array().reshape(expected.shape), expected)
    with pytest.raises(ParameterError) as err:
        study.plot("natural_frequency_hz")  # over the modes too: not a map
    assert err.value.key == "variable"
    with pytest.raises(ParameterError):
        study.plot(at={"bars.diameter": 0.2})
    line = run(vehicle, ["fastening.vertical_stiffness=1e6:1e10:5:log"], model=ModelChoice("paper"))
    fig = line.plot()
    (curve,) = fig.axes[0].lines
    np.testing.assert_array_equal(curve.get_xdata(), line.result.axes[0].values)
    np.testing.assert_array_equal(curve.get_ydata(), line.result.identity.carbody_bending.frequency_hz)
    assert fig.axes[0].get_xscale() == "log"


def test_sweep_results_have_a_short_repr(study):
    for obj in (study, study.result):
        text = repr(obj)
        assert len(text) < 400 and text.count("\n") == 0, text
    assert repr(study.result).startswith("SweepResult(4 × 3 × 2 designs")


def test_a_result_made_without_mode_characters_still_gives_its_dataset(vehicle):
    import dataclasses

    result = run_sweep(plan_sweep(vehicle, [parse_grid("fastening.vertical_stiffness=1e7:1e10:3:log")]))
    full = result.to_xarray()
    bare = dataclasses.replace(result, carbody_bending_share=None, mixed=None).to_xarray()
    assert set(full.data_vars) - set(bare.data_vars) == {"carbody_bending_share", "mixed"}
    np.testing.assert_array_equal(bare["natural_frequency_hz"], full["natural_frequency_hz"])


@settings(max_examples=50, deadline=None)
@given(st.integers(1, 12), st.integers(0, 2**31 - 1))
def test_label_codes_name_each_mode_as_character_labels_do(n_names, seed):
    """The compact codes and their labels give every mode the string of ``character_labels``."""
    from antibend.analysis.character import ModeCharacter, character_labels
    from antibend.analysis.sweep.run import label_codes

    rng = np.random.default_rng(seed)
    names = [f"shape {i}" for i in range(n_names)]
    primary = rng.integers(0, n_names, (40, 6))
    secondary = (primary + rng.integers(1, max(n_names, 2), primary.shape)) % n_names
    mixed = rng.random(primary.shape) < 0.3
    codes, labels = label_codes(primary, secondary, mixed, names)
    expected = character_labels(ModeCharacter(primary, secondary, mixed), names)
    np.testing.assert_array_equal(np.asarray(labels, dtype=object)[codes], expected)
    assert len(set(labels)) == len(labels) and codes.dtype == np.int16
