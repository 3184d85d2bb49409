"""The prebuild pool (app/serve/pool.py): filled to its size while idle, paused after a session
opens, a set handed out once, an empty pool answered with None (the session builds its own);
``--prebuild`` / $TIRE2D_PREBUILD read and checked; a real set (app.dashboard.Parts) is made
outside any document and gives the same page as one built fresh."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from app.serve.pool import DEFAULT_PREBUILD, PREBUILD_ENV, Pool, prebuild_size
from tire2d_core.errors import InputError


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def make_pool(size: int, pause_s: float = 3.0):
    counter = itertools.count()
    clock = Clock()
    built: list[object] = []

    def build():
        obj = ("set", next(counter))
        built.append(obj)
        return obj

    return Pool(size, build, clock=clock, pause_s=pause_s), clock, built


def fill(pool: Pool, clock: Clock, ticks: int = 100) -> int:
    """Run ``ticks`` refills 0.25 s apart; the number of sets built."""
    n = 0
    for _ in range(ticks):
        clock.t += 0.25
        n += pool.refill()
    return n


def test_fills_to_its_size_one_set_per_tick_and_no_more():
    pool, clock, built = make_pool(5)
    assert len(pool) == 0
    assert pool.refill() and len(pool) == 1  # one build per tick
    assert fill(pool, clock) == 4
    assert len(pool) == 5 and len(built) == 5


def test_a_session_takes_a_set_then_the_pool_refills_after_the_pause():
    pool, clock, built = make_pool(3, pause_s=3.0)
    fill(pool, clock)
    got = pool.take()
    assert got in built and len(pool) == 2
    clock.t += 2.9  # a session opened 2.9 s ago: still paused
    assert pool.paused() and not pool.refill()
    clock.t += 0.2
    assert pool.refill() and len(pool) == 3
    assert pool.taken == 1 and pool.missed == 0


def test_a_burst_larger_than_the_pool_gets_none_for_the_rest_and_no_build_meanwhile():
    pool, clock, built = make_pool(4)
    fill(pool, clock)
    got = []
    for _ in range(10):  # ten sessions 0.1 s apart: the pool stays paused throughout
        got.append(pool.take())
        clock.t += 0.1
        assert not pool.refill()
    assert sum(g is not None for g in got) == 4
    assert got[4:] == [None] * 6  # the caller builds its own (the server does: _session)
    assert pool.missed == 6 and len(built) == 4


def test_two_sessions_never_share_a_set():
    pool, clock, _ = make_pool(6, pause_s=0.0)
    handed = []
    for _ in range(40):  # takes and refills interleaved
        fill(pool, clock, ticks=3)
        for _ in range(2):
            s = pool.take()
            if s is not None:
                handed.append(s)
    assert len(handed) == len(set(handed)) > 30


def test_a_failed_build_leaves_the_pool_as_it_was(caplog):
    def build():
        raise RuntimeError("no")

    pool = Pool(2, build, clock=Clock())
    pool._tick()
    assert len(pool) == 0 and "building a set failed" in caplog.text
    assert pool.take() is None


def test_size_from_the_option_then_the_environment(monkeypatch):
    monkeypatch.delenv(PREBUILD_ENV, raising=False)
    assert prebuild_size() == DEFAULT_PREBUILD
    assert prebuild_size(0) == 0
    monkeypatch.setenv(PREBUILD_ENV, "7")
    assert prebuild_size() == 7
    assert prebuild_size(2) == 2  # the option wins
    monkeypatch.setenv(PREBUILD_ENV, "")
    assert prebuild_size() == DEFAULT_PREBUILD


@pytest.mark.parametrize(
    "value, env, needle",
    [
        (-1, None, "--prebuild = -1: give a number of sets >= 0"),
        (None, "ten", "$TIRE2D_PREBUILD = 'ten' is not a whole number"),
        (None, "-3", "$TIRE2D_PREBUILD = -3: give a number of sets >= 0"),
    ],
)
def test_bad_sizes_name_their_source(monkeypatch, value, env, needle):
    if env is None:
        monkeypatch.delenv(PREBUILD_ENV, raising=False)
    else:
        monkeypatch.setenv(PREBUILD_ENV, env)
    with pytest.raises(InputError, match=needle.replace("$", r"\$")):
        prebuild_size(value)


# ---------------------------------------------------------------------------- real sets
#: links that change what the prebuilt parts show: the design, the units, the prescribed
#: input, projector mode, a preset, and a link with problems (its notices)
LINKS = [
    {},
    {"EA": "20000000", "theta_L_deg": "12.5"},
    {"preset": "thesis-2bar", "EI": "9.5", "units": "us", "mag": "5"},
    {"prescribe": "deflection", "deflection": "0.02", "mode": "present"},
    {"EA": "nope", "theta_L_deg": "99", "zzz": "1"},
]


def _controls(sb) -> dict:
    """What the sidebar's controls show."""
    controls = {
        name: (c.slider.value, c.slider.start, c.slider.end, c.input.value, c.input.title)
        for name, c in {**sb.controls, **sb.prescribed_controls}.items()
    }
    visible = {k: c.panel.visible for k, c in sb.prescribed_controls.items()}
    return {"controls": controls, "visible": visible, "help": sb.help_texts()}


def _shown(dash) -> dict:
    """What a page shows of its design: the state, every control, the card, the figures' data."""
    from bokeh.models import ColumnDataSource

    from app.page.accessibility import figures_of

    sb = dash.sidebar
    sources = {}
    for fig in figures_of(dash.plots):
        unnamed = []
        for src in fig.select({"type": ColumnDataSource}):  # (in no fixed order)
            data = {k: repr(np.asarray(v).tolist()) for k, v in src.data.items()}  # NaN == NaN
            if src.name:
                sources[f"{fig.name}/{src.name}"] = data
            else:
                unnamed.append(repr(sorted(data.items())))
        sources[f"{fig.name}/unnamed"] = sorted(unnamed)
    axes = [ax.axis_label for f in figures_of(dash.plots) for ax in (*f.xaxis, *f.yaxis)]
    card = dash.design.card.object
    card = card[: card.index("data-q='compute_ms'")]  # the compute time differs
    return {
        "state": dict(dash.state.param.values()) | {"name": None},
        **_controls(sb),
        "reach": (sb.reach_note.visible, sb.reach_note.text),
        "card": card,
        "status": (dash.design.status.object, dash.design.status.alert_type),
        "axes": axes,
        "sources": sources,
        "help": dash.help._texts,
        "mode": dash.mode,
        "query": dash.query(),
    }


@pytest.mark.parametrize("query", LINKS, ids=lambda q: "&".join(q) or "bare")
def test_a_page_from_a_prebuilt_set_shows_what_a_fresh_page_shows(query):
    import panel as pn

    from app.dashboard import Dashboard, Parts
    from app.page.accessibility import figures_of
    from app.page.sidebar import Sidebar

    parts = Parts()
    assert pn.state.curdoc is None
    for fig in figures_of(parts.plots):  # made outside any document
        assert fig.document is None
    pooled = Dashboard(query=dict(query), parts=parts)
    fresh = Dashboard(query=dict(query))
    assert pooled.plots is parts.plots and pooled.sidebar is parts.sidebar
    a, b = _shown(pooled), _shown(fresh)
    for key in b:
        assert a[key] == b[key], key
    # the sidebar made before the link was read shows what one made after it shows
    assert _controls(pooled.sidebar) == _controls(Sidebar(fresh.state))


def test_a_set_is_not_shared_by_the_pages_made_from_two_sets():
    from app.dashboard import Dashboard, Parts

    one = Dashboard(query={"EI": "9.5"}, parts=Parts())
    two = Dashboard(query={}, parts=Parts())
    assert one.state is not two.state and one.plots is not two.plots
    assert one.sidebar is not two.sidebar
    assert one.state.EI == 9.5 and two.state.EI != 9.5
    assert one.sidebar.controls["EI"].input.value == 9.5
    assert two.sidebar.controls["EI"].input.value != 9.5


def test_a_late_tick_pauses_the_refill_as_a_session_opening_does():
    """The event loop busy (a class's pages still being sent): a tick that comes more than
    LATE_S late builds nothing, and the pool waits PAUSE_S from then."""
    from app.serve.pool import LATE_S, PAUSE_S, TICK_S

    pool, clock, built = make_pool(3, pause_s=PAUSE_S)
    pool._tick()
    assert len(built) == 1
    clock.t += TICK_S
    pool._tick()  # on time: builds
    assert len(built) == 2
    clock.t += TICK_S + LATE_S + 0.01  # late: the loop was held by other work
    pool._tick()
    assert len(built) == 2 and pool.paused()
    for _ in range(int(PAUSE_S / TICK_S) - 1):  # on time again, but within the pause
        clock.t += TICK_S
        pool._tick()
    assert len(built) == 2
    clock.t += 2 * TICK_S - 0.01  # (still within TICK_S + LATE_S of the last tick)
    pool._tick()
    assert len(built) == 3


def test_full_again_after_a_class_is_logged_once(caplog):
    """Once full, the pool says so again each time a class's sets are rebuilt (with the
    memory after the release: benchmarks/classroom.py waits for it before it samples)."""
    caplog.set_level("INFO", logger="tire2d.app")
    pool, clock, _ = make_pool(3)
    fill(pool, clock)
    assert caplog.text.count("prebuild pool full:") == 1
    assert "full again" not in caplog.text
    pool.take(), pool.take()
    clock.t += 3.1
    fill(pool, clock)
    assert caplog.text.count("prebuild pool full again: 3 sets ready") == 1
    fill(pool, clock)  # full: nothing built, nothing said
    assert caplog.text.count("full again") == 1
