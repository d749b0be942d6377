"""Dask worker preload of a local cluster: Ctrl-C is the parent's to handle.

A Ctrl-C at the terminal sends SIGINT to the whole foreground process group, the cluster's
worker processes included; each then printed a KeyboardInterrupt traceback while the parent was
already shutting the cluster down. With this module as the workers' ``preload`` they ignore
SIGINT, and the parent (bladegen's command line) ends them with the cluster; the note each
worker logs for a task cancelled by that end ("Async instruction ... ended with CancelledError")
is dropped too: a sweep or a search cancels tasks only when it is stopped.
"""

from __future__ import annotations

import logging
import signal
import threading

CANCELLED = "ended with CancelledError"


def _not_a_cancel(record: logging.LogRecord) -> bool:
    return CANCELLED not in record.getMessage()


def dask_setup(worker) -> None:
    """Called by Dask in each worker process as it starts (the ``preload`` hook)."""
    if threading.current_thread() is threading.main_thread():  # signal handlers belong to the main thread
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    logging.getLogger("distributed.worker.state_machine").addFilter(_not_a_cancel)
