"""Compile once per vehicle topology (issue 13): count the compilations of a speed sweep and a gain calibration.

Each study runs in a fresh, empty compiled-model cache (RAILSIM_CACHE), serially in this process so that
railsim.sim.compiled.COMPILATIONS counts every gcc run; the libraries left in the cache are counted too.  Runs are
10 s long (a comfort evaluation needs one 5-s block after the run-in): the count does not depend on the duration.  Writes benchmarks/compile_once_results.md.

    PYTHONPATH=. python benchmarks/compile_once.py
"""

from __future__ import annotations

import datetime
import logging
import os
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def study(name, jobs):
    from railsim.sim import compiled
    from railsim.studies.sweep import run_sweep

    with tempfile.TemporaryDirectory() as cache:
        os.environ["RAILSIM_CACHE"] = cache
        before = compiled.COMPILATIONS
        t = time.perf_counter()
        rows = run_sweep(jobs, scheduler="serial")
        wall = time.perf_counter() - t
        libraries = sorted(p.name for p in Path(cache).glob("coach_*.so"))
    n = compiled.COMPILATIONS - before
    status = ", ".join(sorted({r["status"] for r in rows}))
    return f"| {name} | {len(jobs)} | {n} | {len(libraries)} | {wall:.0f} | {status} |"


def main():
    from railsim.sim.benchmark import machine
    from railsim.studies.calibration import calibration_jobs
    from railsim.studies.sweep import expand

    logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s", stream=sys.stdout)
    sweep = expand({"study": "comfort", "duration": 10.0}, {"speed_kmh": [200.0, 250.0]})
    calibration = calibration_jobs([30e3, 50e3, 80e3, 120e3], [60e3, 100e3, 200e3], duration=10.0)
    lines = [
        "# Compile once per vehicle topology",
        "",
        f"{datetime.date.today()}, {machine()}; `PYTHONPATH=. python benchmarks/compile_once.py`.",
        "",
        "Every study in a fresh, empty compiled-model cache, its jobs run one after the other in one process;",
        "`compilations` is railsim.sim.compiled.COMPILATIONS (gcc runs), `libraries` the coach libraries left in the",
        "cache.  Every parameter (stiffnesses, damping tables, preloads, speed, step, loop gains, actuator constants) is",
        "an input of the library, so a study compiles once per topology: the speed sweep once, the calibration twice",
        "(its passive reference run and the skyhook coach are two topologies; its twelve gain pairs share one library).",
        "",
        "| study | runs | compilations | libraries | wall (s) | status |",
        "| --- | --- | --- | --- | --- | --- |",
        study("comfort sweep, 200 and 250 km/h (10 s each)", sweep),
        study("skyhook calibration, passive + 4 x 3 gain pairs (10 s each)", calibration),
    ]
    (HERE / "compile_once_results.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
