"""The worked example of docs/fit.md: the thesis's four tests, synthetic, and the fit.

    python docs/examples/four_tests.py

Writes docs/examples/four_tests/{load,inflation,torsion}.csv from known parameters with 1 %
noise (fixed seeds, so the files are reproducible to the digit), then runs

    tire2d fit load.csv --inflation inflation.csv --torsion torsion.csv \\
        --free EA GA K_rT --k-theta-linear --start thesis-2bar

and writes its table to docs/examples/four_tests/fit.txt. The load file holds the
load–deflection and load–counter-deflection tests (2 pressures × 6 points); the inflation
file 6 pressures; the torsion file 4 rotations at each of the 2 pressures.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np

from tire2d_core import preset
from tire2d_core.cli.commands import main
from tire2d_core.studies.fit import synthetic_inflation, synthetic_measurements, synthetic_torsion
from tire2d_core.studies.measurements import Measurements

HERE = Path(__file__).resolve().parent / "four_tests"
#: The "true" tire: the thesis's 2 bar set with a stiffer belt and sidewall, and
#: K_θ = C·P + D (2.1.20) with half of K_θ at 2 bar structural (thesis 2.1.2).
TRUE = preset("thesis-2bar").replace(EA=1.4e7, GA=1100.0, K_rT=1.4e5)
C, D = 0.15, 3e4
PRESSURES = (1e5, 2e5)


def write_files() -> None:
    parts = [
        synthetic_measurements(
            TRUE.replace(K_theta=C * P + D),
            [P],
            np.linspace(5e-3, 35e-3, 6),
            noise=0.01,
            counter_deflection=True,
            seed=i,
        )
        for i, P in enumerate(PRESSURES)
    ]

    def cat(a: str) -> np.ndarray:
        return np.concatenate([getattr(p, a) for p in parts])

    load = Measurements.from_arrays(
        cat("pressure"), cat("deflection"), cat("load"), cat("counter_deflection")
    )
    inflation = synthetic_inflation(TRUE, np.linspace(0.5e5, 3e5, 6), noise=0.01, seed=5)
    torsion = synthetic_torsion(
        TRUE,
        PRESSURES,
        np.radians([0.5, 1.0, 1.5, 2.0]),
        k_theta={P: C * P + D for P in PRESSURES},
        noise=0.01,
        seed=6,
    )
    head = "# synthetic, docs/examples/four_tests.py: thesis-2bar with EA=1.4e7 N, GA=1100 N,\n"
    head += "# K_rT=1.4e5 Pa, K_theta = 0.15 P + 3e4 Pa; 1 % noise\n"
    (HERE / "load.csv").write_text(head + load.to_csv())
    (HERE / "inflation.csv").write_text(head + inflation.to_csv())
    (HERE / "torsion.csv").write_text(head + torsion.to_csv())


def run_fit() -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        main(
            [
                "fit",
                str(HERE / "load.csv"),
                "--inflation",
                str(HERE / "inflation.csv"),
                "--torsion",
                str(HERE / "torsion.csv"),
                "--free",
                "EA",
                "GA",
                "K_rT",
                "--k-theta-linear",
                "--start",
                "thesis-2bar",
            ]
        )
    return out.getvalue()


if __name__ == "__main__":
    HERE.mkdir(exist_ok=True)
    write_files()
    table = run_fit()
    (HERE / "fit.txt").write_text(table)
    print(table, end="")
