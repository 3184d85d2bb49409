"""Reading inflation and torsion test CSVs: the format, and every bad input named by its line
(the same rules as the load–deflection file, tests/test_measurements.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tire2d_core.errors import MeasurementError
from tire2d_core.studies.measurements import MAX_BYTES, read_inflation, read_torsion

INFLATION = """\
# inflation rig, 2026-11-03
pressure_bar; expansion_mm
0; 0
1.0; 0.20

2.0; 0.39
"""

TORSION = """\
pressure_bar, rotation_deg, torque_Nm
2, 1.0, 228
2, -1.0, -227
0, 0, 0
0, 2.0, 150
"""


def test_good_inflation_file_in_si():
    m = read_inflation(INFLATION)
    assert len(m) == 3 and list(m.line) == [3, 4, 6]
    np.testing.assert_allclose(m.pressure, [0.0, 1e5, 2e5])
    np.testing.assert_allclose(m.expansion, [0.0, 0.20e-3, 0.39e-3])
    again = read_inflation(m.to_csv())
    np.testing.assert_allclose(again.expansion, m.expansion)


def test_good_torsion_file_in_si(tmp_path):
    f = tmp_path / "torsion.csv"
    f.write_text(TORSION)
    m = read_torsion(f)
    assert m.source == "torsion.csv" and len(m) == 4
    np.testing.assert_allclose(m.rotation, np.radians([1.0, -1.0, 0.0, 2.0]))
    np.testing.assert_allclose(m.torque, [228, -227, 0, 150])
    assert list(m.pressures) == [2e5, 0.0]
    again = read_torsion(m.to_csv().encode())
    np.testing.assert_allclose(again.rotation, m.rotation)


IH = "pressure_bar,expansion_mm\n"
TH = "pressure_bar,rotation_deg,torque_Nm\n"


@pytest.mark.parametrize(
    "text, expected",
    [
        ("pressure_bar\n2\n", "line 1 (header): missing column(s) expansion_mm"),
        ("pressure_bar,expansion_m\n2,0.0004\n", "give it as 'expansion_mm'"),
        (IH + "2,abc\n", "line 2: expansion_mm = 'abc' is not a number"),
        (IH + "2,nan\n", "line 2: expansion_mm = 'nan' is not a finite number"),
        (IH + "2,\n", "line 2: expansion_mm is empty"),
        (IH + ",0.4\n", "line 2: pressure_bar is empty"),
        (IH + "1,0.2\n2,-0.4\n", "line 3: expansion_mm = -0.4 must be >= 0"),
        (IH + "200,0.4\n", "pressure_bar = 200 is out of range [0, 10] bar (it looks like kPa"),
        (IH + "2,400\n", "line 2: expansion_mm = 400 is implausibly large"),
        (IH + "0,0.1\n2,0.4\n", "line 2: expansion_mm = 0.1 at 0 bar"),
        (IH + "1,0.0002\n2,0.0004\n", "line 3: the largest expansion_mm is 0.0004; that looks"),
        (IH + "0,0\n", "only 0 bar points"),
        (IH, "no measurements (only a header)"),
        ("", "the file is empty; it needs a header (pressure_bar, expansion_mm)"),
        (IH + "2,0.4,1\n", "line 2: 3 values for 2 columns"),
    ],
)
def test_bad_inflation_input_names_the_line(text, expected):
    with pytest.raises(MeasurementError) as e:
        read_inflation(text if text else b"")
    assert expected in str(e.value), str(e.value)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("pressure_bar,rotation_deg\n2,1\n", "missing column(s) torque_Nm"),
        ("pressure_bar,rotation_rad,torque_Nm\n2,0.02,220\n", "give it as 'rotation_deg'"),
        ("pressure_bar,rotation_deg,torque_kNm\n2,1,0.2\n", "give it as 'torque_Nm'"),
        (TH + "2,1,\n", "line 2: torque_Nm is empty"),
        (TH + "2,,220\n", "line 2: rotation_deg is empty"),
        (TH + "2,1,220\n2,45,9000\n", "line 3: rotation_deg = 45 is out of range [-30, 30]"),
        (TH + "2,1,2.2e5\n", "torque_Nm = 220000 is implausibly large (over 100000 N·m; it looks"),
        (TH + "2,1,-220\n", "line 2: torque_Nm = -220 and rotation_deg = 1 have opposite signs"),
        (TH + "2,0.01,2.2\n2,0.02,4.4\n", "line 3: the largest rotation_deg is 0.02; that looks"),
        (TH + "2,0,0\n", "every rotation_deg is 0"),
        (TH + "20,1,220\n", "pressure_bar = 20 is out of range"),
        (TH + "2,1,-220\n2,2,-440\n", "(and 1 more line(s) with problems)"),
    ],
)
def test_bad_torsion_input_names_the_line(text, expected):
    with pytest.raises(MeasurementError) as e:
        read_torsion(text)
    assert expected in str(e.value), str(e.value)


def test_size_limit_and_unreadable(tmp_path):
    big = IH + "2,0.4\n" * (MAX_BYTES // 6 + 1)
    with pytest.raises(MeasurementError, match="more than the limit"):
        read_inflation(big.encode())
    with pytest.raises(MeasurementError, match="cannot read"):
        read_torsion(tmp_path / "missing.csv")
    with pytest.raises(MeasurementError, match="not a text"):
        read_torsion(b"\xff\xfe\x00\x81binary")
    assert math.isclose(read_inflation(IH + "2,0.4\n").expansion[0], 4e-4)
