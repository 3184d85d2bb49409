"""Text from outside the app on the page: always shown as text, never as markup.

Panel's HTML pane puts its string into the page as HTML, and its Markdown pane (``Alert``
too) renders Markdown with raw HTML allowed. So a value a link, a file or its name supplies
(``?EI=<img src=x onerror=...>``, a CSV header ``[x](javascript:...)``), and any message
quoting one, must not reach them as it is. Two ways, one rule:

- :func:`literal` turns text into markup that an HTML *and* a Markdown pane show as it is:
  every ASCII punctuation character (all of HTML's and Markdown's syntax) becomes a numeric
  character reference, which both read as a plain character, never as syntax; line breaks
  become ``<br>``. Use it for the outside part of markup the app writes itself.
- :class:`TextAlert` is an ``Alert`` whose ``object`` is plain text: it is passed through
  :func:`literal` when drawn, so a message pane cannot forget it. ``.object`` keeps the text.

Bokeh widgets (Select options, FloatInput, tooltips' ``@field`` values) show text as text;
Bokeh's titles and axis labels read ``$$...$$`` as TeX, so text from files goes there as
:class:`bokeh.models.PlainText` (see :func:`plain`).
"""

from __future__ import annotations

import re
from typing import Any

import panel as pn
from bokeh.models import PlainText

__all__ = ["literal", "plain", "TextAlert"]

_SYNTAX = re.compile(r"[!-/:-@\[-`{-~]")  # every ASCII punctuation character
_LINE_BREAK = re.compile(r"\r\n|\r|\n")


def literal(text: Any) -> str:
    """``str(text)`` as markup that HTML and Markdown panes show character for character."""
    lines = _LINE_BREAK.split(str(text))
    return "<br>".join(_SYNTAX.sub(lambda m: f"&#{ord(m.group())};", line) for line in lines)


def plain(text: str) -> PlainText:
    """A Bokeh title or axis label that is shown as it is (a ``str`` may be read as TeX)."""
    return PlainText(text=text)


class TextAlert(pn.pane.Alert):
    """A Panel ``Alert`` for messages: its ``object`` is plain text, shown as it is (no
    Markdown, no HTML); line breaks in it start new lines."""

    def _transform_object(self, obj: Any) -> dict[str, Any]:
        # the hook Panel's ModelPane documents for subclasses: the object -> model properties
        return super()._transform_object(literal("" if obj is None else obj))


def message_box(css_class: str, alert_type: str = "danger", width: int = 1060) -> TextAlert:
    """A tab's message line: hidden and empty until a message is put in it (plain text)."""
    return TextAlert(
        "",
        alert_type=alert_type,
        visible=False,
        width=width,
        margin=(5, 10),
        css_classes=[css_class],
    )
