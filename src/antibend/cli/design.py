"""The command ``design``: which bars give the best ride for their mass (NSGA-II, batched)."""

from __future__ import annotations

import sys

import click

from antibend.parameters import ParameterError, check_memory, require

from .common import Whole, bars_option, cli, fidelity_options, parameter_options

__all__ = ["design"]


@cli.command()
@parameter_options
@bars_option
@fidelity_options(default="fe")  # the one-mode model misjudges the bars
@click.option(
    "--vary",
    "varies",
    multiple=True,
    required=True,
    metavar="KEY=LOW:HIGH",
    help="A design variable and its bounds (repeatable), e.g. bars.length=4:9.",
)
@click.option(
    "--objective",
    "objectives",
    multiple=True,
    metavar="comfort|mass|bending",
    help="Objective (repeatable; default comfort and mass): largest a_w, bars' mass, carbody bending frequency (maximised).",
)
@click.option("--track", required=True, help="Track spectrum, e.g. ore-low, ore-high, fra3.")
@click.option("--speeds", required=True, metavar="LIST|START:STOP:N", help="Speeds [km/h]: V1,V2,... or START:STOP:N.")
@click.option("--position", default="worst", show_default=True, help="centre, front, rear, or worst (the largest).")
@click.option("--weighting", default="wb-en12299", show_default=True, help="Frequency weighting of a_w.")
@click.option(
    "--min-bending-frequency",
    "min_bending",
    type=float,
    default=0.0,
    show_default=True,
    help="Lowest carbody bending frequency allowed [Hz] (0: off).",
)
@click.option(
    "--octave-rule/--no-octave-rule",
    default=False,
    show_default=True,
    help="Require the bars' bending mode at least twice the carbody's.",
)
@click.option("--population", type=int, default=40, show_default=True, help="Designs per generation (>= 4).")
@click.option("--generations", type=int, default=30, show_default=True, help="Generations (>= 1).")
@click.option("--seed", type=Whole(0, 2**63 - 1), default=1, show_default=True, help="Seed of the optimiser (>= 0).")
@click.option(
    "--scheduler", default=None, metavar="ADDRESS", help="Evaluate the batches on this dask.distributed scheduler."
)
@click.option(
    "--robust",
    is_flag=True,
    help="Also minimise the 95th percentile of the comfort objective over --dist (common draws); "
    "nominal and robust fronts side by side.",
)
@click.option(
    "--dist",
    "dists",
    multiple=True,
    metavar="KEY=KIND:P1:P2[:P3]",
    help="Uncertain parameter for --robust (repeatable), as in antibend uncertainty.",
)
@click.option(
    "--robust-samples", type=int, default=32, show_default=True, help="Draws of the --dist parameters per design."
)
@click.option("--out", "out", required=True, type=click.Path(file_okay=False), help="Output folder.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
def design(
    vehicle,
    bars,
    model,
    varies,
    objectives,
    track,
    speeds,
    position,
    weighting,
    min_bending,
    octave_rule,
    population,
    generations,
    seed,
    scheduler,
    robust,
    dists,
    robust_samples,
    out,
    quiet,
):
    """Pareto front of ride comfort against the bars' mass (NSGA-II, each generation one batch).

    Default fidelity: the converged finite-element model (through the reduced model), e.g.

        antibend design --vary bars.length=4:9 --vary bars.diameter=0.08:0.25
        --track ore-low --speeds 80:200:7 --out D
    """
    from antibend.design import DesignProblem, optimise, parse_speeds, parse_vary
    from antibend.output.design import write_design_outputs
    from antibend.output.files import check_output_folder, staged_folder

    check_output_folder(out)
    if bars == "none":
        raise ParameterError("--bars", bars, "designing bars needs --bars spring or --bars beam")
    variables = [parse_vary(v) for v in varies]
    speeds_kmh = parse_speeds(speeds)
    if population < 4:
        raise ParameterError("--population", population, "must be a whole number >= 4 (NSGA-II pairs its members)")
    if generations < 1:
        raise ParameterError("--generations", generations, "must be a whole number >= 1")
    # At least a design's variables and objectives are kept for every design evaluated.
    row = 8 * (len(variables) + max(2, len(objectives)) + 2)
    check_memory("--population", population, population * row, "one generation's designs")
    check_memory("--generations", generations, population * generations * row, "the history of the designs")
    if scheduler is not None:
        require("distributed", "--scheduler", "sweep")
    require("pymoo", "antibend design", "design")
    distributions = _robust_distributions(robust, dists)
    problem = DesignProblem(
        vehicle,
        variables,
        objectives=tuple(objectives) or ("comfort", "mass"),
        track=track,
        speeds_kmh=speeds_kmh,
        position=position,
        weighting=weighting,
        min_bending_hz=min_bending,
        octave_rule=octave_rule,
        bars=bars,
        model=model,
    )
    robust_problem = _robust_problem(problem, distributions, robust_samples, seed) if robust else None
    bar = None
    if not quiet and sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=generations, desc="design", unit="generation", file=sys.stderr, leave=False)
    try:
        run = optimise(
            problem,
            population=population,
            generations=generations,
            seed=seed,
            scheduler=scheduler,
            progress=(lambda g, n: bar.update(1)) if bar else None,
        )
    finally:
        if bar is not None:
            bar.close()
    reference, no_bars = problem.reference(), problem.no_bars()
    robust_run = None
    if robust:
        robust_run, comparison = _robust_run(robust_problem, run, population, generations, seed, quiet)
    with staged_folder(out) as stage:
        write_design_outputs(run, reference, no_bars, stage)
        if robust_run is not None:
            from antibend.output.uncertainty import write_robust_fronts

            (stage / "robust").mkdir()
            write_design_outputs(robust_run, robust_run.problem.reference(), no_bars, stage / "robust")
            write_robust_fronts(comparison, robust_run.problem.describe(), stage)
    d = problem.describe()
    click.echo(f"{d['vehicle']}, {d['model']}; {d['track']}; {d['weighting']}")
    if run.feasible_found:
        click.echo(f"wrote {out}: {len(run.front)} Pareto designs of {len(run.generation)} evaluated")
    else:
        click.echo(
            f"no design within the bounds meets the constraints; wrote {out}: "
            f"the {len(run.front)} least-violating designs with their margins"
        )


def _robust_distributions(robust: bool, dists) -> list:
    """The --dist distributions, checked before any computation (only with --robust)."""
    if not robust:
        if dists:
            raise ParameterError("--dist", dists[0], "uncertain parameters are used by --robust only")
        return []
    if not dists:
        raise ParameterError("--robust", "(no --dist)", "give the uncertain parameters with --dist KEY=KIND:P1:P2")
    require("SALib", "--robust", "uncertainty")
    from antibend.uncertainty import parse_distribution

    return [parse_distribution(d) for d in dists]


def _robust_problem(problem, distributions, samples, seed):
    """The robust version of ``problem`` (its checks run before any optimisation)."""
    import dataclasses

    from antibend.design.robust import RobustDesignProblem

    fields = {f.name: getattr(problem, f.name) for f in dataclasses.fields(problem) if f.init}
    return RobustDesignProblem(**fields, distributions=tuple(distributions), samples=samples, seed=seed)


def _robust_run(robust, nominal_run, population, generations, seed, quiet):
    """The robust optimisation (same settings and seed) and both fronts under both objectives."""
    from antibend.design import optimise
    from antibend.design.robust import ROBUST_COLUMN

    problem = nominal_run.problem
    bar = None
    if not quiet and sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=generations, desc="robust design", unit="generation", file=sys.stderr, leave=False)
    try:
        run = optimise(
            robust,
            population=population,
            generations=generations,
            seed=seed,
            progress=(lambda g, n: bar.update(1)) if bar else None,
        )
    finally:
        if bar is not None:
            bar.close()
    nominal = nominal_run.to_pandas()
    x = nominal[list(problem.keys)].to_numpy()
    nominal[ROBUST_COLUMN] = robust.evaluate(x).columns[ROBUST_COLUMN] if len(x) else []
    nominal.insert(0, "front", "nominal")
    other = run.to_pandas()
    other.insert(0, "front", "robust")
    import pandas as pd

    return run, pd.concat([nominal, other], ignore_index=True)
