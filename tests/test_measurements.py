"""Reading measurement CSVs for the fit: the format, and every bad input named by its line."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tire2d_core.errors import MeasurementError
from tire2d_core.studies.measurements import (
    MAX_BYTES,
    MAX_PRESSURES,
    Measurements,
    read_measurements,
)

GOOD = """\
# rig 3, 2026-11-02
pressure_bar, deflection_mm, load_kN, counter_deflection_mm
2.0, 10.0, 1.79, 0.55

2.0, 20.0, 3.67,
1.0, , 1.20, 0.70
"""


def test_good_file_in_si_with_lines_and_empty_cells():
    m = read_measurements(GOOD)
    assert len(m) == 3
    np.testing.assert_allclose(m.pressure, [2e5, 2e5, 1e5])
    np.testing.assert_allclose(m.load, [1790.0, 3670.0, 1200.0])
    assert m.deflection[0] == pytest.approx(0.010) and math.isnan(m.deflection[2])
    assert m.counter_deflection[0] == pytest.approx(0.55e-3)
    assert math.isnan(m.counter_deflection[1])
    assert list(m.line) == [3, 5, 6]  # comment and blank lines keep their numbers
    assert list(m.pressures) == [2e5, 1e5]  # order of first appearance
    assert m.has_counter_deflection


def test_file_path_bytes_and_semicolons(tmp_path):
    f = tmp_path / "rig.csv"
    f.write_text("pressure_bar;deflection_mm;load_kN\n2;10;1.8\n")
    m = read_measurements(f)
    assert m.source == "rig.csv" and len(m) == 1 and not m.has_counter_deflection
    assert len(read_measurements(b"pressure_bar,deflection_mm,load_kN\n2,10,1.8\n")) == 1


HEADER = "pressure_bar,deflection_mm,load_kN,counter_deflection_mm\n"


@pytest.mark.parametrize(
    "text, expected",
    [
        ("pressure_bar,load_kN\n2,1.8\n", "line 1 (header): missing column(s) deflection_mm"),
        (
            "pressure_bar,deflection_mm,load_N\n2,10,1800\n",
            "unknown column 'load_N'; give it as 'load_kN'",
        ),
        ("pressure_bar,deflection_m,load_kN\n2,0.01,1.8\n", "give it as 'deflection_mm'"),
        ("pressure_bar,deflection_mm,load_kN,load_kN\n2,10,1.8,1.8\n", "appears twice"),
        (HEADER + "2,10,1.8,0.5\n2,abc,3.6,0.9\n", "line 3: deflection_mm = 'abc' is not a number"),
        (HEADER + "2,10,nan,0.5\n", "line 2: load_kN = 'nan' is not a finite number"),
        (HEADER + "2,10,1.8,0.5\n2,20,inf,0.9\n", "line 3: load_kN = 'inf' is not a finite"),
        (HEADER + "2,10,-1.8,0.5\n", "line 2: load_kN = -1.8 must be positive"),
        (HEADER + "2,10,0,0.5\n", "line 2: load_kN = 0 must be positive"),
        (HEADER + "2,-10,1.8,0.5\n", "line 2: deflection_mm = -10 must be positive"),
        (HEADER + "2,10,1.8\n", "line 2: 3 values for 4 columns"),
        (HEADER + "2,,1.8,\n", "line 2: neither deflection_mm nor counter_deflection_mm"),
        (HEADER + ",10,1.8,0.5\n", "line 2: pressure_bar is empty"),
        (
            HEADER + "200,10,1.8,0.5\n",
            "line 2: pressure_bar = 200 is out of range [0, 10] bar (it looks like kPa",
        ),
        (HEADER + "2,10,1800,0.5\n", "line 2: load_kN = 1800 kN is implausibly large"),
        (
            HEADER + "2,0.010,1.8,0.0005\n2,0.020,3.6,0.0009\n",
            "line 3: the largest deflection_mm is 0.02; that looks like metres",
        ),
        (
            HEADER + "2,10,1.8,0.5\n2,20,3.6,500\n",
            "line 3: counter_deflection_mm = 500 is implausibly large",
        ),
        ("", "the file is empty"),
        ("# only a comment\n\n", "the file is empty"),
        (HEADER, "no measurements (only a header)"),
    ],
)
def test_bad_input_names_the_line_and_the_problem(text, expected):
    with pytest.raises(MeasurementError, match=None) as e:
        read_measurements(text if text else b"")
    assert expected in str(e.value), str(e.value)


def test_several_bad_lines_report_the_first_and_count_the_rest():
    text = HEADER + "2,10,-1,0.5\n2,20,-2,0.9\n2,30,-3,1.2\n"
    with pytest.raises(
        MeasurementError,
        match=r"line 2: .* \(and 2 more line\(s\) with "
        r"problems\)",
    ):
        read_measurements(text)


def test_size_limits(tmp_path):
    big = HEADER + "2,10,1.8,0.5\n" * (MAX_BYTES // 13 + 10)
    with pytest.raises(MeasurementError, match=r"more than the limit of 1000000 bytes"):
        read_measurements(big)
    f = tmp_path / "big.csv"
    f.write_text(big)
    with pytest.raises(MeasurementError, match=r"big.csv: \d+ bytes is more than the limit"):
        read_measurements(f)
    with pytest.raises(MeasurementError, match=r"<upload>: \d+ bytes is more than"):
        read_measurements(big.encode())
    many = HEADER + "".join(f"{0.5 * i:g},10,1.8,0.5\n" for i in range(MAX_PRESSURES + 1))
    with pytest.raises(MeasurementError, match="distinct pressures is more than the limit"):
        read_measurements(many)


def test_unreadable_inputs():
    with pytest.raises(MeasurementError, match="cannot read"):
        read_measurements("/nonexistent/data.csv")
    with pytest.raises(MeasurementError, match="not a text"):
        read_measurements(b"\xff\xfe\x00\x81binary")


def test_from_arrays_checks_like_the_reader():
    m = Measurements.from_arrays([2e5, 2e5], [0.01, 0.02], [1800.0, 3600.0])
    assert len(m) == 2 and m.where(1) == "point 2"
    with pytest.raises(MeasurementError, match="point 2: load_kN = -3.6 must be positive"):
        Measurements.from_arrays([2e5, 2e5], [0.01, 0.02], [1800.0, -3600.0])
    with pytest.raises(MeasurementError, match="deflection_m has 1 values"):
        Measurements.from_arrays([2e5, 2e5], [0.01], [1800.0, 3600.0])


def test_to_csv_reads_back_the_same_points():
    m = read_measurements(GOOD)
    again = read_measurements(m.to_csv())
    for a in ("pressure", "deflection", "load", "counter_deflection"):
        np.testing.assert_allclose(getattr(again, a), getattr(m, a), rtol=1e-12)
