"""The solver kernel (thesis chapters 2 and 3): inputs, the ring equations, the contact patch,
the sidewall regions, and the solution.

``params`` (inputs and their metadata), ``ring`` (the belt's ODEs, propagators, inflation),
``chebyshev``, ``contact`` (the flat patch), ``series`` (the thesis's finite series),
``support`` and ``regions`` (the sidewall beyond the patch), ``results`` and ``solver``
(``solve``, ``load_curve``). Imports only numpy, scipy and :mod:`tire2d_core.errors`.
"""
