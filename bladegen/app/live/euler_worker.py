"""The warm Euler worker of the live page: a child process that has done its imports, keeps its
meshes, and solves one job after another.

A job is the run pipeline's in-memory evaluation (:func:`bladegen.app.run.pipeline.evaluate`: design,
mesh, solve) of one design; nothing is written to disk, the Mach contours are drawn into memory
(:func:`solver.flow_pictures.plot_mach_contours`). A mesh is reused when a design meshes the same passage
(same surface points, pitch, angles and domain lengths, level and elements: a change of the exit
Mach number, say). The worker speaks through two queues:

- jobs in: :class:`EulerJob`, or None to end;
- messages out, each ``(job number, kind, payload)``: ``(None, "ready", None)`` once the imports
  are done; ``(n, "stage", text)``; ``(n, "progress", SolveProgress)`` after each iteration;
  ``(n, "done", LiveEulerAnswer)`` without its picture, then ``(n, "contours", PNG bytes)`` (the
  answer is on the page while its contours are drawn); ``(n, "failed", "ErrorType: message")``.

It ends itself when its parent (the server) is gone.
"""

from __future__ import annotations

import hashlib
import io
import os
import threading
import time
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from solver.interface import FlowSummary

from .view import SurfaceMach

SOLVER = "euler"
MESHES_KEPT = 4
"""Passage meshes the worker keeps (the coarse one is some 5 MB)."""


@dataclass(frozen=True)
class EulerJob:
    """One design to solve: its case data (as the case file holds it) and the mesh level."""

    number: int
    data: dict
    source: str
    """Where the case came from (for the parser's messages)."""
    directory: str
    """The case directory (a coordinate file is read relative to it)."""
    level: str


@dataclass(frozen=True, eq=False)
class LiveEulerAnswer:
    """A finished Euler solve as the page shows it."""

    level: str
    surfaces: Mapping[str, SurfaceMach]
    summary: FlowSummary
    contours_png: bytes | None = None
    """Mach contours over two passages (solver.flow_pictures.plot_mach_contours), PNG; None while drawn."""
    cpu_s: float = float("nan")
    """CPU time the worker spent on the answer (design, mesh, solve), all its threads [s]."""


def mesh_key(spec, level: str, elements: str) -> str:
    """What a passage mesh is built from, as a digest: the spec's points and numbers, the level, the elements."""
    digest = hashlib.sha256()
    for points in (spec.suction, spec.pressure):
        digest.update(np.ascontiguousarray(points, dtype=float).tobytes())
    digest.update(repr((spec.pitch, spec.inlet_angle, spec.exit_angle, spec.upstream, spec.downstream, level,
                        elements)).encode())
    return digest.hexdigest()


class MeshCache:
    """The last MESHES_KEPT passage meshes by :func:`mesh_key`; ``build`` is a pipeline mesher."""

    def __init__(self, mesher, said=lambda text: None):
        self._mesher = mesher
        self._said = said
        self._meshes: OrderedDict[str, tuple] = OrderedDict()

    def build(self, spec, level: str, elements: str):
        key = mesh_key(spec, level, elements)
        if key in self._meshes:
            self._meshes.move_to_end(key)
            self._said("mesh reused, setting up the solver")
        else:
            self._said("meshing")
            self._meshes[key] = self._mesher(spec, level, elements)
            self._said("setting up the solver")
            while len(self._meshes) > MESHES_KEPT:
                self._meshes.popitem(last=False)
        return self._meshes[key]


def _end_with(parent: int) -> None:
    """End this process when its parent is gone (a server killed without its Ctrl-C path)."""
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


def serve(jobs, messages, parent: int) -> None:
    """The worker process: import, say ready, then solve each job until None comes."""
    threading.Thread(target=_end_with, args=(parent,), daemon=True).start()
    from tqdm import tqdm

    # tqdm's first bar (the solver's, even disabled) makes a multiprocessing lock, a named
    # semaphore the resource tracker counts as leaked when a cancel or the page's end terminates
    # this process; one process needs only a thread lock
    tqdm.set_lock(threading.RLock())
    from solver.flow_pictures import plot_mach_contours

    from ..case import parse_case
    from bladegen.app.run.pipeline import build_mesh, evaluate

    messages.put((None, "ready", None))
    current = [None]
    meshes = MeshCache(build_mesh, lambda text: messages.put((current[0], "stage", text)))
    while (job := jobs.get()) is not None:
        current[0] = job.number
        try:
            cpu = time.process_time()
            case = parse_case(job.data, job.source, Path(job.directory))
            evaluation = evaluate(case, SOLVER, job.level, mesher=meshes.build,
                                  progress=lambda step, number=job.number: messages.put((number, "progress", step)))
            surfaces = {name: SurfaceMach(f.x, f.mach_is, np.ones(f.x.shape, dtype=bool))
                        for name, f in evaluation.solution.surfaces.items()}
            summary = evaluation.solution.summary
            messages.put((job.number, "done", LiveEulerAnswer(job.level, surfaces, summary,
                                                          cpu_s=time.process_time() - cpu)))
            picture = io.BytesIO()
            plot_mach_contours(evaluation.mesh, evaluation.solution.result, picture)
            messages.put((job.number, "contours", picture.getvalue()))
        except Exception as error:  # noqa: BLE001 - the worker process's boundary: every failure of a job goes to the page
            messages.put((job.number, "failed", f"{type(error).__name__}: {error}"))
