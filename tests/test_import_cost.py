"""What a start loads (issue 8): heavy dependencies are imported where they are used.

Each check runs in a fresh interpreter and lists the modules loaded. The budget
in ``benchmarks/bench_cold_start.py`` (cold analyze < 1.5 s CPU, import < 0.5 s)
rests on these: xarray + pandas (with the dask.array xarray imports) cost about
0.8 s, numba 0.5 s, sympy seconds. scipy.optimize (0.75 s with the scipy.linalg,
sparse, special and spatial it imports) is not loaded by an analysis: the two functions
of it that a sweep uses, brentq and linear_sum_assignment, are loaded alone
(:mod:`rotorstab.analysis.scipy_parts`).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("xarray", "pandas", "dask.array", "numba", "sympy", "matplotlib", "plotly")


def _loaded(code: str) -> set[str]:
    script = code + "\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout
    return set(json.loads(out.strip().splitlines()[-1]))


def test_import_rotorstab_loads_no_numerical_dependency():
    loaded = _loaded("import rotorstab")
    assert not loaded & {*HEAVY, "numpy", "scipy", "scipy.optimize", "pint", "pydantic"}


@pytest.mark.parametrize("lag_damper", [None, 0.0])
def test_mbc_analysis_and_its_summary_load_no_heavy_dependency(lag_damper):
    """MBC on hammond; without lag dampers an unstable range appears and its boundaries are refined.

    (A Floquet analysis loads numba for its kernel, by the kernel policy of analysis/kernels.py.)
    """
    loaded = _loaded("import numpy as np, rotorstab as rs\n"
                     "p = rs.load_example('hammond').parameters\n"
                     f"p = p if {lag_damper!r} is None else p.with_all_blades(lag_damper={lag_damper!r})\n"
                     "r = rs.analyze(p, rotor_speed=np.linspace(10.0, 42.0, 60))\n"
                     f"assert bool(r.unstable_ranges()) == ({lag_damper!r} is not None)\n"
                     "r.eigenvalues; r.least_damped(); r.verdict()")
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_a_floquet_sweep_with_refined_unstable_ranges_loads_no_scipy_optimize():
    """The CLI's default run: a Floquet sweep (numpy scheme, as the front end runs it) whose unstable
    range is refined by brentq and whose branches need assignments; the verdict and the least-damped
    mode as the CLI prints them."""
    loaded = _loaded("import numpy as np, rotorstab as rs\n"
                     "from rotorstab.analysis import kernels; kernels.set_policy('numpy')\n"
                     "r = rs.analyze(rs.load_example('hammond'), damper_out=[1])\n"
                     "ranges = r.unstable_ranges()\n"
                     "assert len(ranges) == 1 and 209 < ranges[0][0] < 212, ranges   # rpm\n"
                     "r.least_damped(); r.verdict()")
    assert not loaded & {"scipy.optimize", "scipy.linalg", "scipy.sparse", "numba", *HEAVY}, \
        sorted(loaded & {"scipy.optimize", "scipy.linalg", "scipy.sparse", "numba", *HEAVY})


def test_results_dataset_is_built_on_first_use():
    """The Dataset is the same as one built at once: building it later changes nothing."""
    code = ("import numpy as np, sys, rotorstab as rs\n"
            "r = rs.analyze(rs.load_example('hammond'), rotor_speed=np.linspace(20.0, 34.0, 8))\n"
            "assert 'xarray' not in sys.modules\n"
            "ds = r.dataset\n"
            "assert 'xarray' in sys.modules and r.dataset is ds\n"
            "lam = ds['real_part'].values + 1j * ds['frequency'].values\n"
            "assert np.array_equal(lam, r.eigenvalues) and ds.attrs['method'] == r.method == 'mbc'\n"
            "assert ds.sizes['mode'] == 6 and 'tracking_margin' in ds and ds['rotor_speed'].attrs['units'] == 'rad/s'\n")
    _loaded(code)
