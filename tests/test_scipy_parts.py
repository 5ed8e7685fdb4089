"""scipy modules loaded alone (:mod:`rotorstab.analysis.scipy_parts`): scipy's results, without scipy.optimize.

The checks run in fresh interpreters (scipy.optimize must not be loaded yet for the cheap route to
be taken) and compare with the public functions imported afterwards in the same process.
"""

import json
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from rotorstab.analysis import scipy_parts


def _run(code: str):
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def test_the_cheap_routes_load_no_scipy_optimize_and_agree_with_scipy():
    got = _run(
        "import json, sys, numpy as np\n"
        "from rotorstab.analysis import scipy_parts as sp\n"
        "f = lambda x: np.cos(x) - x\n"
        "root = sp.brentq(f, 0.0, 1.0, xtol=1e-14)\n"
        "cost = np.array([[4.0, 1.0, 3.0], [2.0, 0.0, 5.0], [3.0, 2.0, 2.0], [1.0, 1.0, 9.0]])\n"
        "rows, cols = sp.linear_sum_assignment(cost)\n"
        "coeff = sp.scipy_module('scipy.integrate._ivp.dop853_coefficients')\n"
        "loaded = 'scipy.optimize' in sys.modules or 'scipy.integrate' in sys.modules\n"
        "import scipy.optimize as so\n"
        "from scipy.integrate._ivp import dop853_coefficients as d\n"
        "r2, c2 = so.linear_sum_assignment(cost)\n"
        "print(json.dumps([loaded, root == so.brentq(f, 0.0, 1.0, xtol=1e-14), rows.tolist() == r2.tolist(),\n"
        "                  cols.tolist() == c2.tolist(),\n"
        "                  sys.modules['scipy.optimize._lsap'].linear_sum_assignment is so.linear_sum_assignment,\n"
        "                  bool(np.array_equal(coeff.A, d.A)), coeff is not d]))\n")
    assert got == [False, True, True, True, True, True, True]


def test_brentq_raises_where_scipy_does():
    """No sign change and a NaN value are errors (a NaN must never be taken for a root or a sign)."""
    with pytest.raises(ValueError):
        scipy_parts.brentq(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="NaN"):
        scipy_parts.brentq(lambda x: np.nan if x > 0.2 else x - 0.5, 0.0, 1.0)
    with pytest.raises(RuntimeError):
        scipy_parts.brentq(lambda x: np.arctan(1e3 * (x - 0.3)), 0.0, 1.0, maxiter=2)
    with pytest.raises(ValueError):
        scipy_parts.brentq(lambda x: x, -1.0, 1.0, xtol=0.0)


@settings(max_examples=40, deadline=None)
@given(st.floats(-5.0, 5.0), st.floats(0.1, 4.0), st.floats(1e-12, 1e-4))
def test_brentq_root_is_the_closed_form(root, scale, xtol):
    """A cubic with one real root: the result lies within the tolerance of it (an independent value)."""
    f = lambda x: scale * (x - root) * ((x - root) ** 2 + 1.0)
    got = scipy_parts.brentq(f, root - 7.0, root + 3.0, xtol=xtol)
    assert abs(got - root) <= 2 * xtol + 8.9e-16 * abs(root) + 1e-15


def test_a_module_that_needs_its_package_is_imported_the_usual_way():
    """scipy.sparse.csgraph's traversal extension imports its own package at load: the loader falls back
    to the usual import (one module object, working), as it would for a future scipy whose _lsap did."""
    got = _run(
        "import json, sys, numpy as np\n"
        "from rotorstab.analysis.scipy_parts import scipy_module\n"
        "m = scipy_module('scipy.sparse.csgraph._traversal')\n"
        "p = np.zeros((4, 4), bool); p[0, 2] = p[2, 0] = True\n"
        "count, labels = m.connected_components(p, directed=False)\n"
        "import scipy.sparse.csgraph as g\n"
        "print(json.dumps([int(count), labels.tolist(), g.connected_components is m.connected_components]))\n")
    assert got == [3, [0, 1, 0, 2], True]
