"""The command ``sweep``: modes and carbody bending peak over a parameter grid."""

from __future__ import annotations

import math
import time
from pathlib import Path

import click

from antibend.parameters import require

from .common import (
    StageProgress,
    Whole,
    as_option,
    bars_option,
    check_outputs,
    cli,
    fidelity_options,
    parameter_options,
    quiet_option,
)

__all__ = ["sweep"]


@cli.command()
@parameter_options
@bars_option
@fidelity_options
@click.option(
    "--grid",
    "grids",
    multiple=True,
    required=True,
    metavar="KEY=START:STOP:N[:log]",
    help="One grid axis (repeatable): N values of parameter KEY from START to STOP, geometric with :log.",
)
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False), help="Output file: .nc (netCDF) or .csv.")
@click.option("--undamped", is_flag=True, help="Drop all damping (peaks are then the poles).")
@click.option("--n-modes", "n_modes", type=Whole(1), default=None, help="Lowest modes to report (default all; fe: 12).")
@click.option("--chunk", type=Whole(1), default=20_000, show_default=True, help="Designs per batched eigen-solve.")
@click.option(
    "--scheduler", default=None, metavar="ADDRESS", help="Send chunks to this running dask.distributed scheduler."
)
@click.option(
    "--track",
    "track",
    default=None,
    metavar="KEY",
    help="Also follow the carbody bending mode along this grid axis by continuation (tracked_* variables).",
)
@quiet_option
def sweep(vehicle, bars, model, grids, out, undamped, n_modes, chunk, scheduler, track, quiet):
    """Natural frequencies, damping ratios and the carbody bending peak of every design of a grid.

    Each --grid adds one dimension, named by its key; e.g.

        antibend sweep --grid fastening.vertical_stiffness=1e6:1e11:1000:log
        --grid fastening.longitudinal_factor=0.5:5:1000 --out sweep.nc

    With --track KEY the carbody bending mode is also followed along the axis KEY at every
    point of the other axes (mode branches through veering), as antibend.analysis.tracking.track_mode.

    The file names its vehicle: netCDF attributes vehicle (name and changes against the
    preset), preset and vehicle_changed (JSON); a CSV starts with # comment lines (read it
    with pandas.read_csv(path, comment="#")).
    """
    from antibend.output.sweep import FORMATS, write
    from antibend.studies.sweep import run

    path = Path(out)
    check_outputs({"--out": out}, suffixes={"--out": FORMATS})
    if scheduler is not None:
        require("distributed", "--scheduler", "sweep")
    t0 = time.perf_counter()
    stages = StageProgress(quiet)

    def progress(stage, n, total):
        what = "sweep" if stage == "sweep" else f"sweep, tracking along {track}"
        stages.bar(stage, what, total, unit="design").update(n)

    with stages:
        study = as_option(
            {"grids": "--grid", "track": "--track", "scheduler": "--scheduler"},
            run,
            vehicle,
            grids,
            bars,
            model,
            damped=not undamped,
            n_modes=n_modes,
            chunk=chunk,
            scheduler=scheduler,
            track=track,
            progress=progress,
        )
    write(study, path)
    elapsed = time.perf_counter() - t0
    designs = study.result.natural_frequency_hz.shape
    click.echo(f"wrote {path}: {math.prod(designs[:-1])} designs × {designs[-1]} modes in {elapsed:.2f} s")
