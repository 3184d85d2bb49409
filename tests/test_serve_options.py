"""``tire2d serve`` options read without starting a server: the number of processes from
--num-procs or $TIRE2D_NUM_PROCS, and bad values refused in one line (exit 2); the pool's
size (--prebuild, $TIRE2D_PREBUILD) likewise, and the image sets it."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.serve.pool import DEFAULT_PREBUILD, PREBUILD_ENV
from app.serve.server import PROCS_ENV, num_procs, serve
from tire2d_core.errors import InputError


def test_num_procs_from_the_option_then_the_environment(monkeypatch):
    monkeypatch.delenv(PROCS_ENV, raising=False)
    assert num_procs() == 1
    assert num_procs(2) == 2
    assert num_procs(0) == 0  # one per core (Bokeh's meaning)
    monkeypatch.setenv(PROCS_ENV, "3")
    assert num_procs() == 3
    assert num_procs(1) == 1  # the option wins
    monkeypatch.setenv(PROCS_ENV, " ")
    assert num_procs() == 1


@pytest.mark.parametrize(
    "value, env, needle",
    [
        (-1, None, "--num-procs = -1: give a number of processes >= 1"),
        (None, "two", "$TIRE2D_NUM_PROCS = 'two' is not a whole number"),
        (None, "-2", "$TIRE2D_NUM_PROCS = -2: give a number of processes >= 1"),
    ],
)
def test_bad_values_name_their_source(monkeypatch, value, env, needle):
    if env is None:
        monkeypatch.delenv(PROCS_ENV, raising=False)
    else:
        monkeypatch.setenv(PROCS_ENV, env)
    with pytest.raises(InputError, match=needle.replace("$", r"\$")):
        num_procs(value)


def test_serve_refuses_a_bad_count_in_one_line(monkeypatch, capsys):
    monkeypatch.setenv(PROCS_ENV, "many")
    assert serve(port=1) == 2
    captured = capsys.readouterr()
    assert captured.out == ""  # errors go to stderr, as every other tire2d error does
    err = captured.err
    assert err.startswith("tire2d serve: error: $TIRE2D_NUM_PROCS = 'many'")
    assert err.endswith("\n") and len(err.splitlines()) == 1


def test_serve_refuses_a_bad_pool_size_in_one_line(monkeypatch, capsys):
    monkeypatch.delenv(PROCS_ENV, raising=False)
    monkeypatch.setenv(PREBUILD_ENV, "a class")
    assert serve(port=1) == 2
    err = capsys.readouterr().err
    want = "tire2d serve: error: $TIRE2D_PREBUILD = 'a class' is not a whole number of sets\n"
    assert err == want
    monkeypatch.delenv(PREBUILD_ENV)
    assert serve(port=1, prebuild=-1) == 2
    assert capsys.readouterr().err.startswith("tire2d serve: error: --prebuild = -1")


def test_the_image_sets_the_default_pool_size():
    dockerfile = (Path(__file__).resolve().parents[1] / "Dockerfile").read_text()
    assert f"{PREBUILD_ENV}={DEFAULT_PREBUILD}" in dockerfile
