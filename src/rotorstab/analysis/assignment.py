"""One-to-one assignment of modes to branches: a certificate first, scipy when it fails.

:func:`scipy.optimize.linear_sum_assignment` solves the assignment (the Hungarian
algorithm; Kuhn 1955, Crouse 2016), loaded without the rest of ``scipy.optimize``
(:mod:`rotorstab.analysis.scipy_parts`). Most assignments a sweep asks for need no
solver: when each row's cheapest column is a different column,
that permutation costs the sum of the row minima, a lower bound on every
assignment, so it is optimal; a strict runner-up in every row makes it the only
optimum. :func:`certified_argmin` checks that certificate (batched over steps).
Where the row minima collide (modes near a coalescence) and the matrix is small
(n ≤ :data:`MAX_ENUMERATED`, every model here: N + 2 modes), :func:`certified_assignment`
totals every permutation at once: a minimum with a strict runner-up is the unique
optimum, the one any exact solver returns. :func:`min_cost_assignment` calls scipy
only where both fail (exact ties, non-finite costs).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

#: A row's best cost must beat its runner-up by this (relative) to be certified without an assignment.
CERTIFY = 1e-9


def certified_argmin(cost):
    """Row-wise best columns of a stack of square costs (k, n, n), and whether each is provably
    the unique optimal assignment (k,) (the certificate above; non-finite minima are never certified).

    >>> best, ok = certified_argmin(np.array([[[4.0, 1.0], [0.0, 5.0]], [[0.0, 1.0], [0.0, 5.0]]]))
    >>> best.tolist(), ok.tolist()
    ([[1, 0], [0, 0]], [True, False])
    """
    cost = np.asarray(cost, dtype=float)
    best = np.argmin(cost, axis=2)
    k, n, _ = cost.shape
    low = np.take_along_axis(cost, best[:, :, None], axis=2)[..., 0]
    masked = cost.copy()
    np.put_along_axis(masked, best[:, :, None], np.inf, axis=2)
    runner = masked.min(axis=2)
    with np.errstate(invalid="ignore"):           # inf − inf rows are not certified (NaN > x is False)
        strict = np.all(runner - low > CERTIFY * (np.abs(low) + 1.0), axis=1)
    distinct = np.all(np.sort(best, axis=1) == np.arange(n)[None, :], axis=1)
    return best, strict & distinct & np.all(np.isfinite(low), axis=1)


#: Largest square size whose assignments are certified by enumerating every permutation (7! = 5040).
MAX_ENUMERATED = 7
#: Steps enumerated at once (bounds the (steps, n!, n) gather to a few MB).
_ENUMERATION_CHUNK = 256


@lru_cache(maxsize=None)
def _permutations(n: int) -> np.ndarray:
    import itertools

    return np.array(list(itertools.permutations(range(n))), dtype=np.intp).reshape(-1, n)


def certified_assignment(cost):
    """Columns of the unique minimum-cost assignment of each square cost in a stack (k, n, n), and
    whether it is certified (k,); uncertified steps (ties, non-finite costs) are left to scipy.

    First :func:`certified_argmin`; where the row minima collide, and n ≤ :data:`MAX_ENUMERATED`,
    the total cost of every permutation is computed (batched over the steps): a minimum that beats
    the runner-up by :data:`CERTIFY` is the unique optimum, which any exact solver returns.

    >>> best, ok = certified_assignment(np.array([[[0.0, 1.0], [0.0, 5.0]], [[1.0, 1.0], [1.0, 1.0]]]))
    >>> best[0].tolist(), ok.tolist()                # a collision settled; a tie is not certified
    ([1, 0], [True, False])
    """
    cost = np.asarray(cost, dtype=float)
    best, ok = certified_argmin(cost)
    n = cost.shape[-1]
    todo = np.flatnonzero(~ok)
    if todo.size == 0 or n > MAX_ENUMERATED or n < 2:
        return best, ok
    perms = _permutations(n)
    rows = np.arange(n)
    for start in range(0, todo.size, _ENUMERATION_CHUNK):
        steps = todo[start:start + _ENUMERATION_CHUNK]
        totals = cost[steps][:, rows[None, :], perms].sum(axis=-1)          # (k, n!)
        first = np.argmin(np.where(np.isnan(totals), np.inf, totals), axis=1)
        low = totals[np.arange(steps.size), first]
        others = totals.copy()
        others[np.arange(steps.size), first] = np.inf
        runner = np.min(np.where(np.isnan(others), -np.inf, others), axis=1)   # a NaN total: never certified
        with np.errstate(invalid="ignore"):
            unique = np.isfinite(low) & (runner - low > CERTIFY * (np.abs(low) + 1.0))
        best[steps[unique]] = perms[first[unique]]
        ok[steps[unique]] = True
    return best, ok


def min_cost_assignment(cost) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns ``(rows, cols)`` of a one-to-one assignment of minimum total cost.

    The contract of :func:`scipy.optimize.linear_sum_assignment`, which solves every
    case the certificates (:func:`certified_assignment`) do not settle.

    >>> min_cost_assignment(np.array([[4.0, 1.0, 3.0], [2.0, 0.0, 5.0], [3.0, 2.0, 2.0]]))[1].tolist()
    [1, 0, 2]
    """
    cost = np.asarray(cost, dtype=float)
    if cost.ndim == 2 and cost.shape[0] == cost.shape[1] and cost.shape[0] > 0:
        best, ok = certified_assignment(cost[None])
        if ok[0]:
            return np.arange(cost.shape[0]), best[0]
    from rotorstab.analysis.scipy_parts import linear_sum_assignment   # only where the certificate fails

    return linear_sum_assignment(cost)
