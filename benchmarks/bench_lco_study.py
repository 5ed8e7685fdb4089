"""The automatic limit-cycle study of ``rotorstab analyze --example hammond-elastomeric --damper-out 1``
(dissimilar blades: the per-blade fixed point of the critical Floquet mode, continued over 40
amplitudes), this tree against a baseline tree, in one run, interleaved.

Usage: python benchmarks/bench_lco_study.py BASELINE_SRC [REPEATS] [SPEEDS]

Each measurement is one subprocess running ``limit_cycle_analysis`` on the example's rotor, blade 1's
damper out, at SPEEDS rotor speeds (default 21) over the example's 100–400 rpm, with the default
amplitudes (the CLI runs the same study at the deck's 151 speeds). The kernels are loaded before the
clock starts, and the CPU time (user + system, all threads) of the study alone is reported by the
child (``time.process_time``). Repeats alternate which tree goes first.

Accuracy: both trees must find the same limit cycles (speed and kind), their amplitudes within 1e-6
relative and blade amplitude ratios within 1e-6; the largest difference of the σ(A, Ω) grid is printed.

Pass/fail line: this tree's median CPU is at most half the baseline's, with the same cycles.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1] / "src"
GOAL_RATIO = 2.0

CHILD = r"""
import json, sys, time, warnings
import numpy as np
warnings.simplefilter("ignore")
from rotorstab.io.deck import load_example
from rotorstab.lco_study import default_amplitudes, limit_cycle_analysis
from rotorstab.analysis import kernels
kernels.ensure_compiled()
deck = load_example("hammond-elastomeric")
speeds = np.linspace(100.0, 400.0, int(sys.argv[1])) * np.pi / 30
start = time.process_time()
study = limit_cycle_analysis(deck, speeds, default_amplitudes(), damper_out=[1])
cpu = time.process_time() - start
np.save(sys.argv[2], study.dataset["growth"].values)
print(json.dumps({"cpu": cpu, "cycles": study.cycles}))
"""


def run(src: Path, speeds: int, grid: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src))
    done = subprocess.run([sys.executable, "-c", CHILD, str(speeds), str(grid)], env=env, check=True,
                          capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def same_cycles(a: list, b: list) -> tuple[bool, float]:
    if [(c["rotor_speed_rpm"], c["kind"]) for c in a] != [(c["rotor_speed_rpm"], c["kind"]) for c in b]:
        return False, float("inf")
    worst = 0.0
    for c, d in zip(a, b):
        worst = max(worst, abs(c["amplitude_deg"] / d["amplitude_deg"] - 1.0))
        for x, y in zip(c.get("blade_amplitude_ratio", []), d.get("blade_amplitude_ratio", [])):
            worst = max(worst, abs(x - y))
    return worst <= 1e-6, worst


def main():
    import numpy as np

    base = Path(sys.argv[1]).resolve()
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    speeds = int(sys.argv[3]) if len(sys.argv) > 3 else 21
    times = {"this": [], "baseline": []}
    last = {}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(repeats):
            order = (("this", HERE), ("baseline", base)) if r % 2 == 0 else (("baseline", base), ("this", HERE))
            for name, src in order:
                grid = Path(tmp) / f"{name}.npy"
                out = run(src, speeds, grid)
                times[name].append(out["cpu"])
                last[name] = out["cycles"], np.load(grid)
    ok, worst = same_cycles(last["this"][0], last["baseline"][0])
    g_this, g_base = last["this"][1], last["baseline"][1]
    finite = np.isfinite(g_this) & np.isfinite(g_base)
    print(f"limit-cycle study, hammond-elastomeric, damper 1 out, {speeds} speeds x 40 amplitudes; "
          f"CPU of the study, {repeats} interleaved rounds")
    for name, t in times.items():
        print(f"  {name:9s} min {min(t):7.2f} s  median {statistics.median(t):7.2f} s")
    ratio_min = min(times["baseline"]) / min(times["this"])
    ratio_med = statistics.median(times["baseline"]) / statistics.median(times["this"])
    print(f"  baseline / this: min {ratio_min:.2f}x, median {ratio_med:.2f}x")
    print(f"  cycles: {len(last['this'][0])} (baseline {len(last['baseline'][0])}); same speeds and kinds, "
          f"amplitudes and ratios within 1e-6: {ok} (largest difference {worst:.1e})")
    print(f"  sigma grid: same NaN pattern {bool(np.all(np.isfinite(g_this) == np.isfinite(g_base)))}, "
          f"largest |difference| {np.max(np.abs(g_this - g_base)[finite]):.2e} 1/s "
          f"(largest |sigma| {np.max(np.abs(g_base[finite])):.2f} 1/s)")
    print(f"{'PASS' if ok and ratio_med >= GOAL_RATIO else 'FAIL'}: limit-cycle study >= {GOAL_RATIO}x "
          f"the baseline (median), same cycles")


if __name__ == "__main__":
    main()
