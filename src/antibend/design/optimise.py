"""NSGA-II on the design problem: each generation one batch through the batched engine.

The optimiser is pymoo's NSGA-II (Deb, Pratap, Agarwal & Meyarivan, "A fast and elitist
multiobjective genetic algorithm: NSGA-II", IEEE Trans. Evol. Comput. 6(2), 2002,
182–197; Blank & Deb, "pymoo: Multi-objective optimization in Python", IEEE Access 8,
2020), constraints as inequality constraints ``G = -margin <= 0`` (constrained
domination).  A generation's designs are evaluated together by
:meth:`~antibend.design.problem.DesignProblem.evaluate`; with a dask.distributed
``scheduler`` the generation is split into one batch per worker.

The reported front is the non-dominated set of every feasible design evaluated
(all generations), so no design found on the way is lost.  The *knee* is the
front's design nearest the ideal point once each objective is scaled to [0, 1]
over the front.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from antibend.design.problem import OBJECTIVES, DesignEvaluation, DesignProblem
from antibend.parameters import ParameterError, check_integer, require

__all__ = [
    "MAX_POPULATION",
    "DesignRun",
    "RunSize",
    "check_settings",
    "non_dominated",
    "objective_columns",
    "optimise",
    "run_size",
]

#: Most designs per generation: NSGA-II's non-dominated sorting compares every pair of the 2N
#: parents and offspring of a generation, 4e8 pairs at N = 10^4 (seconds), 4e16 at N = 10^8.
MAX_POPULATION = 10_000
#: Copies of a generation's per-design arrays alive at once (parents and offspring, the merged
#: population being sorted, the evaluation's own columns): a lower bound on the working memory.
_GENERATION_COPIES = 4

#: Least-violating designs reported when no design meets the constraints.
N_LEAST_VIOLATING = 5


def non_dominated(objectives: np.ndarray) -> np.ndarray:
    """Indices of the non-dominated rows of ``objectives`` (all minimised), first of duplicates.

    Parameters
    ----------
    objectives : array_like
        Objective values (n, n_objectives), all minimised.

    Returns
    -------
    numpy.ndarray
        Row indices (int), ascending: of each set of identical rows only the first, and no
        row that another row dominates.
    """
    f = np.asarray(objectives, float)
    _, first = np.unique(f, axis=0, return_index=True)
    f_u = f[first]
    le = np.all(f_u[:, None, :] <= f_u[None, :, :], axis=2)
    lt = np.any(f_u[:, None, :] < f_u[None, :, :], axis=2)
    dominated = np.any(le & lt, axis=0)
    return np.sort(first[~dominated])


def _concat(parts: list[DesignEvaluation]) -> DesignEvaluation:
    return DesignEvaluation(
        values={k: np.concatenate([p.values[k] for p in parts]) for k in parts[0].values},
        columns={k: np.concatenate([p.columns[k] for p in parts]) for k in parts[0].columns},
        objectives=np.concatenate([p.objectives for p in parts]),
        margins=np.concatenate([p.margins for p in parts]),
        comfort=np.concatenate([p.comfort for p in parts]),
    )


@dataclass
class DesignRun:
    """Result of :func:`optimise`.

    Attributes
    ----------
    problem : DesignProblem
        The problem solved.
    history : DesignEvaluation
        Every design evaluated, in order.
    generation : numpy.ndarray
        Generation of each design of ``history`` (1 = initial population).
    front : numpy.ndarray
        Indices into ``history`` of the reported designs: the non-dominated feasible ones,
        sorted by the first objective; or, if none is feasible, the least-violating ones.
    feasible_found : bool
        Whether some design met every constraint.
    knee : int
        Index into ``history`` of the knee design (see the module docstring).
    settings : dict
        Population, generations, seed.
    """

    problem: DesignProblem
    history: DesignEvaluation
    generation: np.ndarray
    front: np.ndarray
    feasible_found: bool
    knee: int
    settings: dict = field(default_factory=dict)

    def history_frame(self):
        """Every evaluated design: generation, the keys as typed, the quantities and margins.

        Returns
        -------
        pandas.DataFrame
            One row per design of ``history``, in order: ``generation``, the variables' keys, the
            evaluation's columns (quantities and margins) and ``feasible``.
        """
        import pandas as pd

        frame = pd.DataFrame({"generation": self.generation})
        for k, v in self.history.values.items():
            frame[k] = v
        for k, v in self.history.columns.items():
            frame[k] = v
        frame["feasible"] = self.history.feasible
        return frame

    def to_pandas(self):
        """The reported designs (one row each), as in ``pareto.csv``.

        Returns
        -------
        pandas.DataFrame
            The front's designs: the keys as typed, the quantities and margins.
        """
        frame = self.history_frame().iloc[self.front].drop(columns=["generation", "feasible"])
        return frame.reset_index(drop=True)

    def to_xarray(self):
        """Every evaluated design as labelled arrays on the dimension ``design``.

        Returns
        -------
        xarray.Dataset
            The history's keys, quantities and margins, ``generation``, ``feasible`` and
            ``on_front``; ``attrs`` the problem's description (vehicle, model, track,
            weighting, …), the settings and the knee's index.
        """
        import xarray as xr

        frame = self.history_frame()
        frame["on_front"] = np.isin(np.arange(len(frame)), self.front)
        data = xr.Dataset.from_dataframe(frame.rename_axis("design"))
        data.attrs.update({k: str(v) for k, v in self.problem.describe().items()})
        data.attrs.update({k: str(v) for k, v in self.settings.items()} | {"knee": int(self.knee)})
        return data

    def __repr__(self) -> str:
        return (
            f"DesignRun({len(self.history.objectives)} designs in {int(self.generation.max(initial=0))} generations, "
            f"front {len(self.front)}, feasible {self.feasible_found})"
        )

    def vehicle(self, i: int):
        """The complete vehicle of history design ``i``.

        Parameters
        ----------
        i : int
            Index of the design in ``history``.

        Returns
        -------
        Vehicle
            The problem's base vehicle with the design's variable values
            (:meth:`~antibend.design.problem.DesignProblem.vehicle_of`).
        """
        return self.problem.vehicle_of([self.history.values[k][i] for k in self.problem.keys])


def check_settings(population, generations) -> None:
    """Check the optimiser's settings (before any computation).

    Parameters
    ----------
    population : int
        Designs per generation (at least 4: NSGA-II pairs its members).
    generations : int
        Generations (at least 1).

    Raises
    ------
    ParameterError
        Naming ``population`` or ``generations``.
    """
    check_integer("population", population, low=4, high=MAX_POPULATION)
    check_integer("generations", generations, low=1)


@dataclass(frozen=True)
class RunSize:
    """The size of a design run, estimated before it starts (:func:`run_size`).

    Attributes
    ----------
    designs : int
        Designs evaluated (population × generations).
    responses : int
        Random-response runs (designs × speeds × positions).
    generation_bytes : int
        Lower bound on the working memory of one generation [bytes].
    history_bytes : int
        Memory of every evaluated design's numbers, which the run keeps [bytes].
    """

    designs: int
    responses: int
    generation_bytes: int
    history_bytes: int


def run_size(problem: DesignProblem, population: int, generations: int) -> RunSize:
    """Estimate the size of ``optimise(problem, population=..., generations=...)`` before it runs.

    A design keeps its variables, objectives, derived quantities, margins and its ``a_w`` at
    every speed and position (8 bytes each); a generation holds :data:`_GENERATION_COPIES` such
    rows per design at once.

    Parameters
    ----------
    problem : DesignProblem
        Variables, objectives, speeds, positions (and, robust, draws per design).
    population : int
        Designs per generation.
    generations : int
        Generations.

    Returns
    -------
    RunSize
    """
    check_settings(population, generations)
    # a robust problem evaluates each design at each of its draws
    responses_per_design = len(problem.speeds_kmh) * len(problem.positions) * int(getattr(problem, "samples", 1))
    # variables, objectives, columns (mass, a_w, two bending frequencies, margins: at most four)
    numbers = len(problem.keys) + len(problem.objectives) + 8 + responses_per_design
    designs = int(population) * int(generations)
    return RunSize(
        designs=designs,
        responses=designs * responses_per_design,
        generation_bytes=8 * numbers * int(population) * _GENERATION_COPIES,
        history_bytes=8 * numbers * designs,
    )


def optimise(
    problem: DesignProblem,
    *,
    population: int = 40,
    generations: int = 30,
    seed: int = 1,
    scheduler: str | None = None,
    progress=None,
    workers: int | None = None,
) -> DesignRun:
    """Run NSGA-II on ``problem``.

    Parameters
    ----------
    problem : DesignProblem
        Variables, objectives, constraints.
    population : int
        Designs per generation (≥ 4: NSGA-II's binary tournaments pair its members).
    generations : int
        Generations (≥ 1; the first is the random initial population).
    seed : int
        Seed of the optimiser's random generator: the same seed gives the same run.
    scheduler : str, optional
        Address of a dask.distributed scheduler that evaluates the batches.
    progress : callable, optional
        Called with ``(generation, generations)`` after each generation.
    workers : int, optional
        Local threads per batch (default one per core).

    Returns
    -------
    DesignRun
    """
    check_settings(population, generations)
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.config import Config
    from pymoo.core.problem import Problem
    from pymoo.core.repair import Repair
    from pymoo.optimize import minimize

    Config.warnings["not_compiled"] = False
    client = None
    if scheduler is not None:
        distributed = require("distributed", "scheduler", "sweep")
        try:
            client = distributed.Client(scheduler, timeout="4s")
        except (OSError, TimeoutError, ValueError) as err:
            raise ParameterError("scheduler", scheduler, f"no dask scheduler answers there ({err})") from None

    batches: list[DesignEvaluation] = []

    def evaluate(x):
        if client is None:
            return problem.evaluate(x, workers=workers)
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        slices = [s for s in np.array_split(x, n_workers) if len(s)]
        futures = client.map(problem.evaluate, slices, pure=False)
        return _concat(client.gather(futures))

    class _Lattice(Repair):
        def _do(self, _problem, X, **kwargs):
            return problem.on_lattice(X)

    class _Problem(Problem):
        def __init__(self):
            super().__init__(
                n_var=len(problem.variables),
                n_obj=len(problem.objectives),
                n_ieq_constr=len(problem.constraint_names),
                xl=problem.lower,
                xu=problem.upper,
            )

        def _evaluate(self, X, out, *args, **kwargs):
            ev = evaluate(problem.on_lattice(X))
            batches.append(ev)
            # Unbuilt designs (geometry unmet) carry no objectives: a finite stand-in worse than
            # any evaluated one, which constrained domination ranks by their violation anyway.
            obj = ev.objectives
            finite = np.isfinite(obj)
            worst = np.abs(obj[finite]).max() if finite.any() else 0.0
            out["F"] = np.where(finite, obj, 10 * worst + 1)
            out["G"] = -ev.margins
            if progress is not None:
                progress(len(batches), generations)

    from threadpoolctl import threadpool_limits

    algorithm = NSGA2(pop_size=int(population), repair=_Lattice(), eliminate_duplicates=True)
    try:
        # Small dense matrices: BLAS threads would only contend (the batches thread themselves).
        with threadpool_limits(limits=1, user_api="blas"):
            minimize(_Problem(), algorithm, ("n_gen", int(generations)), seed=int(seed), verbose=False)
    finally:
        if client is not None:
            client.close()
    history = _concat(batches)
    generation = np.concatenate([np.full(len(b.objectives), i + 1) for i, b in enumerate(batches)])
    feasible = history.feasible & np.all(np.isfinite(history.objectives), axis=1)
    if np.any(feasible):
        idx = np.flatnonzero(feasible)
        front = idx[non_dominated(history.objectives[idx])]
        front = front[np.argsort(history.objectives[front, 0], kind="stable")]
        f = history.objectives[front]
        span = np.where(np.ptp(f, axis=0) > 0, np.ptp(f, axis=0), 1.0)
        knee = int(front[np.argmin(np.linalg.norm((f - f.min(axis=0)) / span, axis=1))])
    else:
        order = np.argsort(history.violation, kind="stable")
        _, first = np.unique(np.column_stack(list(history.values.values()))[order], axis=0, return_index=True)
        front = order[np.sort(first)][:N_LEAST_VIOLATING]
        knee = int(front[0])
    return DesignRun(
        problem=problem,
        history=history,
        generation=generation,
        front=front,
        feasible_found=bool(np.any(feasible)),
        knee=knee,
        settings={"population": int(population), "generations": int(generations), "seed": int(seed)},
    )


def objective_columns(problem: DesignProblem) -> list[str]:
    """Output columns of the problem's objectives.

    Parameters
    ----------
    problem : DesignProblem
        The design problem.

    Returns
    -------
    list of str
        One column name of :data:`~antibend.design.problem.OBJECTIVES` per objective, in the
        problem's order.
    """
    return [OBJECTIVES[o][0] for o in problem.objectives]
