"""Benchmark: the first and later ``rotorstab analyze --example hammond --damper-out 1`` after a non-editable install.

The package is installed (``pip install --no-deps --target``; the dependencies come from the running
environment) into a temporary site directory whose ``rotorstab/analysis/__pycache__`` is replaced by a
regular file, so the in-tree numba cache cannot be written whatever the user's rights (root ignores
chmod); the kernel cache must go to the per-user directory (``XDG_CACHE_HOME`` points to a fresh
temporary directory for each cold round).

Bytecode is cached as in a user's install (``PYTHONPYCACHEPREFIX``, filled by one untimed run; the
blocked ``__pycache__`` would otherwise make every run re-compile ``rotorstab.analysis``).

Each round: a cold run (empty cache), the wait for a background compile if it started one (the default
sweep fits the front end's numpy budget and starts none, ``rotorstab.analysis.kernels.POLICIES``), then
a warm run.
Measured per run: wall time and CPU time (user + sys of the child process). Variants of the cold run:

* ``ROTORSTAB_KERNEL=auto`` (the policy the CLI sets: numpy scheme now, compile in the background),
* ``ROTORSTAB_KERNEL=numba`` (compile in the process before the analysis),

and ``python -c "import rotorstab.cli"`` for the import cost alone. The machine is shared by other jobs,
so wall times are inflated; CPU times are the comparable figures. A last set of warm runs is split by
phase (CPU and wall, exclusive of nested phases: importing the CLI, the analysis
``rotorstab.study.analyze``, the plotly HTML report, ``write_analysis`` with its files and figures, and the
rest, which includes the lazy imports of numpy/scipy/matplotlib/pandas on first use), timed inside the
CLI process by wrapping those functions.

With ``BENCH_BASELINE=<git revision>`` the warm run of that revision (installed the same way, its
kernel cache filled first) is timed interleaved with this tree's, and the ratios are printed.

Run: ``python benchmarks/bench_first_run.py`` (``BENCH_BASELINE=dc52598 python benchmarks/bench_first_run.py``).
"""

from __future__ import annotations

import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REPEATS = int(os.environ.get("BENCH_REPEATS", 5))
GOAL_FIRST = 6.0
GOAL_WARM = 1.5


def timed(cmd, env):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd} failed:\n{proc.stderr[-2000:]}")
    return wall, cpu, proc.stdout + proc.stderr


PHASES = """
import atexit, sys, time
c0, w0 = time.process_time(), time.perf_counter()
from rotorstab.cli import main, own_process
spent = {"import rotorstab.cli": (time.process_time() - c0, time.perf_counter() - w0)}
own_process(sys.argv[1:])                   # as main() does, before the imports below load numpy
import rotorstab.study, rotorstab.io.outputs, rotorstab.report
stack = []
def timer(module, name, label):
    fn = getattr(module, name)
    def wrapped(*args, **kwargs):
        c, w = time.process_time(), time.perf_counter()
        stack.append([0.0, 0.0])
        try:
            return fn(*args, **kwargs)
        finally:
            dc, dw = time.process_time() - c, time.perf_counter() - w
            inner = stack.pop()
            if stack:                       # exclusive times: a nested phase is not counted twice
                stack[-1][0] += dc
                stack[-1][1] += dw
            old = spent.get(label, (0.0, 0.0))
            spent[label] = (old[0] + dc - inner[0], old[1] + dw - inner[1])
    setattr(module, name, wrapped)
timer(rotorstab.study, "analyze", "analysis (study.analyze)")
timer(rotorstab.report, "analysis_report", "HTML report (plotly)")
timer(rotorstab.io.outputs, "write_analysis", "files + figures (write_analysis)")
def report():                               # main() leaves through os._exit after the atexit handlers
    total = (time.process_time() - c0, time.perf_counter() - w0)
    spent["rest (lazy imports, deck, verdict)"] = (total[0] - sum(v[0] for v in spent.values()),
                                                  total[1] - sum(v[1] for v in spent.values()))
    spent["total"] = total
    print("PHASES", repr(spent), flush=True)
atexit.register(report)
sys.argv[0] = "rotorstab"
main()
"""


def main():
    work = Path(tempfile.mkdtemp(prefix="rotorstab-first-run-"))
    site = work / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                    "--target", str(site), str(ROOT)], check=True)
    pycache = site / "rotorstab" / "analysis" / "__pycache__"
    shutil.rmtree(pycache, ignore_errors=True)
    pycache.write_text("a file where the in-tree cache would go: the package directory is not writable\n")
    cli = [sys.executable, "-c", "import sys; from rotorstab.cli import main; sys.argv[0] = 'rotorstab'; main()"]
    # Bytecode: pip compiled it at install, but the blocked __pycache__ above holds none for
    # rotorstab.analysis. A user's read-only install has it, so the children keep all bytecode in
    # one prefix tree (PYTHONPYCACHEPREFIX; numba's in-tree cache still finds its directory
    # blocked), filled by one untimed run with the numpy scheme and its own kernel cache.
    base_env = {k: v for k, v in os.environ.items() if k not in ("PYTHONDONTWRITEBYTECODE", "NUMBA_CACHE_DIR")}
    base_env["PYTHONPYCACHEPREFIX"] = str(work / "bytecode")
    timed([*cli, "analyze", "--example", "hammond", "--damper-out", "1", "--out", str(work / "bytecode-run")],
          {**base_env, "PYTHONPATH": str(site), "XDG_CACHE_HOME": str(work / "cache-bytecode"),
           "ROTORSTAB_KERNEL": "numpy"})
    rows = {k: [] for k in ("import rotorstab.cli", "first run, policy auto", "first run, compile in process",
                            "warm run")}
    baseline = os.environ.get("BENCH_BASELINE")          # a git revision whose warm run is timed interleaved
    if baseline:
        base_src, base_site = work / "baseline-src", work / "baseline-site"
        base_src.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", baseline], check=True, capture_output=True)
        subprocess.run(["tar", "-x", "-C", str(base_src)], input=archive.stdout, check=True)
        subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(base_site),
                        str(base_src)], check=True)
        base_run_env = {**base_env, "PYTHONPATH": str(base_site), "XDG_CACHE_HOME": str(work / "cache-baseline")}
        subprocess.run([sys.executable, "-m", "rotorstab.analysis.kernels"], env=base_run_env, check=True)
        timed([*cli, "analyze", "--example", "hammond", "--damper-out", "1", "--out", str(work / "baseline-0")],
              base_run_env)                               # its bytecode, untimed
        rows[f"warm run, baseline {baseline}"] = []
    notices = set()
    chosen_dirs = set()
    for r in range(REPEATS):
        for variant in ("first run, policy auto", "first run, compile in process"):
            cache = work / f"cache-{r}-{variant[-4:]}"
            env = {**base_env, "PYTHONPATH": str(site), "XDG_CACHE_HOME": str(cache),
                   "ROTORSTAB_KERNEL": "auto" if "auto" in variant else "numba"}
            wall, cpu, out = timed([*cli[:2], cli[2].replace("main()", "from rotorstab.analysis import kernels; "
                                   "kernels.on_compile(lambda: print('compiling numerical kernels (once per machine)…'));"
                                   " main()"), "analyze", "--example", "hammond", "--damper-out", "1", "--out",
                                   str(work / f"out-{r}-{variant[-4:]}")], env)
            rows[variant].append((wall, cpu))
            started = out.count("compiling numerical kernels")
            notices.add((variant, started))
            # wait for a background compile (policy auto, when it started one) to fill the per-user cache;
            # the default sweep fits the numpy budget, so its auto run starts none
            probe = [sys.executable, "-c", "from rotorstab.analysis import kernels; import sys; "
                     "print(kernels.CACHE_DIRECTORY); sys.exit(0 if kernels.cache_is_warm() else 1)"]
            deadline = time.time() + (600 if started and "auto" in variant else 0)
            while subprocess.run(probe, env=env, capture_output=True).returncode != 0 and time.time() < deadline:
                time.sleep(2)
            chosen_dirs.add(subprocess.run(probe, env=env, capture_output=True, text=True).stdout.strip())
            if "auto" in variant:
                wall, cpu, out = timed([*cli, "analyze", "--example", "hammond", "--damper-out", "1", "--out",
                                        str(work / f"warm-{r}")], env)
                rows["warm run"].append((wall, cpu))
                if baseline:
                    wall, cpu, out = timed([*cli, "analyze", "--example", "hammond", "--damper-out", "1", "--out",
                                            str(work / f"baseline-{r + 1}")], base_run_env)
                    rows[f"warm run, baseline {baseline}"].append((wall, cpu))
        env = {**base_env, "PYTHONPATH": str(site), "XDG_CACHE_HOME": str(work / "cache-import")}
        wall, cpu, _ = timed([sys.executable, "-c", "import rotorstab.cli"], env)
        rows["import rotorstab.cli"].append((wall, cpu))

    phases = []
    env = {**base_env, "PYTHONPATH": str(site), "XDG_CACHE_HOME": str(work / f"cache-{REPEATS - 1}-auto")}
    for r in range(REPEATS):
        proc = subprocess.run([sys.executable, "-c", PHASES, "analyze", "--example", "hammond", "--damper-out", "1",
                               "--out", str(work / f"phases-{r}")], env=env, capture_output=True, text=True)
        line = [ln for ln in proc.stdout.splitlines() if ln.startswith("PHASES ")]
        if not line:
            raise RuntimeError(proc.stderr[-2000:])
        phases.append(eval(line[0][7:]))

    print(f"rotorstab analyze --example hammond --damper-out 1, non-editable install in {site}")
    print(f"in-tree cache blocked; kernel cache chosen: {sorted(chosen_dirs)}; compile notices per cold run: "
          f"{sorted(notices)}; {REPEATS} rounds")
    print(f"{'run':<34}{'wall min':>10}{'wall med':>10}{'CPU min':>10}{'CPU med':>10}")
    for name, values in rows.items():
        walls, cpus = [v[0] for v in values], [v[1] for v in values]
        print(f"{name:<34}{min(walls):>10.2f}{statistics.median(walls):>10.2f}{min(cpus):>10.2f}"
              f"{statistics.median(cpus):>10.2f}")
    print(f"\nwarm run by phase (inside the CLI process), {REPEATS} runs:")
    print(f"{'phase':<34}{'CPU min':>10}{'CPU med':>10}{'wall min':>10}{'wall med':>10}")
    for name in phases[0]:
        cpus, walls = [p[name][0] for p in phases], [p[name][1] for p in phases]
        print(f"{name:<34}{min(cpus):>10.2f}{statistics.median(cpus):>10.2f}{min(walls):>10.2f}"
              f"{statistics.median(walls):>10.2f}")
    print()
    first = statistics.median(v[0] for v in rows["first run, policy auto"])
    warm = statistics.median(v[0] for v in rows["warm run"])
    first_cpu = statistics.median(v[1] for v in rows["first run, policy auto"])
    warm_cpu = statistics.median(v[1] for v in rows["warm run"])
    if baseline:
        pairs = list(zip(rows[f"warm run, baseline {baseline}"], rows["warm run"]))
        for k, unit in ((0, "wall"), (1, "CPU")):
            ratios = [b[k] / t[k] for b, t in pairs]
            print(f"warm run, baseline {baseline} / this tree ({unit}, interleaved): min {min(ratios):.2f}x, "
                  f"median {statistics.median(ratios):.2f}x")
    print(f"GOAL first run < {GOAL_FIRST:.0f} s wall: {'PASS' if first < GOAL_FIRST else 'FAIL'} "
          f"({first:.1f} s wall, {first_cpu:.1f} s CPU)")
    print(f"GOAL warm run < {GOAL_WARM} s wall: {'PASS' if warm < GOAL_WARM else 'FAIL'} "
          f"({warm:.1f} s wall, {warm_cpu:.1f} s CPU)")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
