"""Hostile text through the command line: ``--params`` JSON, ``--set``, the fit's CSV and the
sweep's design CSV. Each is refused with one line on stderr and exit code 2, the offending
text quoted as text: no line break, no terminal escape sequence, no traceback."""

from __future__ import annotations

import csv
import json

import pytest

from tire2d_core.cli import main
from tire2d_core.cli.output import one_line

#: The page's payloads (tests/browser/test_browser_hostile_input.py) and one for a terminal:
#: a line break, an ANSI colour sequence and a right-to-left override.
PAYLOADS = {
    "tag": '<img src=x onerror="window.__pwned=1">',
    "script": "<script>window.__pwned=1</script>",
    "js_link": '<a href="javascript:window.__pwned=1">x</a>',
    "md_link": "[x](javascript:window.__pwned=1)",
    "terminal": "EI\n\x1b[31mred\x1b[0m\u202e",
}
IDS = list(PAYLOADS)
#: In a CSV file a line break ends the line, so the CSV payloads have none.
CSV_PAYLOADS = [p.replace("\n", "") for p in PAYLOADS.values()]


def _csv(path, *rows) -> str:
    with open(path, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)
    return str(path)


def _refused(args, capsys) -> str:
    """stderr of ``tire2d ARGS``, checked: exit 2, one line of printable text, no traceback."""
    code = main(args)
    out = capsys.readouterr()
    assert code == 2, out
    assert out.out == ""
    err = out.err
    assert err.endswith("\n") and err.count("\n") == 1, err
    line = err[:-1]
    assert line.startswith(f"tire2d {args[0]}: error: ")
    assert line.isprintable(), line  # no control characters left for a terminal to act on
    assert "Traceback" not in line
    return line


def _shown(payload: str, line: str) -> None:
    """The payload is in the message as text: as it is, or in Python escapes (repr)."""
    assert one_line(payload) in line or one_line(repr(payload)[1:-1]) in line, line


@pytest.mark.parametrize("payload", PAYLOADS.values(), ids=IDS)
def test_params_json_key_and_value(payload, tmp_path, capsys):
    path = tmp_path / "params.json"
    path.write_text(json.dumps({payload: 1.0}))
    line = _refused(["solve", "--theta-L-deg", "10", "--params", str(path)], capsys)
    assert "unknown parameter" in line
    _shown(payload, line)
    path.write_text(json.dumps({"EI": payload}))
    line = _refused(["solve", "--theta-L-deg", "10", "--params", str(path)], capsys)
    assert "EI must be a number (SI units)" in line
    _shown(payload, line)


@pytest.mark.parametrize("payload", PAYLOADS.values(), ids=IDS)
def test_set_name_and_value(payload, capsys):
    line = _refused(["solve", "--theta-L-deg", "10", "--set", f"EI={payload}"], capsys)
    assert "value must be a number (SI units)" in line
    _shown(payload, line)
    line = _refused(["curve", "--set", f"{payload}=1"], capsys)
    assert "unknown parameter" in line
    _shown(payload, line)


@pytest.mark.parametrize("payload", CSV_PAYLOADS, ids=IDS)
def test_fit_csv_header_cell_and_file_name(payload, tmp_path, capsys):
    header = _csv(tmp_path / "header.csv", ["pressure_bar", "deflection_mm", payload], [2, 10, 1.8])
    line = _refused(["fit", header, "--free", "EI"], capsys)
    assert "unknown column" in line
    _shown(payload, line)
    cells = ["pressure_bar", "deflection_mm", "load_kN"]
    cell = _csv(tmp_path / "cell.csv", cells, [2, 10, payload])
    line = _refused(["fit", cell, "--free", "EI"], capsys)
    assert "load_kN = " in line and "is not a number" in line
    _shown(payload, line)
    name = payload.replace("/", "_") + ".csv"  # '/' cannot be in a file name
    named = _csv(tmp_path / name, cells)
    line = _refused(["fit", named, "--free", "EI"], capsys)
    assert "no measurements" in line
    _shown(name, line)


@pytest.mark.parametrize("payload", CSV_PAYLOADS, ids=IDS)
def test_sweep_design_csv_column_and_cell(payload, tmp_path, capsys):
    out = str(tmp_path / "out.parquet")
    column = _csv(tmp_path / "column.csv", ["EI", payload], [6, 1])
    line = _refused(["sweep", "--designs", column, "--out", out], capsys)
    assert "unknown column(s)" in line
    _shown(payload, line)
    cell = _csv(tmp_path / "cell.csv", ["EI", "GA"], [6, payload])
    line = _refused(["sweep", "--designs", cell, "--out", out], capsys)
    assert "is not a number" in line
    _shown(payload, line)


def test_one_line_escapes_what_a_terminal_acts_on():
    assert one_line("a\nb\r\tc\x1b[31m\u202ed") == "a\\nb\\r\\tc\\x1b[31m\\u202ed"
    text = "EI='<img src=x>' is not a number in [0.1, 1000] N·m²; ünïcode kept"
    assert one_line(text) == text
