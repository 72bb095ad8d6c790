"""Benchmarks of the response engine against its peers, side by side in one process.

Run (from the repository root, with ``pip install -e ".[bench]"``)::

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python benchmarks/run.py

(the two variables, set on some machines for old OpenBLAS builds, slow a current
numpy; they are unset for this command only).  Options: ``--quick`` runs every
comparison on smaller sizes; ``--only a,b`` picks comparisons.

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
    designs, scaled).
(d) A 10^4-design sweep at converged FE accuracy (default mesh through the
    Craig–Bampton model), against the same loop on the full FE model (on 5
    designs, scaled).

Time is wall-clock (best of the repeats for the short runs); peak memory is the
peak of Python-traced allocations (``tracemalloc``, which numpy reports to) in a
separate run of the same size.
"""

from __future__ import annotations

import argparse
import gc
import os
import platform
import sys
import time
import tracemalloc

import numpy as np

from antibend.analysis.frf import frequency_response, point_rows
from antibend.analysis.modes import natural_modes
from antibend.analysis.peaks import carbody_bending_peak
from antibend.analysis.sweep import GridAxis, parse_grid, plan_sweep, run_sweep
from antibend.model.arrangements import build_system
from antibend.parameters.presets import reference_vehicle
from antibend.studies.article import LONGITUDINAL_FACTORS, STIFF_FASTENINGS, with_fastening


def measure(func, repeat=1):
    """(best time [s], peak traced memory [MB], result) of ``func()``."""
    times = []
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
    return min(times), peak, result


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
        "numpy batched linalg.solve": (numpy_batched, 10**5 if quick else 10**6),
        "numpy.linalg.solve loop": (numpy_loop, 10**4),
        "scipy.signal.freqresp": (scipy_freqresp, 10**5),
        "python-control frequency_response": (control_fr, 10**4 if quick else 10**5),
    }
    for name, (func, n) in subsets.items():
        idx = np.linspace(0, n_total - 1, n).astype(int)
        t, mem, hp = measure(lambda func=func, idx=idx: func(f[idx]))
        err = float(np.max(np.abs(hp - h[idx]) / np.abs(h[idx])))
        ratios[name] = row(name, n, t, mem, per_ours, f"subset, scaled per point; max rel. diff. to ours {err:.1e}")
    print(
        f"  targets: ≥ 20× numpy batched (got {ratios['numpy batched linalg.solve']:.1f}×), "
        f"≥ 500× python-control (got {ratios['python-control frequency_response']:.0f}×)"
    )
    return ratios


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
    row("ours: carbody_bending_peak (Brent)", 20, t_br, mem_br, t_sw / 20, "(modes + all peaks, one by one)")
    row("10 µHz grid scan (direct solve)", 20, t_sc, mem_sc, t_sw / 20, f"({n_scan} points in ±2 bandwidths windows)")
    print(
        f"  {'k_z N/m':>10} {'K':>5} {'ours Hz':>18} {'scan − ours µHz':>16} {'Brent − ours µHz':>17} {'±1 µHz max?':>12}"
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


def _loop_designs(vehicle, values, model_args):
    out = []
    for kz, factor in values:
        s = build_system(
            with_fastening(vehicle, vertical_stiffness=kz, longitudinal_factor=factor), "beam", **model_args
        )
        modes = natural_modes(s)
        out.append((modes.natural_frequency_hz, carbody_bending_peak(s).frequency_hz))
    return out


def bench_sweep(quick, fe):
    label = (
        "(d) 10^4-design sweep, converged FE (Craig–Bampton of the default mesh)"
        if fe
        else ("(c) 10^6-design sweep of the article's model")
    )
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
    row(
        "loop natural_modes + peak" + (" (full FE)" if fe else ""),
        n_loop,
        t_loop,
        mem_loop,
        t / n,
        "subset, scaled per design",
    )
    print(f"  target: ≤ {60 if fe else 10} s (got {t:.1f} s for {n} designs, best of 2 runs)")


def machine():
    print("antibend benchmarks")
    print(
        f"  python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}, "
        f"{os.cpu_count()} cores, {platform.processor() or platform.platform()}"
    )
    try:
        with open("/proc/cpuinfo") as fh:
            model = next((ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name")), "")
        print(f"  cpu: {model}")
    except OSError:
        pass
    for var in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
        print(f"  {var}={os.environ.get(var, '(unset)')}")
    try:
        from threadpoolctl import threadpool_info

        for info in threadpool_info():
            print(
                f"  threadpool: {info.get('internal_api')} {info.get('version')} "
                f"core={info.get('architecture')} threads={info.get('num_threads')}"
            )
    except ImportError:
        print("  threadpoolctl not installed (pip install -e '.[bench]')")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    parser.add_argument("--only", default="a,b,c,d", help="comparisons to run, e.g. a,b")
    args = parser.parse_args(argv)
    which = set(args.only.split(","))
    machine()
    if "a" in which:
        bench_frf(args.quick)
    if "b" in which:
        bench_peaks(args.quick)
    if "c" in which:
        bench_sweep(args.quick, fe=False)
    if "d" in which:
        bench_sweep(args.quick, fe=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
