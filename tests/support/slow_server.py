"""``tire2d serve`` with a solver made slow on purpose for one design, for the tests that the
server never waits on one session (issue 22).

``python -m tests.support.slow_server PORT`` serves the dashboard on 127.0.0.1:PORT; a
solve of a design with ``GA ==`` :data:`SLOW_GA` first spends :data:`SLOW_S` seconds busy
in Python (holding the GIL between the interpreter's switches, as the real solver's Python
parts do), then solves as usual; the θ_L root find of a prescribed load or deflection
(:func:`~tire2d_core.model.solver.theta_L_for`) of a design with ``GA ==``
:data:`SLOW_ROOT_GA` spends :data:`SLOW_ROOT_S` seconds so (the solves of that design are as
usual). Every other
design is solved as usual. Test support, not part of the product.
"""

from __future__ import annotations

import sys
import time

#: the shear stiffness GA [N] that makes a solve slow (inside the slider's range)
SLOW_GA = 1234.5
#: the shear stiffness GA [N] that makes the root find for a prescribed load slow
SLOW_ROOT_GA = 1234.25
#: how long such a solve spends before solving [s]
SLOW_S = 20.0
#: how long such a root find spends before finding [s] (longer: a study tab's test opens the
#: tab and runs the study within it, which on a busy 2-core machine took over 20 s)
SLOW_ROOT_S = 40.0


def _busy(seconds: float) -> None:
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        sum(range(1000))


def install() -> None:
    """Make :func:`tire2d_core.model.solver.solve` slow for GA == SLOW_GA and
    :func:`~tire2d_core.model.solver.theta_L_for` slow for GA == SLOW_ROOT_GA."""
    from tire2d_core.model import solver

    solve, theta_L_for = solver.solve, solver.theta_L_for

    def slow_solve(params, *args, **kwargs):
        if params.GA == SLOW_GA:
            _busy(SLOW_S)
        return solve(params, *args, **kwargs)

    def slow_theta_L_for(params, *args, **kwargs):
        if params.GA == SLOW_ROOT_GA:
            _busy(SLOW_ROOT_S)
        return theta_L_for(params, *args, **kwargs)

    solver.solve = slow_solve
    solver.theta_L_for = slow_theta_L_for


def main(argv: list[str]) -> int:
    from app.serve.server import serve

    install()
    return serve(port=int(argv[0]), address="127.0.0.1")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
