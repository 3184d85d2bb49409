"""Bokeh figure builders, one module per tab (``design.py`` draws the Design tab's figures).

Figures only: no widgets, no tabs (import-linter contracts in pyproject.toml).
"""
