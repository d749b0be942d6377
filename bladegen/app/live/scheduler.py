"""When the live page's views are computed: by one worker thread, newest first.

A change asks for a view (:meth:`ViewScheduler.request`); while one is computed, further changes
only mark it out of date, so a dragged slider never queues up work. The view is handed to the
page's ``show`` on the document's next tick (Bokeh models are changed there, under the document
lock), and once the design rests for FIGURES_DELAY its key figures (the full geometry report) to
``show_figures``.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from functools import partial

from bokeh.document import Document

from .state import DesignSession

log = logging.getLogger(__name__)
FIGURES_DELAY = 0.3
"""Seconds without a change before the key figures (the full geometry report) are computed."""


class ViewScheduler:
    """The views of one session, computed off the document's thread (see the module docstring).

    ``show(views, failure, revision)`` gets (current, baseline) views or None with the reason;
    ``show_figures(figures)`` gets (current, baseline) key figures."""

    def __init__(self, doc: Document, session: DesignSession, show: Callable, show_figures: Callable):
        self._doc, self._session = doc, session
        self._show, self._show_figures = show, show_figures
        self._worker = ThreadPoolExecutor(1, thread_name_prefix="bladegen-live")
        self._wake = threading.Condition()
        self._wanted, self._busy = 0, False

    def request(self) -> None:
        """Ask for a view of the current design (computed in the worker, newest first)."""
        with self._wake:
            self._wanted += 1
            self._wake.notify()
            if self._busy:
                return
            self._busy = True
        self._worker.submit(self._evaluate).add_done_callback(_report_failure)

    def _evaluate(self) -> None:
        """The worker: views until the newest design is shown; then, after FIGURES_DELAY without a
        change (not while a slider moves, nor while the view is being sent), its figures."""
        while True:
            with self._wake:
                wanted = self._wanted
            try:
                views = (self._session.evaluate(), self._session.baseline_view())
                failure = None
            except Exception as error:  # noqa: BLE001 - the page's worker thread: a design that cannot be evaluated is shown, not raised
                views, failure = None, f"{type(error).__name__}: {error}"
            self._doc.add_next_tick_callback(partial(self._show, views, failure, wanted))
            with self._wake:
                if self._wake.wait_for(lambda wanted=wanted: self._wanted != wanted, FIGURES_DELAY):
                    continue
            figures = self._figures()
            with self._wake:
                if self._wanted == wanted:
                    self._busy = False
                    if figures is not None:
                        self._doc.add_next_tick_callback(partial(self._show_figures, figures))
                    return

    def _figures(self):
        try:
            return self._session.figures(), self._session.baseline_figures()
        except Exception:  # noqa: BLE001 - the figures are extras; the view already said what failed
            return None

    def close(self) -> None:
        self._worker.shutdown(wait=False, cancel_futures=True)


def _report_failure(future) -> None:
    """A worker that stopped on an error the page could not show: log it (the tab stays up)."""
    if future.exception() is not None:
        log.error("bladegen live: the evaluation worker stopped", exc_info=future.exception())
