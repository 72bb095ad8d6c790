"""Benchmarks of the response engine against its peers, side by side in one process.

Run (from the repository root, with ``pip install -e ".[bench]"``)::

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python benchmarks/run.py

(the two variables, set on some machines for old OpenBLAS builds, slow a current
numpy; they are unset for this command only).  Options: ``--quick`` runs every
comparison on smaller sizes; ``--only a,b`` picks comparisons; ``--results PATH`` is where
the measured numbers go; ``--repeats N`` interleaved runs of (c) and its peers (medians);
``--old-commit REV`` the commit (c) is compared with (default f4649d6; needs this checkout's git).

Every comparison run is stored in ``benchmarks/results.json`` (``--results``): per entry its
measured numbers, its peers and their ratios, its targets and whether they are met, the
machine and the date.  ``--only a,b`` replaces just those entries and keeps the others; the
file is replaced atomically.  A ``--quick`` run writes only to an explicit ``--results``
path (its sizes are not the README's).  ``python docs/make_figures.py`` renders the README's
benchmark table from that file.

Comparisons
-----------
(a) FRF of the carbody centre, 0.1–100 Hz, 10^7 points, article's damped model:
    ours (modal, pole–residue) against numpy's batched ``linalg.solve``, a
    per-frequency ``numpy.linalg.solve`` loop, ``scipy.signal.freqresp`` and
    python-control's ``frequency_response``.  The peers run on a subset of the
    points and their time is scaled per point (printed).
(b) The 20 carbody bending peaks of the article's Table 3: ours (vectorised Newton
    on the pole–residue form, as ``antibend sweep``; and ``carbody_bending_peak``,
    Brent on the exact derivative) against a 10 µHz grid scan — of a window of
    ±2 half-power bandwidths around each damped bending pole, not of the whole
    band — with the difference of each and a certificate of our error.
(c) A 10^6-design sweep of the article's model (k_z 1000 values × K 1000 values),
    against a loop of ``natural_modes`` + ``carbody_bending_peak`` (on 200
    designs, scaled); interleaved ``--repeats`` times with the same sweep at
    ``--old-commit`` (f4649d6, its own source in a subprocess), the command line with its
    netCDF file and the bare numpy floor of its grid (``numpy_baseline``), medians compared;
    then the command's stages (``staged_cli_sweep``).  ``docs/performance.md`` is rendered
    from this entry by ``benchmarks/performance_page.py``.
(d) A 10^4-design sweep at converged FE accuracy (default mesh through the
    Craig–Bampton model), against the same loop on the full FE model (on 5
    designs, scaled).

(e) ``antibend reproduce`` (article's model and the converged FE model), and the
    branch tracking of its parameter studies in both models: Table 3 along K (one line
    per k_z) and along k_z (K = ∞), the bar-length study along the length (K = 2, 5).


(f) Batched comfort: 10^4 designs (k_z, K, h scattered) × 13 speeds × 3 positions at the
    converged FE fidelity (Craig–Bampton), ORE B176 low, EN 12299 Wb, against a loop of
    the single-design path (``wheelset_transfer`` + ``random_response`` +
    ``weighted_rms`` on the same frequency grid) on a subset, scaled; the largest
    relative difference of the two on the subset is printed.
(fb) The bars' own response on (f)'s designs, speeds and positions: ``bars_response`` (the
    comfort and the bars' loads from the same poles; ``lean``, the outputs the strength criteria
    read, as ``antibend design`` and ``antibend uncertainty`` use it, and all the outputs)
    against ``batched_comfort`` alone, side by side in one process; the overhead is their
    ratio less one (target ≤ 30 %).
(g) ``antibend design --vary bars.length=4:9 --vary bars.diameter=0.08:0.25
    --track ore-low --speeds 80:200:7`` at its defaults (FE fidelity, 40 × 30, the bars'
    strength constraints on); beside it the same with ``--constraint none``.
(u1) Uncertainty: 10^5 samples (Saltelli design, N = 2^14, d = 4: k_z, K, carbody
    mass, carbody damping) of the bending frequency and the damped bending peak,
    article's model, through ``antibend.uncertainty.propagate``; the Sobol' indices
    timed apart; against the loop of ``natural_modes`` + ``carbody_bending_peak``
    (200 samples, scaled).
(u2) Uncertainty: 10^4 Monte Carlo samples of a_w at 7 speeds (80–200 km/h, ORE
    B176 high, carbody centre), converged FE through the Craig–Bampton model,
    against a loop of ``wheelset_transfer`` + ``random_response`` +
    ``weighted_rms`` per sample (3 samples, scaled).
(r) ``antibend remedies --track ore-low --equipment-mass 3400`` at its defaults (FE fidelity, 80–200 km/h in 7
    speeds, the three positions): every remedy and its searches; beside it, the first grid
    of the tuned-mounts search (7 × 7 designs of the equipment's mount stiffness and damping)
    through the batched engine against the loop of the single-design path on 3 of them, scaled.

Time is wall-clock (best of the repeats for the short runs); peak memory is the
peak of Python-traced allocations (``tracemalloc``, which numpy reports to) in a
separate run of the same size.
"""

from __future__ import annotations

import argparse
import datetime
import gc
import json
import math
import os
import platform
import sys
import tempfile
import time
import tracemalloc
from functools import partial
from pathlib import Path

import numpy as np

from antibend.analysis.frf import frequency_response, point_rows
from antibend.analysis.modes import natural_modes
from antibend.analysis.peaks import carbody_bending_peak
from antibend.analysis.sweep import GridAxis, parse_grid, plan_sweep, run_sweep
from antibend.model.arrangements import build_system
from antibend.parameters.presets import reference_vehicle
from antibend.studies.article import LONGITUDINAL_FACTORS, STIFF_FASTENINGS, with_fastening

#: The comparisons, in the order of the README's table.
ENTRIES = ("a", "b", "c", "d", "e", "f", "fb", "g", "u1", "u2", "u3", "r", "t")
#: Where the measured numbers are stored (``--results``).
RESULTS = Path(__file__).resolve().parent / "results.json"


def _timing(n, t, mem, **extra):
    """One measured method for the results file: items, time [s], peak traced memory [MB]."""
    return {"n": int(n), "time_s": float(t), "peak_mb": None if mem is None else float(mem)} | extra


def _target(text, met):
    return {"text": text, "met": bool(met)}


def measure(func, repeat=1):
    """(best time [s], peak traced memory [MB], result) of ``func()``.

    ``repeat = 0``: only the traced run (time NaN, result None), for a run timed elsewhere.
    """
    times, result = [], None
    for _ in range(repeat):
        gc.collect()
        t0 = time.perf_counter()
        result = func()
        times.append(time.perf_counter() - t0)
    gc.collect()
    tracemalloc.start()
    func()
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return (min(times) if times else math.nan), peak, result


def row(name, n, t, mem, t_ours_per, note=""):
    per = t / n
    ratio = per / t_ours_per
    print(f"  {name:<34} {n:>10.3g} {t:>9.3f} {per * 1e6:>12.4f} {mem:>9.1f} {ratio:>10.1f}×  {note}")
    return ratio


def header():
    print(f"  {'method':<34} {'n':>10} {'time s':>9} {'µs per item':>12} {'peak MB':>9} {'ours ×':>11}")


def state_space(system, u):
    """(A, B, C, D) of the carbody-centre displacement per unit bogie input, velocity input folded in."""
    m, c, k = system.mass, system.damping, system.stiffness
    n = system.n_dof
    minv = np.linalg.inv(m)
    b0, b1 = system.input_stiffness @ u, system.input_damping @ u
    # x1 = q, x2 = q' - M^-1 b1 u  =>  x1' = x2 + M^-1 b1 u,  x2' = -M^-1 K x1 - M^-1 C x2 + M^-1 (b0 - C M^-1 b1) u
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    b = np.concatenate([minv @ b1, minv @ (b0 - c @ minv @ b1)])[:, None]
    rows, _ = point_rows(system, ["carbody centre"])
    cc = np.concatenate([rows[0], np.zeros(n)])[None, :]
    return a, b, cc, np.zeros((1, 1))


def bench_frf(quick):
    print("\n(a) FRF of the carbody centre, 0.1–100 Hz, article's model with damping")
    system = build_system(reference_vehicle(), "beam")
    u = np.array([1.0, 1.0])
    rows, _ = point_rows(system, ["carbody centre"])
    row_c = rows[0]
    n_total = 10**6 if quick else 10**7
    f = np.linspace(0.1, 100.0, n_total)
    t_ours, mem_ours, h = measure(lambda: frequency_response(system, f, method="modal").values[:, 0], repeat=3)
    m, c, k = system.mass, system.damping, system.stiffness
    b0, b1 = system.input_stiffness @ u, system.input_damping @ u

    def numpy_batched(fs, chunk=100_000):
        out = np.empty(len(fs), complex)
        for s in range(0, len(fs), chunk):
            w = 2 * np.pi * fs[s : s + chunk, None, None]
            a = k + 1j * w * c - w**2 * m
            rhs = (b0 + 1j * w[:, :, 0] * b1)[..., None]
            out[s : s + chunk] = np.linalg.solve(a, rhs)[..., 0] @ row_c
        return out

    def numpy_loop(fs):
        out = np.empty(len(fs), complex)
        for i, fi in enumerate(fs):
            w = 2 * np.pi * fi
            out[i] = row_c @ np.linalg.solve(k + 1j * w * c - w**2 * m, b0 + 1j * w * b1)
        return out

    a, b, cc, d = state_space(system, u)
    import scipy.signal

    lti = scipy.signal.StateSpace(a, b, cc, d)

    def scipy_freqresp(fs):
        import warnings

        with warnings.catch_warnings():  # it converts to polynomials and warns of their conditioning
            warnings.simplefilter("ignore", scipy.signal.BadCoefficients)
            return scipy.signal.freqresp(lti, 2 * np.pi * fs)[1]

    import control

    sys_c = control.ss(a, b, cc, d)

    def control_fr(fs):
        return np.asarray(control.frequency_response(sys_c, 2 * np.pi * fs).complex).ravel()

    per_ours = t_ours / n_total
    header()
    ratios = {}
    row("ours: modal pole–residue", n_total, t_ours, mem_ours, per_ours, "(all points)")
    subsets = {
        "numpy batched linalg.solve": ("numpy_batched", numpy_batched, 10**5 if quick else 10**6, 20),
        "numpy.linalg.solve loop": ("numpy_loop", numpy_loop, 10**4, None),
        "scipy.signal.freqresp": ("scipy_freqresp", scipy_freqresp, 10**5, None),
        "python-control frequency_response": ("control", control_fr, 10**4 if quick else 10**5, 500),
    }
    peers = []
    for name, (key, func, n, want) in subsets.items():
        idx = np.linspace(0, n_total - 1, n).astype(int)
        t, mem, hp = measure(lambda func=func, idx=idx: func(f[idx]))
        err = float(np.max(np.abs(hp - h[idx]) / np.abs(h[idx])))
        ratios[name] = row(name, n, t, mem, per_ours, f"subset, scaled per point; max rel. diff. to ours {err:.1e}")
        peer = _timing(n, t, mem, key=key, ratio=ratios[name], max_rel_diff=err)
        if want is not None:
            peer["target"] = _target(f"≥ {want}×", ratios[name] >= want)
        peers.append(peer)
    print(
        f"  targets: ≥ 20× numpy batched (got {ratios['numpy batched linalg.solve']:.1f}×), "
        f"≥ 500× python-control (got {ratios['python-control frequency_response']:.0f}×)"
    )
    return {"ours": _timing(n_total, t_ours, mem_ours), "peers": peers, "targets": []}


def table3_systems(vehicle):
    return [
        build_system(with_fastening(vehicle, vertical_stiffness=kz, longitudinal_factor=factor), "beam")
        for kz in STIFF_FASTENINGS
        for factor in LONGITUDINAL_FACTORS
    ]


def bench_peaks(quick):
    print("\n(b) The 20 carbody bending peaks of Table 3 (k_z × K), article's model with damping")
    vehicle = reference_vehicle()
    axes = [
        GridAxis("fastening.vertical_stiffness", np.array(STIFF_FASTENINGS)),
        GridAxis("fastening.longitudinal_factor", np.array(LONGITUDINAL_FACTORS)),
    ]

    def ours_sweep():
        return run_sweep(plan_sweep(vehicle, axes)).peak_frequency_hz.ravel()

    t_sw, mem_sw, f_sw = measure(ours_sweep, repeat=5)
    systems = table3_systems(vehicle)
    t_br, mem_br, peaks = measure(lambda: [carbody_bending_peak(s) for s in systems], repeat=1)
    f_br = np.array([p.frequency_hz for p in peaks])

    def scan():
        out = []
        for s in systems:
            modes = natural_modes(s)
            i = modes.find("carbody bending")
            fd, z = modes.damped_frequency_hz[i], modes.damping_ratio[i]
            half = 2 * z * fd
            grid = np.arange(fd - half, fd + half, 10e-6)
            mag = np.abs(frequency_response(s, grid, method="direct").values[:, 0])
            out.append((grid[np.argmax(mag)], len(grid)))
        return out

    t_sc, mem_sc, scanned = measure(scan)
    f_sc = np.array([g for g, _ in scanned])
    n_scan = sum(n for _, n in scanned)
    # Certificate of our error: |H| at f ± 1e-6 Hz lies below |H| at f, so the maximum is within 1e-6 Hz.
    certified = []
    for s, fp in zip(systems, f_sw):
        mags = np.abs(frequency_response(s, [fp - 1e-6, fp, fp + 1e-6], method="direct").values[:, 0])
        certified.append(bool(mags[1] >= mags[0] and mags[1] >= mags[2]))
    header()
    row("ours: sweep (vectorised Newton)", 20, t_sw, mem_sw, t_sw / 20, "(plan + solve, 20 designs)")
    row("ours: carbody_bending_peak", 20, t_br, mem_br, t_sw / 20, "(one design at a time)")
    row("10 µHz grid scan (direct solve)", 20, t_sc, mem_sc, t_sw / 20, f"({n_scan} points in ±2 bandwidths windows)")
    print(
        f"  {'k_z N/m':>10} {'K':>5} {'ours Hz':>18} {'scan − ours µHz':>16} {'single − ours µHz':>17} {'±1 µHz max?':>12}"
    )
    for (kz, factor), a, b, cert, fbr in zip(
        [(kz, fa) for kz in STIFF_FASTENINGS for fa in LONGITUDINAL_FACTORS], f_sw, f_sc, certified, f_br
    ):
        print(f"  {kz:>10.0e} {factor:>5g} {a:>18.9f} {(b - a) * 1e6:>16.2f} {(fbr - a) * 1e6:>17.5f} {str(cert):>12}")
    print(
        f"  targets: all 20 in ≤ 50 ms (got {t_sw * 1e3:.1f} ms), error ≤ 1e-6 Hz "
        f"(certified for {sum(certified)}/20; scan differs by ≤ {np.abs(f_sc - f_sw).max() * 1e6:.1f} µHz, "
        f"its step being 10 µHz)"
    )
    scan_diff = float(np.abs(f_sc - f_sw).max() * 1e6)
    return {
        "ours": _timing(20, t_sw, mem_sw, certified=int(sum(certified)), single_time_s=float(t_br)),
        "peers": [_timing(20, t_sc, mem_sc, key="scan", ratio=t_sc / t_sw, points=int(n_scan), max_diff_uhz=scan_diff)],
        "targets": [_target("≤ 50 ms, ≤ 1e-6 Hz", t_sw <= 0.05 and all(certified))],
    }


def _loop_designs(vehicle, values, model_args):
    out = []
    for kz, factor in values:
        s = build_system(
            with_fastening(vehicle, vertical_stiffness=kz, longitudinal_factor=factor), "beam", **model_args
        )
        modes = natural_modes(s)
        out.append((modes.natural_frequency_hz, carbody_bending_peak(s).frequency_hz))
    return out


#: The commit the sweep's speed is compared with in (c): the sweep before the mode character,
#: tracking and design work (its ``run_sweep(plan_sweep(...))`` of the same grid, run from that
#: commit's source in a subprocess).
OLD_COMMIT = "f4649d6"
#: The command line of (c): the article's model over k_z × K, written to netCDF.
CLI_GRID = ("fastening.vertical_stiffness=1e6:1e11:{n}:log", "fastening.longitudinal_factor=0.5:10:{n}")

#: Run in a subprocess with PYTHONPATH at a commit's ``src``: its plan_sweep + run_sweep of a grid,
#: timed (wall and CPU of the process, its threads included) after a warm-up on a small grid.
_PEER_SWEEP = """
import json, sys, time
try:
    from antibend.analysis.sweep import parse_grid, plan_sweep, run_sweep
except ImportError:  # the layout before the subpackages
    from antibend.sweep import parse_grid, plan_sweep, run_sweep
from antibend import reference_vehicle
import antibend
grids, reps = json.loads(sys.argv[1]), int(sys.argv[2])
vehicle = reference_vehicle()
def small(text):  # the same axis with 20 values (KEY=START:STOP:N[:log])
    key, spec = text.split("=")
    parts = spec.split(":")
    parts[2] = "20"
    return key + "=" + ":".join(parts)
small = [small(g) for g in grids]
run_sweep(plan_sweep(vehicle, [parse_grid(g) for g in small]))
times = []
for _ in range(reps):
    t0, c0 = time.perf_counter(), time.process_time()
    run_sweep(plan_sweep(vehicle, [parse_grid(g) for g in grids]))
    times.append((time.perf_counter() - t0, time.process_time() - c0))
print(json.dumps({"times": times, "source": antibend.__file__}))
"""


def _commit_source(commit: str, folder: Path) -> Path | None:
    """``src`` of ``commit`` of this repository exported into ``folder`` (None without git or the commit)."""
    import subprocess

    root = Path(__file__).resolve().parents[1]
    try:
        archive = subprocess.run(
            ["git", "-C", str(root), "archive", commit, "src"], capture_output=True, check=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True, capture_output=True)
    except (OSError, subprocess.CalledProcessError) as err:
        print(f"  ({commit} not measured: {err})")
        return None
    return folder / "src"


def _peer_sweep(src: Path, grids, reps: int = 1) -> list[tuple[float, float]]:
    """(wall, CPU) seconds of ``reps`` plan_sweep + run_sweep of ``grids`` by the source at ``src``."""
    import subprocess

    env = dict(os.environ, PYTHONPATH=str(src))
    out = subprocess.run(
        [sys.executable, "-c", _PEER_SWEEP, json.dumps(list(grids)), str(reps)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    doc = json.loads(out.strip().splitlines()[-1])
    if not doc["source"].startswith(str(src)):
        raise RuntimeError(f"the peer imported {doc['source']}, not the commit's source")
    return [tuple(t) for t in doc["times"]]


def numpy_baseline(plan):
    """The bare, hand-vectorised numpy floor of a sweep: its designs' symmetric 4 × 4 (M, K) and ``eigvalsh``.

    Per chunk of 20 000 designs: the stacks of ``K`` and ``M`` of the symmetric block from its parts
    (one matrix product each), ``cholesky(M) = L``, ``inv(L)`` and ``eigvalsh(L⁻¹ K L⁻ᵀ)`` — the
    eigenvalues only: no vectors, no damping, no labels, no peaks, no file.
    """
    block = max(plan.blocks[0], key=lambda b: len(b.coords))  # the symmetric motion
    (sel_m, _, sel_k), (mat_m, _, mat_k) = block.parts, block.matrices
    n = len(block.coords)
    factors = plan.factors

    def run():
        sizes = [len(f) for f in factors]
        total = int(np.prod(sizes))
        out = np.empty((total, n))
        for a in range(0, total, 20_000):
            flat = np.arange(a, min(a + 20_000, total))
            coef = np.ones((len(flat), factors[0].shape[1]))
            for f, idx in zip(factors, np.unravel_index(flat, sizes)):
                coef *= f[idx]
            k = (coef[:, sel_k] @ mat_k).reshape(-1, n, n)
            m = (coef[:, sel_m] @ mat_m).reshape(-1, n, n)
            li = np.linalg.inv(np.linalg.cholesky(m))
            out[flat] = np.linalg.eigvalsh(li @ k @ li.transpose(0, 2, 1))
        return out

    return run


def staged_cli_sweep(vehicle, grids, path: Path):
    """The steps of ``antibend sweep`` (plan, solve, labels, dataset, encoding and writing), each timed.

    Returns the :class:`antibend.analysis.sweep.Stages` of the run: the chunks' stages summed over
    the worker threads, the others on the main thread.
    """
    from antibend.analysis.sweep import Stages
    from antibend.model.arrangements import ModelChoice
    from antibend.output.files import atomic_write
    from antibend.output.sweep import dataset_writer

    stages = Stages()
    with stages("planning"):
        plan = plan_sweep(vehicle, [parse_grid(g) for g in grids], "beam", ModelChoice("paper"))
    result = run_sweep(plan, stages=stages)
    with stages("dataset"):
        ds = result.to_xarray()
        ds.attrs["grid"] = " ".join(grids)
    with stages("encoding and writing"):
        atomic_write(path, dataset_writer(ds, path))
    return stages


def bench_article_sweep(quick, reps=3, old_commit=OLD_COMMIT):
    """(c): ours, the same sweep at ``old_commit``, the command line with its file and the numpy floor,
    interleaved ``reps`` times (medians compared), and the command's stages."""
    from antibend.cli import main as cli_main

    print("\n(c) 10^6-design sweep of the article's model")
    vehicle = reference_vehicle()
    n_side = 200 if quick else 1000
    n = n_side**2
    grids = [f"fastening.vertical_stiffness=1e4:1e11:{n_side}:log", f"fastening.longitudinal_factor=0.5:5:{n_side}"]
    cli_grids = [g.format(n=n_side) for g in CLI_GRID]

    def ours():
        return run_sweep(plan_sweep(vehicle, [parse_grid(g) for g in grids]))

    _, mem, res = measure(ours, repeat=1)  # warm-up and the traced run of the memory
    plan = plan_sweep(vehicle, [parse_grid(g) for g in cli_grids])
    baseline = numpy_baseline(plan)
    with tempfile.TemporaryDirectory() as tmp:
        src = _commit_source(old_commit, Path(tmp))
        out = Path(tmp) / "s.nc"
        argv = ["sweep", "--bars", "beam", "--fidelity", "paper", "--out", str(out), "--quiet"]
        for g in cli_grids:
            argv += ["--grid", g]
        times = {"ours": [], "old": [], "cli": [], "numpy": []}
        cpu = {"ours": [], "old": [], "cli": [], "numpy": []}  # CPU of the process, all its threads
        for _ in range(reps):
            for key, func in (("ours", ours), ("cli", lambda: cli_main(argv)), ("numpy", baseline)):
                gc.collect()
                t0, c0 = time.perf_counter(), time.process_time()
                func()
                times[key].append(time.perf_counter() - t0)
                cpu[key].append(time.process_time() - c0)
            if src is not None:
                wall, used = _peer_sweep(src, grids)[0]
                times["old"].append(wall)
                cpu["old"].append(used)
        gc.collect()
        stages = staged_cli_sweep(vehicle, cli_grids, Path(tmp) / "staged.nc")
    med = {k: float(np.median(v)) for k, v in times.items() if v}
    med_cpu = {k: float(np.median(v)) for k, v in cpu.items() if v}
    t = med["ours"]
    kz = np.geomspace(1e4, 1e11, 7)
    rng = np.random.default_rng(0)
    values = [(float(rng.choice(kz)), float(rng.uniform(0.5, 5))) for _ in range(200)]
    t_loop, mem_loop, _ = measure(lambda: _loop_designs(vehicle, values, {}))
    header()
    row(
        "ours: run_sweep(plan_sweep(...))",
        n,
        t,
        mem,
        t / n,
        f"median of {reps}, {res.natural_frequency_hz.shape[-1]} modes + peak",
    )
    loop_ratio = row("loop natural_modes + peak", 200, t_loop, mem_loop, t / n, "subset, scaled per design")
    peers = [_timing(200, t_loop, mem_loop, key="loop", ratio=loop_ratio)]
    targets = [_target("≤ 10 s", t <= 10)]
    if "old" in med:
        old_ratio = med["old"] / t
        row(f"the same at {old_commit}", n, med["old"], math.nan, t / n, f"median of {reps}, its own source")
        peers.append(
            _timing(
                n,
                med["old"],
                None,
                key="old_commit",
                commit=old_commit,
                ratio=old_ratio,
                times_s=times["old"],
                cpu_s=med_cpu["old"],
                cpu_ratio=med_cpu["old"] / med_cpu["ours"],
            )
        )
        targets.append(_target(f"≤ ½ of {old_commit}", old_ratio >= 2))
    cli_ratio = med["cli"] / med["numpy"]
    print(
        f"  {'command line, netCDF file included':<34} {n:>10.3g} {med['cli']:>9.3f}   ({' '.join(cli_argv_text(argv))})"
    )
    print(
        f"  {'numpy floor: cholesky + eigvalsh':<34} {n:>10.3g} {med['numpy']:>9.3f}   (the symmetric 4 × 4 of each design)"
    )
    print(f"  command line / numpy floor: {cli_ratio:.2f} (target ≤ 3)")
    peers.append(
        _timing(
            n,
            med["cli"],
            None,
            key="cli",
            argv=cli_argv_text(argv),
            times_s=times["cli"],
            ratio_to_numpy=cli_ratio,
            cpu_s=med_cpu["cli"],
            cpu_ratio_to_numpy=med_cpu["cli"] / med_cpu["numpy"],
        )
    )
    peers.append(_timing(n, med["numpy"], None, key="numpy_floor", times_s=times["numpy"], cpu_s=med_cpu["numpy"]))
    print(
        f"  CPU seconds (all threads; medians): ours {med_cpu['ours']:.1f}, command {med_cpu['cli']:.1f}, "
        f"numpy floor {med_cpu['numpy']:.1f}" + (f", {old_commit} {med_cpu['old']:.1f}" if "old" in med_cpu else "")
    )
    targets.append(_target("command ≤ 3× the numpy floor", cli_ratio <= 3))
    print("  stages of the command (wall s on the main thread, CPU s summed over the chunk threads):")
    for name in stages.wall_s:
        print(f"    {name:<18} {stages.wall_s[name]:8.3f} {stages.cpu_s[name]:8.3f}")
    print(f"  targets: ≤ 10 s (got {t:.1f} s), ≤ ½ of {old_commit}, command ≤ 3× numpy floor")
    ours_entry = _timing(
        n, t, mem, modes=int(res.natural_frequency_hz.shape[-1]), times_s=times["ours"], cpu_s=med_cpu["ours"]
    )
    ours_entry["stages"] = {k: {"wall_s": stages.wall_s[k], "cpu_s": stages.cpu_s[k]} for k in stages.wall_s}
    return {"ours": ours_entry, "peers": peers, "targets": targets}


def cli_argv_text(argv):
    """The command line of ``argv`` with a placeholder output path."""
    out = list(argv)
    out[out.index("--out") + 1] = "s.nc"
    return ["antibend", *[a for a in out if a != "--quiet"]]


def bench_sweep(quick, fe):
    label = "(d) 10^4-design sweep, converged FE (Craig–Bampton of the default mesh)"
    print("\n" + label)
    vehicle = reference_vehicle()
    if fe:
        n_side = 30 if quick else 100
        model_args = {"fidelity": "fe"}
    else:
        n_side = 200 if quick else 1000
        model_args = {}
    grids = [f"fastening.vertical_stiffness=1e4:1e11:{n_side}:log", f"fastening.longitudinal_factor=0.5:5:{n_side}"]
    from antibend.model.arrangements import ModelChoice

    model = ModelChoice("fe") if fe else ModelChoice()

    def ours():
        plan = plan_sweep(vehicle, [parse_grid(g) for g in grids], model=model)
        return run_sweep(plan)

    t, mem, res = measure(ours, repeat=2)  # best of two, as (a) and (b) take the best of theirs
    n = n_side**2
    kz = np.geomspace(1e4, 1e11, 7)
    n_loop = 5 if fe else 200
    rng = np.random.default_rng(0)
    values = [(float(rng.choice(kz)), float(rng.uniform(0.5, 5))) for _ in range(n_loop)]
    t_loop, mem_loop, _ = measure(lambda: _loop_designs(vehicle, values, model_args))
    header()
    row("ours: antibend sweep (batched)", n, t, mem, t / n, f"{res.natural_frequency_hz.shape[-1]} modes + peak")
    ratio = row(
        "loop natural_modes + peak" + (" (full FE)" if fe else ""),
        n_loop,
        t_loop,
        mem_loop,
        t / n,
        "subset, scaled per design",
    )
    limit = 60 if fe else 10
    print(f"  target: ≤ {limit} s (got {t:.1f} s for {n} designs, best of 2 runs)")
    return {
        "ours": _timing(n, t, mem, modes=int(res.natural_frequency_hz.shape[-1])),
        "peers": [_timing(n_loop, t_loop, mem_loop, key="loop", ratio=ratio)],
        "targets": [_target(f"≤ {limit} s", t <= limit)],
    }


def bench_reproduce(quick):
    print("\n(e) antibend reproduce (article's model + converged FE), and the branch tracking of its studies")
    import tempfile

    from antibend.analysis.sweep import GridAxis as Axis
    from antibend.analysis.tracking import track_branches
    from antibend.cli import main as cli_main
    from antibend.model.arrangements import ModelChoice
    from antibend.studies.article import BAR_LENGTH_FACTORS, BAR_LENGTH_FASTENING, BAR_LENGTHS

    with tempfile.TemporaryDirectory() as tmp:
        gc.collect()
        t0, c0 = time.perf_counter(), time.process_time()
        code = cli_main(["reproduce", "--out", os.path.join(tmp, "r")])
        t_rep, cpu_rep = time.perf_counter() - t0, time.process_time() - c0  # CPU: every thread of the process
        _, mem_rep, _ = measure(lambda: cli_main(["reproduce", "--out", os.path.join(tmp, "m")]), repeat=0)
    vehicle = reference_vehicle()
    inf = with_fastening(vehicle, longitudinal_factor=math.inf)
    length_base = with_fastening(vehicle, vertical_stiffness=BAR_LENGTH_FASTENING)
    studies = [
        (
            "Table 3 along K",
            vehicle,
            "fastening.longitudinal_factor",
            sorted(LONGITUDINAL_FACTORS),
            [Axis("fastening.vertical_stiffness", np.array(STIFF_FASTENINGS))],
        ),
        ("Table 3 along k_z", inf, "fastening.vertical_stiffness", sorted(STIFF_FASTENINGS, reverse=True), []),
        (
            "bar length",
            length_base,
            "bars.length",
            list(BAR_LENGTHS),
            [Axis("fastening.longitudinal_factor", np.array(BAR_LENGTH_FACTORS))],
        ),
    ]
    header()
    row("antibend reproduce", 1, t_rep, mem_rep, t_rep, f"exit {code}")
    total = 0.0
    for fidelity in ("paper", "fe"):
        model = ModelChoice(fidelity)
        for name, base, key, values, others in studies:
            t, mem, branches = measure(partial(track_branches, base, key, values, others, model=model))
            total += t
            solved = sum(len(b.evaluated_values) for b in branches)
            peaks = " ".join(f"{p:.2f}" for b in branches for p in b.peak_frequency_hz)
            row(f"track {name} ({fidelity})", solved, t, mem, t / solved, f"peaks {peaks} Hz")
    print(
        f"  target: reproduce with tracking in both models under 60 s (reproduce {t_rep:.1f} s + tracking {total:.1f} s)"
    )
    return {
        "ours": _timing(1, t_rep, mem_rep, cpu_s=float(cpu_rep), exit=int(code), tracking_s=float(total)),
        "peers": [],
        "targets": [_target("≤ 60 s", t_rep <= 60)],
    }


def bench_comfort(quick):
    print("\n(f) batched comfort, 10^4 designs × 13 speeds × 3 positions, converged FE (Craig–Bampton)")
    from threadpoolctl import threadpool_limits

    from antibend.analysis.sweep.designs import design_parts
    from antibend.analysis.sweep.plan import system_builder
    from antibend.model.arrangements import ModelChoice
    from antibend.ride.batched import batched_comfort, comfort_frequencies
    from antibend.ride.comfort import weighted_rms
    from antibend.ride.random_response import random_response, wheelset_transfer
    from antibend.ride.track import get_track

    vehicle = reference_vehicle()
    n = 1000 if quick else 10**4
    rng = np.random.default_rng(0)
    values = {
        "fastening.vertical_stiffness": 10 ** rng.uniform(6, 10, n),
        "fastening.longitudinal_factor": rng.uniform(0.5, 5, n),
        "bars.lever_arm": rng.uniform(0.8, 1.5, n),
    }
    speeds = np.linspace(80, 200, 13)
    track, f = get_track("ore-low"), comfort_frequencies()
    build = system_builder(vehicle, "beam", ModelChoice("fe"), full_vehicle=True)

    def ours():
        with threadpool_limits(1):
            parts = design_parts(build, values)
            return batched_comfort(vehicle, values, track=track, speeds_kmh=speeds, parts=parts)

    t, mem, res = measure(ours)
    n_loop = 5 if quick else 20
    outputs = ["carbody centre", "carbody above front bogie", "carbody above rear bogie"]

    def loop():
        out = []
        with threadpool_limits(1):
            for i in range(n_loop):
                system = build({k: float(v[i]) for k, v in values.items()})
                transfer = wheelset_transfer(system, f, outputs)
                out.append(
                    [weighted_rms(f, random_response(transfer, track, v / 3.6).psd, "wb-en12299") for v in speeds]
                )
        return np.array(out)

    t_loop, mem_loop, ref = measure(loop)
    diff = np.abs(res.weighted_rms[:n_loop] / ref - 1).max()
    header()
    row("ours: batched_comfort", n, t, mem, t / n, "13 speeds × 3 positions per design")
    row("loop single-design comfort", n_loop, t_loop, mem_loop, t / n, f"subset, scaled; max rel. diff {diff:.1e}")
    print(f"  target: ≤ 30 s and ≥ 100× (got {t:.1f} s for {n} designs)")
    ratio = (t_loop / n_loop) / (t / n)
    return {
        "ours": _timing(n, t, mem, speeds=len(speeds), positions=len(outputs)),
        "peers": [_timing(n_loop, t_loop, mem_loop, key="loop", ratio=ratio, max_rel_diff=float(diff))],
        "targets": [_target("≤ 30 s", t <= 30), _target("≥ 100×", ratio >= 100)],
    }


def bench_bars_response(quick):
    print("\n(fb) the bars' own response on (f): overhead on the batched comfort, side by side")
    from threadpoolctl import threadpool_limits

    from antibend.analysis.sweep.designs import design_parts
    from antibend.analysis.sweep.plan import system_builder
    from antibend.model.arrangements import ModelChoice
    from antibend.ride.bars_loads import bars_response
    from antibend.ride.batched import batched_comfort
    from antibend.ride.track import get_track

    vehicle = reference_vehicle()
    n = 1000 if quick else 10**4
    rng = np.random.default_rng(0)
    values = {
        "fastening.vertical_stiffness": 10 ** rng.uniform(6, 10, n),
        "fastening.longitudinal_factor": rng.uniform(0.5, 5, n),
        "bars.lever_arm": rng.uniform(0.8, 1.5, n),
    }
    speeds = np.linspace(80, 200, 13)
    track = get_track("ore-low")
    build = system_builder(vehicle, "beam", ModelChoice("fe"), full_vehicle=True)
    with threadpool_limits(1):
        parts = design_parts(build, values)

    def comfort():
        with threadpool_limits(1):
            return batched_comfort(vehicle, values, track=track, speeds_kmh=speeds, parts=parts)

    def bars(lean):
        with threadpool_limits(1):
            return bars_response(vehicle, values, track=track, speeds_kmh=speeds, parts=parts, lean=lean)

    # alternated, so that a change of the machine's load falls on all three alike (and traced: memory)
    tc, mem_c, res_c = measure(comfort)
    tl, mem_l, (_, res_l) = measure(lambda: bars(True))
    ta, mem_a, _ = measure(lambda: bars(False))
    diff = float(np.abs(res_l.weighted_rms / res_c.weighted_rms - 1).max())
    header()
    row("batched_comfort alone", n, tc, mem_c, tc / n)
    row(
        "bars_response, lean (design)", n, tl, mem_l, tc / n, f"overhead {tl / tc - 1:.0%}; comfort equal to {diff:.1e}"
    )
    row("bars_response, every output", n, ta, mem_a, tc / n, f"overhead {ta / tc - 1:.0%}")
    print("  target: the bars' response adds ≤ 30 % (a quiet machine is needed for final numbers)")
    return {
        "ours": _timing(n, tl, mem_l, speeds=len(speeds), overhead=tl / tc - 1, overhead_all=ta / tc - 1),
        "peers": [
            _timing(n, tc, mem_c, key="batched_comfort", ratio=tc / tl, max_rel_diff=diff),
            _timing(n, ta, mem_a, key="every output", ratio=ta / tl),
        ],
        "targets": [_target("≤ 30 % over (f)", tl / tc - 1 <= 0.30)],
    }


def bench_design(quick):
    print("\n(g) antibend design, default problem (FE fidelity), with and without the strength constraints")
    import tempfile

    from antibend.cli import main as cli_main
    from antibend.cli.design import design

    argv = ["design", "--vary", "bars.length=4:9", "--vary", "bars.diameter=0.08:0.25", "--track", "ore-low"]
    argv += ["--speeds", "80:200:7", "--quiet"]
    sizes = {p.name: p.default for p in design.params if p.name in ("population", "generations")}
    if quick:
        sizes = {"population": 12, "generations": 4}
        argv += ["--population", "12", "--generations", "4"]
    times, status = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, extra in (("constraints", []), ("none", ["--constraint", "none"])):
            t0 = time.perf_counter()
            status[name] = cli_main([*argv, *extra, "--out", os.path.join(tmp, name)])
            times[name] = time.perf_counter() - t0
    t, t0 = times["constraints"], times["none"]
    print(f"  exit {status['constraints']}; {t:.1f} s with the constraints, {t0:.1f} s without ({t / t0:.2f}×)")
    print("  target ≤ 120 s at the defaults (a quiet machine is needed for final numbers)")
    ours = _timing(sizes["population"] * sizes["generations"], t, None, exit=int(status["constraints"]))
    return {
        "ours": ours | {k: int(v) for k, v in sizes.items()},
        "peers": [_timing(sizes["population"] * sizes["generations"], t0, None, key="--constraint none", ratio=t0 / t)],
        "targets": [_target("≤ 2 min", t <= 120)],
    }


def bench_remedies(quick):
    print("\n(r) antibend remedies, default speeds at the FE fidelity")
    import tempfile

    from antibend.analysis.absorber import tune_absorber
    from antibend.analysis.sweep.plan import system_builder
    from antibend.cli import main as cli_main
    from antibend.model.arrangements import ModelChoice
    from antibend.parameters import update_vehicle
    from antibend.ride.batched import batched_comfort, comfort_frequencies
    from antibend.ride.comfort import weighted_rms
    from antibend.ride.random_response import random_response, wheelset_transfer
    from antibend.ride.track import get_track

    argv = ["remedies", "--track", "ore-low", "--equipment-mass", "3400"] + (
        ["--fidelity", "paper", "--speeds", "120,160"] if quick else []
    )
    with tempfile.TemporaryDirectory() as tmp:
        gc.collect()
        t0, c0 = time.perf_counter(), time.process_time()
        status = cli_main([*argv, "--out", os.path.join(tmp, "r")])
        t, cpu = time.perf_counter() - t0, time.process_time() - c0
    # The engine underneath: one grid of the tuned-mounts search, batched, against the single-design loop.
    model = ModelChoice("paper" if quick else "fe")
    vehicle = update_vehicle(reference_vehicle(), {"equipment.mass": 3400.0})
    tuning = tune_absorber(vehicle, model=model)
    vehicle = update_vehicle(vehicle, tuning.values())
    speeds = [120.0, 160.0] if quick else list(np.linspace(80, 200, 7))
    k = tuning.mount_stiffness * np.geomspace(0.5, 2, 7)
    c = tuning.mount_damping * np.geomspace(0.25, 4, 7)
    kk, cc = (a.ravel() for a in np.meshgrid(k, c, indexing="ij"))
    values = {"equipment.mount_stiffness": kk, "equipment.mount_damping": cc}
    track, f = get_track("ore-low"), comfort_frequencies()
    t_grid, mem_grid, res = measure(
        lambda: batched_comfort(
            vehicle, values, track=track, speeds_kmh=speeds, bars="none", model=model, frequency_hz=f
        ),
        repeat=1,
    )
    outputs = ["carbody centre", "carbody above front bogie", "carbody above rear bogie"]
    build = system_builder(vehicle, "none", model, full_vehicle=True)
    picks = [0, 24, 48]

    def loop():
        out = []
        for i in picks:
            transfer = wheelset_transfer(build({k_: float(a[i]) for k_, a in values.items()}), f, outputs)
            out.append([weighted_rms(f, random_response(transfer, track, v / 3.6).psd, "wb-en12299") for v in speeds])
        return np.array(out)

    t_loop, mem_loop, single = measure(loop)
    diff = float(np.max(np.abs(single / res.weighted_rms[picks] - 1)))
    header()
    row("antibend remedies (CLI, every remedy)", 1, t, 0.0, t, f"exit {status}, {cpu:.1f} s CPU")
    row("ours: one 7 × 7 grid, batched", len(kk), t_grid, mem_grid, t_grid / len(kk), "(factor fits included)")
    ratio = row("single-design loop", len(picks), t_loop, mem_loop, t_grid / len(kk), f"subset; agree to {diff:.1e}")
    print(f"  target: ≤ 2 min (got {t:.1f} s wall; the final number needs a quiet machine)")
    return {
        "ours": _timing(1, t, None, cpu_s=float(cpu), exit=int(status), grid_s=float(t_grid), grid_n=len(kk)),
        "peers": [_timing(len(picks), t_loop, mem_loop, key="loop", ratio=ratio, max_rel_diff=diff)],
        "targets": [_target("≤ 2 min", t <= 120)],
    }


def bench_tests(quick):
    print("\n(t) the test suite (the README's test command after its install), slow cases included")
    import subprocess

    root = Path(__file__).resolve().parents[1]
    argv = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rfE", "--durations=20"]
    argv += ["-m", "not slow"] if quick else []
    t0 = time.perf_counter()
    done = subprocess.run(argv, cwd=root, capture_output=True, text=True)
    t = time.perf_counter() - t0
    lines = done.stdout.strip().splitlines() or [""]
    last = lines[-1]
    failed = [line.split(" - ")[0].split(" ", 1)[1] for line in lines if line.startswith(("FAILED ", "ERROR "))]
    slowest = lines[next((i for i, line in enumerate(lines) if "slowest" in line), len(lines)) :]
    print("\n".join(f"  {line}" for line in slowest if line.strip() and not line.startswith("=")))
    print(f"  exit {done.returncode}: {last}")
    print(f"  {t / 60:.1f} min; target ≤ 10 min on a quiet machine")
    return {
        "ours": _timing(1, t, None, exit=int(done.returncode), summary=last, failed=failed, slow=not quick),
        "peers": [],
        "targets": [_target("≤ 10 min", t <= 600)],
    }


UNCERTAIN = (
    "fastening.vertical_stiffness=loguniform:1e8:1e11",
    "fastening.longitudinal_factor=uniform:0.5:5",
    "carbody.mass=normal:34000:1500",
    "carbody.material_damping=uniform:4e-4:8e-4",
)


def bench_uncertainty(quick, comfort):
    from antibend.model.arrangements import ModelChoice
    from antibend.parameters import update_vehicle
    from antibend.uncertainty import parse_distribution, propagate
    from antibend.uncertainty.vehicle import VehicleModel

    vehicle = reference_vehicle()
    dists = [parse_distribution(t) for t in UNCERTAIN]
    if not comfort:
        print("\n(u1) 10^5 samples of the bending frequency and peak, article's model (Saltelli design)")
        n_base = 2**10 if quick else 2**15  # N (d + 2) = 196 608 evaluations for d = 4: at least 10^5
        vm = VehicleModel(vehicle, ("bending", "peak"), dists)
        t, mem, res = measure(lambda: propagate(vm, dists, n_base, seed=0), repeat=2)
        t_sobol, _, _ = measure(res.sobol)
        n = len(res.inputs)
        picks = np.random.default_rng(0).choice(n, 200, replace=False)

        def loop():
            for i in picks:
                s = build_system(update_vehicle(vehicle, {d.key: float(x) for d, x in zip(dists, res.inputs[i])}))
                natural_modes(s)
                carbody_bending_peak(s)

        t_loop, mem_loop, _ = measure(loop)
        header()
        row("ours: propagate (batched engine)", n, t, mem, t / n, "bending frequency + peak")
        row("loop natural_modes + peak", len(picks), t_loop, mem_loop, t / n, "subset, scaled per sample")
        print(f"  Sobol' indices (SALib, 3 outputs × 4 inputs, 100 bootstrap resamples): {t_sobol:.2f} s")
        print(f"  target: ≤ 10 s (got {t:.1f} s for {n} samples, best of 2 runs)")
        return {
            "ours": _timing(n, t, mem, base_samples=int(n_base), inputs=len(dists), sobol_s=float(t_sobol)),
            "peers": [_timing(len(picks), t_loop, mem_loop, key="loop", ratio=(t_loop / len(picks)) / (t / n))],
            "targets": [_target("≤ 10 s", t <= 10)],
        }
    print("\n(u2) 10^4 samples of comfort at 7 speeds, converged FE (Craig–Bampton), Monte Carlo")
    from antibend.analysis.sweep.plan import system_builder
    from antibend.ride.comfort import weighted_rms
    from antibend.ride.random_response import random_response, wheelset_transfer
    from antibend.ride.track import get_track

    speeds = tuple(np.linspace(80, 200, 7))
    n = 10**3 if quick else 10**4
    model = ModelChoice("fe")
    vm = VehicleModel(vehicle, ("comfort",), dists, model=model, track="ore-high", speeds_kmh=speeds)
    t, mem, res = measure(lambda: propagate(vm, dists, n, method="montecarlo", seed=0))
    track = get_track("ore-high")
    build = system_builder(vehicle, "beam", model, full_vehicle=True)

    def loop():
        for i in range(3):
            system = build({d.key: float(x) for d, x in zip(dists, res.inputs[i])})
            transfer = wheelset_transfer(system, None, ["carbody centre"])
            for v in speeds:
                weighted_rms(transfer.frequency_hz, random_response(transfer, track, v / 3.6).psd, "wb-en12299")

    t_loop, mem_loop, _ = measure(loop)
    header()
    row("ours: propagate (batched comfort)", n, t, mem, t / n, "a_w at 7 speeds")
    ratio = row("loop transfer + random response", 3, t_loop, mem_loop, t / n, "subset, scaled per sample")
    print(f"  target: ≤ 60 s (got {t:.1f} s for {n} samples)")
    return {
        "ours": _timing(n, t, mem, speeds=len(speeds)),
        "peers": [_timing(3, t_loop, mem_loop, key="loop", ratio=ratio)],
        "targets": [_target("≤ 60 s", t <= 60)],
    }


def bench_robust(quick):
    """One generation of the robust design problem at the FE fidelity, beside the nominal one."""
    from antibend.design import DesignProblem, parse_vary
    from antibend.design.robust import RobustDesignProblem
    from antibend.model.arrangements import ModelChoice
    from antibend.uncertainty import parse_distribution

    print("\n(u3) robust design at FE: one generation (population 40 × 32 common draws)")
    population, samples = (8, 8) if quick else (40, 32)
    variables = [parse_vary("bars.length=4:9"), parse_vary("bars.diameter=0.08:0.25")]
    args = dict(track="ore-low", speeds_kmh=np.linspace(80, 200, 7), model=ModelChoice("fe"))
    dists = tuple(parse_distribution(t) for t in UNCERTAIN[:2])
    nominal = DesignProblem(reference_vehicle(), variables, **args)
    robust = RobustDesignProblem(reference_vehicle(), variables, **args, distributions=dists, samples=samples, seed=0)
    x = np.random.default_rng(0).uniform(nominal.lower, nominal.upper, (population, 2))
    t_nom, mem_nom, _ = measure(lambda: nominal.evaluate(x))
    t, mem, ev = measure(lambda: robust.evaluate(x))
    generations = 30
    print(f"  nominal generation {t_nom:.2f} s; robust generation {t:.1f} s ({population * (samples + 1)} designs)")
    print(f"  default robust run (30 generations, after the nominal one): about {generations * t / 60:.1f} min")
    ours = _timing(population * (samples + 1), t, mem, population=population, samples=samples)
    ours["projected_run_s"] = generations * t
    return {
        "ours": ours,
        "peers": [_timing(population, t_nom, mem_nom, key="nominal", ratio=t / t_nom)],
        "targets": [],
    }


def machine_info() -> dict:
    """Python, numpy, processor, BLAS threads and the variables that change them."""
    info = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "machine": platform.machine(),
        "cores": os.cpu_count(),
        "processor": platform.processor() or platform.platform(),
        "cpu": "",
        "environment": {
            var: os.environ.get(var, "(unset)")
            for var in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")
        },
        "threadpools": [],
    }
    try:
        with open("/proc/cpuinfo") as fh:
            info["cpu"] = next((ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name")), "")
    except OSError:
        pass
    try:
        from threadpoolctl import threadpool_info

        info["threadpools"] = [
            {k: t.get(k) for k in ("internal_api", "version", "architecture", "num_threads")} for t in threadpool_info()
        ]
    except ImportError:
        info["threadpools"] = None
    return info


def machine() -> dict:
    """Print the machine (:func:`machine_info`) and return it."""
    info = machine_info()
    print("antibend benchmarks")
    print(
        f"  python {info['python']}, numpy {info['numpy']}, {info['machine']}, {info['cores']} cores, {info['processor']}"
    )
    if info["cpu"]:
        print(f"  cpu: {info['cpu']}")
    for var, value in info["environment"].items():
        print(f"  {var}={value}")
    if info["threadpools"] is None:
        print("  threadpoolctl not installed (pip install -e '.[bench]')")
    for t in info["threadpools"] or []:
        print(f"  threadpool: {t['internal_api']} {t['version']} core={t['architecture']} threads={t['num_threads']}")
    return info


def _load_average() -> float | None:
    try:
        return float(os.getloadavg()[0])
    except OSError:
        return None


def write_results(path: Path, entries: dict) -> None:
    """Replace ``entries`` in the results file at ``path`` (others kept), atomically."""
    path = Path(path)
    doc = {"entries": {}}
    if path.exists():
        doc = json.loads(path.read_text(encoding="utf-8"))
    doc.setdefault("entries", {}).update(entries)
    doc["entries"] = {k: doc["entries"][k] for k in sorted(doc["entries"], key=_order)}
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(doc, fh, indent=2, allow_nan=False, ensure_ascii=False)
            fh.write("\n")
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _order(key: str):
    return (ENTRIES.index(key) if key in ENTRIES else len(ENTRIES), key)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    parser.add_argument("--only", default=",".join(ENTRIES), help="comparisons to run, e.g. a,b")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved runs of (c) and its peers (medians)")
    parser.add_argument("--old-commit", default=OLD_COMMIT, help="the commit (c) is compared with")
    parser.add_argument(
        "--results",
        type=Path,
        default=None,
        help=f"JSON file the numbers go to (default {RESULTS.relative_to(RESULTS.parents[1])}; "
        "a --quick run writes only to a path given here)",
    )
    args = parser.parse_args(argv)
    which = args.only.split(",")
    unknown = [w for w in which if w not in ENTRIES]
    if unknown:
        parser.error(f"--only: unknown comparison {', '.join(unknown)}; allowed: {', '.join(ENTRIES)}")
    path = args.results if args.results is not None else (None if args.quick else RESULTS)
    if path is not None and not Path(path).parent.is_dir():
        parser.error(f"--results: folder {Path(path).parent} does not exist")
    info = machine()
    benches = {
        "a": lambda: bench_frf(args.quick),
        "b": lambda: bench_peaks(args.quick),
        "c": lambda: bench_article_sweep(args.quick, args.repeats, args.old_commit),
        "d": lambda: bench_sweep(args.quick, fe=True),
        "e": lambda: bench_reproduce(args.quick),
        "f": lambda: bench_comfort(args.quick),
        "fb": lambda: bench_bars_response(args.quick),
        "g": lambda: bench_design(args.quick),
        "u1": lambda: bench_uncertainty(args.quick, comfort=False),
        "u2": lambda: bench_uncertainty(args.quick, comfort=True),
        "u3": lambda: bench_robust(args.quick),
        "r": lambda: bench_remedies(args.quick),
        "t": lambda: bench_tests(args.quick),
    }
    entries = {}
    for key in sorted(set(which), key=_order):
        load = _load_average()
        entry = benches[key]()
        date = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
        entries[key] = entry | {"quick": args.quick, "load_average": load, "date": date, "machine": info}
    if path is not None:
        write_results(path, entries)
        print(f"\nwrote {', '.join(entries)} into {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
