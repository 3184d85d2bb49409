"""Play θ_L: animate the contact half-angle from 0.5° to 20° and back, every plot following.

:class:`ThetaPlayer` steps ``state.theta_L_deg`` through :data:`FRAMES_DEG` from the server
session (Panel's ``Player`` widget is not used: its buttons carry only icons, no accessible
names, and it runs its clock in the browser, which keeps sending frames to a server that may
lag). Each frame is one state change, so the dashboard redraws it like a slider move (one
solve, one message). The next frame is scheduled once the browser has applied the last one
(:meth:`ThetaPlayer.pace_by`: a figure source that every frame changes reports back), one frame
interval after the last began but never sooner than :data:`IDLE_MS` after that report. So a
slow machine or browser gets fewer frames per second instead of a growing queue of frames,
and the page answers the user's next input at once. (Without a browser to report, e.g. under
a test, the next frame follows the server's redraw.)

Any change of the state that the player did not make (a slider, a number box, a select, the
preset, Reset, applied fitted values) stops it, and so does :meth:`stop`, which the dashboard
calls for its other controls (pin, tabs). A frame whose design cannot be drawn (an invalid
input, a solve that fails) is the last: the dashboard stops the player when it shows the
error, so the button reads "Play" again.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
import panel as pn
import param
from bokeh.models import Column, ColumnDataSource, CustomJS, Row

from . import bound

__all__ = ["ThetaPlayer", "FRAMES_DEG", "SPEEDS_FPS", "LOOPS", "IDLE_MS"]

#: least time between a frame's redraw and the next frame [ms]
IDLE_MS = 40

#: θ_L of the frames [deg]: 0.5° to 20° in steps of 0.5° (the load curves' range)
FRAMES_DEG: tuple[float, ...] = tuple(float(x) for x in np.round(np.arange(0.5, 20.01, 0.5), 6))
#: frame rates offered [frames per second]
SPEEDS_FPS = {"2 frames/s (slow)": 2, "5 frames/s": 5, "10 frames/s": 10, "20 frames/s (fast)": 20}
#: what happens at the ends of the range
LOOPS = {
    "there and back, repeat": "reflect",
    "0.5° → 20°, repeat": "loop",
    "there and back once": "once",
}


class ThetaPlayer(pn.viewable.Viewer):
    """Play/Pause button, speed and loop selects, driving ``state.theta_L_deg``.

    Outside a server session (scripts, tests, the benchmark) nothing runs on its own:
    :meth:`step` advances one frame."""

    fps = param.Selector(objects=SPEEDS_FPS, default=10, label="Speed")
    loop = param.Selector(objects=LOOPS, default="reflect", label="At the ends")
    playing = param.Boolean(default=False, doc="Whether the animation runs.")

    def __init__(self, state: param.Parameterized, width: int = 310, **params: Any) -> None:
        super().__init__(**params)
        self.state = state
        self.index = 0
        self.direction = 1
        self.frames_played = 0
        self._driving = False
        self._callback = None
        self._doc = None
        self._t_frame = 0.0
        self._paced = False
        #: the browser's count of frames applied (see pace_by)
        self.ack = ColumnDataSource(data={"frame": [0]}, name="player_ack")
        self.ack.on_change("data", self._on_ack)
        # bare Bokeh widgets, made with the sidebar (app.page.bound: issue 24)
        self.button = bound.toggle(
            self,
            "playing",
            label="▶ Play θ_L",
            button_type="primary",
            width=width // 2 - 5,
            css_classes=["play-button"],
        )
        self.speed_select = bound.select(
            self, "fps", width=width // 2 - 5, css_classes=["play-speed"]
        )
        self.loop_select = bound.select(self, "loop", width=width - 10, css_classes=["play-loop"])
        self.param.watch(self._on_playing, "playing")
        state.param.watch(self._on_state, [p for p in state.param if p not in ("name",)])
        #: the player's Bokeh column (in the sidebar's)
        self.column = Column(
            children=[Row(children=[self.button, self.speed_select], margin=0), self.loop_select],
            margin=0,
            css_classes=["theta-player"],
        )

    def __panel__(self) -> pn.viewable.Viewable:
        if getattr(self, "_layout", None) is None:
            self._layout = pn.pane.Bokeh(self.column)
        return self._layout

    # ------------------------------------------------------------------------------ control
    def play(self) -> None:
        self.playing = True

    def stop(self) -> None:
        """Stop after the frame shown (θ_L stays where it is)."""
        self.playing = False

    def _on_playing(self, event) -> None:
        self.button.label = "⏸ Pause" if event.new else "▶ Play θ_L"
        if event.new:
            self._start_from(self.state.theta_L_deg)
            self._schedule(0)
        else:
            self._unschedule()

    def _on_state(self, *events) -> None:
        if self._driving or not self.playing:
            return
        if all(e.name == "last_design" for e in events):  # a frame was drawn
            if not self._paced:
                self._next_frame()
            return
        self.stop()

    def pace_by(self, source: Any) -> None:
        """Take the next frame only once the browser has applied the last: ``source`` (a
        Bokeh ColumnDataSource that every frame changes) reports each change back."""
        source.js_on_change(
            "data",
            CustomJS(args={"ack": self.ack}, code="ack.data = {frame: [ack.data.frame[0] + 1]};"),
        )
        self._paced = True

    def _on_ack(self, attr, old, new) -> None:
        if self.playing and self._callback is None:
            self._next_frame()

    def _next_frame(self) -> None:
        elapsed = (time.perf_counter() - self._t_frame) * 1e3
        self._schedule(max(1000 / self.fps - elapsed, IDLE_MS))

    def _start_from(self, theta_deg: float) -> None:
        """Continue from the frame nearest the current θ_L, upwards (down from the top)."""
        t = theta_deg if math.isfinite(theta_deg) else FRAMES_DEG[0]
        self.index = int(np.argmin(np.abs(np.asarray(FRAMES_DEG) - t)))
        at_top = self.index == len(FRAMES_DEG) - 1
        self.direction = -1 if at_top and self.loop != "loop" else 1

    def _schedule(self, delay_ms: float) -> None:
        doc = pn.state.curdoc or self._doc
        if doc is None or doc.session_context is None:
            return
        self._unschedule()
        self._doc = doc
        self._callback = doc.add_timeout_callback(self._timed_step, int(delay_ms))

    def _unschedule(self) -> None:
        cb, self._callback = self._callback, None
        if cb is not None:
            try:
                self._doc.remove_timeout_callback(cb)
            except ValueError:  # it has run already
                pass

    def _timed_step(self) -> None:
        self._callback = None
        self.step()

    # ------------------------------------------------------------------------------ frames
    def next_index(self) -> int | None:
        """The frame after the current one under the loop policy; None: the end (once)."""
        last = len(FRAMES_DEG) - 1
        i = self.index + self.direction
        if 0 <= i <= last:
            return i
        if self.loop == "loop":
            return 0 if self.direction > 0 else last
        if self.loop == "once" and self.direction < 0:
            return None
        self.direction = -self.direction
        return self.index + self.direction

    def step(self) -> None:
        """Show the next frame (or stop at the end of a single run)."""
        if not self.playing:
            return
        i = self.next_index()
        if i is None:
            self.stop()
            return
        self.index = i
        self._t_frame = time.perf_counter()
        self._driving = True
        try:
            self.state.theta_L_deg = FRAMES_DEG[i]
        finally:
            self._driving = False
        self.frames_played += 1
