"""The live page's Euler job: "Run Euler", "Cancel", the progress line, and the result shown.

The solve runs in the session's warm worker (:mod:`.euler`); while it runs, or its contours are
drawn, the page asks for its status every POLL_MS. The result shown is the current design's at
the chosen level; else the last one, marked as a result of an earlier design; else none.
"""

from __future__ import annotations

import base64
from collections.abc import Callable
from html import escape

from bokeh.document import Document

from .euler import LiveEulerAnswer, EulerStatus
from .layout import COLOURS, PageModels
from .state import DesignSession

POLL_MS = 300
"""How often the page asks a running Euler solve for its progress [ms]."""


class EulerPanel:
    """The Euler buttons and results of one page; ``put(source, data)`` is the page's renderer's."""

    def __init__(self, doc: Document, session: DesignSession, models: PageModels, put: Callable[[str, dict], None]):
        self._doc, self._session, self._models, self._put = doc, session, models, put
        self._poll = None
        models.run_euler.on_click(self.run)
        models.cancel_euler.on_click(self.cancel)
        models.level.on_change("value", lambda attr, old, new: self.show())

    def run(self) -> None:
        level = self._models.level.value
        if self._session.euler_result(level) is not None:
            self._models.euler_status.text = (f"Euler ({escape(level)}): this design was solved before; "
                                              f"its result is shown")
            self.show()
            return
        status = self._session.run_euler(level)
        self._show_status(status)
        if (status.running or status.drawing) and self._poll is None:
            self._poll = self._doc.add_periodic_callback(self._poll_status, POLL_MS)
        self.show()

    def cancel(self) -> None:
        self._show_status(self._session.euler.cancel())

    def _poll_status(self) -> None:
        status = self._session.euler.poll()
        self._show_status(status)
        if not status.running:
            self.show()  # the answer at once, its contours when they come
        if not (status.running or status.drawing):
            self._doc.remove_periodic_callback(self._poll)
            self._poll = None

    def _show_status(self, status: EulerStatus) -> None:
        self._models.euler_status.text = escape(status.describe())
        self._models.run_euler.disabled = status.running
        self._models.cancel_euler.disabled = not status.running

    def show(self) -> None:
        """The Euler result of the current design at the chosen level; else the last one, marked as
        a result of an earlier design; else none."""
        result, current = self._session.euler_result(self._models.level.value), True
        if result is None and self._session.euler.latest() is not None:
            result, current = self._session.euler.latest()[1], False
        for name in COLOURS:
            surface = None if result is None else result.surfaces[name]
            self._put(f"euler_{name}", {"x": [], "y": []} if surface is None else {"x": surface.x, "y": surface.mach})
        self._models.contours.text = "" if result is None else contours_html(result, current)


def contours_html(result: LiveEulerAnswer, current: bool) -> str:
    """The result's figures in one line, and its Mach contours once drawn."""
    summary = result.summary
    state = "converged" if summary.converged else "<b style='color:#b00000'>NOT converged</b>"
    earlier = "" if current else ("<b style='color:#b06000'>Of an earlier design (the one the run started "
                                  "from): set it back, or run again.</b> ")
    text = (f"<div style='font-size:12px'>{earlier}Euler ({escape(result.level)} mesh, {summary.cells} cells): "
            f"{state}, {escape(summary.reason)}; {summary.iterations} iterations in {summary.wall_s:.1f} s; exit "
            f"flow angle {summary.exit_flow_angle_deg:.2f} deg, exit Mach {summary.exit_mach:.3f}, loss "
            f"{summary.loss:.1e}</div>")
    if result.contours_png is None:
        return text
    image = base64.b64encode(result.contours_png).decode()
    return text + f"<img src='data:image/png;base64,{image}' style='max-width:1100px' alt='Euler Mach contours'>"
