"""The Design tab's downloads of the design shown: its fields and load curve (CSV, in the
units shown), its parameters and results (JSON, SI units) and the report (one offline HTML
file, :mod:`app.page.report`). Each file is made when its button is pressed."""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import panel as pn

from tire2d_core.model.results import REGION_CODES

from ..design import Design, diff_text
from ..plots.modes import ModesShown
from ..state import DesignState
from ..units import csv_suffix, unit
from .report import report_filename, report_html

__all__ = ["Downloads"]


def _json_safe(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    if isinstance(x, np.generic):
        return _json_safe(x.item())
    return x


class Downloads(pn.viewable.Viewer):
    """The four download buttons under the results card.

    ``shown()`` is the (design, solution, load curve) on screen, or None before the first;
    ``pins()`` the pinned designs with their load curves (the report draws them);
    ``modes()`` what the Modes tab shows, or None (never opened: the report has no modes)."""

    def __init__(
        self,
        state: DesignState,
        shown: Callable[[], tuple[Design, Any, Any] | None],
        pins: Callable[[], list[tuple[Design, Any]]],
        modes: Callable[[], ModesShown | None] = lambda: None,
        **params: Any,
    ) -> None:
        super().__init__(**params)
        self.state, self.shown, self.pins, self.modes = state, shown, pins, modes
        self.download_fields = pn.widgets.FileDownload(
            callback=self.fields_csv,
            filename="tire2d_fields.csv",
            label="Fields CSV",
            color="default",
            width=150,
            css_classes=["download-fields"],
            embed=False,
        )
        self.download_curve = pn.widgets.FileDownload(
            callback=self.curve_csv,
            filename="tire2d_load_curve.csv",
            label="Load curve CSV",
            color="default",
            width=150,
            css_classes=["download-curve"],
            embed=False,
        )
        self.head = pn.pane.HTML(self._head(), margin=(0, 5))
        self.download_json = pn.widgets.FileDownload(
            callback=self.design_json,
            filename="tire2d_design.json",
            label="Parameters + results JSON",
            color="default",
            width=200,
            css_classes=["download-json"],
            embed=False,
        )
        self.download_report = pn.widgets.FileDownload(
            callback=self.report,
            filename=report_filename(),
            label="Report (HTML: plots, results, parameters)",
            color="default",
            width=310,
            css_classes=["download-report"],
            embed=False,
        )

    def __panel__(self):
        if getattr(self, "_layout", None) is None:
            self._layout = pn.Column(
                self.head,
                pn.Row(self.download_fields, self.download_curve, margin=0),
                self.download_json,
                self.download_report,
                margin=(5, 10),
                width=460,
            )
        return self._layout

    #: the report's help text (:class:`app.page.help.PageHelp`)
    HELP_TEXTS = {
        "download-report": (
            "Report",
            "One self-contained HTML file of this design: the plots, the results table, the "
            "parameters and the model options; opens offline.",
        )
    }

    def set_units(self) -> None:
        """The heading says the CSV files' units (those shown)."""
        self.head.object = self._head()

    def _head(self) -> str:
        csv_units = "m, N, Pa" if self.state.units == "si" else "in, lbf, psi"
        return f"<b>Downloads</b> (CSV in {csv_units}; JSON in SI units)"

    def fields_csv(self) -> io.StringIO:
        """The fields of the design shown, as the "Fields CSV" download."""
        if self.shown() is None:
            return io.StringIO("")
        _design, sol, _curve = self.shown()
        f = sol.fields
        names = {v: k for k, v in REGION_CODES.items()}
        cols = {
            "theta_rad": f.theta,
            "theta_deg": np.degrees(f.theta),
            **self._csv_columns(
                [
                    ("u_r", "m", f.u_r),
                    ("u_theta", "m", f.u_theta),
                    ("phi", "rad", f.phi),
                    ("N", "N", f.N),
                    ("V", "N", f.V),
                    ("M", "N·m", f.M),
                    ("pressure", "Pa", f.pressure),
                    ("x", "m", f.x),
                    ("y", "m", f.y),
                    ("curvature", "1/m", f.curvature),
                ]
            ),
        }
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        w.writerow([*cols, "region"])
        for i in range(len(f.theta)):
            w.writerow([f"{cols[c][i]:.10g}" for c in cols] + [names.get(int(f.region[i]), "?")])
        out.seek(0)
        return out

    def curve_csv(self) -> io.StringIO:
        """The load curve of the design shown, as the "Load curve CSV" download."""
        if self.shown() is None:
            return io.StringIO("")
        c = self.shown()[2]
        cols = {
            "theta_L_deg": c.theta_L_deg,
            **self._csv_columns(
                [
                    ("deflection", "m", c.deflection),
                    ("load", "N", c.load),
                    ("load_structural", "N", c.load_structural),
                    ("counter_deflection", "m", c.counter_deflection),
                    ("p_star", "Pa", c.p_star),
                ]
            ),
            "theta_s_deg": np.degrees(c.theta_s),
            **self._csv_columns([("contact_length", "m", c.contact_length)]),
        }
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        w.writerow(cols)
        for i in range(len(c.theta_L)):
            w.writerow([f"{cols[k][i]:.10g}" for k in cols])
        out.seek(0)
        return out

    #: column suffix of each SI unit in the CSV downloads in SI units (as they have always been)
    _SI_SUFFIX = {"m": "m", "N": "N", "Pa": "Pa", "N·m": "Nm", "1/m": "1_per_m", "rad": "rad"}

    def _csv_columns(self, columns: list[tuple[str, str, np.ndarray]]) -> dict[str, np.ndarray]:
        """CSV columns ``name_unit`` in the units shown: SI base units (m, N, Pa) or US (in,
        lbf, psi, lbf·in, 1/in); angles stay in rad and deg."""
        out = {}
        for name, si, data in columns:
            if self.state.units == "si" or si == "rad":
                out[f"{name}_{self._SI_SUFFIX[si]}"] = data
            else:
                u = unit(si, self.state.units)
                out[f"{name}_{csv_suffix(u)}"] = u.to_display(data)
        return out

    def design_dict(self) -> dict[str, Any]:
        """The design shown and its results (SI), as the JSON download holds them."""
        if self.shown() is None:
            return {}
        design, sol, _ = self.shown()
        return _json_safe(
            {
                "tire2d": "dashboard design",
                "units": "SI",
                "params": design.params.to_dict(),
                "theta_L_deg": design.theta_L_deg,
                "m": design.m,
                "corrected": design.corrected,
                "sidewall_law": design.sidewall_law,
                "results": sol.scalars(),
            }
        )

    def design_json(self) -> io.StringIO:
        """The "Parameters + results JSON" download."""
        return io.StringIO(json.dumps(self.design_dict(), indent=2, allow_nan=False))

    def report(self) -> io.StringIO:
        """The "Report" download: one self-contained HTML file (app/page/report.py)."""
        if self.shown() is None:
            return io.StringIO("")
        design, sol, curve = self.shown()
        pins = [
            (pin_curve, f"pin {k + 1}: {diff_text(p, design, self.state.units)}")
            for k, (p, pin_curve) in enumerate(self.pins())
        ]
        self.download_report.filename = report_filename()
        return io.StringIO(
            report_html(
                design,
                sol,
                curve,
                self.state.preset,
                mag=self.state.mag,
                pins=pins,
                units=self.state.units,
                modes=self.modes(),
            )
        )
