"""The commands ``modes``, ``frf``, ``reproduce`` and ``params``."""

from __future__ import annotations

import json
import math
import time
from dataclasses import replace

import click
import numpy as np

from antibend.analysis.frf import frequency_response
from antibend.analysis.modes import natural_modes
from antibend.model.bodies import Point
from antibend.output.files import atomic_write, check_output_folder, ensure_writable_file, staged_folder
from antibend.parameters import ParameterError, parameter_keys

from .common import bars_option, cli, fidelity_options, parameter_options

__all__ = ["frf", "modes", "params", "reproduce"]


@cli.command()
@parameter_options
@bars_option
@fidelity_options
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@click.option("--undamped", is_flag=True, help="Drop all damping.")
def modes(vehicle, bars, model, as_json, undamped):
    """Natural frequencies, damping ratios and mode labels."""
    system = model.build(vehicle, bars, damped=not undamped)
    result = natural_modes(system)
    if as_json:
        doc = {
            "vehicle": vehicle.name,
            "bars": bars,
            "fidelity": model.fidelity,
            "model": model.description,
            "damped": not undamped,
            "modes": result.records(),
        }
        click.echo(json.dumps(doc, indent=2))
    else:
        click.echo(f"{vehicle.name}: bars={bars}, {model.description}")
        click.echo(result.table())


def _parse_point(system, text: str) -> Point:
    named = system.points
    if text in named:
        return named[text]
    body_name, sep, x = text.partition(":")
    bodies = {b.name: b for b in system.free_bodies}
    if not sep or body_name not in bodies:
        allowed = ", ".join([*named, *(f"{b}:X" for b in bodies)])
        raise ParameterError("--point", text, f"must be one of {allowed} (X in m from the body's left end)")
    body = bodies[body_name]
    try:
        xv = float(x)
    except ValueError:
        raise ParameterError("--point", text, f"position must be a number of metres, 0 to {body.length:g}") from None
    if not 0 <= xv <= body.length:
        raise ParameterError("--point", text, f"position must lie on the {body_name}, 0 to {body.length:g} m")
    return body.at(xv)


def _parse_excitation(text: str):
    if text in ("symmetric", "antisymmetric"):
        return text
    try:
        values = [complex(v.replace(" ", "")) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 2:
        raise ParameterError("--excitation", text, "must be symmetric, antisymmetric or two amplitudes A,B")
    return values


@cli.command()
@parameter_options
@bars_option
@fidelity_options
@click.option(
    "--point", "points", multiple=True, help="Output point: 'carbody centre', 'bars middle' or BODY:X [m]. Repeatable."
)
@click.option("--f-min", type=float, default=0.1, show_default=True, help="Lowest frequency [Hz].")
@click.option("--f-max", type=float, default=100.0, show_default=True, help="Highest frequency [Hz].")
@click.option("--n", "n_points", type=int, default=2000, show_default=True, help="Number of frequencies.")
@click.option(
    "--spacing", type=click.Choice(["log", "linear"]), default="log", show_default=True, help="Frequency spacing."
)
@click.option(
    "--excitation", default="symmetric", show_default=True, help="symmetric, antisymmetric or A,B (bogie 1, bogie 2)."
)
@click.option(
    "--quantity",
    type=click.Choice(["displacement", "acceleration"]),
    default="displacement",
    show_default=True,
    help="Displacement [m/m] or acceleration [(m/s²)/m] per unit bogie displacement.",
)
@click.option("--undamped", is_flag=True, help="Drop all damping.")
@click.option("--out", "out", type=click.Path(dir_okay=False), required=True, help="CSV file to write.")
@click.option("--png", type=click.Path(dir_okay=False), help="Also plot |H| to this PNG.")
def frf(vehicle, bars, model, points, f_min, f_max, n_points, spacing, excitation, quantity, undamped, out, png):
    """Frequency response at chosen points, to CSV (and optionally PNG)."""
    if not (math.isfinite(f_min) and math.isfinite(f_max) and f_min >= 0):
        raise ParameterError("--f-min/--f-max", (f_min, f_max), "must be finite and >= 0")
    if not f_min < f_max:
        raise ParameterError(
            "--f-min/--f-max", (f_min, f_max), "the range must not be empty or reversed (f_min < f_max)"
        )
    if spacing == "log" and f_min <= 0:
        raise ParameterError("--f-min", f_min, "must be > 0 with --spacing log")
    if n_points < 2:
        raise ParameterError("--n", n_points, "must be a whole number >= 2")
    system = model.build(vehicle, bars, damped=not undamped)
    pts = [_parse_point(system, p) for p in (points or ["carbody centre"])]
    names = list(points) if points else ["carbody centre"]
    f = np.geomspace(f_min, f_max, n_points) if spacing == "log" else np.linspace(f_min, f_max, n_points)
    for key, target in (("--out", out), ("--png", png)):
        if target:
            ensure_writable_file(target, key)
    result = frequency_response(system, f, pts, _parse_excitation(excitation), quantity)
    result = replace(result, outputs=tuple(names))  # as the user typed them
    df = result.to_pandas()
    atomic_write(out, df.to_csv(float_format="%.12g"))
    if png:
        from matplotlib.figure import Figure

        from antibend.output.plots import save_png

        fig = Figure(figsize=(7, 4), layout="constrained")
        ax = fig.subplots()
        result.plot(ax)
        ax.set_title(f"{vehicle.name}: bars={bars}, {model.fidelity}, {result.excitation}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        save_png(fig, png)
    click.echo(f"wrote {out}" + (f" and {png}" if png else ""))


@cli.command()
@parameter_options
@fidelity_options
@click.option(
    "--out", "out", type=click.Path(file_okay=False), default="reproduce", show_default=True, help="Output folder."
)
def reproduce(vehicle, model, out):
    """Run every study of the article and write figures, tables and report.md."""
    from antibend.output.report import reproduce as run

    check_output_folder(out)
    start = time.perf_counter()
    with staged_folder(out) as folder:
        run(vehicle, folder, model, progress=lambda m: click.echo(f"  {m}", err=True))
    click.echo(f"wrote {out}/report.md and the figures in {time.perf_counter() - start:.1f} s")


@cli.command()
@parameter_options
@click.option("--save", type=click.Path(dir_okay=False), help="Write the parameters as a TOML file.")
def params(vehicle, save):
    """List every parameter key with its unit and value (or save them as TOML)."""
    if save:
        from antibend.output.files import save_vehicle

        ensure_writable_file(save, "--save")
        save_vehicle(vehicle, save)
        click.echo(f"wrote {save}")
        return
    for key, info in parameter_keys().items():
        section, name = key.split(".")
        value = getattr(getattr(vehicle, section), name)
        click.echo(f"{key:<32} {'' if value is None else f'{value:.6g}':>12} {info['unit']:<8} {info['doc']}")
