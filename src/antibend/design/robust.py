r"""Robust design: the comfort objective as a high percentile over uncertain parameters.

A design's ride depends on parameters nobody can quote exactly (the fastening stiffnesses,
the payload, the damping).  :class:`RobustDesignProblem` replaces the comfort objective of
:class:`~antibend.design.problem.DesignProblem` — the largest :math:`a_w` over the speeds —
by its ``percentile`` (95th by default) over ``samples`` draws of the given distributions
(:mod:`antibend.uncertainty`), so that the front shows the ride a design keeps in most cars,
not in the nominal one.

*Common random numbers*: the draws are made once (seeded Monte Carlo), and every design of
every generation is evaluated on the same ones, so two designs differ only by their own
values and the robust front is as smooth as the nominal one.  Each generation is still one
batch: its ``n`` designs × ``samples`` draws go through the batched engine together.  The
other objectives and the constraints stay those of the nominal design.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from antibend.analysis.sweep.designs import fit_factor_model
from antibend.design.problem import OBJECTIVES, DesignEvaluation, DesignProblem
from antibend.parameters import ParameterError
from antibend.uncertainty.sampling import sample_unit, transform
from antibend.uncertainty.vehicle import support

__all__ = ["ROBUST_COLUMN", "RobustDesignProblem"]

#: Column of the comfort objective's percentile over the draws.
ROBUST_COLUMN = "comfort_aw_p95"


@dataclass
class RobustDesignProblem(DesignProblem):
    """:class:`DesignProblem` whose comfort objective is a percentile over uncertain parameters.

    Parameters
    ----------
    distributions : tuple of Distribution
        Uncertain parameters (keys that scale the model: stiffnesses, masses, dampings), none
        of them a design variable.
    samples : int
        Draws of the distributions (common to every design).
    seed : int
        Seed of the draws.
    percentile : float
        Percentile of the comfort objective over the draws [%].

    Other Parameters
    ----------------
    vehicle, variables, objectives, track, speeds_kmh, position, weighting : object
        As :class:`DesignProblem` (``speeds_kmh`` [km/h]).
    min_bending_hz : float
        Lowest carbody bending frequency allowed [Hz] (0: no constraint).
    octave_rule, bars, model : object
        As :class:`DesignProblem`.
    frequency_hz : numpy.ndarray
        Integration grid of the comfort objective [Hz].
    """

    distributions: tuple = ()
    samples: int = 32
    seed: int = 0
    percentile: float = 95.0

    def __post_init__(self):
        super().__post_init__()
        self.distributions = tuple(self.distributions)
        if not self.distributions:
            raise ParameterError("--dist", "(none)", "robust design needs at least one KEY=KIND:P1:P2")
        keys = [d.key for d in self.distributions]
        for k in keys:
            if k in self.keys:
                raise ParameterError("--dist", k, "is a design variable (--vary); it cannot also be uncertain")
            if keys.count(k) > 1:
                raise ParameterError("--dist", k, "each key may have one distribution only")
        if "comfort" not in self.objectives:
            raise ParameterError("--robust", ",".join(self.objectives), "robust design needs the comfort objective")
        if isinstance(self.samples, bool) or not isinstance(self.samples, (int, np.integer)) or self.samples < 2:
            raise ParameterError("--robust-samples", self.samples, "must be a whole number >= 2")
        if not 0 < self.percentile < 100:
            raise ParameterError("percentile", self.percentile, "must be between 0 and 100")
        for name, build in self._builders.items():
            for d in self.distributions:
                model = fit_factor_model(build, d.key, support(d))
                if model is None:
                    raise ParameterError(
                        "--dist", d.key, "must be a key that scales the model (a stiffness, mass or damping)"
                    )
                self._models[name][d.key] = model
        unit = sample_unit(len(self.distributions), int(self.samples), "montecarlo", int(self.seed))
        self.draws = transform(list(self.distributions), unit)

    def evaluate(self, x, *, scheduler: str | None = None, workers: int | None = None) -> DesignEvaluation:
        """The nominal evaluation of ``x``, with its comfort objective replaced by a percentile.

        The percentile is over the draws (column :data:`ROBUST_COLUMN`); ``n × samples``
        designs in one batch.

        Parameters
        ----------
        x : array_like
            Designs (n, n_var) [units of the keys].
        scheduler : str, optional
            Address of a dask.distributed scheduler.
        workers : int, optional
            Local threads (default one per core).
        """
        x = np.atleast_2d(np.asarray(x, dtype=float))
        n, m = len(x), int(self.samples)
        nominal = super().evaluate(x, scheduler=scheduler, workers=workers)
        drawn = super().evaluate(
            np.repeat(x, m, axis=0),
            scheduler=scheduler,
            workers=workers,
            extra={k: np.tile(v, n) for k, v in self.draws.items()},
        )
        a_w = drawn.columns["comfort_aw"].reshape(n, m)
        robust = np.full(n, np.nan)
        ok = np.all(np.isfinite(a_w), axis=1)
        robust[ok] = np.percentile(a_w[ok], self.percentile, axis=1)
        columns = {**nominal.columns, ROBUST_COLUMN: robust}
        objectives = nominal.objectives.copy()
        objectives[:, self.objectives.index("comfort")] = robust
        return DesignEvaluation(nominal.values, columns, objectives, nominal.margins, nominal.comfort)

    def describe(self) -> dict:
        """As :meth:`DesignProblem.describe`, with the distributions, draws and percentile."""
        d = super().describe()
        d["robust"] = (
            f"comfort objective = {self.percentile:g}th percentile of {OBJECTIVES['comfort'][0]} over "
            f"{self.samples} common draws (seed {self.seed}) of "
            + ", ".join(f"{x.key}={x.text}" for x in self.distributions)
        )
        return d
