"""Options shared by the commands: parameters, bars variant and fidelity."""

from __future__ import annotations

import functools

import click

from antibend.model.arrangements import BARS_VARIANTS, FIDELITIES, ModelChoice
from antibend.parameters import ParameterError, Vehicle
from antibend.parameters.config import apply_overrides, load_vehicle
from antibend.parameters.presets import PRESETS, get_preset

__all__ = ["bars_option", "cli", "fidelity_options", "parameter_options"]


@click.group(context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(package_name="antibend")
def cli():
    """Vertical dynamics of railway carbodies with anti-bending bars."""


def _load(preset: str, config, overrides) -> Vehicle:
    vehicle = get_preset(preset)
    if config is not None:
        vehicle = load_vehicle(config, base=vehicle)
    return apply_overrides(vehicle, overrides)


def parameter_options(func):
    """Add ``--preset``, ``--config`` and ``--set``; pass ``vehicle`` to the command.

    Parameters
    ----------
    func : callable
        The click command function.
    """

    @click.option(
        "--preset",
        default="apostol-mazilu-dumitriu",
        show_default=True,
        help=f"Built-in parameter set ({', '.join(PRESETS)}).",
    )
    @click.option(
        "--config", "config", type=click.Path(dir_okay=False), help="TOML parameter file (on top of the preset)."
    )
    @click.option(
        "--set",
        "overrides",
        multiple=True,
        metavar="SECTION.KEY=VALUE",
        help="Override one parameter (SI units; repeatable), e.g. fastening.vertical_stiffness=1e6.",
    )
    @functools.wraps(func)
    def wrapper(*args, preset, config, overrides, **kwargs):
        return func(*args, vehicle=_load(preset, config, overrides), **kwargs)

    return wrapper


def bars_option(func):
    """Add ``--bars``; pass ``bars`` to the command.

    Parameters
    ----------
    func : callable
        The click command function.
    """
    return click.option(
        "--bars",
        type=click.Choice(BARS_VARIANTS),
        default="beam",
        show_default=True,
        help="Bars variant: none, massless axial springs, or beams on elastic fastenings.",
    )(func)


def fidelity_options(func):
    """Add ``--fidelity``, ``--modes``, ``--elements``; pass ``model`` (a ModelChoice).

    Parameters
    ----------
    func : callable
        The click command function.
    """

    @click.option(
        "--fidelity",
        type=click.Choice(FIDELITIES),
        default="paper",
        show_default=True,
        help="Beam model: the article's one mode, N modes, or finite elements.",
    )
    @click.option("--modes", type=int, default=6, show_default=True, help="Bending modes per beam (--fidelity modal).")
    @click.option(
        "--elements", type=int, default=None, help="Carbody elements (--fidelity fe; default mesh converged)."
    )
    @functools.wraps(func)
    def wrapper(*args, fidelity, modes, elements, **kwargs):
        if modes < 1:
            raise ParameterError("--modes", modes, "must be a whole number >= 1")
        if elements is not None and elements < 2:
            raise ParameterError("--elements", elements, "must be a whole number >= 2")
        model = ModelChoice(fidelity, modes if fidelity == "modal" else 1, elements if fidelity == "fe" else None)
        return func(*args, model=model, **kwargs)

    return wrapper
