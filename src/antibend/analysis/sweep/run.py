"""Running a sweep: chunks on threads or a dask cluster, and the labelled result."""

from __future__ import annotations

import contextlib
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from antibend.analysis.character import ModeCharacter, character_codes
from antibend.analysis.identity import STATUSES, Identities
from antibend.analysis.modes import POLE_METHODS
from antibend.analysis.sweep.grid import GridAxis, parse_grid
from antibend.analysis.sweep.plan import _STATE_ENTRIES, DEFAULT_CHUNK, SweepPlan, plan_sweep
from antibend.analysis.sweep.solve import Stages, evaluate_chunk
from antibend.analysis.sweep.store import ArrayStore
from antibend.model.arrangements import ModelChoice
from antibend.parameters import ParameterError, Vehicle, check_choice, check_integer, renamed, require

__all__ = [
    "Stages",
    "SweepResult",
    "add_identity",
    "compact_codes",
    "evaluate_plan",
    "label_codes",
    "run_sweep",
    "sweep",
]


@dataclass(frozen=True, repr=False)
class SweepResult:
    """Results of a sweep over a grid.

    Attributes
    ----------
    axes : tuple of GridAxis
        The grid (dimension names are the keys).
    natural_frequency_hz, damped_frequency_hz, damping_ratio : numpy.ndarray
        (grid shape..., n_modes), modes ascending in undamped frequency [Hz, Hz, -].
    mode_label : numpy.ndarray
        Index into ``labels`` of each mode's label (grid shape..., n_modes).
    labels : tuple of str
        Mode labels (:mod:`antibend.analysis.character`: ``"carbody bending"``, or for a
        mixed mode ``"carbody bending + bars bounce"``), unique within a design.
    carbody_bending_share : numpy.ndarray
        Kinetic-energy share of the carbody's first bending shape in each mode (grid shape...,
        n_modes) [-].
    mixed : numpy.ndarray
        True where no character holds more than half of a mode's kinetic energy (grid shape...,
        n_modes).
    peak_frequency_hz : numpy.ndarray
        Frequency of the carbody-centre FRF peak of the carbody bending mode (the mode holding
        the largest carbody-bending share, :mod:`antibend.analysis.identity`) (grid shape)
        [Hz]; NaN where there is none.
    peak_magnitude : numpy.ndarray
        ``|H_c(l_c/2)|`` at that peak [m/m] (inf without damping).
    attrs : dict
        Description of the model.
    identity : Identities or None
        The carbody bending, the bars' bounce and the bars' flexure of every design (grid
        shape), each with its share and, where mixed, the second candidate — over every mode
        of the design, not only the ``n_modes`` reported.
    """

    axes: tuple[GridAxis, ...]
    natural_frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    mode_label: np.ndarray
    labels: tuple[str, ...]
    peak_frequency_hz: np.ndarray
    peak_magnitude: np.ndarray
    carbody_bending_share: np.ndarray | None = None
    mixed: np.ndarray | None = None
    attrs: dict = field(default_factory=dict)
    identity: Identities | None = None

    def __repr__(self) -> str:
        shape = " × ".join(str(a.size) for a in self.axes)
        keys = ", ".join(a.key for a in self.axes)
        return f"SweepResult({shape} designs over {keys}: {self.natural_frequency_hz.shape[-1]} modes each)"

    def to_xarray(self):
        """An :class:`xarray.Dataset` with the grid keys as dimensions and a ``mode`` dimension.

        Returns
        -------
        xarray.Dataset
            Over (grid keys..., ``mode``, 1-based): ``natural_frequency_hz``,
            ``damped_frequency_hz`` [Hz], ``damping_ratio``, ``mode_label`` (flags: the
            labels), ``carbody_bending_share`` [-] and ``mixed`` (0/1); over the grid keys:
            ``peak_frequency_hz`` [Hz], ``peak_magnitude`` [m/m] and, with an
            :attr:`identity`, its variables (:func:`add_identity`); ``attrs`` a copy of
            :attr:`attrs`.
        """
        import xarray as xr

        dims = [a.key for a in self.axes]
        coords = {a.key: a.values for a in self.axes}
        coords["mode"] = np.arange(1, self.natural_frequency_hz.shape[-1] + 1)
        md = [*dims, "mode"]
        flags = " ".join(lab.replace(" ", "_") for lab in self.labels)
        data = {
            "natural_frequency_hz": (md, self.natural_frequency_hz, {"units": "Hz", "long_name": "undamped"}),
            "damped_frequency_hz": (md, self.damped_frequency_hz, {"units": "Hz"}),
            "damping_ratio": (md, self.damping_ratio, {"units": "1"}),
            "mode_label": (
                md,
                self.mode_label,
                {"flag_values": np.arange(len(self.labels), dtype=np.int16), "flag_meanings": flags},
            ),
            "carbody_bending_share": (
                md,
                self.carbody_bending_share,
                {"units": "1", "long_name": "kinetic-energy share of carbody bending"},
            ),
            "mixed": (
                md,
                None if self.mixed is None else np.asarray(self.mixed).astype(np.int8),
                {"long_name": "no character above one half"},
            ),
            "peak_frequency_hz": (
                dims,
                self.peak_frequency_hz,
                {"units": "Hz", "long_name": "carbody bending peak"},
            ),
            "peak_magnitude": (
                dims,
                self.peak_magnitude,
                {"units": "m/m", "long_name": "|H_c(l_c/2)| at the peak"},
            ),
        }
        ds = xr.Dataset(
            {name: var for name, var in data.items() if var[1] is not None},  # a result made without characters
            coords=coords,
            attrs=dict(self.attrs),
        )
        if self.identity is not None:
            add_identity(ds, self.identity, dims)
        return ds

    def label_of(self, index) -> np.ndarray:
        """The mode labels as strings, for ``mode_label[index]``.

        Parameters
        ----------
        index : int, tuple or slice
            Index into :attr:`mode_label` (grid indices, then mode).

        Returns
        -------
        numpy.ndarray
            The labels (object array of str), of the shape of ``mode_label[index]``.
        """
        return np.asarray(self.labels, dtype=object)[self.mode_label[index]]


def add_identity(ds, identity: Identities, dims) -> None:
    """Add the variables of ``identity`` to the dataset ``ds`` over the dimensions ``dims``.

    Per quantity ``q`` (``carbody_bending``, ``bars_bounce``, ``bars_flexure``): ``q_frequency_hz``,
    ``q_mode_share`` (the share the identified mode holds), ``q_status`` (flags ``pure mixed none``), ``q_mode`` (1-based, 0 if none) and,
    where mixed, ``q_other_frequency_hz`` and ``q_other_share``; the carbody bending's other
    candidate's peak as ``other_peak_frequency_hz``.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset to extend.
    identity : Identities
        With the leading shape of ``dims``.
    dims : sequence of str
        Dimension names of the designs.
    """
    dims = list(dims)
    for ident in identity:
        q = ident.quantity.replace(" ", "_")
        mixed = np.asarray(ident.mixed)
        about = f"mode holding the largest {ident.quantity} share"
        ds[f"{q}_frequency_hz"] = (dims, np.asarray(ident.frequency_hz), {"units": "Hz", "long_name": about})
        ds[f"{q}_mode_share"] = (dims, np.asarray(ident.share), {"units": "1", "long_name": f"share of the {about}"})
        ds[f"{q}_status"] = (
            dims,
            ident.code,
            {"flag_values": np.arange(len(STATUSES), dtype=np.int8), "flag_meanings": " ".join(STATUSES)},
        )
        ds[f"{q}_mode"] = (dims, (np.asarray(ident.mode) + 1).astype(np.int32), {"long_name": "1-based, 0: none"})
        ds[f"{q}_other_frequency_hz"] = (
            dims,
            np.where(mixed, ident.other_frequency_hz, np.nan),
            {"units": "Hz", "long_name": "second candidate where mixed"},
        )
        ds[f"{q}_other_share"] = (dims, np.where(mixed, ident.other_share, np.nan), {"units": "1"})
    bend = identity.carbody_bending
    ds["other_peak_frequency_hz"] = (
        dims,
        np.where(np.asarray(bend.mixed), bend.other_peak_frequency_hz, np.nan),
        {"units": "Hz", "long_name": "carbody bending peak of the second candidate where mixed"},
    )


def _label_dtype(n_labels: int):
    """The narrowest integer type of the label codes: int16, or int32 for 2**15 labels or more."""
    return np.int16 if n_labels < 2**15 else np.int32


def label_codes(primary, secondary, mixed, names) -> tuple[np.ndarray, tuple[str, ...]]:
    """Compact label indices and the labels that occur, from the character indices of modes.

    The labels are those of :func:`antibend.analysis.character.character_labels`.

    Parameters
    ----------
    primary, secondary : numpy.ndarray of int
        Index into ``names`` of each mode's leading and second character.
    mixed : numpy.ndarray of bool
        Whether each mode is mixed (labelled ``primary + secondary``).
    names : sequence of str
        The character names.

    Returns
    -------
    codes : numpy.ndarray
        Index into ``labels`` of each mode's label (int16, or int32 for 2**15 labels or
        more), of the shape of ``primary``.
    labels : tuple of str
        The labels that occur, a character name or ``"primary + secondary"`` for a mixed
        mode, in the order of their codes.
    """
    kind = ModeCharacter(np.asarray(primary), np.asarray(secondary), np.asarray(mixed))
    return compact_codes(character_codes(kind, len(names)), names)


def compact_codes(code, names) -> tuple[np.ndarray, tuple[str, ...]]:
    """:func:`label_codes` from the modes' :func:`~antibend.analysis.character.character_codes`.

    Parameters
    ----------
    code : numpy.ndarray of int
        Each mode's character code, in ``[0, n + n²)`` for ``n`` names.
    names : sequence of str
        The character names.

    Returns
    -------
    codes : numpy.ndarray
        Index into ``labels`` of each mode's label (int16, or int32 for 2**15 labels or
        more), of the shape of ``code``.
    labels : tuple of str
        The labels that occur, in the order of their codes.
    """
    code = np.asarray(code)
    v = len(names)
    if code.size and v + v * v <= max(2**16, code.size):
        # The codes lie in [0, v + v²): which occur, and their ranks, by counting (no sort).
        present = np.bincount(code.ravel(), minlength=v + v * v) > 0
        uniq = np.flatnonzero(present)
        inverse = (np.cumsum(present) - 1).astype(_label_dtype(len(uniq)))[code]
    else:
        uniq, inverse = np.unique(code, return_inverse=True)
        inverse = inverse.reshape(code.shape).astype(_label_dtype(len(uniq)))
    labels = tuple(names[c] if c < v else f"{names[(c - v) // v]} + {names[(c - v) % v]}" for c in uniq.tolist())
    return inverse, labels


def evaluate_plan(
    plan: SweepPlan,
    *,
    chunk: int = DEFAULT_CHUNK,
    scheduler: str | None = None,
    progress=None,
    workers: int | None = None,
    detail: bool = False,
    pole_method: str = "auto",
    stages: Stages | None = None,
) -> dict[str, np.ndarray]:
    """Every design of ``plan`` through :func:`~antibend.analysis.sweep.solve.evaluate_chunk`, in grid order.

    Locally the chunks run on ``workers`` threads (default: one per core); with
    ``scheduler`` on that dask.distributed cluster.  Returns each field of
    :func:`~antibend.analysis.sweep.solve.evaluate_chunk` (``detail`` included) with the grid's
    shape in front of its own.

    Parameters
    ----------
    plan : SweepPlan
        The sweep.
    chunk : int
        Designs per task (capped so the work arrays stay bounded).
    scheduler : str, optional
        Address of a dask.distributed scheduler (default: local threads).
    progress : callable, optional
        Called with the number of designs just finished.
    workers : int, optional
        Local threads (default one per core).
    detail : bool
        Passed to :func:`~antibend.analysis.sweep.solve.evaluate_chunk`.
    pole_method : {"auto", "newton", "eig"}
        How the damped poles are found (:func:`antibend.analysis.modes.mode_poles`).
    stages : Stages, optional
        Collects the time of each stage of the local chunks, and of storing their results.

    Returns
    -------
    dict of str to numpy.ndarray
        The fields of :func:`~antibend.analysis.sweep.solve.evaluate_chunk`, each of shape
        (grid shape..., its own trailing shape), in the order of ``plan.axes``.

    Raises
    ------
    ParameterError
        An unknown ``pole_method``, or no dask scheduler answering at ``scheduler``.
    """
    check_choice("pole_method", pole_method, POLE_METHODS)
    stage = (lambda name: contextlib.nullcontext()) if stages is None else stages
    # Bound the work arrays: ~_STATE_ENTRIES state-matrix entries per chunk (a few hundred MB in all).
    chunk = max(1, min(chunk, _STATE_ENTRIES // (2 * plan.n_dof) ** 2))
    tasks = plan.tasks(chunk)
    n_scal = plan.n_scaling_designs
    n_shape = len(plan.parts)
    flat = ArrayStore((n_shape, n_scal))

    def store(task, res):
        """Copy a chunk's results into the grid's arrays (disjoint slices: safe from worker threads)."""
        g, a, b = task
        with stage("storing results"):
            flat.put((g, slice(a, b)), res)

    def evaluate(task):
        store(task, evaluate_chunk(plan, task, detail, pole_method, stages))
        return task

    if scheduler is None:
        # numpy's stacked LAPACK calls release the GIL: chunks run on ``workers`` threads.
        workers = max(1, min(workers or os.cpu_count() or 1, len(tasks)))
        if workers == 1:
            for task in tasks:
                evaluate(task)
                if progress is not None:
                    progress(task[2] - task[1])
        else:
            from threadpoolctl import threadpool_limits

            # The chunks are the parallelism: BLAS threads inside each would only oversubscribe.
            # Each worker stores its own chunk; progress is reported here, on the calling thread.
            with threadpool_limits(1), ThreadPoolExecutor(workers) as pool:
                for _, a, b in pool.map(evaluate, tasks):
                    if progress is not None:
                        progress(b - a)
    else:
        distributed = require("distributed", "scheduler", "sweep")
        Client, as_completed = distributed.Client, distributed.as_completed
        try:
            client = Client(scheduler, timeout="4s")
        except (OSError, TimeoutError, ValueError) as err:
            raise ParameterError("scheduler", scheduler, f"no dask scheduler answers there ({err})") from None
        with client:
            shared = client.scatter(plan, broadcast=True)
            futures = {client.submit(evaluate_chunk, shared, t, detail, pole_method, pure=False): t for t in tasks}
            for fut in as_completed(futures):
                store(futures[fut], fut.result())
                if progress is not None:
                    progress(futures[fut][2] - futures[fut][1])
    # (shape combos, scaling designs) -> grid order
    shape_sizes = [plan.axes[i].size for i in plan.shape_axes]
    scal_sizes = [plan.axes[i].size for i in plan.scaling_axes]
    order = list(plan.shape_axes) + list(plan.scaling_axes)
    perm = np.argsort(order)

    def to_grid(arr):
        extra = arr.shape[2:]
        arr = arr.reshape(*shape_sizes, *scal_sizes, *extra)
        return np.transpose(arr, [*perm, *range(len(order), len(order) + len(extra))])

    with stage("storing results"):
        return {name: to_grid(arr) for name, arr in flat.items()}


def run_sweep(
    plan: SweepPlan,
    *,
    chunk: int = DEFAULT_CHUNK,
    scheduler: str | None = None,
    progress=None,
    workers: int | None = None,
    pole_method: str = "auto",
    stages: Stages | None = None,
) -> SweepResult:
    """Evaluate every design of ``plan``, locally or on the dask.distributed cluster at ``scheduler``.

    Locally the chunks run on ``workers`` threads (default: one per core).

    ``progress`` is a callable taking the number of designs just finished (e.g. a
    tqdm bar's ``update``), or None.

    Parameters
    ----------
    plan : SweepPlan
        The planned sweep (:func:`antibend.analysis.sweep.plan.plan_sweep`).
    chunk : int
        Designs per batched solve [-].
    scheduler : str, optional
        Address of a running dask.distributed scheduler; None runs here.
    progress : callable, optional
        Called with the number of designs finished after each chunk.
    workers : int, optional
        Threads for local chunks (default: one per core).
    pole_method : {"auto", "newton", "eig"}
        How the damped poles are found (:func:`antibend.analysis.modes.mode_poles`; the same
        poles to rounding).
    stages : Stages, optional
        Collects the time of each stage (the chunks' stages, storing, labels).

    Returns
    -------
    SweepResult
        The modes, labels, carbody bending peak and identities of every design, over the
        plan's grid; ``attrs`` the plan's description.
    """
    chunk = check_integer("chunk", chunk, low=1)
    res = evaluate_plan(
        plan,
        chunk=chunk,
        scheduler=scheduler,
        progress=progress,
        workers=workers,
        pole_method=pole_method,
        stages=stages,
    )
    with contextlib.nullcontext() if stages is None else stages("labels"):
        codes, labels = compact_codes(res["mode_code"], plan.labels)
    return SweepResult(
        axes=plan.axes,
        natural_frequency_hz=res["natural_frequency_hz"],
        damped_frequency_hz=res["damped_frequency_hz"],
        damping_ratio=res["damping_ratio"],
        mode_label=codes,
        labels=labels,
        peak_frequency_hz=res["peak_frequency_hz"],
        peak_magnitude=res["peak_magnitude"],
        carbody_bending_share=res["carbody_bending_share"],
        mixed=res["mode_mixed"],
        attrs=dict(plan.description),
        identity=Identities.unstack(res),
    )


def sweep(
    vehicle: Vehicle,
    axes,
    bars: str = "beam",
    model: ModelChoice | None = None,
    *,
    damped: bool = True,
    n_modes: int | None = None,
    chunk: int = DEFAULT_CHUNK,
    scheduler: str | None = None,
    progress=None,
    workers: int | None = None,
) -> SweepResult:
    """Natural frequencies, damping ratios, labels and the carbody bending peak over a grid.

    Parameters
    ----------
    vehicle : Vehicle
        Base design.
    axes : sequence of GridAxis or str
        Grid axes (``KEY=START:STOP:N[:log]`` strings are parsed).
    bars : {"none", "spring", "beam"}
        Bars variant.
    model : ModelChoice, optional
        Beam model (None: the article's, ``ModelChoice("paper")``); ``fe`` uses the
        reduced-order model of :mod:`antibend.model.reduction`.
    damped : bool
        Keep damping.
    n_modes : int, optional
        Lowest modes to report.
    chunk : int
        Designs per batched solve.
    scheduler : str, optional
        Address of a running dask.distributed scheduler; None runs here.
    progress : callable, optional
        Called with the number of designs finished after each chunk.
    workers : int, optional
        Threads for local chunks (default: one per core).

    Returns
    -------
    SweepResult
    """
    chunk = check_integer("chunk", chunk, low=1)
    try:
        axes = [parse_grid(a) if isinstance(a, str) else a for a in axes]
        plan = plan_sweep(vehicle, axes, bars, model, damped=damped, n_modes=n_modes)
        return run_sweep(plan, chunk=chunk, scheduler=scheduler, progress=progress, workers=workers)
    except ParameterError as err:  # the parser's text and the plan are this function's axes
        raise renamed(err, {"text": "axes", "plan": "axes"}) from None
