"""The command ``design``: which bars give the best ride for their mass (NSGA-II, batched)."""

from __future__ import annotations

import click

from antibend.parameters import ParameterError, require

from .common import (
    StageProgress,
    Whole,
    as_option,
    bars_option,
    check_not_set,
    cli,
    fidelity_options,
    parameter_options,
    quiet_option,
)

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
    default=None,
    help="Require the bars' flexural mode between supports at least twice the carbody bending "
    "(default: on with --bars beam at --fidelity fe, the model that resolves that mode for every design).",
)
@click.option(
    "--constraint",
    "constraints",
    multiple=True,
    metavar="stress|buckling|fatigue|displacement|none",
    help="The bars' strength constraints (repeatable; default stress, buckling and fatigue for beam bars; "
    "none: off). See docs/strength.md.",
)
@click.option(
    "--criterion",
    "criteria",
    multiple=True,
    metavar="KEY=VALUE",
    help="A strength criterion (repeatable), e.g. detail_category_mpa=71 or displacement_ratio_limit=1.5.",
)
@click.option("--population", type=Whole(), default=40, show_default=True, help="Designs per generation (4 to 10000).")
@click.option("--generations", type=Whole(), default=30, show_default=True, help="Generations (>= 1).")
@click.option("--seed", type=Whole(0, 2**63 - 1), default=1, show_default=True, help="Seed of the optimiser (>= 0).")
@click.option(
    "--scheduler", default=None, metavar="ADDRESS", help="Evaluate the batches on this dask.distributed scheduler."
)
@click.option(
    "--robust",
    is_flag=True,
    help="Also optimise over --dist (common draws): the unfavourable percentile of each objective and "
    "constraint; nominal and robust fronts side by side.",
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
@click.option(
    "--robust-percentile",
    type=float,
    default=95.0,
    show_default=True,
    help="P [%, 50 to < 100]: the P-th percentile of a_w and mass, the (100 - P)-th of the bending frequency.",
)
@click.option("--out", "out", required=True, type=click.Path(file_okay=False), help="Output folder.")
@quiet_option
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
    constraints,
    criteria,
    population,
    generations,
    seed,
    scheduler,
    robust,
    dists,
    robust_samples,
    robust_percentile,
    out,
    quiet,
):
    """Pareto front of ride comfort against the bars' mass (NSGA-II, each generation one batch).

    Default fidelity: the converged finite-element model (through the reduced model), e.g.

        antibend design --vary bars.length=4:9 --vary bars.diameter=0.08:0.25
        --track ore-low --speeds 80:200:7 --out D
    """
    from antibend.design import parse_speeds, parse_vary
    from antibend.design import run as design_run
    from antibend.output.design import write
    from antibend.output.files import check_output_folder, staged_folder

    check_output_folder(out, "--out")
    variables = [parse_vary(v, "--vary") for v in varies]
    speeds_kmh = parse_speeds(speeds, "--speeds")
    if scheduler is not None:
        require("distributed", "--scheduler", "sweep")
    require("pymoo", "antibend design", "design")
    distributions = _checked_distributions(robust, dists, vehicle)
    stages = StageProgress(quiet)

    def progress(what, g, n):  # one bar per optimisation, a flushed line per generation into a log
        stages.bar(what, what, generations, unit="generation").update(1, f"generation {g} of {n}")

    with stages:
        study = as_option(
            OPTIONS,
            design_run,
            vehicle,
            variables,
            population=population,
            generations=generations,
            seed=seed,
            scheduler=scheduler,
            distributions=distributions,
            samples=robust_samples,
            percentile=robust_percentile,
            progress=progress,
            objectives=tuple(objectives) or ("comfort", "mass"),
            track=track,
            speeds_kmh=speeds_kmh,
            position=position,
            weighting=weighting,
            min_bending_hz=min_bending,
            octave_rule=octave_rule,
            bars=bars,
            model=model,
            **_strength(constraints, criteria),
        )
    with staged_folder(out, "--out") as stage:
        write(study, stage)
    d = study.problem.describe()
    click.echo(f"{d['vehicle']}, {d['model']}; {d['track']}; {d['weighting']}")
    for name, r in (("", study.run), ("robust: ", study.robust_run)):
        if r is None:
            continue
        if r.feasible_found:
            click.echo(f"{name}wrote {out}: {len(r.front)} Pareto designs of {len(r.generation)} evaluated")
        else:
            click.echo(
                f"{name}no design within the bounds meets the constraints; wrote {out}: "
                f"the {len(r.front)} least-violating designs with their margins"
            )


#: The command-line option of each argument of the design problem and the optimiser.
OPTIONS = {
    "variables": "--vary",
    "objectives": "--objective",
    "track": "--track",
    "weighting": "--weighting",
    "position": "--position",
    "bars": "--bars",
    "min_bending_hz": "--min-bending-frequency",
    "octave_rule": "--octave-rule",
    "constraints": "--constraint",
    "criteria": "--criterion",
    "population": "--population",
    "generations": "--generations",
    "scheduler": "--scheduler",
    "distributions": "--dist",
    "samples": "--robust-samples",
    "percentile": "--robust-percentile",
}


def _strength(constraints, criteria) -> dict:
    """``constraints`` (None: the default) and ``criteria`` of the design problem from the options."""
    from antibend.parameters.strength import StrengthCriteria, parse_criterion

    out = {}
    if constraints:
        out["constraints"] = () if tuple(constraints) == ("none",) else tuple(constraints)
    if criteria:
        changes = dict(parse_criterion(t) for t in criteria)
        flags = {f: f"--criterion {f}" for f in StrengthCriteria().describe()}
        out["criteria"] = as_option(flags, StrengthCriteria().updated, **changes)
    return out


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


def _checked_distributions(robust: bool, dists, vehicle) -> list:
    """The --dist distributions, none of a key that --set or --config gives."""
    distributions = _robust_distributions(robust, dists)
    check_not_set(vehicle, distributions)
    return distributions
