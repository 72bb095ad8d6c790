"""Result objects of the analyses: named fields, tables, pandas/xarray export, plots.

pandas, xarray and matplotlib are imported inside the methods that need them,
so the numeric core stays free of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["FrequencyResponse", "ModeNotFound", "Modes", "Peak"]


class ModeNotFound(KeyError):
    """No mode carries the requested label (e.g. no mode is mostly carbody bending)."""

    def __str__(self):
        return str(self.args[0])


def _finite_or_none(x: float):
    return None if not math.isfinite(x) else float(x)


@dataclass(frozen=True)
class Modes:
    """Natural and damped modes of a system, ascending in undamped frequency.

    Attributes
    ----------
    natural_frequency_hz : numpy.ndarray
        Undamped natural frequencies [Hz].
    damped_frequency_hz : numpy.ndarray
        Damped natural frequencies, imaginary part of the pole over 2π [Hz].
    damping_ratio : numpy.ndarray
        Modal damping ratios ``-Re(s)/|s|`` [-] (NaN for a rigid-body mode).
    symmetry : tuple of str
        ``"symmetric"`` or ``"antisymmetric"``, from the mode shape.
    label : tuple of str
        Dominant body (most kinetic energy) and its dominant shape.
    shapes : numpy.ndarray
        Undamped mode shapes (n_dof, n_modes), mass-normalised.
    kinetic_energy_fraction : tuple of dict
        For each mode, the fraction of kinetic energy held by each body.
    coordinate_names : tuple of str
        Names of the rows of ``shapes``.
    """

    natural_frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    symmetry: tuple[str, ...]
    label: tuple[str, ...]
    shapes: np.ndarray
    kinetic_energy_fraction: tuple[dict, ...]
    coordinate_names: tuple[str, ...] = ()
    system_name: str = ""

    def __len__(self):
        return len(self.natural_frequency_hz)

    def find(self, label: str) -> int:
        """Index of the lowest mode with ``label``; KeyError if none."""
        for i, lab in enumerate(self.label):
            if lab == label:
                return i
        raise ModeNotFound(
            f"no mode is labelled {label!r} for these parameters; the labels are {', '.join(self.label)}"
        )

    def records(self) -> list[dict]:
        """One dict per mode with the JSON field names of ``antibend modes --json``."""
        return [
            {
                "natural_frequency_hz": _finite_or_none(self.natural_frequency_hz[i]),
                "damped_frequency_hz": _finite_or_none(self.damped_frequency_hz[i]),
                "damping_ratio": _finite_or_none(self.damping_ratio[i]),
                "symmetry": self.symmetry[i],
                "label": self.label[i],
            }
            for i in range(len(self))
        ]

    def to_pandas(self):
        """The modes as a :class:`pandas.DataFrame`, one row per mode."""
        import pandas as pd

        return pd.DataFrame(self.records())

    def table(self) -> str:
        """A fixed-width text table."""
        head = f"{'#':>3}  {'f_n [Hz]':>12}  {'f_d [Hz]':>12}  {'zeta [-]':>9}  {'symmetry':<13}  label"
        lines = [head, "-" * len(head)]
        for i, r in enumerate(self.records(), 1):
            zeta = "" if r["damping_ratio"] is None else f"{r['damping_ratio']:.4f}"
            fd = "" if r["damped_frequency_hz"] is None else f"{r['damped_frequency_hz']:.6g}"
            lines.append(
                f"{i:>3}  {r['natural_frequency_hz']:>12.6g}  {fd:>12}  {zeta:>9}  {r['symmetry']:<13}  {r['label']}"
            )
        return "\n".join(lines)


@dataclass(frozen=True)
class Peak:
    """A local maximum of an FRF magnitude.

    Attributes
    ----------
    frequency_hz : float
        Peak frequency [Hz] (a root of d|H|/df, or an undamped natural frequency).
    magnitude : float
        ``|H|`` at the peak (``inf`` at an undamped resonance).
    output : str
        Output name.
    """

    frequency_hz: float
    magnitude: float
    output: str


@dataclass(frozen=True)
class FrequencyResponse:
    """Frequency response functions at named outputs.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Frequencies [Hz], shape (n_freq,).
    values : numpy.ndarray
        Complex response per unit input, shape (n_freq, n_outputs) [m/m for
        displacement, (m/s²)/m for acceleration].
    outputs : tuple of str
        Output names.
    quantity : str
        ``"displacement"`` or ``"acceleration"``.
    excitation : str
        Description of the input combination.
    metadata : dict
        Description of the model (e.g. ``system``).
    """

    frequency_hz: np.ndarray
    values: np.ndarray
    outputs: tuple[str, ...]
    quantity: str = "displacement"
    excitation: str = "symmetric"
    metadata: dict = field(default_factory=dict)

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.values)

    def __getitem__(self, output: str) -> np.ndarray:
        return self.values[:, self.outputs.index(output)]

    def to_pandas(self):
        """A :class:`pandas.DataFrame` indexed by frequency, columns ``|H| <output>``."""
        import pandas as pd

        df = pd.DataFrame(
            {f"abs {o}": np.abs(self.values[:, i]) for i, o in enumerate(self.outputs)}
            | {f"phase_deg {o}": np.degrees(np.angle(self.values[:, i])) for i, o in enumerate(self.outputs)},
            index=pd.Index(self.frequency_hz, name="frequency_hz"),
        )
        return df

    def to_xarray(self):
        """An :class:`xarray.DataArray` over (frequency_hz, output)."""
        import xarray as xr

        return xr.DataArray(
            self.values,
            coords={"frequency_hz": self.frequency_hz, "output": list(self.outputs)},
            dims=("frequency_hz", "output"),
            attrs={"quantity": self.quantity, "excitation": self.excitation},
        )

    def plot(self, ax=None, **kwargs):
        """Plot ``|H|`` on a log amplitude axis; returns the axes.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default: a new figure's).
        **kwargs
            Passed to :meth:`matplotlib.axes.Axes.semilogy`.
        """
        import matplotlib.pyplot as plt

        ax = ax or plt.gca()
        for i, o in enumerate(self.outputs):
            ax.semilogy(self.frequency_hz, np.abs(self.values[:, i]), label=o, **kwargs)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("|H| [m/m]" if self.quantity == "displacement" else "|H| [(m/s²)/m]")
        ax.legend()
        return ax
