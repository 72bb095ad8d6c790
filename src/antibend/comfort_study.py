"""The comfort study: the full vehicle on one track over speeds and bars variants.

:func:`comfort_study` returns plain data (a :class:`ComfortStudy`: table rows,
PSDs and settings); its ``psd_figure`` / ``speed_figure`` methods and
:func:`comparison_figure` draw it (matplotlib imported lazily), and
:func:`report_markdown` writes the report text.  ``antibend comfort`` is the
command-line front end.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .analysis import natural_modes
from .comfort import Weighting, comfort_scale, sperling_index, weighted_rms
from .parameters import Vehicle
from .random_response import DEFAULT_BAND_HZ, RandomResponse, random_response, response_frequencies, wheelset_transfer
from .track import TrackSpectrum
from .vehicle import POSITIONS, build_vehicle_system

__all__ = ["ComfortStudy", "comfort_study", "comparison_figure", "report_markdown"]

_BARS_LABEL = {"none": "no bars", "spring": "bars as springs", "beam": "bars as beams"}


@dataclass(frozen=True)
class ComfortStudy:
    """Comfort of the full vehicle on one track, per speed, bars variant and position.

    Attributes
    ----------
    rows : list of dict
        One per (speed, bars, position) with ``speed_kmh``, ``bars``,
        ``position``, ``weighted_rms`` [m/s²], ``sperling_wz`` [-], ``n_mvz``
        [-] (None without a time-domain run), and the extra fields ``rms``
        [m/s², unweighted], ``td_weighted_rms`` [m/s²] (time domain, or None).
    responses : dict
        ``(bars, speed_kmh)`` → :class:`~antibend.random_response.RandomResponse`.
    settings : dict
        Track, weighting, model, speeds, band and run settings (for every output).
    bending_hz : dict
        ``bars`` → damped frequency of the full vehicle's carbody bending mode [Hz].
    bars_middle_rms : dict
        ``(bars, speed_kmh)`` → rms acceleration of the bars' middle [m/s²] (bars as beams).
    """

    rows: list[dict]
    responses: dict
    settings: dict
    bending_hz: dict = field(default_factory=dict)
    bars_middle_rms: dict = field(default_factory=dict)

    def value(self, speed_kmh: float, bars: str, position: str, key: str):
        for r in self.rows:
            if r["speed_kmh"] == speed_kmh and r["bars"] == bars and r["position"] == position:
                return r[key]
        raise KeyError((speed_kmh, bars, position))

    @property
    def speeds(self) -> list[float]:
        return list(self.settings["speeds_kmh"])

    @property
    def variants(self) -> list[str]:
        return list(self.settings["bars"])

    def title(self) -> str:
        s = self.settings
        return f"{s['vehicle']}, {s['model']}\n{s['track_description']}, {s['weighting_description']}"

    def psd_figure(self):
        """PSD of the carbody-centre acceleration at up to three speeds, one curve per bars variant."""
        from matplotlib.figure import Figure

        speeds = self.speeds
        chosen = sorted({speeds[0], speeds[len(speeds) // 2], speeds[-1]})
        fig = Figure(figsize=(7.5, 2.9 * len(chosen)), layout="constrained")
        axes = fig.subplots(len(chosen), 1, squeeze=False)[:, 0]
        for ax, v in zip(axes, chosen):
            top = 0.0
            for bars in self.variants:
                r: RandomResponse = self.responses[(bars, v)]
                ax.loglog(r.frequency_hz, r[POSITIONS["centre"]], lw=1.0, label=_BARS_LABEL[bars])
                top = max(top, float(r[POSITIONS["centre"]].max()))
            # the wheelbase-filter zeros reach down to rounding; show eight decades below the peak
            ax.set_ylim(top * 1e-8, top * 3)
            ax.set_xlim(0.5, 100)
            ax.set_title(f"carbody centre, {v:g} km/h", fontsize=9)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel("one-sided PSD [(m/s²)²/Hz]")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
        fig.suptitle(self.title(), fontsize=9)
        return fig

    def axis_label(self, key: str) -> str:
        """Axis label of a comfort column, naming its weighting."""
        w = self.settings["weighting"]
        return {
            "weighted_rms": f"a_w ({w}) [m/s²]",
            "sperling_wz": "Sperling Wz [-]",
            "n_mvz": "N_MVZ (EN 12299 Wb) [-]",
        }.get(key, key)

    def plot_against_speed(self, ax, position: str, key: str) -> None:
        """One curve per bars variant: comfort column ``key`` at ``position`` against speed."""
        for bars in self.variants:
            values = [self.value(v, bars, position, key) for v in self.speeds]
            ax.plot(self.speeds, values, marker="o", ms=3, label=_BARS_LABEL[bars])

    def speed_figure(self):
        """Weighted rms, Sperling Wz (and N_MVZ) against speed at the three positions."""
        from matplotlib.figure import Figure

        keys = ["weighted_rms", "sperling_wz"] + (["n_mvz"] if self.settings["time_domain"] else [])
        fig = Figure(figsize=(10, 2.8 * len(keys)), layout="constrained")
        axes = fig.subplots(len(keys), 3, squeeze=False, sharex=True)
        for j, position in enumerate(POSITIONS):
            for i, key in enumerate(keys):
                ax = axes[i, j]
                self.plot_against_speed(ax, position, key)
                ax.set_ylabel(self.axis_label(key), fontsize=8)
                ax.grid(True, alpha=0.3)
                if i == 0:
                    ax.set_title(position, fontsize=9)
                if i == len(keys) - 1:
                    ax.set_xlabel("speed [km/h]")
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(self.title(), fontsize=9)
        return fig


def comfort_study(
    vehicle: Vehicle,
    model,
    track: TrackSpectrum,
    speeds_kmh: Sequence[float],
    variants: Sequence[str],
    weighting: Weighting,
    *,
    time_domain: bool = False,
    duration_s: float = 300.0,
    seed: int = 0,
    band_hz: tuple[float, float] = DEFAULT_BAND_HZ,
    sample_rate_hz: float = 400.0,
    progress: Callable[[], None] | None = None,
) -> ComfortStudy:
    """Comfort indices of the full vehicle for every speed and bars variant.

    Parameters
    ----------
    vehicle : Vehicle
        Parameters (``vehicle.bogie`` for the bogies).
    model : antibend.studies.ModelChoice
        Fidelity of the carbody and bars.
    track : TrackSpectrum
        Track irregularity.
    speeds_kmh : sequence of float
        Speeds [km/h].
    variants : sequence of str
        Bars variants.
    weighting : Weighting
        Vertical weighting for ``weighted_rms`` (``N_MVZ`` is always EN 12299's ``Wb``).
    time_domain : bool
        Also run :func:`antibend.timedomain.simulate` for ``N_MVZ``.
    duration_s, seed, sample_rate_hz
        Time-domain run settings [s, -, Hz].
    band_hz : (float, float)
        Band of the frequency-domain integrals and of the profile [Hz].
    progress : callable, optional
        Called once per finished frequency-domain or time-domain run.
    """
    from .timedomain import simulate

    rows, responses, bending, middle = [], {}, {}, {}
    for bars in variants:
        system = build_vehicle_system(vehicle, bars, model.fidelity, modes=model.modes, elements=model.elements)
        modes = natural_modes(system)
        try:
            bending[bars] = float(modes.damped_frequency_hz[modes.find("carbody bending")])
        except KeyError:  # no mode dominated by the carbody's bending (an extreme parameter set)
            pass
        transfer = wheelset_transfer(system, response_frequencies(system, band_hz))
        for v in speeds_kmh:
            r = random_response(transfer, track, v / 3.6)
            responses[(bars, v)] = r
            names = [POSITIONS[p] for p in POSITIONS]
            cols = [r.outputs.index(n) for n in names]
            aw = weighted_rms(r.frequency_hz, r.psd[:, cols], weighting)
            wz = sperling_index(r.frequency_hz, r.psd[:, cols])
            rms = r.rms()[cols]
            if "bars middle" in r.outputs:
                middle[(bars, v)] = float(r.rms()[r.outputs.index("bars middle")])
            if progress:
                progress()
            n_mvz = td_aw = [None] * 3
            if time_domain:
                td = simulate(
                    system,
                    track,
                    v / 3.6,
                    duration_s,
                    seed=seed,
                    sample_rate_hz=sample_rate_hz,
                    band_hz=band_hz,
                    weighting=weighting,
                    outputs=names,
                )
                n_mvz, td_aw = list(td.n_mvz()), list(td.weighted_rms())
                if progress:
                    progress()
            for i, position in enumerate(POSITIONS):
                rows.append(
                    {
                        "speed_kmh": float(v),
                        "bars": bars,
                        "position": position,
                        "weighted_rms": float(aw[i]),
                        "sperling_wz": float(wz[i]),
                        "n_mvz": None if n_mvz[i] is None else float(n_mvz[i]),
                        "rms": float(rms[i]),
                        "td_weighted_rms": None if td_aw[i] is None else float(td_aw[i]),
                    }
                )
    order = {b: i for i, b in enumerate(variants)} | {p: i for i, p in enumerate(POSITIONS)}
    rows.sort(key=lambda r: (r["speed_kmh"], order[r["bars"]], order[r["position"]]))
    settings = {
        "vehicle": vehicle.name,
        "track": track.name,
        "track_description": track.description,
        "psd_convention": "one-sided; track S(Omega) in m^2/(rad/m); acceleration PSD in (m/s^2)^2/Hz",
        "weighting": weighting.name,
        "weighting_description": weighting.description,
        "fidelity": model.fidelity,
        "model": model.description,
        "speeds_kmh": [float(v) for v in speeds_kmh],
        "bars": list(variants),
        "band_hz": list(band_hz),
        "sperling_band_hz": [0.5, 30.0],
        "time_domain": bool(time_domain),
        "duration_s": float(duration_s) if time_domain else None,
        "seed": int(seed) if time_domain else None,
        "sample_rate_hz": float(sample_rate_hz) if time_domain else None,
        "bogie": {
            "mass": vehicle.bogie.mass,
            "pitch_inertia": vehicle.bogie.pitch_inertia,
            "wheelbase": vehicle.bogie.wheelbase,
            "axle_box_stiffness": vehicle.bogie.axle_box_stiffness,
            "axle_box_damping": vehicle.bogie.axle_box_damping,
        },
        "columns": {
            "speed_kmh": "km/h",
            "weighted_rms": "m/s^2, frequency domain",
            "sperling_wz": "-, spectral form 0.5-30 Hz",
            "n_mvz": "-, time domain, EN 12299 Wb (empty without --time-domain)",
        },
    }
    return ComfortStudy(rows, responses, settings, bending, middle)


def comparison_figure(studies: dict[str, ComfortStudy], key: str = "weighted_rms"):
    """``key`` against speed at the three positions for several studies (one row per study)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 2.9 * len(studies)), layout="constrained")
    axes = fig.subplots(len(studies), 3, squeeze=False, sharex=True)
    for i, (label, study) in enumerate(studies.items()):
        for j, position in enumerate(POSITIONS):
            ax = axes[i, j]
            study.plot_against_speed(ax, position, key)
            ax.set_title(f"{label}: {position}", fontsize=8)
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.set_ylabel(study.axis_label(key), fontsize=8)
            if i == len(studies) - 1:
                ax.set_xlabel("speed [km/h]")
    axes[0, 0].legend(fontsize=8)
    return fig


def _findings(study: ComfortStudy) -> list[str]:
    out = []
    s = study.settings
    speeds = study.speeds
    for bars, f in study.bending_hz.items():
        out.append(f"Carbody bending of the full vehicle with {_BARS_LABEL[bars]}: {f:.3f} Hz (damped).")
    if "none" in study.variants:
        for bars in (b for b in study.variants if b != "none"):
            for position in POSITIONS:
                ratio = np.array(
                    [
                        study.value(v, bars, position, "weighted_rms")
                        / study.value(v, "none", position, "weighted_rms")
                        for v in speeds
                    ]
                )
                lo, hi = int(np.argmin(ratio)), int(np.argmax(ratio))
                out.append(
                    f"{position}, {_BARS_LABEL[bars]} vs no bars: a_w changes by {100 * (ratio[lo] - 1):+.1f} % "
                    f"at {speeds[lo]:g} km/h to {100 * (ratio[hi] - 1):+.1f} % at {speeds[hi]:g} km/h."
                )
    worst = max(study.rows, key=lambda r: r["weighted_rms"])
    out.append(
        f"Largest a_w ({s['weighting']}): {worst['weighted_rms']:.4f} m/s² at the {worst['position']}, "
        f"{worst['speed_kmh']:g} km/h, {_BARS_LABEL[worst['bars']]}."
    )
    worst = max(study.rows, key=lambda r: r["sperling_wz"])
    out.append(
        f"Largest Sperling Wz: {worst['sperling_wz']:.3f} at the {worst['position']}, "
        f"{worst['speed_kmh']:g} km/h, {_BARS_LABEL[worst['bars']]}."
    )
    if s["time_domain"]:
        worst = max(study.rows, key=lambda r: r["n_mvz"])
        out.append(
            f"Largest N_MVZ: {worst['n_mvz']:.3f} ({comfort_scale(worst['n_mvz'])} on the EN 12299 scale) at the "
            f"{worst['position']}, {worst['speed_kmh']:g} km/h, {_BARS_LABEL[worst['bars']]}."
        )
        diff = max(abs(r["td_weighted_rms"] / r["weighted_rms"] - 1) for r in study.rows)
        out.append(
            f"Time-domain a_w over the whole {s['duration_s']:g}-s run agrees with the frequency-domain a_w "
            f"within {100 * diff:.2f} % (largest difference over all rows; with the default fixed-amplitude "
            "profile the whole-run mean square has no statistical scatter, and the difference is the first-order "
            "hold's sinc²(f Δt) attenuation and the profile's line spectrum)."
        )
    if study.bars_middle_rms:
        (b, v), a = max(study.bars_middle_rms.items(), key=lambda kv: kv[1])
        out.append(f"Largest rms acceleration of the bars' middle ({_BARS_LABEL[b]}): {a:.4f} m/s² at {v:g} km/h.")
    return out


def report_markdown(study: ComfortStudy) -> str:
    """The report of a comfort study as Markdown."""
    s = study.settings
    lines = [
        "# Ride comfort on a random track",
        "",
        f"* vehicle: {s['vehicle']}; bogies: m_b = {s['bogie']['mass']:g} kg, J_b = {s['bogie']['pitch_inertia']:g} "
        f"kg m², 2 a_b = {s['bogie']['wheelbase']:g} m, per axle box {s['bogie']['axle_box_stiffness']:g} N/m and "
        f"{s['bogie']['axle_box_damping']:g} N s/m",
        f"* track: {s['track']} — {s['track_description']} ({s['psd_convention']})",
        f"* weighting: {s['weighting']} — {s['weighting_description']}",
        f"* model: {s['model']} (fidelity {s['fidelity']})",
        f"* speeds: {', '.join(f'{v:g}' for v in s['speeds_kmh'])} km/h; bars: {', '.join(s['bars'])}",
        f"* frequency-domain integrals over {s['band_hz'][0]:g}–{s['band_hz'][1]:g} Hz; Sperling over 0.5–30 Hz",
    ]
    if s["time_domain"]:
        lines.append(
            f"* time domain: {s['duration_s']:g} s per run at {s['sample_rate_hz']:g} Hz, seed {s['seed']}, "
            "exact (first-order-hold) discretisation, periodic steady state; N_MVZ with EN 12299's Wb, "
            "5-s blocks, 95th percentile"
        )
        v_lo, v_hi = min(s["speeds_kmh"]) / 3.6, max(s["speeds_kmh"]) / 3.6
        f_lo, f_hi = s["band_hz"]
        lines.append(
            f"* profile: sum of harmonics with seeded random phases and amplitudes sqrt(2 S dOmega), one line every "
            f"1/{s['duration_s']:g} Hz, wavelengths V/{f_hi:g} Hz to V/{f_lo:g} Hz "
            f"({v_lo / f_hi:.3g}–{v_lo / f_lo:.4g} m at the lowest speed, {v_hi / f_hi:.3g}–{v_hi / f_lo:.4g} m at the highest)"
        )
    else:
        lines.append("* N_MVZ not computed (no time-domain run; use --time-domain)")
    lines += [
        "",
        "## Comfort",
        "",
        f"| speed [km/h] | bars | position | a_w {s['weighting']} [m/s²] | Sperling Wz | N_MVZ |",
        "|---|---|---|---|---|---|",
    ]
    for r in study.rows:
        n = "" if r["n_mvz"] is None else f"{r['n_mvz']:.3f}"
        lines.append(
            f"| {r['speed_kmh']:g} | {r['bars']} | {r['position']} | {r['weighted_rms']:.4f} | {r['sperling_wz']:.3f} | {n} |"
        )
    if study.bars_middle_rms:
        lines += [
            "",
            "## The bars' middle (bars as beams)",
            "",
            "| speed [km/h] | rms acceleration [m/s²] |",
            "|---|---|",
        ]
        lines += [
            f"| {v:g} | {a:.4f} |" for (_, v), a in sorted(study.bars_middle_rms.items(), key=lambda kv: kv[0][1])
        ]
    lines += ["", "## Findings", ""] + [f"* {f}" for f in _findings(study)]
    lines += ["", "Figures: `comfort_speed.png` (indices against speed), `psd_centre.png` (PSD at the centre).", ""]
    return "\n".join(lines)
