r"""Synthetic tests: the model's own FRFs with stated, seeded noise, as a stand-in for a measured carbody.

Used by the example dataset (``examples/make_synthetic_test.py``) and by the tests
of the calibration: data made by the model at known parameters, so that a fit
can be checked against the truth.  The noise is complex, relative and Gaussian,

.. math::  \tilde H_j(f) = H_j(f)\,\bigl(1 + \sigma\,(n_1 + i n_2)/\sqrt 2\bigr),
           \qquad n_{1,2} \sim \mathcal N(0, 1),

which is what the relative residuals of :mod:`antibend.calibration.fit` assume,
with the coherence :math:`\gamma^2 = 1/(1 + \sigma^2)` of such an estimate
(constant over frequency, so it does not change the fit's weighting).
"""

from __future__ import annotations

import numpy as np

from antibend.calibration.layout import Layout
from antibend.calibration.measured import FRF_TYPES, MeasuredFRF
from antibend.calibration.model import TestSetup
from antibend.model.arrangements import ModelChoice
from antibend.parameters import ParameterError, Vehicle

__all__ = ["synthetic_test"]


def synthetic_test(
    vehicle: Vehicle,
    layout: Layout,
    frequency_hz,
    *,
    response_nodes=None,
    frf_type: str = "accelerance",
    noise: float = 0.0,
    seed: int | None = None,
    bars: str = "beam",
    model: ModelChoice = ModelChoice("fe"),
    source: str = "synthetic",
) -> MeasuredFRF:
    """The model's FRFs at the layout's nodes, with relative noise ``noise`` (rms, [-]) from ``seed``.

    Parameters
    ----------
    vehicle : Vehicle
        The "true" parameters.
    layout : Layout
        Nodes and excitation (every FRF is referred to the excitation node).
    frequency_hz : array_like
        Frequencies [Hz].
    response_nodes : sequence of int, optional
        The response nodes (default: every node of the layout, ascending).
    frf_type : str
        One of :data:`~antibend.calibration.measured.FRF_TYPES` matching the excitation.
    noise : float
        Relative rms noise :math:`\\sigma` [-] (0: exact data, no coherence).
    seed : int, optional
        Seed of the noise (:func:`numpy.random.default_rng`).
    bars, model : str, ModelChoice
        The model that makes the data (default: finite elements, the converged model).
    source : str
        Name given to the data.
    """
    if frf_type not in FRF_TYPES:
        raise ParameterError("frf_type", frf_type, f"must be one of {', '.join(FRF_TYPES)}")
    quantity, kind = FRF_TYPES[frf_type]
    if (kind == "force") != (layout.excitation == "force"):
        raise ParameterError("frf_type", frf_type, f"does not match the layout's excitation {layout.excitation!r}")
    if not (np.isfinite(noise) and noise >= 0):
        raise ParameterError("noise", noise, "must be a finite number >= 0")
    f = np.asarray(frequency_hz, float)
    nodes = tuple(sorted(layout.nodes) if response_nodes is None else response_nodes)
    shell = MeasuredFRF(
        f,
        np.ones((len(f), len(nodes)), complex),
        nodes,
        (layout.excitation_node,) * len(nodes),
        (quantity,) * len(nodes),
        kind,
        None,
        source,
    )
    h = TestSetup(shell, layout, bars, model).frfs([vehicle])[0]
    coherence = None
    if noise > 0:
        rng = np.random.default_rng(seed)
        h = h * (1 + noise * (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)) / np.sqrt(2))
        coherence = np.full(h.shape, 1 / (1 + noise**2))
    return MeasuredFRF(f, h, nodes, shell.reference_nodes, shell.quantities, kind, coherence, source)
