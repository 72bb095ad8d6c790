"""Output: files written atomically, tables, plots and reports.

* :mod:`~antibend.output.files` — atomic writes and vehicle files;
* :mod:`~antibend.output.plots` — figures (matplotlib, imported here only);
* :mod:`~antibend.output.report` — the ``reproduce`` outputs and report.
"""
