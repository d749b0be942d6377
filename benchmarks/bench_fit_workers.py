"""The fit on one and on two worker processes (bladegen.fit.concurrent; issue 24's 10 s on 2 cores).

The files of `bench_fit.py --real` (tests/helpers/real_blade.py: real B2, A1, A2, and B2 with a circular and an
elliptic nose), each fitted with workers=1 and workers=2 in alternation (the order swapped every repeat), so
both see the machine's load of the same minutes. Per fit: wall time; CPU of this process and of its worker
processes (os.wait4); the md5 of the case text and report (what `bladegen fit` writes), which must agree;
and the **critical path** of the two-worker fit in CPU seconds, the wall time it would take on two idle
cores: a clock that advances with this process's CPU time and, where it waits for a worker, to that
worker's start on the clock plus its CPU time (at most two processes compute at any time: this one and one
worker beside the first fit, or two workers while it waits; bladegen.fit.engine, refine). Within the same
run, the **serial work**: this process's CPU plus the workers' CPU for the results taken (the serial code
computes exactly those), and the **waste**: the workers' CPU for those dropped. The critical path over the
serial work of one run is the gain, free of the run-to-run spread of CPU time on this machine (the same
serial fit 13.1 and 15.4 s CPU in consecutive runs at load 3); the load swells CPU time itself (1.5-2
times at load 6-18, docs/fitting.md).

Run: PYTHONPATH=. .venv/bin/python benchmarks/bench_fit_workers.py [REPEATS [NAME ...]]  (NAME: B2 A1 A2 circle ellipse)
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.append(str(REPO / "tests"))  # after the packages: tests/solver would shadow solver

import bladegen.fit.concurrent as concurrent  # noqa: E402 - after sys.path.insert
from bladegen.app.case import load_case  # noqa: E402 - after sys.path.insert
from bladegen.app.fitting import blade_points  # noqa: E402 - after sys.path.insert
from bladegen.app.run.pipeline import case_section  # noqa: E402 - after sys.path.insert
from bladegen.fit import fit_blade  # noqa: E402 - after sys.path.insert
from helpers.real_blade import write_real_case  # noqa: E402 - after sys.path.insert

FILES = {  # name: (paper case, write_real_case options), as bench_fit.py --real writes them
    "B2": ("B2", {}), "A1": ("A1", {}), "A2": ("A2", {}),
    "circle": ("B2", {"decimals": 5, "le_radius": 0.008}),
    "ellipse": ("B2", {"decimals": 5, "le_radius": 0.016, "le_aspect": 2.0}),
}


class CriticalPath:
    """The two-worker fit's time on two idle cores [CPU s], kept by wrapping Ahead's start and outcome."""

    def __init__(self):
        self.waited, self.taken, self.dropped = 0.0, 0.0, 0.0
        self.start = time.process_time()
        self.begun: dict[int, float] = {}

    def now(self) -> float:
        return time.process_time() - self.start + self.waited

    def __enter__(self):
        init, outcome, drop = concurrent.Ahead.__init__, concurrent.Ahead.outcome, concurrent.Ahead.drop
        path = self

        def started(ahead, task):
            init(ahead, task)
            path.begun[ahead.pid] = path.now()

        def taken(ahead):
            fresh = ahead._done is None
            result = outcome(ahead)
            if fresh:
                path.waited += max(0.0, path.begun[ahead.pid] + ahead.cpu - path.now())
                path.taken += ahead.cpu
            return result

        def dropped(ahead):
            fresh = ahead._done is None
            drop(ahead)
            if fresh:
                path.dropped += ahead.cpu

        self.originals = init, outcome, drop
        concurrent.Ahead.__init__, concurrent.Ahead.outcome, concurrent.Ahead.drop = started, taken, dropped
        return self

    def __exit__(self, *exc):
        concurrent.Ahead.__init__, concurrent.Ahead.outcome, concurrent.Ahead.drop = self.originals


def fitted(points, workers: int) -> dict:
    """One fit: wall [s], CPU of this process and of the workers [s], critical path [CPU s], md5."""
    before, wall = os.times(), time.perf_counter()
    with CriticalPath() as path:
        result = fit_blade(points, workers=workers)
        critical = path.now()
    wall, after = time.perf_counter() - wall, os.times()
    text = result.case_toml("fit") + repr(result.report())
    cpu = after.user + after.system - before.user - before.system
    return {"wall": wall, "cpu": cpu,
            "workers": after.children_user + after.children_system - before.children_user - before.children_system,
            "critical": critical, "serial": cpu + path.taken, "waste": path.dropped,
            "md5": hashlib.md5(text.encode()).hexdigest()[:12]}


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    names = sys.argv[2:] or list(FILES)
    with tempfile.TemporaryDirectory() as out:
        for name in names:
            case, options = FILES[name]
            source = load_case(REPO / "cases" / case)
            points = blade_points(load_case(write_real_case(Path(out) / name, case_section(source),
                                                            source.blade.cascade, **options)))
            hashes = set()
            for repeat in range(repeats):
                for workers in ((1, 2) if repeat % 2 == 0 else (2, 1)):
                    run = fitted(points, workers)
                    hashes.add(run["md5"])
                    print(f"{name:8s} workers={workers} wall {run['wall']:6.2f} s  CPU here {run['cpu']:6.2f} s  "
                          f"workers' CPU {run['workers']:6.2f} s  critical path {run['critical']:6.2f} CPU s  "
                          f"serial work {run['serial']:6.2f} s ({run['critical'] / run['serial'] - 1:+.0%})  "
                          f"waste {run['waste']:5.2f} s  "
                          f"md5 {run['md5']}  load {os.getloadavg()[0]:.1f}", flush=True)
            print(f"{name:8s} {'the same fit' if len(hashes) == 1 else 'DIFFERENT FITS'} with 1 and 2 workers",
                  flush=True)


if __name__ == "__main__":
    main()
