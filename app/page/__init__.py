"""Parts of the page that are not a tab: the sidebar's controls, Play θ_L, projector mode and
the narrow-screen layout, accessibility, the teaching text, the URL state and the downloads.

They may use the state and the figures, never a tab (import-linter contracts in pyproject.toml).
"""
