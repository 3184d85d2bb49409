"""What a screen reader, a keyboard and a colour-blind reader get of the page.

Bokeh draws titles and axes on a canvas, which a screen reader cannot read, so each figure's
element gets ``role="img"`` and an ``aria-label`` naming what it shows (:func:`describe_figures`).
Some of Bokeh's and Panel's widgets render elements without an accessible name (the slider
handles, the number boxes' spin buttons, checkboxes) and tab headers that Enter does not open;
:func:`install_page_access` adds a small script to the session's page that names them
(slider names from the dashboard, else the widget's own label), takes the spin buttons
out of the Tab order (the arrow keys step the box) and opens a focused tab header with Enter.
The region colours are Okabe–Ito's vermillion, blue and bluish green (distinct under red–green
colour blindness, checked in the tests) and the regions also differ by dash
(:data:`app.plots.design.REGION_DASH`).
"""

from __future__ import annotations

from typing import Any

import panel as pn
from bokeh.models import CustomJS, SaveTool

__all__ = [
    "FIGURE_LABELS",
    "describe_figures",
    "figures_of",
    "install_page_access",
    "readable_code",
]

#: aria-label of each figure, by its Bokeh name
FIGURE_LABELS = {
    "fig_shape": "Plot: deformed belt over the unloaded inflated belt and the ground, coloured "
    "by sidewall region, with the angles θ_L and θ_S marked",
    "fig_pressure": "Plot: contact pressure along the patch [bar] against the position along "
    "the ground [mm], with the inflation pressure P and the mean contact pressure",
    "fig_N": "Plot: belt normal force N [kN] around the tire, θ from −180° to 180°",
    "fig_V": "Plot: belt shear force V [kN] around the tire, θ from −180° to 180°",
    "fig_M": "Plot: belt bending moment M [N·m] around the tire, θ from −180° to 180°",
    "fig_curve_D": "Plot: vertical load F [kN] against deflection D [mm] for θ_L from 0.5° to "
    "20°, the current θ_L marked, pinned designs dashed",
    "fig_curve_c": "Plot: vertical load F [kN] against counter-deflection at the top [mm] for "
    "θ_L from 0.5° to 20°, the current θ_L marked",
}


def figures_of(plots: Any) -> list:
    """The seven figures of a :class:`~app.plots.design.Plots`."""
    return [
        plots.fig_shape,
        plots.fig_pressure,
        plots.fig_N,
        plots.fig_V,
        plots.fig_M,
        plots.fig_curve_D,
        plots.fig_curve_c,
    ]


def describe_figures(plots: Any) -> None:
    """Give every figure of ``plots`` a role, an aria-label and a save tool (PNG)."""
    for f in figures_of(plots):
        f.html_attributes = {
            **f.html_attributes,
            "role": "img",
            "aria-label": FIGURE_LABELS[f.name],
        }
        if not any(isinstance(t, SaveTool) for t in f.tools):
            f.add_tools(SaveTool())


#: the page script: walks the page (shadow roots included) once the document is ready and
#: again every second (widgets re-render), fixing only what is still missing
_PAGE_JS = """
const names = slider_names;
function hostClasses(el) {
  const out = [];
  for (let n = el; n; ) {
    if (n.classList) out.push(...n.classList);
    const root = n.getRootNode();
    n = n.parentElement || (root && root.host) || null;
  }
  return out;
}
function fix(el) {
  if (el.getAttribute('role') === 'slider' && !el.hasAttribute('aria-label')) {
    const cls = hostClasses(el).find(c => c.startsWith('slider-') && names[c]);
    el.setAttribute('aria-label', cls ? names[cls] : 'slider');
  } else if (el.tagName === 'BUTTON' && el.classList.contains('bk-spin-btn')) {
    if (!el.hasAttribute('aria-label')) {
      const up = el.classList.contains('bk-spin-btn-up');
      el.setAttribute('aria-label', up ? 'increase' : 'decrease');
      el.setAttribute('tabindex', '-1');
    }
  } else if (el.tagName === 'INPUT' && el.type === 'file' && !el.hasAttribute('aria-label')) {
    el.setAttribute('aria-label', 'choose a file to upload' + (el.accept ? ` (${el.accept})` : ''));
  } else if (el.tagName === 'INPUT' && el.type === 'checkbox' && !el.hasAttribute('aria-label')) {
    const text = (el.parentElement && el.parentElement.textContent || '').trim();
    el.setAttribute('aria-label', text || 'checkbox');
  } else if (el.classList && el.classList.contains('bk-tab')) {
    el.setAttribute('aria-selected', String(el.classList.contains('bk-active')));
    if (!el.dataset.keys) {
      el.dataset.keys = 'enter';
      if (el.parentElement) el.parentElement.setAttribute('role', 'tablist');
      el.setAttribute('role', 'tab');
      el.addEventListener('keydown', (ev) => {
        if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); el.click(); }
      });
    }
  }
}
function walk(node) {
  for (const el of node.querySelectorAll('*')) {
    fix(el);
    if (el.shadowRoot) walk(el.shadowRoot);
  }
}
walk(document);
if (!window.__tire2d_access) window.__tire2d_access = setInterval(() => walk(document), 1000);
"""


def install_page_access(doc: Any, slider_names: dict[str, str]) -> None:
    """Run the page script in ``doc`` (a session's Bokeh document) once it is ready.

    ``slider_names``: accessible name of each slider, by its CSS class ("slider-EI")."""
    doc.js_on_event("document_ready", CustomJS(args={"slider_names": slider_names}, code=_PAGE_JS))


#: Panel's Markdown shows inline code in a light grey below the contrast WCAG AA asks for
_CODE_CSS = "code { color: #1f1f1f !important; }"


def readable_code(layout: Any) -> None:
    """Inline code in every Markdown pane of ``layout`` in dark text."""

    for pane in layout.select(pn.pane.Markdown):
        pane.stylesheets = [*pane.stylesheets, _CODE_CSS]
