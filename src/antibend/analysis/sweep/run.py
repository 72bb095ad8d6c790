"""Running a sweep: chunks on threads or a dask cluster, and the labelled result."""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from antibend.analysis.sweep.grid import GridAxis, parse_grid
from antibend.analysis.sweep.plan import _STATE_ENTRIES, DEFAULT_CHUNK, SweepPlan, plan_sweep
from antibend.analysis.sweep.solve import evaluate_chunk
from antibend.model.arrangements import ModelChoice
from antibend.parameters import ParameterError, Vehicle, require

__all__ = ["SweepResult", "run_sweep", "sweep"]


@dataclass(frozen=True)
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
        Mode labels.
    peak_frequency_hz : numpy.ndarray
        Frequency of the carbody-centre FRF peak of the carbody bending mode
        (grid shape) [Hz]; NaN where there is none.
    peak_magnitude : numpy.ndarray
        ``|H_c(l_c/2)|`` at that peak [m/m] (inf without damping).
    attrs : dict
        Description of the model.
    """

    axes: tuple[GridAxis, ...]
    natural_frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    mode_label: np.ndarray
    labels: tuple[str, ...]
    peak_frequency_hz: np.ndarray
    peak_magnitude: np.ndarray
    attrs: dict = field(default_factory=dict)

    def to_xarray(self):
        """An :class:`xarray.Dataset` with the grid keys as dimensions and a ``mode`` dimension."""
        import xarray as xr

        dims = [a.key for a in self.axes]
        coords = {a.key: a.values for a in self.axes}
        coords["mode"] = np.arange(1, self.natural_frequency_hz.shape[-1] + 1)
        md = [*dims, "mode"]
        flags = " ".join(lab.replace(" ", "_") for lab in self.labels)
        ds = xr.Dataset(
            {
                "natural_frequency_hz": (md, self.natural_frequency_hz, {"units": "Hz", "long_name": "undamped"}),
                "damped_frequency_hz": (md, self.damped_frequency_hz, {"units": "Hz"}),
                "damping_ratio": (md, self.damping_ratio, {"units": "1"}),
                "mode_label": (
                    md,
                    self.mode_label,
                    {"flag_values": np.arange(len(self.labels), dtype=np.int16), "flag_meanings": flags},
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
            },
            coords=coords,
            attrs=dict(self.attrs),
        )
        return ds

    def label_of(self, index) -> np.ndarray:
        """The mode labels as strings, for ``mode_label[index]``.

        Parameters
        ----------
        index : int, tuple or slice
            Index into :attr:`mode_label` (grid indices, then mode).
        """
        return np.asarray(self.labels, dtype=object)[self.mode_label[index]]


_FIELDS = ("natural_frequency_hz", "damped_frequency_hz", "damping_ratio", "mode_label")


def run_sweep(
    plan: SweepPlan,
    *,
    chunk: int = DEFAULT_CHUNK,
    scheduler: str | None = None,
    progress=None,
    workers: int | None = None,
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
    """
    # Bound the work arrays: ~_STATE_ENTRIES state-matrix entries per chunk (a few hundred MB in all).
    chunk = max(1, min(chunk, _STATE_ENTRIES // (2 * plan.n_dof) ** 2))
    tasks = plan.tasks(chunk)
    n_scal = plan.n_scaling_designs
    n_shape = len(plan.parts)
    nm = plan.n_modes
    flat = {
        "natural_frequency_hz": np.full((n_shape, n_scal, nm), np.nan),
        "damped_frequency_hz": np.full((n_shape, n_scal, nm), np.nan),
        "damping_ratio": np.full((n_shape, n_scal, nm), np.nan),
        "mode_label": np.zeros((n_shape, n_scal, nm), np.int16),
        "peak_frequency_hz": np.full((n_shape, n_scal), np.nan),
        "peak_magnitude": np.full((n_shape, n_scal), np.nan),
    }

    def store(task, res):
        g, a, b = task
        for name, arr in res.items():
            flat[name][g, a:b] = arr
        if progress is not None:
            progress(b - a)

    if scheduler is None:
        # numpy's stacked LAPACK calls release the GIL: chunks run on ``workers`` threads.
        workers = max(1, min(workers or os.cpu_count() or 1, len(tasks)))
        if workers == 1:
            for task in tasks:
                store(task, evaluate_chunk(plan, task))
        else:
            from threadpoolctl import threadpool_limits

            # The chunks are the parallelism: BLAS threads inside each would only oversubscribe.
            with threadpool_limits(1), ThreadPoolExecutor(workers) as pool:
                for task, res in zip(tasks, pool.map(lambda t: evaluate_chunk(plan, t), tasks)):
                    store(task, res)
    else:
        distributed = require("distributed", "scheduler", "sweep")
        Client, as_completed = distributed.Client, distributed.as_completed
        try:
            client = Client(scheduler, timeout="4s")
        except (OSError, TimeoutError, ValueError) as err:
            raise ParameterError("--scheduler", scheduler, f"no dask scheduler answers there ({err})") from None
        with client:
            shared = client.scatter(plan, broadcast=True)
            futures = {client.submit(evaluate_chunk, shared, t, pure=False): t for t in tasks}
            for fut in as_completed(futures):
                store(futures[fut], fut.result())
    # (shape combos, scaling designs) -> grid order
    shape_sizes = [plan.axes[i].size for i in plan.shape_axes]
    scal_sizes = [plan.axes[i].size for i in plan.scaling_axes]
    order = list(plan.shape_axes) + list(plan.scaling_axes)
    perm = np.argsort(order)

    def to_grid(arr, extra):
        arr = arr.reshape(*shape_sizes, *scal_sizes, *extra)
        return np.transpose(arr, [*perm, *range(len(order), len(order) + len(extra))])

    return SweepResult(
        axes=plan.axes,
        natural_frequency_hz=to_grid(flat["natural_frequency_hz"], (nm,)),
        damped_frequency_hz=to_grid(flat["damped_frequency_hz"], (nm,)),
        damping_ratio=to_grid(flat["damping_ratio"], (nm,)),
        mode_label=to_grid(flat["mode_label"], (nm,)),
        labels=plan.labels,
        peak_frequency_hz=to_grid(flat["peak_frequency_hz"], ()),
        peak_magnitude=to_grid(flat["peak_magnitude"], ()),
        attrs=dict(plan.description),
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
    axes = [parse_grid(a) if isinstance(a, str) else a for a in axes]
    plan = plan_sweep(vehicle, axes, bars, model, damped=damped, n_modes=n_modes)
    return run_sweep(plan, chunk=chunk, scheduler=scheduler, progress=progress, workers=workers)
