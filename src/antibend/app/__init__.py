"""The design explorer: ``antibend explore`` serves a local page where a design is changed live.

* :mod:`~antibend.app.design` — the page's state (:class:`Design`) and its URL form;
* :mod:`~antibend.app.compute` — what each panel shows, computed by the library's analyses;
* :mod:`~antibend.app.page` — the Panel/Bokeh page, computing off the UI thread;
* :mod:`~antibend.app.server` — the local Bokeh server.

Needs the ``explore`` extra (Panel and Bokeh); :mod:`~antibend.app.design` and
:mod:`~antibend.app.compute` need only the core.
"""

__all__ = ["compute", "design", "page", "server"]
