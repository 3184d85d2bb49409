"""The "Design space" view without a browser (fast): loading a sweep's output, axes,
units, the current design's marker, bad files.  Not marked ``browser``."""

from __future__ import annotations

import math

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from app.dashboard import Dashboard
from app.tabs.design_space import MAX_POINTS, DesignSpace
from tire2d_core import preset
from tire2d_core.studies.sweep_outputs import evaluate_design


@pytest.fixture(scope="module")
def sweep_file(small_sweep):
    return small_sweep[0]


@pytest.fixture(scope="module")
def settings(small_sweep):
    return small_sweep[1]


@pytest.fixture(scope="module")
def dash():
    return Dashboard(query={})


def test_load_shows_designs_in_engineering_units_and_marks_current(sweep_file, settings, dash):
    view = DesignSpace(dash.state)
    assert not view.plot_pane.visible  # nothing to plot yet
    assert view.load_path(sweep_file)
    assert view.plot_pane.visible
    st = view.state()
    table = pq.read_table(sweep_file).to_pydict()
    assert st["message"] == ""
    assert st["x"] in ("EI", "P", "F_p") and st["y"] == "load_N_at_D_0.01m"
    assert st["n"] == 12
    # the y values are the file's loads in kN, x the inputs in their display units
    view.x_select.value, view.logx.value = "P", False
    xs = np.array(view.points.data["x"])
    assert np.allclose(xs, np.array(table["P"]) * 1e-5)  # Pa → bar
    ys = np.array(view.points.data["y"])
    assert np.allclose(ys, np.array(table["load_N_at_D_0.01m"]) * 1e-3, equal_nan=True)
    assert view.figure.xaxis[0].axis_label.text == "Inflation pressure P [bar]"
    assert view.figure.yaxis[0].axis_label.text == "Load at D = 10 mm [kN]"
    n_err = table["status"].count("error")
    assert n_err > 0 and f"{n_err} with errors" in view.summary.object
    # the current design (the 2 bar preset) is marked where the sweep's settings put it
    expect, _ = evaluate_design(preset("thesis-2bar"), settings)
    cur = view.current.data
    assert cur["x"] == [pytest.approx(2.0)]
    assert cur["y"] == [pytest.approx(expect["load_N_at_D_0.01m"] * 1e-3)]


def test_axes_change_and_log_scale(sweep_file, dash):
    view = DesignSpace(dash.state)
    view.load_path(sweep_file)
    view.y_select.value = "stiffness_N_per_m_at_F_2000N"
    view.x_select.value = "EI"
    view.logx.value = True
    table = pq.read_table(sweep_file).to_pydict()
    assert np.allclose(view.points.data["x"], np.log10(table["EI"]))
    assert view.figure.xaxis[0].axis_label.text == "log₁₀ Belt bending stiffness EI [N·m²]"
    assert view.figure.yaxis[0].axis_label.text.startswith("Vertical stiffness at F = 2 kN [kN/mm]")
    assert view.current.data["x"] == [pytest.approx(math.log10(6.0))]
    view.c_select.value = "p_star_Pa_at_F_2000N"
    assert view.colorbar.title.text == "P* at F = 2 kN [bar]"
    finite = [c for c in view.points.data["c"] if math.isfinite(c)]
    assert view.mapper.low == pytest.approx(min(finite))


def test_marker_follows_the_sidebar(sweep_file):
    d = Dashboard(query={})
    d.__panel__()
    view = d.tab("Design space")
    view.load_path(sweep_file)
    view.x_select.value, view.logx.value = "EI", False
    d.tabs.active = d.tab_index("Design space")
    d.state.apply_params(preset("thesis-2bar").replace(EI=12.0))
    assert view.current.data["x"] == [pytest.approx(12.0)]
    d.state.F_p = 1e6  # invalid: the last valid design stays marked
    assert d.design.status.alert_type == "danger"
    assert view.current.data["x"] == [pytest.approx(12.0)]
    # while another tab is shown the marker waits, and catches up when the tab is selected
    d.tabs.active = 0
    d.state.apply_params(preset("thesis-2bar").replace(EI=20.0))
    assert view.current.data["x"] == [pytest.approx(12.0)]
    d.tabs.active = d.tab_index("Design space")
    assert view.current.data["x"] == [pytest.approx(20.0)]


def test_bad_files_give_messages(tmp_path):
    view = DesignSpace()
    assert not view.load_bytes(b"not parquet at all", "x.parquet")
    assert not view.plot_pane.visible
    assert "x.parquet is not a readable Parquet file" in view.state()["message"]
    plain = tmp_path / "plain.parquet"
    pq.write_table(pa.table({"a": [1.0]}), plain)
    assert not view.load_path(plain)
    assert "is not the output of tire2d sweep" in view.state()["message"]
    assert not view.load_path(tmp_path / "none.parquet")
    assert "cannot read" in view.state()["message"]
    assert not view.load_bytes(b"0" * (101 * 2**20), "big.parquet")
    assert "the limit is 100 MB" in view.state()["message"]


def test_large_sweeps_are_sampled(sweep_file):
    t = pq.read_table(sweep_file)
    reps = MAX_POINTS // t.num_rows + 2
    big = pa.concat_tables([t] * reps).replace_schema_metadata(t.schema.metadata)
    view = DesignSpace()
    assert view.load_table(big, "big")
    assert view.state()["n"] == MAX_POINTS
    assert "random sample" in view.summary.object


def _mixed(sweep_file) -> tuple[pa.Table, list[bool]]:
    """The small sweep with the assumption warnings of every other ok design removed (the
    view reads only that column), one of them hostile text."""
    t = pq.read_table(sweep_file)
    texts = t.column("assumption_warnings").to_pylist()
    ok = [s == "ok" for s in t.column("status").to_pylist()]
    assert all(texts[i] for i in range(len(ok)) if ok[i])  # the sweep's own: all warned
    keep = [k % 2 == 0 for k in range(len(texts))]
    texts = [w if k else "" for w, k in zip(texts, keep, strict=True)]
    texts[keep.index(True)] = "<b>bold</b> [x](javascript:y)"
    col = t.schema.get_field_index("assumption_warnings")
    t = t.set_column(col, "assumption_warnings", pa.array(texts))
    return t, [bool(w) for w in texts]


def test_warned_designs_are_drawn_hollow_and_can_be_hidden(sweep_file):
    from app.tabs.design_space import WARNED_LABEL

    table, warned = _mixed(sweep_file)
    view = DesignSpace()
    assert view.hide_warned.disabled
    assert view.load_table(table, "mixed")
    assert not view.hide_warned.disabled and not view.hide_warned.value
    st = view.state()
    assert st["n"] == 12 and st["n_warned"] == sum(warned) and st["warned_shown"]
    assert view.warned_filter.booleans == warned
    assert view.inside_filter.booleans == [not w for w in warned]
    assert view.points.data["assumptions"][0] == "<b>bold</b> [x](javascript:y)"  # as text
    # hollow: no fill, the outline in the colour of the scale; its own legend entry
    glyph = view.warned_renderer.glyph
    assert glyph.fill_color is None and glyph.line_color["field"] == "c"
    labels = [item.label.value for item in view.figure.legend[0].items]
    assert WARNED_LABEL in labels
    x = np.asarray(view.points.data["x"])
    y = np.asarray(view.points.data["y"])
    on_plot = np.isfinite(x) & np.isfinite(y)
    n_warned = int(np.sum(on_plot & np.array(warned)))
    assert 0 < n_warned < int(on_plot.sum())
    assert f"{int(on_plot.sum())} points on this plot" in view.summary.object
    assert f"{n_warned} outside the model&#39;s assumptions &#40;hollow&#41;" in (
        view.summary.object
    )
    view.hide_warned.value = True
    assert not view.state()["warned_shown"]
    assert f"{int(on_plot.sum()) - n_warned} points on this plot" in view.summary.object
    assert "&#40;hidden&#41;" in view.summary.object
    view.hide_warned.value = False
    assert view.state()["warned_shown"]


def test_a_sweep_without_assumption_warnings_is_drawn_as_before(sweep_file):
    t = pq.read_table(sweep_file)
    old = t.drop_columns(["assumption_warnings"])
    view = DesignSpace()
    assert view.load_table(old, "format1")
    assert view.state()["n_warned"] == 0 and view.state()["n"] == 12
    assert "no assumption warnings in this file" in view.summary.object
