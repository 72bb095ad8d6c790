"""Options shared by the commands: parameters, bars variant and fidelity; validated option types;
the command group; progress and warnings on stderr.

Every command validates all of its options, output paths included, before it computes
(see docs/reliability.md): numbers through :class:`Number` and :class:`Whole` (one-line
errors naming the option), output files through :func:`check_outputs`.

The commands are registered in one place, :data:`COMMANDS` (name → module of
``antibend.cli``); a module is imported only when its command runs or shows its help, and
no module of ``antibend.cli`` imports scipy, matplotlib or the numeric layers at import time,
so that ``antibend --help`` answers at once (tests/test_cli.py checks it).
"""

from __future__ import annotations

import functools
import importlib
import sys
import time

import click

from antibend.output.files import check_distinct_outputs, check_output_file, check_output_folder
from antibend.parameters import ParameterError, Vehicle, as_argument, check_integer, check_number
from antibend.parameters.choices import BARS_VARIANTS, DEFAULT_FIDELITY, FIDELITIES, MAX_MODES
from antibend.parameters.config import apply_overrides, load_vehicle
from antibend.parameters.presets import PRESETS, get_preset

__all__ = [
    "COMMANDS",
    "CommandFailed",
    "Number",
    "Progress",
    "StageProgress",
    "Whole",
    "as_option",
    "check_not_set",
    "bars_option",
    "check_outputs",
    "cli",
    "fidelity_options",
    "option_name",
    "parameter_options",
    "quiet_option",
    "report_warnings",
]

#: Every command of ``antibend``: its name and the module of :mod:`antibend.cli` that defines
#: it (with ``@cli.command()``).  A new command is one line here.
COMMANDS = {
    "calibrate": "calibrate",
    "comfort": "comfort",
    "convergence": "convergence",
    "design": "design",
    "explore": "explore",
    "frf": "core",
    "modes": "core",
    "params": "core",
    "remedies": "remedies",
    "reproduce": "core",
    "strength": "strength",
    "sweep": "sweep",
    "uncertainty": "uncertainty",
}


class CommandFailed(Exception):
    """A command ran but its result fails a check the user set: ``message`` on one line, exit ``status``.

    Unlike a :class:`~antibend.parameters.ParameterError` (bad input, status 2, nothing written),
    the command has done its work and written its outputs; the status says that the result
    does not pass (``calibrate``: a rejected fit, status 3).

    Parameters
    ----------
    status : int
        Exit status (> 2).
    message : str
        The line printed on stderr.
    """

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status


def check_not_set(vehicle: Vehicle, distributions) -> None:
    """Refuse a ``--dist`` of a key that ``--set`` or ``--config`` also gives (one of them would be dropped).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle of ``--preset``/``--config``/``--set``.
    distributions : sequence of Distribution
        The parsed ``--dist`` options.
    """
    from antibend.parameters import vehicle_changes

    changed = vehicle_changes(vehicle)
    for d in distributions:
        if d.key in changed:
            raise ParameterError(
                "--dist",
                f"{d.key}={d.text}",
                f"{d.key} is also set to {changed[d.key][0]!r} by --set or --config; a key with a "
                "distribution takes its values from it: give one of the two",
            )


def option_name(param) -> str:
    """The flag of a click parameter as the user types it (``--f-max``), for error messages.

    Parameters
    ----------
    param : click.Parameter or None
        The parameter; its longest flag is the name (its ``name``, or ``"value"``, without flags).

    Returns
    -------
    str
        The flag.
    """
    opts = getattr(param, "opts", None) or [getattr(param, "name", "value")]
    return max(opts, key=len)


class Number(click.ParamType):
    """A real number option checked by :func:`antibend.parameters.check_number`: nan, inf and text refused.

    Parameters
    ----------
    low, high : float, optional
        Inclusive bounds, in ``unit`` (``low_open``: ``low < x``); None: unbounded.
    low_open : bool
        Exclude ``low`` itself (``low < x``).
    unit : str
        Unit shown in the error.
    """

    name = "number"

    def __init__(self, low=None, high=None, *, low_open=False, unit=""):
        self.low, self.high, self.low_open, self.unit = low, high, low_open, unit

    def convert(self, value, param, ctx):
        """The option's value as a float, checked by :func:`antibend.parameters.check_number`.

        Parameters
        ----------
        value : object
            The option's value: text from the command line, or a default already converted.
        param : click.Parameter or None
            The option, whose flag names the error.
        ctx : click.Context or None
            The click context (unused).

        Returns
        -------
        float
            The checked value.
        """
        if isinstance(value, float):
            text = value
        else:
            try:
                text = float(str(value).strip())
            except ValueError:
                text = str(value)
        return check_number(
            option_name(param), text, low=self.low, high=self.high, low_open=self.low_open, unit=self.unit
        )


class Whole(click.ParamType):
    """A whole-number option (``1e6`` accepted as 1000000) in ``[low, high]``.

    Parameters
    ----------
    low : int, optional
        Least allowed value (inclusive); None: unbounded below.
    high : int, optional
        Greatest allowed value (inclusive); None: unbounded above.
    """

    name = "integer"

    def __init__(self, low=None, high=None):
        self.low, self.high = low, high

    def convert(self, value, param, ctx):
        """The option's value as an int, checked by :func:`antibend.parameters.check_integer`.

        Parameters
        ----------
        value : object
            The option's value: text from the command line, or a default already converted.
        param : click.Parameter or None
            The option, whose flag names the error.
        ctx : click.Context or None
            The click context (unused).

        Returns
        -------
        int
            The checked value.
        """
        if not isinstance(value, int):
            text = str(value).strip()
            try:
                value = int(text)
            except ValueError:
                try:
                    value = float(text)
                except ValueError:
                    value = text
        return check_integer(option_name(param), value, low=self.low, high=self.high)


def check_outputs(files: dict | None = None, folders: dict | None = None, suffixes: dict | None = None) -> None:
    """Check every output path of a command before it computes: writable, regular, all distinct.

    Parameters
    ----------
    files : dict
        Option → output file (None entries skipped).
    folders : dict
        Option → output folder.
    suffixes : dict
        Option → allowed endings of its file name.
    """
    files, folders, suffixes = files or {}, folders or {}, suffixes or {}
    for key, path in files.items():
        if path is not None:
            check_output_file(path, key, suffixes.get(key))
    for key, path in folders.items():
        if path is not None:
            check_output_folder(path, key)
    check_distinct_outputs({**files, **folders})


class LazyGroup(click.Group):
    """A click group whose commands are imported from their modules when first needed (:data:`COMMANDS`)."""

    def list_commands(self, ctx):
        """The names of every command, sorted.

        Parameters
        ----------
        ctx : click.Context
            The group's context.

        Returns
        -------
        list of str
            The command names.
        """
        return sorted(set(COMMANDS) | set(self.commands))

    def get_command(self, ctx, cmd_name):
        """The command ``cmd_name``, its module imported on first use (None: no such command).

        Parameters
        ----------
        ctx : click.Context
            The group's context.
        cmd_name : str
            The command's name.

        Returns
        -------
        click.Command or None
            The command.
        """
        if cmd_name not in self.commands and cmd_name in COMMANDS:
            importlib.import_module(f"{__package__}.{COMMANDS[cmd_name]}")
        return self.commands.get(cmd_name)

    def add_command(self, cmd, name=None):
        """Register ``cmd`` (from its module's ``@cli.command()``); its name must be in :data:`COMMANDS`.

        Parameters
        ----------
        cmd : click.Command
            The command.
        name : str, optional
            Its name (default ``cmd.name``).
        """
        name = name or cmd.name
        if name not in COMMANDS:
            raise RuntimeError(f"command {name!r} is not registered in antibend.cli.common.COMMANDS")
        super().add_command(cmd, name)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(package_name="antibend")
def cli():
    """Vertical dynamics of railway carbodies with anti-bending bars.

    Every command that models the vehicle uses the converged finite-element model unless
    given --fidelity paper (the article's one bending mode per beam) or --fidelity modal.
    """


def _load(preset: str, config, overrides) -> Vehicle:
    vehicle = as_option("--preset", get_preset, preset)
    if config is not None:
        try:
            vehicle = load_vehicle(config, base=vehicle)
        except ParameterError as err:
            if err.key == "config":  # the file itself
                raise ParameterError("--config", err.value, err.allowed) from None
            raise ParameterError(f"--config {config}: {err.key}", err.value, err.allowed) from None
    return as_option({"overrides": "--set"}, apply_overrides, vehicle, overrides)


def parameter_options(func):
    """Add ``--preset``, ``--config`` and ``--set``; pass ``vehicle`` to the command.

    Parameters
    ----------
    func : callable
        The click command function.

    Returns
    -------
    callable
        A wrapper of ``func`` (a decorator's result, not a decorator) with the three options: it
        builds the vehicle from them and calls ``func`` with ``vehicle=`` in their place.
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

    Returns
    -------
    callable
        ``func`` itself with the option attached (``click.option(...)(func)``): used as a
        decorator, ``@bars_option``, not called to make one.
    """
    return click.option(
        "--bars",
        type=click.Choice(BARS_VARIANTS),
        default="beam",
        show_default=True,
        help="Bars variant: none, massless axial springs, or beams on elastic fastenings.",
    )(func)


def fidelity_options(func=None, *, default: str = DEFAULT_FIDELITY):
    """Add ``--fidelity``, ``--modes``, ``--elements``; pass ``model`` (a ModelChoice).

    Used bare (``@fidelity_options``: the converged finite elements by default) or with
    another default fidelity (``@fidelity_options(default="paper")``), which the help then shows.

    Parameters
    ----------
    func : callable, optional
        The click command function.
    default : str
        The fidelity when ``--fidelity`` is not given.

    Returns
    -------
    callable
        With ``func``: a wrapper of it with the three options, calling ``func`` with ``model=``
        in their place.  Without ``func``: a decorator that does this with ``default``.
    """
    if func is None:
        return functools.partial(fidelity_options, default=default)

    @click.option(
        "--fidelity",
        type=click.Choice(FIDELITIES),
        default=default,
        show_default=True,
        help="Beam model: fe, the converged finite elements; paper, the article's one bending mode per "
        "beam; modal, N modes per beam.",
    )
    @click.option(
        "--modes",
        type=Whole(1, MAX_MODES),
        default=6,
        show_default=True,
        help=f"Bending modes per beam (--fidelity modal; at most {MAX_MODES}).",
    )
    @click.option(
        "--elements",
        type=Whole(2),
        default=None,
        help="Carbody elements (--fidelity fe; default mesh converged; limited by memory).",
    )
    @functools.wraps(func)
    def wrapper(*args, fidelity, modes, elements, **kwargs):
        from antibend.model.arrangements import ModelChoice, check_model_size

        check_model_size(fidelity, modes, elements, keys=("--modes", "--elements"))
        model = ModelChoice(fidelity, modes if fidelity == "modal" else 1, elements if fidelity == "fe" else None)
        return func(*args, model=model, **kwargs)

    return wrapper


def as_option(flag, function, *args, **kwargs):
    """``function(*args, **kwargs)``, its :class:`~antibend.parameters.UserError` naming command-line options.

    Library functions name their own arguments (e.g. ``name`` of
    :func:`antibend.ride.track.get_track`); the command line names its options.  The
    arguments after ``function`` are passed to it.

    Parameters
    ----------
    flag : str or dict of str to str
        The option to name for any error, e.g. ``"--track"``; or argument → option
        (``{"axes": "--grid"}``), an error naming another argument left as it is.
    function : callable
        The library function.
    *args, **kwargs
        Its arguments.

    Returns
    -------
    object
        What ``function`` returns.
    """
    return as_argument(flag, function, *args, **kwargs)


def quiet_option(func):
    """Add ``--quiet``: no progress, and the warnings in one summary line; pass ``quiet``.

    Parameters
    ----------
    func : callable
        The click command function.

    Returns
    -------
    callable
        ``func`` itself with the flag attached (``click.option(...)(func)``): used as a
        decorator, ``@quiet_option``, not called to make one.
    """
    return click.option(
        "--quiet", is_flag=True, help="No progress on stderr; warnings as one summary line (each is in the report)."
    )(func)


class Progress:
    """Progress of a long command on stderr: a bar on a terminal, one line per stage otherwise.

    On a terminal it is a tqdm bar (when tqdm is installed); into a pipe or a redirected
    log it writes one flushed line per stage (a new ``message``) and, between stages, at
    most one line every ``interval`` seconds, so that a log shows how far a run is; with
    ``quiet`` it writes nothing.  Use it as a context manager.

    Parameters
    ----------
    command : str
        The command's name, which starts every line.
    total : int, optional
        The number of steps (None: unknown).
    unit : str
        What a step is (``"generation"``, ``"sample"``).
    quiet : bool
        Write nothing.
    interval : float
        Least time between two lines of the same stage, into a pipe [s].
    stream : file, optional
        Where to write (default ``sys.stderr``).
    """

    def __init__(self, command, total=None, *, unit="step", quiet=False, interval=1.0, stream=None):
        self.command, self.total, self.unit, self.quiet, self.interval = command, total, unit, quiet, interval
        self.stream = sys.stderr if stream is None else stream
        self.count, self.message, self.note = 0, None, None
        self._start = self._last = time.perf_counter()
        self._bar = None
        if not quiet and _isatty(self.stream):
            try:
                from tqdm import tqdm
            except ImportError:  # the bar is a convenience; lines are written instead
                tqdm = None
            if tqdm is not None:
                self._bar = tqdm(
                    total=total, desc=command, unit=unit, unit_scale=unit != "step", file=self.stream, leave=False
                )

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def update(self, n: int = 1, message: str | None = None, note: str | None = None) -> None:
        """Advance by ``n`` steps; a new ``message`` starts a stage (always written into a pipe).

        Parameters
        ----------
        n : int
            Steps done since the last call.
        message : str, optional
            What is being done now.
        note : str, optional
            A passing value shown with the progress (e.g. an optimiser's cost); not a new stage.
        """
        self.count += n
        stage = message is not None and message != self.message
        if message is not None:
            self.message = message
        if note is not None:
            self.note = note
        if self.quiet:
            return
        if self._bar is not None:
            if message is not None or note is not None:
                self._bar.set_postfix_str(", ".join(filter(None, (self.message, self.note))), refresh=False)
            self._bar.update(n)
            return
        now = time.perf_counter()
        done = self.total is not None and self.count >= self.total
        if stage or done or now - self._last >= self.interval:
            self._last = now
            self._line()

    def stage(self, message: str) -> None:
        """One step, named ``message`` (a stage of a command whose steps are stages).

        Parameters
        ----------
        message : str
            What the step does.
        """
        self.update(1, message)

    def close(self) -> None:
        """Remove the bar (a terminal) or do nothing more (a pipe)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def _line(self) -> None:
        elapsed = time.perf_counter() - self._start
        if self.total:
            where = f"{self.count}/{self.total} {self.unit}s ({100 * self.count / self.total:.0f} %)"
        else:
            where = f"{self.count} {self.unit}s"
        what = ": " + ", ".join(filter(None, (self.message, self.note))) if self.message or self.note else ""
        print(f"antibend {self.command}: {where}, {elapsed:.1f} s{what}", file=self.stream, flush=True)


class StageProgress:
    """One :class:`Progress` per stage of a command: a stage's bar starts when its first step is
    reported, and the bars before it are closed then.  Use it as a context manager (every bar is
    closed on leaving).

    Parameters
    ----------
    quiet : bool
        Write nothing.
    """

    def __init__(self, quiet=False):
        self.quiet = quiet
        self._bars: dict = {}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def bar(self, stage, command, total=None, *, unit="step") -> Progress:
        """The bar of ``stage``; at its first call ``Progress(command, total, unit=unit)``, the others closed.

        Parameters
        ----------
        stage : hashable
            Which stage.
        command : str
            The new bar's name (:class:`Progress`'s ``command``).
        total : int, optional
            The new bar's number of steps (None: unknown).
        unit : str
            What a step of the new bar is.

        Returns
        -------
        Progress
            The stage's bar, to :meth:`~Progress.update`.
        """
        if stage not in self._bars:
            self.close()
            self._bars[stage] = Progress(command, total, unit=unit, quiet=self.quiet)
        return self._bars[stage]

    def close(self) -> None:
        """Close every bar (:meth:`Progress.close`)."""
        for bar in self._bars.values():
            bar.close()


def _isatty(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # no such method, or a closed stream
        return False


def report_warnings(command: str, messages, quiet: bool, where: str | None = None) -> None:
    """Write a command's warnings to stderr: each once, or with ``quiet`` one summary line.

    A message repeated word for word is written once with its count.

    Parameters
    ----------
    command : str
        The command's name, which starts every line.
    messages : sequence of str
        The warnings, in order.
    quiet : bool
        Write one line counting them (and saying where they are written in full).
    where : str, optional
        The file that holds every warning (named in the summary line).
    """
    counts: dict[str, int] = {}
    for m in messages:
        counts[m] = counts.get(m, 0) + 1
    if not counts:
        return
    if quiet:
        n = sum(counts.values())
        also = f", each in {where}" if where else ""
        click.echo(f"antibend {command}: {n} warning{'s' if n > 1 else ''}{also} (not shown: --quiet)", err=True)
        return
    for m, n in counts.items():
        click.echo(f"antibend {command}: warning: {m}" + (f" (×{n})" if n > 1 else ""), err=True)
