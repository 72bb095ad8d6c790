"""Studies: the article's, the convergence study and the comfort study, as plain data.

Nothing here draws or writes files; :mod:`antibend.output` does.

* :mod:`~antibend.studies.article` — the studies of the article (figures, tables, conclusions);
* :mod:`~antibend.studies.published` — the article's printed numbers, for comparison only;
* :mod:`~antibend.studies.convergence` — frequencies against mesh and mode count;
* :mod:`~antibend.studies.comfort` — the full vehicle over speeds and bars variants.
"""
