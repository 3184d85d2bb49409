"""The controls' help texts: one "?" button per control, one popover for all, made on demand.

A Panel ``description`` is two Bokeh models per widget (a ``Tooltip`` and its HTML content,
the text rendered as Markdown); the page had 23 of them, built, converted and serialized for
every visitor, and shown only on hover. Here the texts go to the browser in one model,
:attr:`PageHelp.model` (its ``tags``, which Bokeh keeps for user data; updated in place when
a text changes, e.g. the allowed range in other units), and a page script adds a small "?"
button to each control named in them (by the control's CSS class, e.g. ``input-EI``): an
element with the button role (not a ``<button>``: the control's own button stays the only
one in it), a Tab stop, opened by Enter, Space or a click. It opens one shared popover,
created on the first use, that shows the text as text (``textContent``, never markup) and
is read out (``role="status"``); Escape, a click elsewhere or the button again closes it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from bokeh.models import CustomJS, Div

__all__ = ["PageHelp"]

#: the page script: adds the buttons once the document is ready and again every second
#: (a widget that re-renders loses what was added to its shadow root)
_HELP_JS = """
const texts = () => (help.tags && help.tags[0]) || {};
const CSS = `:host { position: relative; }
.tire2d-help { position: absolute; top: -4px; right: -4px; width: 17px; height: 17px;
  padding: 0; border: 1px solid #555; border-radius: 50%; background: #fff; color: #1f1f1f;
  font: bold 11px/15px sans-serif; text-align: center; cursor: pointer; z-index: 2;
  box-sizing: border-box; user-select: none; }
.tire2d-help:focus-visible { outline: 2px solid #0b57d0; outline-offset: 1px; }`;
// a button or a group of buttons has no label row to hold the "?" above it: the control
// gives up 22 px on its right (its host's padding) and the "?" sits there, centred, off the
// buttons (over their corner it hid part of the label and took clicks meant for them)
const BESIDE = `:host { padding-right: 22px !important; }
.tire2d-help { top: calc(50% - 8.5px); right: 1px; }`;
const beside = (root) => root.querySelector('.bk-btn') !== null
  && ![...root.querySelectorAll('label')].some(l => l.textContent.trim());
let pop = null, owner = null;
function close(refocus) {
  if (pop === null || pop.hidden) return;
  pop.hidden = true;
  if (owner !== null) {
    owner.setAttribute('aria-expanded', 'false');
    if (refocus) owner.focus();
  }
  owner = null;
}
function makePopover() {
  pop = document.createElement('div');
  pop.className = 'tire2d-help-popover';
  pop.setAttribute('role', 'status');
  Object.assign(pop.style, {position: 'fixed', zIndex: '10000', maxWidth: '300px',
    padding: '6px 9px', background: '#fff', color: '#1f1f1f', border: '1px solid #555',
    borderRadius: '4px', boxShadow: '0 2px 8px rgba(0,0,0,0.25)',
    font: '12.5px/1.4 sans-serif', whiteSpace: 'normal'});
  pop.hidden = true;
  document.body.appendChild(pop);
  document.addEventListener('keydown', (ev) => { if (ev.key === 'Escape') close(true); });
  document.addEventListener('click', (ev) => {
    const path = ev.composedPath();
    if (!path.some(n => n === pop || (n.classList && n.classList.contains('tire2d-help'))))
      close(false);
  }, true);
}
function open(button, key) {
  const entry = texts()[key];
  if (!entry) return;
  if (pop === null) makePopover();
  if (owner !== null) owner.setAttribute('aria-expanded', 'false');
  owner = button;
  pop.textContent = entry.text;
  pop.hidden = false;
  button.setAttribute('aria-expanded', 'true');
  const r = button.getBoundingClientRect();
  const left = Math.max(4, Math.min(r.left - 8, window.innerWidth - pop.offsetWidth - 4));
  let top = r.bottom + 4;
  if (top + pop.offsetHeight > window.innerHeight) top = Math.max(4, r.top - pop.offsetHeight - 4);
  pop.style.left = left + 'px';
  pop.style.top = top + 'px';
}
function addButton(host, key, entry) {
  const root = host.shadowRoot;
  if (!root || [...root.children].some(n => n.classList.contains('tire2d-help'))) return;
  const style = document.createElement('style');
  style.textContent = beside(root) ? CSS + BESIDE : CSS;
  const button = document.createElement('span');
  button.className = 'tire2d-help';
  button.textContent = '?';
  button.setAttribute('role', 'button');
  button.setAttribute('tabindex', '0');
  button.setAttribute('aria-label', 'Help: ' + entry.name);
  button.setAttribute('aria-expanded', 'false');
  const toggle = (ev) => {
    ev.preventDefault();
    ev.stopPropagation();
    if (owner === button && !pop.hidden) close(false);
    else open(button, key);
  };
  button.addEventListener('click', toggle);
  button.addEventListener('keydown', (ev) => {
    if (ev.key === 'Enter' || ev.key === ' ') toggle(ev);
  });
  root.append(style, button);
}
function walk(node, all, inside) {
  for (const el of node.querySelectorAll('*')) {
    // the outermost element with the class (Panel puts it on a widget's inner view too)
    const key = el.classList && [...el.classList].find(c => all[c] && c !== inside);
    if (key) addButton(el, key, all[key]);
    if (el.shadowRoot) walk(el.shadowRoot, all, key || inside);
  }
}
const all = () => walk(document, texts(), null);
all();
if (!window.__tire2d_help) window.__tire2d_help = setInterval(all, 1000);
"""


class PageHelp:
    """The help texts of one page's controls, by the control's CSS class.

    :meth:`set` adds or replaces texts (``{css_class: (name, text)}``: the control's name,
    said by the button as "Help: name", and the text); :attr:`model` must be in the page's
    layout (it is invisible) and :meth:`install` run on a server session's document."""

    def __init__(self) -> None:
        self._texts: dict[str, dict[str, str]] = {}
        #: carries the texts to the browser (``tags[0]``); never shown itself
        self.model = Div(name="page_help", visible=False, render_as_text=True, tags=[{}])

    def set(self, texts: Mapping[str, tuple[str, str]]) -> None:
        """Add or replace the texts of some controls (one update of the model)."""
        new = {key: {"name": name, "text": text} for key, (name, text) in texts.items()}
        if all(self._texts.get(key) == value for key, value in new.items()):
            return
        self._texts.update(new)
        self.model.tags = [dict(self._texts)]

    def text(self, css_class: str) -> str:
        """The help text of the control with ``css_class``."""
        return self._texts[css_class]["text"]

    def install(self, doc: Any) -> None:
        """Run the page script in ``doc`` (a session's Bokeh document) once it is ready."""
        doc.js_on_event("document_ready", CustomJS(args={"help": self.model}, code=_HELP_JS))
