"""The explorer page: inputs, plots and tables of one design, redrawn off the UI thread.

Panel on Bokeh: the inputs are Panel widgets, the plots Bokeh figures whose data sources
are replaced on each redraw.  Every computation runs on a worker thread
(:class:`_Latest`): the event loop only parses the fields, starts the work and draws
its result, so the page never freezes, and of the changes that arrive while one is
being computed only the latest is computed next.  The FRF and mode table of every
session have worker threads of their own, so that a page's first view never waits
behind other pages' slower panels, and a view computed for one session is shared with
every session that shows the same design (:data:`SHARED`).
"""

from __future__ import annotations

import asyncio
import html
import io
import math
import tempfile
import threading
import time
from collections import OrderedDict
from concurrent.futures import Future
from functools import partial
from pathlib import Path
from urllib.parse import urlencode

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Span
from bokeh.plotting import figure

from antibend.analysis.results import ModeNotFound
from antibend.output.files import save_vehicle
from antibend.parameters import ParameterError, get_preset, parameter_keys, sections

from .compute import bending_continuation, comfort_curve, response_view, strength_table
from .design import (
    CHOICES,
    Design,
    design_from_query,
    design_query,
    field_text,
    parameter_value,
    slider_position,
    slider_values,
    with_field,
)

__all__ = ["SHARED", "ExplorePage", "SharedResults"]

#: Colours of the FRF curves (Bokeh's Category10).
_COLOURS = {
    "carbody centre": "#1f77b4",
    "bars middle": "#ff7f0e",
    "carbody centre, no bars": "#7f7f7f",
    "carbody centre, spring model": "#2ca02c",
}
#: The mode table lists the modes up to this frequency [Hz] (twice the FRF's band).
MODE_TABLE_MAX_HZ = 200.0
_POSITION_COLOURS = {"centre": "#1f77b4", "front": "#d62728", "rear": "#9467bd"}
#: Sections whose card is open when the page loads (the bars and their fastenings).
OPEN_SECTIONS = ("fastening", "bars")
#: Errors shown in the page (the command line's one-line errors).
_USER_ERRORS = (ParameterError, ModeNotFound)


class SharedResults:
    """The results of pure functions of a design, computed once for every session that asks.

    Twenty pages opened on one design compute its FRF, bending branch and comfort curve
    once: the first request computes, the others wait for the same result.  The latest
    ``size`` results are kept.

    Parameters
    ----------
    size : int
        Results kept.
    """

    def __init__(self, size: int = 64):
        self._size = size
        self._lock = threading.Lock()
        self._futures: OrderedDict = OrderedDict()

    def compute(self, function, design: Design):
        """``function(design)``, or the result another session computed for the same design.

        Parameters
        ----------
        function : callable
            A pure function of the design (``response_view``, ``bending_continuation``, ``comfort_curve``).
        design : Design
            The design.

        Returns
        -------
        object
            What ``function(design)`` returns: the same object for every session that asks
            while it is among the latest ``size`` results.
        """
        key = (function.__module__, function.__qualname__, design)
        with self._lock:
            future = self._futures.get(key)
            owner = future is None
            if owner:
                future = self._futures[key] = Future()
                while len(self._futures) > self._size:
                    self._futures.popitem(last=False)
            else:
                self._futures.move_to_end(key)
        if owner:
            try:
                future.set_result(function(design))
            except _USER_ERRORS as err:  # the design's own error: the same for every session
                future.set_exception(err)
            except BaseException as err:
                with self._lock:
                    self._futures.pop(key, None)
                future.set_exception(err)
        return future.result()


#: The results shared by the sessions of a server.
SHARED = SharedResults()


class _Latest:
    """Run ``compute(design)`` on a worker thread, coalescing requests: only the latest waits."""

    def __init__(self, compute, show, executor, doc):
        self._compute, self._show, self._executor, self._doc = compute, show, executor, doc
        self._pending: Design | None = None
        self._busy = False

    @property
    def busy(self) -> bool:
        """Whether a computation runs or waits."""
        return self._busy or self._pending is not None

    def request(self, design: Design) -> None:
        self._pending = design
        if not self._busy:
            self._busy = True
            asyncio.ensure_future(self._run())

    async def _run(self) -> None:
        loop = asyncio.get_running_loop()
        try:
            while self._pending is not None:
                design, self._pending = self._pending, None
                start = time.perf_counter()
                try:
                    result = await loop.run_in_executor(self._executor, self._compute, design)
                except _USER_ERRORS as err:
                    result = err
                elapsed = time.perf_counter() - start
                self._doc.add_next_tick_callback(partial(self._show, design, result, elapsed))
        finally:
            self._busy = False


def _field_label(key: str, info: dict) -> str:
    return f"{key.split('.', 1)[1]} [{info['unit']}]"


class ExplorePage:
    """The page of one browser session.

    Parameters
    ----------
    base : Design
        The design the server was started with (its choices fill a URL that omits them).
    executor : concurrent.futures.Executor
        Worker threads shared by the sessions (the FRF and mode table).
    query : mapping, optional
        The URL's query parameters; a valid one restores the design it encodes.
    slow_executor : concurrent.futures.Executor, optional
        Worker threads of the bending branch and the comfort curve (default ``executor``).
    shared : SharedResults, optional
        Results shared with the other sessions (default: none, each page computes its own).
    """

    def __init__(self, base: Design, executor, query=None, slow_executor=None, shared: SharedResults | None = None):
        self._doc = pn.state.curdoc
        self._syncing = False
        self.error = pn.pane.HTML("", visible=False, css_classes=["explore-error"])
        self.design = base
        if query:
            try:
                self.design = design_from_query(query, base)
            except ParameterError as err:
                self._show_error(err)
        self.views = 0
        self._changed_at = time.perf_counter()
        self._build_inputs()
        self._build_outputs()
        slow = executor if slow_executor is None else slow_executor

        def sharing(function):
            return function if shared is None else partial(shared.compute, function)

        def panel(function, show, pool):
            return _Latest(sharing(function), self._then_activity(show), pool, self._doc)

        self._response = panel(response_view, self._show_response, executor)
        self._continuation = panel(bending_continuation, self._show_continuation, slow)
        self._comfort = panel(comfort_curve, self._show_comfort, slow)
        self._strength = panel(strength_table, self._show_strength, slow)

    # Inputs ---------------------------------------------------------------------------------
    def _build_inputs(self) -> None:
        d = self.design
        self.choices = {
            name: pn.widgets.Select(label=name, options=list(allowed), value=getattr(d, name), width=125)
            for name, allowed in CHOICES.items()
        }
        for name, widget in self.choices.items():
            widget.param.watch(partial(self._on_choice, name), "value")
        keys = parameter_keys(d.vehicle)
        preset = get_preset(d.preset)
        self.fields: dict[str, pn.widgets.TextInput] = {}
        cards = []
        for section in sections():
            rows = []
            for key, info in keys.items():
                if not key.startswith(section + "."):
                    continue
                widget = pn.widgets.TextInput(
                    label=_field_label(key, info),
                    value=field_text(d.value(key)),
                    description=f"{key}: {info['doc']}",
                    css_classes=[f"field-{key.replace('.', '-')}"],
                    width=230,
                )
                widget.param.watch(partial(self._on_field, key), "value")
                self.fields[key] = widget
                note = f"{info['allowed']}; preset {field_text(parameter_value(preset, key))}"
                rows += [widget, pn.pane.HTML(f"<small>{html.escape(note)}</small>")]
            collapsed = section not in OPEN_SECTIONS
            # a collapsed card's fields are built into the page when it is first opened: most of
            # a page's cost is the models of its widgets (the fields exist, and take values, already)
            card = pn.Card(*([] if collapsed else rows), title=section, collapsed=collapsed, width=260)
            if collapsed:
                card.param.watch(partial(self._fill_card, card, rows), "collapsed")
            cards.append(card)
        self.speeds = pn.widgets.TextInput(
            label="comfort speeds [km/h]",
            value=d.speeds,
            description="LIST (80,120,160) or START:STOP:N (80:200:13), as every command's --speeds",
            css_classes=["field-speeds"],
            width=260,
        )
        self.speeds.param.watch(self._on_speeds, "value")
        self.slider_key = pn.widgets.Select(label="slider moves", options=list(keys), value=d.slider, width=260)
        self.slider_key.param.watch(self._on_slider_key, "value")
        self.slider = pn.widgets.DiscreteSlider(label=d.slider, options=[0.0], value=0.0, width=260)
        self._set_slider()
        self.slider.param.watch(self._on_slider, "value")
        self.download = pn.widgets.FileDownload(
            callback=self._toml, filename="design.toml", label="Save this design (TOML)", embed=False, width=260
        )
        self.link = pn.pane.HTML("", css_classes=["design-link"])
        self.sidebar = pn.Column(
            pn.Row(*list(self.choices.values())[:2]),
            pn.Row(*list(self.choices.values())[2:4]),
            self.choices["weighting"],
            self.speeds,
            self.slider_key,
            self.slider,
            self.download,
            self.link,
            *cards,
            width=300,
        )

    @staticmethod
    def _fill_card(card, rows, event) -> None:
        if not event.new and not card.objects:
            card.objects = rows

    def _set_slider(self) -> None:
        values = slider_values(self.design.vehicle, self.design.slider)
        options = {}
        for v in values:
            label = field_text(v) if math.isinf(v) else f"{v:.4g}"
            options[field_text(v) if label in options else label] = float(v)
        target = slider_position(self.design.vehicle, self.design.slider)
        self._syncing = True
        try:
            self.slider.param.update(label=self.design.slider, options=options, value=float(target))
        finally:
            self._syncing = False

    def _on_choice(self, name, event) -> None:
        if self._syncing:
            return
        self._set_design(Design(**{**self._choices_of(self.design), name: event.new}))

    def _choices_of(self, design: Design) -> dict:
        return {f: getattr(design, f) for f in ("vehicle", "preset", *CHOICES, "slider", "speeds", "modes", "elements")}

    def _on_speeds(self, event) -> None:
        if self._syncing:
            return
        try:
            design = Design(**{**self._choices_of(self.design), "speeds": event.new.strip()})
        except ParameterError as err:
            self._show_error(err)
            return
        self._set_design(design)

    def _on_field(self, key, event) -> None:
        if self._syncing:
            return
        try:
            vehicle = with_field(self.design.vehicle, key, event.new)
        except ParameterError as err:
            self._show_error(err)
            return
        self._set_design(Design(**{**self._choices_of(self.design), "vehicle": vehicle}))
        if key == self.design.slider:
            if slider_position(vehicle, key) in self.slider.options.values():
                self._sync(self.slider, slider_position(vehicle, key))
            else:
                self._set_slider()

    def _on_slider_key(self, event) -> None:
        self.design = Design(**{**self._choices_of(self.design), "slider": event.new})
        self._set_slider()
        self._set_design(self.design)

    def _on_slider(self, event) -> None:
        if self._syncing:
            return
        key = self.design.slider
        try:
            vehicle = with_field(self.design.vehicle, key, field_text(event.new))
        except ParameterError as err:
            self._show_error(err)
            return
        self._sync(self.fields[key], field_text(event.new))
        self._set_design(Design(**{**self._choices_of(self.design), "vehicle": vehicle}))

    def _sync(self, widget, value) -> None:
        self._syncing = True
        try:
            widget.value = value
        finally:
            self._syncing = False

    def _set_design(self, design: Design) -> None:
        self.design = design
        self.error.visible = False
        self.refresh()

    def refresh(self) -> None:
        """Recompute every panel for the current design (on the worker threads)."""
        self._changed_at = time.perf_counter()
        self._response.request(self.design)
        self._update_link()

    def _update_link(self) -> None:
        query = urlencode(design_query(self.design))
        href = f"?{query}" if query else "?"
        self.link.object = f'<a class="design-link" href="{html.escape(href)}">Link to this design</a>'
        if pn.state.location is not None:
            pn.state.location.search = href if query else ""

    def toml_bytes(self) -> bytes:
        """The current design as the TOML file every command accepts (``--config``).

        Returns
        -------
        bytes
            The file's content (:func:`~antibend.output.files.save_vehicle` of the design's vehicle).
        """
        with tempfile.TemporaryDirectory() as folder:
            path = save_vehicle(self.design.vehicle, Path(folder) / "design.toml")
            return path.read_bytes()

    def _toml(self):
        return io.BytesIO(self.toml_bytes())

    def _show_error(self, err) -> None:
        self.error.object = (
            "<div class='error-message' style='color:#842029;background:#f8d7da;padding:6px 10px;"
            f"border-radius:4px'>{html.escape(str(err))}</div>"
        )
        self.error.visible = True

    # Outputs --------------------------------------------------------------------------------
    def _build_outputs(self) -> None:
        self.bending = pn.pane.HTML("", css_classes=["bending"])
        self.status = pn.pane.HTML("computing…", css_classes=["status"])
        self.activity = pn.pane.HTML("<small class='busy'>computing…</small>")
        fig = figure(
            height=330,
            sizing_mode="stretch_width",
            x_axis_type="log",
            y_axis_type="log",
            x_axis_label="frequency [Hz]",
            y_axis_label="|H| [m/m]",
            tools="pan,wheel_zoom,box_zoom,reset,save",
        )
        self.frf_sources = {}
        for name, colour in _COLOURS.items():
            source = ColumnDataSource({"f": [], "h": []})
            dashed = "dashed" if "," in name else "solid"
            fig.line("f", "h", source=source, color=colour, line_dash=dashed, line_width=2, legend_label=name)
            self.frf_sources[name] = source
        fig.legend.location = "bottom_left"
        fig.legend.label_text_font_size = "9pt"
        self.frf_figure = fig
        self.modes = pn.pane.DataFrame(None, index=False, float_format=lambda x: f"{x:.5g}", css_classes=["modes"])
        self.modes_note = pn.pane.HTML("")
        self.continuation = pn.pane.Bokeh(None, sizing_mode="stretch_width")
        self.comfort = pn.pane.Bokeh(None, sizing_mode="stretch_width")
        self.comfort_status = pn.pane.HTML("")
        self.strength = pn.pane.DataFrame(None, index=False, css_classes=["strength"])
        self.strength_status = pn.pane.HTML("")
        self.main = pn.Column(
            pn.pane.HTML("<h2>antibend explore</h2>"),
            self.error,
            pn.Row(self.bending, self.status, self.activity),
            pn.pane.Bokeh(fig, sizing_mode="stretch_width"),
            pn.Column(
                "**Modes** (character; mixed: no character holds half the kinetic energy)", self.modes, self.modes_note
            ),
            pn.Row(
                pn.Column("**Carbody bending along the slider's key**", self.continuation, sizing_mode="stretch_width"),
                pn.Column("**Comfort against speed**", self.comfort_status, self.comfort, sizing_mode="stretch_width"),
                sizing_mode="stretch_width",
            ),
            pn.Column(
                "**The bars' strength** (one bar; docs/strength.md)",
                self.strength_status,
                self.strength,
                sizing_mode="stretch_width",
            ),
            sizing_mode="stretch_width",
        )

    def _show_response(self, design: Design, view, elapsed: float) -> None:
        if design == self.design:  # the slower panels follow, so that the FRF has the CPU to itself
            self._continuation.request(design)
            self._comfort.request(design)
            self._strength.request(design)
        if isinstance(view, Exception):
            self._show_error(view)
            return
        self.views += 1
        for name, source in self.frf_sources.items():
            h = view.curves.get(name)
            source.data = {"f": view.frequency_hz, "h": h} if h is not None else {"f": [], "h": []}
        self.frf_figure.title.text = f"|H| per unit bogie displacement — {view.label}"
        shown = view.modes["f_n [Hz]"] <= MODE_TABLE_MAX_HZ
        self.modes.object = view.modes[shown]
        hidden = int((~shown).sum())
        self.modes_note.object = f"<small>{hidden} more above {MODE_TABLE_MAX_HZ:g} Hz</small>" if hidden else ""
        text = "—" if math.isnan(view.bending_hz) else f"{view.bending_hz:.2f}"
        self.bending.object = (
            f"<b>carbody bending f<sub>n</sub> = <span class='bending-hz'>{text}</span> Hz</b> "
            f"<small>({html.escape(design.label())})</small>"
        )
        self.status.object = (
            f"<small class='view' data-view='{self.views}'>view {self.views}: computed in "
            f"<span class='compute-ms'>{1e3 * view.elapsed_s:.0f}</span> ms "
            f"(<span class='round-ms'>{1e3 * elapsed:.0f}</span> ms with the hand-off; "
            f"<span class='server-ms'>{1e3 * (time.perf_counter() - self._changed_at):.0f}</span> ms since the change "
            "reached the server)</small>"
        )

    def _show_continuation(self, design: Design, result, elapsed: float) -> None:
        if isinstance(result, Exception):
            self._show_error(result)
            return
        key = result.key
        finite = np.isfinite(result.values)
        log = bool(np.all(result.values[finite] > 0)) and (
            key == "fastening.longitudinal_factor" or np.ptp(np.log10(result.values[finite])) > 1.5
        )
        unit = parameter_keys()[key]["unit"]
        fig = figure(
            height=300,
            sizing_mode="stretch_width",
            x_axis_type="log" if log else "linear",
            x_axis_label=f"{key} [{unit}]",
            y_axis_label="carbody bending f_n [Hz]",
            title=result.label,
            tools="pan,wheel_zoom,reset,save",
        )
        branch = result.bending_hz if result.branch_hz is None else result.branch_hz
        fig.line(result.values[finite], branch[finite], line_width=2, legend_label="continued branch")
        if not finite.all():
            fig.add_layout(Span(location=float(branch[~finite][0]), dimension="width", line_dash="dashed"))
        # Where the branch has lost the carbody-bending character, the mode that holds it.
        moved = finite & (np.asarray(result.follows, dtype=object) != "branch") if result.follows else finite & False
        if np.any(moved):
            fig.scatter(
                result.values[moved],
                result.bending_hz[moved],
                marker="triangle",
                size=8,
                legend_label="carbody bending by character (branch lost it)",
            )
        current = design.value(key)
        if current is not None and math.isfinite(current):
            i = np.flatnonzero(result.values == current)
            if i.size:
                fig.scatter([current], [result.bending_hz[i[0]]], size=10, color="#d62728")
        self.continuation.object = fig

    def _show_comfort(self, design: Design, result, elapsed: float) -> None:
        if isinstance(result, Exception):
            self.comfort_status.object = html.escape(str(result))
            return
        df, settings = result
        fig = figure(
            height=300,
            sizing_mode="stretch_width",
            x_axis_label="speed [km/h]",
            y_axis_label=f"a_w [m/s²] ({settings['weighting']})",
            title=f"track {settings['track']}, bars={design.bars}, fidelity {design.fidelity}",
            tools="pan,wheel_zoom,reset,save",
        )
        for position, colour in _POSITION_COLOURS.items():
            rows = df[df["position"] == position]
            fig.line(rows["speed_kmh"], rows["weighted_rms"], color=colour, line_width=2, legend_label=position)
        fig.legend.label_text_font_size = "9pt"
        fig.add_layout(fig.legend[0], "below")  # beside the data, never over a curve
        fig.legend.orientation = "horizontal"
        self.comfort.object = fig
        self.comfort_status.object = (
            f"<small class='comfort-done'>full vehicle, computed in {1e3 * elapsed:.0f} ms</small>"
        )

    def _show_strength(self, design: Design, result, elapsed: float) -> None:
        if isinstance(result, Exception):
            self.strength.object = None
            self.strength_status.object = f"<small>{html.escape(str(result))}</small>"
            return
        table, label = result
        self.strength.object = table
        self.strength_status.object = (
            f"<small class='strength-done'>{html.escape(label)}; computed in {1e3 * elapsed:.0f} ms</small>"
        )

    def _then_activity(self, show):
        """``show`` of a panel's result, followed by the activity line (also when ``show`` raises)."""

        def shown(design: Design, result, elapsed: float) -> None:
            try:
                show(design, result, elapsed)
            finally:
                self._update_activity()

        return shown

    def _update_activity(self) -> None:
        busy = any(task.busy for task in (self._response, self._continuation, self._comfort, self._strength))
        self.activity.object = "<small class='busy'>computing…</small>" if busy else "<small class='idle'>ready</small>"

    # Page -----------------------------------------------------------------------------------
    def layout(self):
        """The page's layout, without starting any computation.

        Returns
        -------
        panel.Row
            The sidebar (inputs) beside the main column (plots and tables).
        """
        return pn.Row(self.sidebar, self.main, sizing_mode="stretch_width")

    def view(self):
        """The page's layout (computation starts once the browser has loaded it).

        Returns
        -------
        panel.Row
            The layout of :meth:`layout`; :meth:`refresh` is registered to run on load.
        """
        pn.state.onload(self.refresh)
        return self.layout()
