"""The dashboard's tabs: one module per tab, each a view over the sidebar's design.

A tab takes a :class:`~app.design.DesignSource` and may import the state, the jobs, the
figures (:mod:`app.plots`) and the page parts (:mod:`app.page`), never another tab or the
dashboard (import-linter contracts in pyproject.toml; docs/architecture.md).
"""
