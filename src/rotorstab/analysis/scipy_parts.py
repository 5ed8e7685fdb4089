"""Single scipy modules, loaded without the ``__init__`` of the subpackage that holds them.

``import scipy.optimize`` executes the whole subpackage's ``__init__``: every solver,
with scipy.linalg, scipy.sparse, scipy.special and scipy.spatial (0.75 s of CPU on
the reference machine, more than the default Floquet sweep itself). A front end that
needs one function of it, :func:`scipy.optimize.linear_sum_assignment` (a C
extension, ``scipy/optimize/_lsap``) or DOP853's coefficient table (a plain file,
``scipy/integrate/_ivp/dop853_coefficients.py``), loads that module alone from
scipy's own files: the code is scipy's either way.

* An extension module is loaded under its own name and registered in
  :data:`sys.modules`, so a later ``import scipy.optimize`` finds and reuses it
  (one module object, one function).
* A source module is executed under a private name and not registered: its
  package, imported later, runs its own copy as usual.

When the subpackage is already imported, the file is not where scipy keeps it, or
the module turns out to need its package (another layout or version), it is
imported the usual way.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import importlib.util
import sys
from functools import lru_cache
from pathlib import Path


@lru_cache(maxsize=None)
def scipy_module(name: str):
    """The scipy module ``name`` (``"scipy.optimize._lsap"``), without its subpackage's ``__init__``
    where it can be loaded alone.

    >>> lsap = scipy_module("scipy.optimize._lsap")
    >>> lsap.linear_sum_assignment([[4.0, 1.0], [2.0, 0.0]])[1].tolist()
    [1, 0]
    """
    package = name.rpartition(".")[0]
    if name in sys.modules or package in sys.modules or not name.startswith("scipy."):
        return importlib.import_module(name)
    import scipy

    folder = Path(scipy.__file__).parent.joinpath(*name.split(".")[1:-1])
    leaf = name.rpartition(".")[2]
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / (leaf + suffix)
        if path.is_file():
            spec = importlib.util.spec_from_file_location(name, path)
            module = importlib.util.module_from_spec(spec)
            sys.modules[name] = module
            try:
                spec.loader.exec_module(module)
            except ImportError:                # it needs its package after all (another scipy): the usual way
                sys.modules.pop(name, None)
                return importlib.import_module(name)
            except BaseException:
                sys.modules.pop(name, None)
                raise
            return module
    path = folder / (leaf + ".py")
    if path.is_file():
        spec = importlib.util.spec_from_file_location("rotorstab._scipy_" + leaf, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module
    return importlib.import_module(name)  # pragma: no cover - scipy moved the file


def linear_sum_assignment(cost):
    """:func:`scipy.optimize.linear_sum_assignment` of ``cost``, without importing all of scipy.optimize.

    >>> linear_sum_assignment([[4.0, 1.0, 3.0], [2.0, 0.0, 5.0], [3.0, 2.0, 2.0]])[1].tolist()
    [1, 0, 2]
    """
    return scipy_module("scipy.optimize._lsap").linear_sum_assignment(cost)


#: scipy.optimize.brentq's smallest (and default) relative tolerance, 4 ε.
MIN_RTOL = 4 * sys.float_info.epsilon


def brentq(f, a: float, b: float, xtol: float = 2e-12, rtol: float = MIN_RTOL, maxiter: int = 100) -> float:
    """The root of ``f`` in ``[a, b]`` by :func:`scipy.optimize.brentq` (Brent 1973), without
    importing all of scipy.optimize.

    scipy's C routine (``scipy/optimize/_zeros``) is called with the checks of
    :func:`scipy.optimize.brentq`: a NaN value of ``f`` raises ``ValueError`` (as
    scipy's ``_wrap_nan_raise`` does), as does a bracket without a sign change; no
    convergence in ``maxiter`` raises ``RuntimeError``. Once scipy.optimize is loaded,
    or if the routine is not where this scipy keeps it, the public function is called.

    >>> round(brentq(lambda x: x * x - 2.0, 0.0, 2.0), 12)
    1.414213562373
    """
    if xtol <= 0 or rtol < MIN_RTOL:
        raise ValueError(f"brentq needs xtol > 0 and rtol >= 4 eps (got {xtol}, {rtol})")
    zeros = None if "scipy.optimize" in sys.modules else scipy_module("scipy.optimize._zeros")
    if zeros is None or not hasattr(zeros, "_brentq"):
        from scipy.optimize import brentq as public

        return float(public(f, a, b, xtol=xtol, rtol=rtol, maxiter=maxiter))

    def checked(x):
        value = f(x)
        if value != value:
            raise ValueError(f"the function value at x={x} is NaN; brentq cannot continue")
        return value

    return float(zeros._brentq(checked, float(a), float(b), float(xtol), float(rtol), int(maxiter), (), False, True))
