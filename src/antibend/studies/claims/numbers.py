"""Every number the article prints beside the computed one (:func:`compare_numbers`)."""

from __future__ import annotations

import math

from antibend.studies.article import BAR_LENGTHS
from antibend.studies.published import (
    BAR_LENGTH_ENDS,
    DISAGREEMENTS,
    FIG11C_PEAK,
    FIG11C_SPRING,
    FOURTH_RESONANCE,
    PUBLISHED_FREQUENCIES,
    TABLE3,
    TABLE3_NOTES,
)

from .results import Comparison

__all__ = ["compare_numbers", "printed_case"]


def printed_case(params: dict) -> str:
    """The case of a printed number as the report names it (``"k_z = 1e+10 N/m, K = inf"``).

    Parameters
    ----------
    params : dict
        ``vertical_stiffness`` [N/m], ``K`` [-], ``bar_length`` [m], those that apply.

    Returns
    -------
    str
    """
    out = []
    if "vertical_stiffness" in params:
        out.append(f"k_z = {params['vertical_stiffness']:g} N/m")
    if "K" in params:
        out.append(f"K = {'inf' if math.isinf(params['K']) else format(params['K'], 'g')}")
    if "bar_length" in params:
        out.append(f"l = {params['bar_length']:g} m")
    return ", ".join(out)


def _match(rows, params) -> dict:
    for r in rows:
        if all(r.get(k) == v for k, v in params.items() if k != "vertical_stiffness" or "vertical_stiffness" in r):
            return r
    raise KeyError(params)


def _unexplained(computed: float, pub, read_outs) -> str:
    note = (
        f"not explained: {computed - pub.value:+.4f} Hz from the printed value, beyond its precision; the computed "
        "peak is a certified maximum (a root of d|H|/df), so the difference lies in the article's computation or "
        "read-out, which it does not describe"
    )
    if not read_outs:
        return note
    closest = sorted(read_outs, key=lambda r: (-r["reproduced"], r["worst_misfit"]))[:3]
    return note + (
        f". None of {len(read_outs)} read-outs tried on all 20 cells of Table 3 reproduces them all "
        "(docs/article.md); those reproducing most: "
        + "; ".join(
            f"{r['read_out']}: {r['reproduced']} of 20, worst "
            f"{printed_case(dict(zip(('vertical_stiffness', 'K'), r['worst_cell'])))} at {r['worst_value']:.4f} Hz "
            f"against {r['worst_printed']:.2f}"
            for r in closest
        )
    )


def _branch_reading(r: dict) -> tuple[float, str]:
    """The article's reading of a study row: the continued carbody-bending branch's peak [Hz].

    The article reads Table 3 and the length study along the carbody-bending branch, through
    the veering (its 12.20 Hz at 100 MN/m, K = inf, is the lower peak of the veering pair).
    Where the branch no longer holds most of the carbody-bending character (``follows`` is
    not ``"branch"``), the note says so and gives the mode holding it.
    """
    value = float(r.get("branch_peak_frequency_hz", r["peak_frequency_hz"]))
    if r.get("follows", "branch") == "branch":
        return value, ""
    share = r.get("branch_carbody_bending_share", math.nan)
    return value, (
        f"the branch holds {share:.0%} of the carbody bending here; the mode holding most of it "
        f"({r['carbody_bending_share']:.0%}) peaks at {r['peak_frequency_hz']:.4f} Hz"
    )


def _joined(*notes: str) -> str:
    return "; ".join(n for n in notes if n)


def compare_numbers(studies: dict, spring, read_outs=(), reference: bool = True) -> list[Comparison]:
    """Every printed number of the article beside the value computed in one model.

    Parameters
    ----------
    studies : dict
        :func:`~antibend.studies.article.run_studies` output of one model.
    spring : ReferenceCase
        That model's spring-model reference case (its damped peak and undamped bending [Hz]).
    read_outs : sequence of dict
        :func:`~antibend.studies.claims.table3_read_outs` (in the article's model), for the notes.
    reference : bool
        Whether the vehicle is the article's reference vehicle; if not, ``within`` is None.

    Returns
    -------
    list of Comparison
        36 numbers: 8 natural frequencies, 2 brackets, 20 Table 3 cells, 4 length ends, the
        13.51 Hz of Fig. 11c and the spring model's 14.05 Hz beside it.
    """
    fid = studies["model"].fidelity
    paper = fid == "paper"
    other = "" if paper else "the converged model differs from the article's one-mode model"
    out = []

    def add(id, quantity, source, case, article, decimals, computed, note="", always=False):
        if isinstance(article, tuple):
            unit = 0.5 * 10.0**-decimals
            within = article[0] - unit <= computed <= article[1] + unit
        else:
            within = abs(computed - article) <= 0.5 * 10.0**-decimals * (1 + 1e-9)
        if not paper:
            note = other if not within else ""
        elif within and not always:
            note = ""
        out.append(
            Comparison(
                id, quantity, source, case, fid, article, decimals, float(computed), within if reference else None, note
            )
        )

    def add_printed(pub, computed, note="", always=False):
        # a printed value of one case of the studies' parameters
        add(
            pub.id,
            pub.quantity,
            pub.source,
            printed_case(pub.parameters),
            pub.value,
            pub.decimals,
            computed,
            note,
            always,
        )

    for pub, r in zip(PUBLISHED_FREQUENCIES, studies["checks"]):
        add(
            pub.id,
            f"{pub.mode} (undamped)",
            "text with Figs. 6, 7",
            pub.case,
            pub.frequency_hz,
            pub.decimals,
            r["computed_hz"],
        )
    fourth = {r["vertical_stiffness"]: r for r in studies["fourth_resonance"]}
    for b in FOURTH_RESONANCE:
        add(
            b.id,
            b.quantity,
            b.source,
            printed_case({"vertical_stiffness": b.vertical_stiffness}),
            (b.low_hz, b.high_hz),
            b.decimals,
            fourth[b.vertical_stiffness]["pole_hz"],
        )
    for pub in TABLE3:
        r = _match(studies["table3"], pub.parameters)
        key = (pub.parameters["vertical_stiffness"], pub.parameters["K"])
        value, lost = _branch_reading(r)
        note = _joined(TABLE3_NOTES.get(key, _unexplained(value, pub, read_outs)), lost)
        add_printed(pub, value, note, always=key in TABLE3_NOTES or bool(lost))
    for pub in BAR_LENGTH_ENDS:
        r = _match(studies["bar_length"], {k: v for k, v in pub.parameters.items() if k != "vertical_stiffness"})
        value, lost = _branch_reading(r)
        note = _unexplained(value, pub, read_outs)
        if pub.parameters["bar_length"] == BAR_LENGTHS[0]:  # the bars of Table 3: the same case as one of its cells
            same = next(
                p for p in TABLE3 if p.parameters == {k: pub.parameters[k] for k in ("vertical_stiffness", "K")}
            )
            note = (
                f"the same case as Table 3's ({printed_case(same.parameters)}) cell, printed {same.value:.2f} Hz "
                f"there; {note}"
            )
        add_printed(pub, value, _joined(note, lost), always=bool(lost))
    r = _match(studies["table3"], FIG11C_PEAK.parameters)
    (disagreement,) = [d for d in DISAGREEMENTS if FIG11C_PEAK.id in d.ids]
    (other_id,) = [i for i in disagreement.ids if i != FIG11C_PEAK.id]
    table = next(p for p in TABLE3 if p.id == other_id)
    fig11c, lost = _branch_reading(r)
    matches = abs(fig11c - table.value) <= table.tolerance_hz * (1 + 1e-9)
    add_printed(
        FIG11C_PEAK,
        fig11c,
        _joined(
            f"a disagreement within the article: {disagreement.note}; the computed peak "
            + ("matches Table 3's value" if matches else "matches neither")
            + f", the text's {FIG11C_PEAK.value:.2f} Hz is {table.value - FIG11C_PEAK.value:.2f} Hz below the "
            "article's own table",
            lost,
        ),
    )
    add(
        FIG11C_SPRING.id,
        FIG11C_SPRING.quantity,
        FIG11C_SPRING.source,
        "spring model",
        FIG11C_SPRING.value,
        FIG11C_SPRING.decimals,
        spring.peak_hz,
        f"14.05 Hz is the spring model's undamped natural frequency ({spring.bending_hz:.4f} Hz, text with "
        "Fig. 6), quoted again here; the damped peak lies lower",
    )
    return out
