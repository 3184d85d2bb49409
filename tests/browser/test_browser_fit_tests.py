"""The "Fit to data" tab with the inflation and torsion files in headless Chromium: upload
the worked example's three files, fit, see the tests drawn with their model, the page's
numbers the core's. Screenshot: /tmp/shots/fit_four_tests.png."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from tire2d_core import preset
from tire2d_core.studies.fit import fit
from tire2d_core.studies.measurements import read_inflation, read_measurements, read_torsion

pytestmark = [pytest.mark.browser, pytest.mark.timeout(300)]

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "four_tests"


def test_upload_the_four_tests_and_fit(app):
    app.open()
    app.page.get_by_text("Fit to data", exact=True).click()
    app.page.locator(".fit-tab").wait_for()
    app.page.locator(".fit-upload input[type=file]").set_input_files(str(EXAMPLE / "load.csv"))
    app.page.locator(".fit-data-summary").filter(has_text="12 points at 1, 2 bar").wait_for()
    for kind in ("inflation", "torsion"):
        app.page.locator(f".fit-upload-{kind} input[type=file]").set_input_files(
            str(EXAMPLE / f"{kind}.csv")
        )
    app.page.locator(".fit-tests-summary").filter(has_text="8 torsion points").wait_for()
    assert "6 inflation points" in app.text()
    app.page.locator(".fit-free-EA input").check()
    app.page.locator(".fit-free-EI input").uncheck()
    app.page.locator(".fit-k-linear input").check()
    app.page.locator(".fit-run button").click()
    app.page.locator(".fit-result").filter(has_text="RMS residual").wait_for(timeout=120_000)
    api = fit(
        read_measurements(EXAMPLE / "load.csv"),
        ["EA", "GA", "K_rT"],
        start=preset("thesis-2bar"),
        k_theta_linear_in_pressure=True,
        inflation=read_inflation(EXAMPLE / "inflation.csv"),
        torsion=read_torsion(EXAMPLE / "torsion.csv"),
    )
    shown = float(app.page.locator(".fit-result [data-v=EA]").inner_text())
    assert math.isclose(shown, api.values["EA"] * 1e-3, rel_tol=1e-3)  # kN
    assert len(app.source("fit_inflation_model", "P")) == 7  # 0 bar and the 6 points
    app.page.locator(".fit-result").scroll_into_view_if_needed()
    app.page.screenshot(path="/tmp/shots/fit_four_tests.png", full_page=True)
    assert app.errors == []
