"""Studies built on the solver kernel: measurements and fits (``measurements``, ``fit``),
Chapter 4's sensitivity studies (``sensitivity``), and design-space sweeps (``sampling``,
``sweep``, ``sweep_outputs``, ``sweep_store``). Each imports the kernel, never the
interfaces or the app.
"""
