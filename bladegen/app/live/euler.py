"""Euler solves of the live page in a warm background process: progress, cancel, results by design.

The solves run in one worker process per page (:mod:`.euler_worker`), started by "spawn" (a fork
would copy the server's threads) when the page opens, so its imports are done before the first
"Run Euler", and reused for every solve after it, with its meshes. The page stays responsive,
and a cancel ends the solve at once: the worker is ended and a fresh one started in its place.
Progress comes as data (the solver's :class:`~solver.interface.SolveProgress`: iteration, cap,
residual) through the worker's queue. Results are kept by the digest of the design and the mesh
level, so a design that comes back (undo, or a value set back) is not solved again.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import time
from dataclasses import dataclass, replace

from .euler_worker import EulerJob, LiveEulerAnswer, serve

STOP_SECONDS = 5.0
"""How long an ended worker may take to go after SIGTERM before it is killed [s]."""
STARTING = "starting the solver process"
SETTING_UP = "meshing and setting up"


@dataclass(frozen=True)
class EulerStatus:
    """Where the solve of one design stands."""

    state: str
    """"idle", "running", "done", "failed" or "cancelled"."""
    digest: str | None = None
    """The design and level the solve is for."""
    level: str | None = None
    stage: str = SETTING_UP
    """What a running solve does before its first iteration."""
    iteration: int | None = None
    iterations: int | None = None
    """Iteration cap of the solver."""
    residual: float | None = None
    """Density residual relative to the first iteration."""
    elapsed: float = 0.0
    """Seconds from "Run Euler" to the answer [s]."""
    error: str | None = None
    drawing: bool = False
    """Done, and its Mach contours are being drawn."""

    @property
    def running(self) -> bool:
        return self.state == "running"

    def describe(self) -> str:
        """One line for the page."""
        if self.state == "running":
            if self.iteration is None:
                return f"Euler ({self.level}): {self.stage}, {self.elapsed:.0f} s"
            residual = "" if self.residual is None else f", residual {self.residual:.1e}"
            return (f"Euler ({self.level}): iteration {self.iteration} of at most {self.iterations}{residual}, "
                    f"{self.elapsed:.0f} s")
        if self.state == "failed":
            return f"Euler ({self.level}) failed: {self.error}"
        if self.state == "done":
            drawing = ", drawing the Mach contours" if self.drawing else ""
            return f"Euler ({self.level}): done in {self.elapsed:.1f} s{drawing}"
        if self.state == "cancelled":
            return f"Euler ({self.level}) cancelled after {self.elapsed:.0f} s"
        return ""


class Worker:
    """The parent's handle on one worker process and its two queues."""

    def __init__(self, context):
        self.jobs, self.messages = context.Queue(), context.Queue()
        self.process = context.Process(target=serve, args=(self.jobs, self.messages, os.getpid()), daemon=True,
                                       name="bladegen-euler")
        self.process.start()
        self.ready = False

    def received(self) -> list[tuple]:
        """The messages that came since the last call; notes when the imports are done."""
        out = []
        while True:
            try:
                message = self.messages.get_nowait()
            except queue.Empty:
                break
            self.ready = self.ready or message[1] == "ready"
            out.append(message)
        return out

    def stop(self) -> None:
        """End the process (SIGTERM, then SIGKILL after STOP_SECONDS)."""
        self.process.terminate()
        self.process.join(STOP_SECONDS)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()
        for channel in (self.jobs, self.messages):
            channel.close()
            channel.cancel_join_thread()


class EulerRuns:
    """The Euler solves of one design session: at most one running, finished ones kept."""

    def __init__(self):
        self._context = multiprocessing.get_context("spawn")
        self._results: dict[str, LiveEulerAnswer] = {}
        self._latest: tuple[str, LiveEulerAnswer] | None = None
        self._worker: Worker | None = None
        self._job = 0
        self._drawing: dict[int, str] = {}
        """Jobs whose answer came and whose contours are being drawn: job number -> digest."""
        self._started = 0.0
        self._status = EulerStatus("idle")

    @property
    def process(self):
        """The worker process (None before ``warm``, and after ``close``)."""
        return None if self._worker is None else self._worker.process

    @property
    def ready(self) -> bool:
        """True when the worker runs and its imports are done (reads its messages, as ``poll``)."""
        self.poll()
        return self._worker is not None and self._worker.ready

    def warm(self) -> None:
        """Start the worker, unless it runs: its imports are then done before the first solve."""
        if self._worker is None or not self._worker.process.is_alive():
            self._worker = Worker(self._context)

    def result(self, digest: str) -> LiveEulerAnswer | None:
        """The finished solve of design ``digest``, if there is one."""
        return self._results.get(digest)

    def latest(self) -> tuple[str, LiveEulerAnswer] | None:
        """The digest and result of the solve that finished last, if any."""
        return self._latest

    def start(self, digest: str, data: dict, source: str, directory, level: str) -> EulerStatus:
        """Solve design ``digest`` (its case ``data``) at ``level``, unless it is solved or running."""
        if digest in self._results:
            return self.poll()
        if self._status.running and self._status.digest == digest:
            return self.poll()
        self.cancel()
        self.warm()
        self._worker.received()  # a "ready" that came in the meantime
        self._job += 1
        self._worker.jobs.put(EulerJob(self._job, data, source, str(directory), level))
        self._started = time.monotonic()
        self._status = EulerStatus("running", digest, level, SETTING_UP if self._worker.ready else STARTING)
        return self._status

    def poll(self) -> EulerStatus:
        """Read the worker's messages; the status after them."""
        if self._worker is None:
            return self._status
        status = self._status
        for number, kind, payload in self._worker.received():
            if kind == "contours":  # of this solve or of one before it (a new one was started meanwhile)
                digest = self._drawing.pop(number)
                self._keep(digest, replace(self._results[digest], contours_png=payload))
                if number == self._job:
                    status = replace(status, drawing=False)
            elif status.running and (number == self._job or kind == "ready"):
                status = self._receive(status, kind, payload)
        if (status.running or status.drawing) and not self._worker.process.is_alive():
            status = replace(status, state="failed", drawing=False,
                             error=f"the solver process ended (exit code {self._worker.process.exitcode})")
            self._worker = None
        if status.running:
            status = replace(status, elapsed=time.monotonic() - self._started)
        self._status = status
        return status

    def _receive(self, status: EulerStatus, kind: str, payload) -> EulerStatus:
        elapsed = time.monotonic() - self._started
        if kind == "ready":
            return replace(status, stage=SETTING_UP)
        if kind == "stage":
            return replace(status, stage=payload)
        if kind == "progress":
            return replace(status, iteration=payload.iteration, iterations=payload.max_iterations,
                           residual=payload.residual, elapsed=elapsed)
        if kind == "done":
            self._keep(status.digest, payload)
            self._drawing[self._job] = status.digest
            return replace(status, state="done", elapsed=elapsed, drawing=True)
        return replace(status, state="failed", error=payload, elapsed=elapsed)

    def _keep(self, digest: str, result: LiveEulerAnswer) -> None:
        self._results[digest] = result
        if self._latest is None or self._latest[0] == digest or result.contours_png is None:
            self._latest = (digest, result)

    def cancel(self) -> EulerStatus:
        """End the running solve, if any: its worker is ended and a fresh one started (a solve
        whose contours are being drawn is left to finish them)."""
        if self._status.running:
            self._worker.stop()
            self._worker = None
            self._drawing.clear()
            self._status = replace(self._status, state="cancelled", elapsed=time.monotonic() - self._started)
            self.warm()
        return self._status

    def close(self) -> None:
        """End the running solve, if any, and the worker."""
        if self._status.running:
            self._status = replace(self._status, state="cancelled", elapsed=time.monotonic() - self._started)
        if self._worker is not None:
            self._worker.stop()
            self._worker = None
