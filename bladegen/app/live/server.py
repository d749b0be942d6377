"""The live server: a Bokeh server with one page per browser tab, on 127.0.0.1 unless asked.

The server process evaluates designs with one BLAS thread: the panel method's dense solve
gains nothing from a second one, and on a shared two-core machine a second BLAS thread waiting
for a busy core made the evaluation about three times slower (measured; see
benchmarks/bench_live.py). Ctrl-C (or SIGTERM) stops the server and the Euler solves it
started; nothing is written anywhere by the server itself. SIGUSR1 prints the stack of every
thread to stderr (faulthandler), for a server that seems stuck.
"""

from __future__ import annotations

import faulthandler
import signal
import socket
import sys
import webbrowser
from collections.abc import Callable
from functools import partial
from pathlib import Path

from bokeh.application import Application
from bokeh.application.handlers.function import FunctionHandler
from bokeh.server.server import Server
from threadpoolctl import threadpool_limits

from .page import make_document
from .state import DesignSession

LOOPBACK = ("127.0.0.1", "localhost", "::1")
WILDCARD = ("0.0.0.0", "::", "")


def _origins(host: str, port: int) -> list[str]:
    """The page origins the server's websocket accepts: the host asked for (and its loopback names)."""
    if host in WILDCARD:
        return ["*"]  # listening on every interface was asked for: the page may come under any name
    names = {"localhost", "127.0.0.1"} if host in LOOPBACK else {host}
    return [f"{name}:{port}" for name in sorted(names)]


def _free_port(host: str) -> int:
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as probe:
        probe.bind((host, 0))
        return probe.getsockname()[1]


def _stop_on_signals(io_loop) -> None:
    """Ctrl-C (SIGINT) and SIGTERM stop the event loop, through the loop itself.

    A process-directed signal may be delivered to any thread. Python's own handler then only sets
    a flag for the main thread, which sleeps in the loop's select() until its next timer (Bokeh's
    are 10-20 s apart): the server ignored Ctrl-C for over 15 s in some test runs (caught with
    faulthandler's stacks: main thread idle in select). The loop's signal handlers write to its
    wake-up file descriptor, so the loop wakes at once whichever thread the signal reached. Where
    the loop cannot take signal handlers (Windows), Ctrl-C raises KeyboardInterrupt as usual."""
    loop = io_loop.asyncio_loop
    for number in (signal.SIGINT, signal.SIGTERM):
        try:
            loop.add_signal_handler(number, io_loop.stop)
        except (NotImplementedError, RuntimeError):
            return


def serve(case_dir: Path, host: str, port: int, open_browser: bool, say: Callable[[str], None]) -> None:
    """Serve the live page of ``case_dir`` until Ctrl-C; port 0 takes a free one. The case is
    opened once first, so a case that cannot be read or built stops here with its message."""
    name = DesignSession(case_dir).design.case.name
    threadpool_limits(1)
    port = port or _free_port(host)
    application = Application(FunctionHandler(partial(make_document, Path(case_dir))))
    server = Server({"/": application}, address=host, port=port, allow_websocket_origin=_origins(host, port),
                    num_procs=1)
    server.start()
    url = f"http://{f'[{host}]' if ':' in host else host}:{port}/"
    say(f"bladegen live: {name} at {url} (Ctrl-C stops)")
    sys.stdout.flush()
    if open_browser:
        server.io_loop.add_callback(webbrowser.open, url)
    _stop_on_signals(server.io_loop)
    if hasattr(signal, "SIGUSR1"):
        faulthandler.register(signal.SIGUSR1, all_threads=True)
    try:
        server.io_loop.start()
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
        say("bladegen live: stopped")
