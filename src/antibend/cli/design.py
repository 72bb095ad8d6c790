"""The command ``design``: which bars give the best ride for their mass (NSGA-II, batched)."""

from __future__ import annotations

import sys

import click

from antibend.model.arrangements import ModelChoice
from antibend.parameters import ParameterError, require

from .common import bars_option, cli, fidelity_options, parameter_options

__all__ = ["design"]


@cli.command()
@parameter_options
@bars_option
@fidelity_options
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
@click.option("--track", required=True, help="Track spectrum, e.g. ore-low, ore-high, fra-3.")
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
@click.option("--seed", type=int, default=1, show_default=True, help="Seed of the optimiser.")
@click.option(
    "--scheduler", default=None, metavar="ADDRESS", help="Evaluate the batches on this dask.distributed scheduler."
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

    ctx = click.get_current_context()
    if ctx.get_parameter_source("fidelity") == click.core.ParameterSource.DEFAULT:
        model = ModelChoice("fe", 1, model.elements)  # the one-mode model misjudges the bars
    check_output_folder(out)
    if bars == "none":
        raise ParameterError("--bars", bars, "designing bars needs --bars spring or --bars beam")
    variables = [parse_vary(v) for v in varies]
    speeds_kmh = parse_speeds(speeds)
    if population < 4:
        raise ParameterError("--population", population, "must be a whole number >= 4 (NSGA-II pairs its members)")
    if generations < 1:
        raise ParameterError("--generations", generations, "must be a whole number >= 1")
    if scheduler is not None:
        require("distributed", "--scheduler", "sweep")
    require("pymoo", "antibend design", "design")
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
    with staged_folder(out) as stage:
        write_design_outputs(run, reference, no_bars, stage)
    d = problem.describe()
    click.echo(f"{d['vehicle']}, {d['model']}; {d['track']}; {d['weighting']}")
    if run.feasible_found:
        click.echo(f"wrote {out}: {len(run.front)} Pareto designs of {len(run.generation)} evaluated")
    else:
        click.echo(
            f"no design within the bounds meets the constraints; wrote {out}: "
            f"the {len(run.front)} least-violating designs with their margins"
        )
