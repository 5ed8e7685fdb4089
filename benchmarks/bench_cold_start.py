"""Cold start of the complex model, ``import rotorstab``, ``rotorstab --help`` and a warm CLI run (issue 8).

Every case runs in a fresh subprocess; its CPU time (user + system of the child,
``resource.getrusage(RUSAGE_CHILDREN)``, the child's ``time.process_time``) is
measured. The cases are interleaved, ``--repeats`` times (≥ 5); min and median
are printed, with the wall-time median (inflated on a shared machine). Cases:

* ``cold analyze``: ``rs.analyze(rs.load_example("bousman"))`` (199 speeds, MBC, one
  instability boundary refined) and its summary (eigenvalues, unstable ranges,
  least-damped mode) in a fresh process, derivation cache populated — the goal;
* ``cold analyze + dataset``: the same, then ``res.dataset`` (builds the xarray Dataset:
  xarray, pandas and the dask.array that xarray imports);
* ``baseline cold analyze``: the first case on the baseline commit :data:`BASELINE`
  (``git archive`` of its ``src/`` into a temporary directory), same run, interleaved;
* ``cold (scratch)``: the first case with the derivation cache off
  (``ROTORSTAB_CACHE_DIR=off``): the sympy derivation runs;
* ``import rotorstab``; ``rotorstab --help``;
* ``CLI hammond (warm)``: ``rotorstab analyze --example hammond --out DIR`` (simple model, all
  outputs: summary, report, CSV, NetCDF, two PNGs), caches warm; and the same on the baseline.

The children run with bytecode caching on (``PYTHONDONTWRITEBYTECODE`` removed), as a user's
Python does; the first, untimed round of each case writes the caches.

Accuracy: max |Δ| of the eigenvalues and of the refined boundaries, this tree's cache run
against its scratch run and against the baseline.
Pass: cold analyze median < 1.5 s, import median < 0.5 s, ``--help`` median < 1.0 s, and the
cache and scratch runs give identical eigenvalues. The margins are wide enough that the line
does not flip between runs.

Run: ``PYTHONPATH=src python benchmarks/bench_cold_start.py [--repeats 5]`` (``BENCH_BASELINE=<rev>`` for another baseline).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: The main branch before this work (issue 8, third session): 2.5 s CPU cold start.
BASELINE = os.environ.get("BENCH_BASELINE", "b26612f")   # a git revision; BENCH_BASELINE=<rev> to choose

SUMMARY = ("import json, numpy as np, rotorstab as rs; r = rs.analyze(rs.load_example('bousman')); "
           "lam = r.eigenvalues; ranges = r.unstable_ranges('rad/s'); r.least_damped(); {extra}"
           "print(json.dumps({{'re': np.nan_to_num(lam.real).tolist(), 'im': lam.imag.tolist(), 'ranges': ranges}}))")
ANALYZE = SUMMARY.format(extra="")
ANALYZE_DATASET = SUMMARY.format(extra="r.dataset; ")
HELP = "import sys; from rotorstab.cli import main; sys.argv = ['rotorstab', '--help']; main()"
CLI = "import sys; from rotorstab.cli import main; sys.argv = ['rotorstab', 'analyze', '--example', 'hammond', '--out', sys.argv[1]]; main()"


def run(args, env):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run(args, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode not in (0, 1):              # 1: the CLI's verdict "fails" (not an error)
        raise RuntimeError(f"{args[:3]} failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall, proc.stdout


def baseline_tree(workdir: Path) -> Path:
    """``src/`` of :data:`BASELINE` extracted under ``workdir``."""
    archive = workdir / "baseline.tar"
    subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), BASELINE, "src"], check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(workdir / "baseline", filter="data")
    return workdir / "baseline" / "src"


def max_difference(a: dict, b: dict) -> float:
    lam = max(float(abs(x - y)) for key in ("re", "im") for ra, rb in zip(a[key], b[key]) for x, y in zip(ra, rb))
    if len(a["ranges"]) != len(b["ranges"]):
        return float("inf")
    edges = [abs(x - y) for ra, rb in zip(a["ranges"], b["ranges"]) for x, y in zip(ra, rb)]
    return max([lam] + edges)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    opts = parser.parse_args()
    repeats = max(5, opts.repeats)
    work = Path(tempfile.mkdtemp(prefix="rotorstab-bench-"))
    try:
        base_src = baseline_tree(work)
        py = sys.executable
        # A user's Python caches bytecode (pip compiles it at install, an editable tree on first import);
        # a sandbox that sets PYTHONDONTWRITEBYTECODE would re-compile every module on every start.
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONDONTWRITEBYTECODE")}
        ours = {**env, "PYTHONPATH": str(ROOT / "src"), "ROTORSTAB_CACHE_DIR": str(work / "cache")}
        theirs = {**env, "PYTHONPATH": str(base_src), "ROTORSTAB_CACHE_DIR": str(work / "cache-baseline")}
        scratch = {**ours, "ROTORSTAB_CACHE_DIR": "off"}
        counter = iter(range(10 ** 6))
        out_dir = lambda: str(work / f"out{next(counter)}")
        cases = {
            "cold analyze": lambda: run([py, "-c", ANALYZE], ours),
            "cold analyze + dataset": lambda: run([py, "-c", ANALYZE_DATASET], ours),
            "baseline cold analyze": lambda: run([py, "-c", ANALYZE], theirs),
            "cold (scratch)": lambda: run([py, "-c", ANALYZE], scratch),
            "import rotorstab": lambda: run([py, "-c", "import rotorstab"], ours),
            "rotorstab --help": lambda: run([py, "-c", HELP], ours),
            "CLI hammond (warm)": lambda: run([py, "-c", CLI, out_dir()], ours),
            "baseline CLI hammond": lambda: run([py, "-c", CLI, out_dir()], theirs),
        }
        for name in ("cold analyze", "baseline cold analyze", "CLI hammond (warm)", "baseline CLI hammond"):
            cases[name]()                                  # populate the derivation and kernel caches
        times = {name: [] for name in cases}
        walls = {name: [] for name in cases}
        outputs = {}
        for _ in range(repeats):
            for name, case in cases.items():               # interleaved
                cpu, wall, out = case()
                times[name].append(cpu)
                walls[name].append(wall)
                outputs[name] = out
        result = {name: json.loads(outputs[name].strip().splitlines()[-1])
                  for name in ("cold analyze", "cold (scratch)", "baseline cold analyze")}
        vs_scratch = max_difference(result["cold analyze"], result["cold (scratch)"])
        vs_baseline = max_difference(result["cold analyze"], result["baseline cold analyze"])
    finally:
        shutil.rmtree(work, ignore_errors=True)
    med = {name: statistics.median(v) for name, v in times.items()}
    print(f"{'case':24s} {'cpu min':>8s} {'cpu median':>11s} {'wall median':>12s}   (s, {repeats} repeats, interleaved)")
    for name in cases:
        print(f"{name:24s} {min(times[name]):8.3f} {med[name]:11.3f} {statistics.median(walls[name]):12.3f}")
    print(f"cold analyze: baseline {BASELINE} / this tree (median cpu) {med['baseline cold analyze'] / med['cold analyze']:.2f}x, "
          f"scratch / cache {med['cold (scratch)'] / med['cold analyze']:.1f}x; "
          f"CLI hammond baseline / this tree {med['baseline CLI hammond'] / med['CLI hammond (warm)']:.2f}x")
    print(f"accuracy: max |Δλ|, |Δ boundary| cache vs scratch {vs_scratch:.3g}, vs baseline {vs_baseline:.3g} (1/s, rad/s)")
    ok = (med["cold analyze"] < 1.5 and med["import rotorstab"] < 0.5 and med["rotorstab --help"] < 1.0
          and vs_scratch == 0.0)
    print(f"{'PASS' if ok else 'FAIL'}: cold analyze {med['cold analyze']:.2f} s < 1.5 s, import {med['import rotorstab']:.2f} s "
          f"< 0.5 s, --help {med['rotorstab --help']:.2f} s < 1.0 s, cache = scratch results")


if __name__ == "__main__":
    main()
