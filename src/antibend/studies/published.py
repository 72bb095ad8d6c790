"""Values published by Apostol, Mazilu & Dumitriu, for comparison only.

These numbers are the article's, printed to the precision given here; they are
never used as inputs of a computation.  Source: M. Apostol, T. Mazilu,
M. Dumitriu, *Study on the dynamic response of the carbody–anti-bending bars
system* (undamped natural frequencies quoted in the text with its Figs. 6 and 7;
docs/model.md).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["PUBLISHED_FREQUENCIES", "PublishedFrequency"]


@dataclass(frozen=True)
class PublishedFrequency:
    """One published undamped natural frequency.

    Attributes
    ----------
    case : str
        Description of the case.
    bars : str
        Bars variant.
    vertical_stiffness : float or None
        ``fastening.vertical_stiffness`` of the case [N/m] (None: not used).
    mode : str
        Mode label as :func:`antibend.analysis.modes.natural_modes` names it.
    frequency_hz : float
        Published value [Hz].
    decimals : int
        Decimals printed in the article (sets the comparison tolerance).
    """

    case: str
    bars: str
    vertical_stiffness: float | None
    mode: str
    frequency_hz: float
    decimals: int

    @property
    def tolerance_hz(self) -> float:
        """Half a unit of the last printed digit [Hz]."""
        return 0.5 * 10.0**-self.decimals


PUBLISHED_FREQUENCIES = (
    PublishedFrequency("no bars", "none", None, "carbody bounce", 1.328, 3),
    PublishedFrequency("no bars", "none", None, "carbody bending", 8.058, 3),
    PublishedFrequency("spring model", "spring", None, "carbody bounce", 1.334, 3),
    PublishedFrequency("spring model", "spring", None, "carbody bending", 14.05, 2),
    PublishedFrequency("bars as beams, k_z = 1 MN/m, K = inf", "beam", 1e6, "bars bounce", 6.597, 3),
    PublishedFrequency("bars as beams, k_z = 1 MN/m, K = inf", "beam", 1e6, "bars bending", 31.91, 2),
    PublishedFrequency("bars as beams, k_z = 10 MN/m, K = inf", "beam", 1e7, "bars bounce", 11.08, 2),
    PublishedFrequency("bars as beams, k_z = 10 MN/m, K = inf", "beam", 1e7, "bars bending", 58.40, 2),
)
