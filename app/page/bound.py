"""Bare Bokeh widgets bound to the parameters of a ``param`` state: the sidebar's controls.

As Panel widgets the sidebar's 30 controls were most of a session's Panel→Bokeh conversion
(Panel links, checks and styles each one when a page is sent; issue 24). As Bokeh models they
are made once, with the rest of a prebuilt set (:mod:`app.serve.pool`), and a page's
conversion only hands them over. The state stays ``param``: :func:`bind` keeps one widget
property and one parameter equal both ways, so the URL, the units, the prescribed input, the
player and every watcher of the state work as before.

A value the server sets on a widget comes back from Bokeh as a change, at once or when a held
document (``pn.io.hold()``) lets go; :class:`Echoes` remembers such values so that only a
user's own changes set the state.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import param
from bokeh.models import Checkbox, RadioButtonGroup, Select, Toggle

__all__ = [
    "Echoes",
    "bind",
    "select",
    "radio_buttons",
    "checkbox",
    "toggle",
    "WIDGET_MARGIN",
    "PRIMARY_CSS",
]

#: a Panel widget's margin (top/bottom, left/right) [px]: the page looks as it did
WIDGET_MARGIN = (5, 10)
#: Panel's primary blue for a primary button: Bokeh's own lighter blue has too little
#: contrast with the white label (axe-core: 3.9:1 against the 4.5:1 needed; this is 5.1:1)
PRIMARY_CSS = (
    ".bk-btn-primary { background-color: #0072b5; border-color: #005d94; }"
    ".bk-btn-primary:hover, .bk-btn-primary.bk-active { background-color: #005d94; }"
)


class Echoes:
    """The last value the server set on one widget property, until Bokeh reports it back.

    Only the last counts: under a held document Bokeh combines several changes of one
    property into one report, of the last value."""

    def __init__(self) -> None:
        self._value: Any = _NOTHING

    def expect(self, old: Any, new: Any) -> None:
        """``new`` replaces ``old``: Bokeh will report it (only if it differs)."""
        if not _same(old, new):
            self._value = new

    def seen(self, value: Any) -> bool:
        """Whether a reported ``value`` is the one the server set last. Either way that one
        is forgotten: the server's changes are reported before the next user change
        arrives, so a report that differs is the user's."""
        expected, self._value = self._value, _NOTHING
        return expected is not _NOTHING and _same(value, expected)


_NOTHING = object()


def _same(a: Any, b: Any) -> bool:
    return a == b or (a != a and b != b)  # NaN is the same as NaN


def bind(
    widget: Any,
    prop: str,
    state: param.Parameterized,
    name: str,
    to_widget: Callable[[Any], Any] = lambda v: v,
    from_widget: Callable[[Any], Any] = lambda v: v,
) -> None:
    """Keep ``widget.<prop>`` and ``state.<name>`` equal: the parameter shown through
    ``to_widget``, a user's change of the property setting the parameter through
    ``from_widget``."""
    echoes = Echoes()

    def show(value: Any) -> None:
        new = to_widget(value)
        echoes.expect(getattr(widget, prop), new)
        setattr(widget, prop, new)

    def changed(attr: str, old: Any, new: Any) -> None:
        if not echoes.seen(new):
            setattr(state, name, from_widget(new))

    widget.on_change(prop, changed)
    show(getattr(state, name))
    state.param.watch(lambda event: show(event.new), name)


def _choices(state: param.Parameterized, name: str) -> tuple[list[str], list[Any]]:
    """The labels and the values of a ``param.Selector``, in its order."""
    p = state.param[name]
    names = p.names or {str(v): v for v in p.objects}
    return list(names), list(names.values())


def select(state: param.Parameterized, name: str, **props: Any) -> Select:
    """A drop-down of a ``param.Selector``: its label as the title, its names as options."""
    labels, values = _choices(state, name)
    props.setdefault("margin", WIDGET_MARGIN)
    widget = Select(title=state.param[name].label, options=labels, value=labels[0], **props)
    shown, chosen = (lambda v: labels[values.index(v)]), (lambda s: values[labels.index(s)])
    bind(widget, "value", state, name, shown, chosen)
    return widget


def radio_buttons(state: param.Parameterized, name: str, **props: Any) -> RadioButtonGroup:
    """A row of buttons of a ``param.Selector``, the selected one pressed."""
    labels, values = _choices(state, name)
    props.setdefault("margin", WIDGET_MARGIN)
    widget = RadioButtonGroup(labels=labels, active=0, **props)
    bind(widget, "active", state, name, values.index, values.__getitem__)
    return widget


def checkbox(state: param.Parameterized, name: str, **props: Any) -> Checkbox:
    """A checkbox of a ``param.Boolean``, its label beside it."""
    props.setdefault("margin", WIDGET_MARGIN)
    widget = Checkbox(label=state.param[name].label, **props)
    bind(widget, "active", state, name, bool, bool)
    return widget


def toggle(state: param.Parameterized, name: str, **props: Any) -> Toggle:
    """A button that stays pressed while a ``param.Boolean`` is true."""
    props.setdefault("margin", WIDGET_MARGIN)
    props.setdefault("stylesheets", [PRIMARY_CSS])
    widget = Toggle(**props)
    bind(widget, "active", state, name, bool, bool)
    return widget
