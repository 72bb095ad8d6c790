"""Batched design sweeps: modes and the carbody bending peak of every design of a grid.

* :mod:`~antibend.analysis.sweep.grid` — the grid axes;
* :mod:`~antibend.analysis.sweep.factors` — the parts of a design's matrices and each key's factors of them;
* :mod:`~antibend.analysis.sweep.plan` — parts, factors and blocks, planned once (the method);
* :mod:`~antibend.analysis.sweep.solve` — one chunk of designs: assembly, eigensolves, peaks;
* :mod:`~antibend.analysis.sweep.run` — chunks on threads or a cluster, the labelled result;
* :mod:`~antibend.analysis.sweep.designs` — scattered designs (optimiser generations, samples);
* :mod:`~antibend.analysis.sweep.store` — the batch's arrays, filled as its pieces come back.
"""

from antibend.analysis.sweep.designs import (
    DesignParts,
    DesignResult,
    FactorModel,
    design_parts,
    evaluate_designs,
    fit_factor_model,
)
from antibend.analysis.sweep.grid import GridAxis, parse_grid
from antibend.analysis.sweep.plan import SweepPlan, plan_sweep
from antibend.analysis.sweep.run import SweepResult, run_sweep, sweep
from antibend.analysis.sweep.solve import Stages

__all__ = [
    "DesignParts",
    "DesignResult",
    "FactorModel",
    "GridAxis",
    "Stages",
    "SweepPlan",
    "SweepResult",
    "design_parts",
    "evaluate_designs",
    "fit_factor_model",
    "parse_grid",
    "plan_sweep",
    "run_sweep",
    "sweep",
]
