"""Mode tracking across a rotor-speed sweep by one-to-one assignment.

Between consecutive speeds, old branches are matched to new eigenvalues by the
Hungarian algorithm (:func:`scipy.optimize.linear_sum_assignment`) on a cost
that mixes eigenvalue proximity to a linear prediction with shape similarity
(1 − MAC). Near coalescence, where ground resonance lives, shapes become nearly
parallel, so eigenvalue continuity carries most of the weight; unlike a
row-wise argmax on MAC, two old modes can never map onto one new mode.
"""

from __future__ import annotations

import numpy as np

from rotorstab.analysis.assignment import certified_argmin


def modal_assurance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """MAC matrix between the columns of shape sets ``a`` (k, n) and ``b`` (k, n).

    ``MAC_ij = |a_iᴴ b_j|² / (|a_i|² |b_j|²)``

    >>> a = np.eye(2)
    >>> modal_assurance(a, a[:, ::-1]).round(3)
    array([[0., 1.],
           [1., 0.]])
    """
    num = np.abs(a.conj().T @ b) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))
    return num / np.where(den > 0, den, 1.0)


def track_modes(eigenvalues: np.ndarray, shapes: np.ndarray | None = None, shape_weight: float = 0.3,
                period: np.ndarray | None = None, scale: np.ndarray | None = None):
    """Order modes at each speed so that each column is one continuous branch.

    Parameters
    ----------
    eigenvalues : (m, modes) complex
        Eigenvalues at each of m rotor speeds, in any order.
    shapes : (m, modes, k) complex, optional
        Mode shapes used for the MAC part of the cost.
    shape_weight : float
        Weight of (1 − MAC) against the normalised eigenvalue distance.
    period : (m,) float, optional
        When given, imaginary parts are known only modulo ``period[j]`` (Floquet
        exponents, defined up to ``i k Ω``): distances and slopes are measured on
        that cylinder, so a branch that wraps from ``+P/2`` to ``−P/2`` stays
        one branch. ``inf`` means no wrap at that speed (e.g. Ω = 0).
    scale : (m,) float, optional
        Eigenvalue distance unit at each speed (default: the median |λ|).

    Returns
    -------
    order : (m, modes) int
        ``eigenvalues[j, order[j]]`` is tracked.
    margin : (m,) float
        Relative gap between the best and the second-best assignment cost of the
        most ambiguous match at each step (small → a near-tie; 1 at j = 0).

    Examples
    --------
    Two branches that cross: the assignment follows the slopes, not the sort order.

    >>> s = np.linspace(0, 1, 11)
    >>> lam = np.stack([1j * (1 + s), 1j * (2 - s)], axis=1)
    >>> scrambled = np.sort_complex(lam)          # sorting swaps them at the crossing
    >>> order, _ = track_modes(scrambled)
    >>> tracked = np.take_along_axis(scrambled, order, axis=1)
    >>> bool(np.allclose(np.diff(tracked[:, 0].imag), 0.1))
    True

    On a cylinder of circumference 1 a branch rising through +0.5 reappears at −0.5:

    >>> up = 0.3 + 0.1 * np.arange(5)                       # 0.3 … 0.7, i.e. … −0.4, −0.3
    >>> lam = np.stack([-1 + 1j * ((up + 0.5) % 1 - 0.5), -2 + 0.45j * np.ones(5)], axis=1)
    >>> order, _ = track_modes(lam, period=np.ones(5))
    >>> np.take_along_axis(lam, order, axis=1)[:, 0].real.tolist()
    [-1.0, -1.0, -1.0, -1.0, -1.0]
    """
    eigenvalues = np.asarray(eigenvalues)
    m, modes = eigenvalues.shape
    if period is not None:
        period = np.broadcast_to(np.asarray(period, dtype=float), (m,))
    order = np.tile(np.arange(modes), (m, 1))
    margin = np.ones(m)
    if m < 2:
        return order, margin
    scales = (np.median(np.abs(eigenvalues), axis=1) if scale is None else np.asarray(scale, dtype=float)) + 1e-12
    shape_cost = None
    if shapes is not None:
        # 1 − MAC between the raw modes of consecutive speeds, for all steps at once.
        shapes = np.asarray(shapes)
        cross = np.abs(np.einsum("jak,jbk->jab", shapes[:-1].conj(), shapes[1:])) ** 2
        power = np.sum(np.abs(shapes) ** 2, axis=-1)
        den = power[:-1, :, None] * power[1:, None, :]
        shape_cost = shape_weight * (1.0 - cross / np.where(den > 0, den, 1.0))
    if modes == 1:
        return order, margin

    # Work in raw indices: step j (p = j − 1) pairs raw mode a at j − 1 with pairing[p, a] at j. Its cost
    # depends on the pairing of step j − 1 only (through the slope of the prediction).
    steps = m - 1
    pairing = np.tile(np.arange(modes), (steps, 1))
    used = pairing.copy()                      # pairing of step p − 1 with which cost[p] was built
    cost = certified = None
    for _ in range(_BATCH_ITERATIONS):
        used = np.concatenate([np.arange(modes)[None], pairing[:-1]])
        cost = _costs(eigenvalues, scales, shape_cost, used, np.arange(steps), period)
        best, certified = certified_argmin(cost)
        new = np.where(certified[:, None], best, pairing)
        if np.array_equal(new, pairing):
            break
        pairing = new
    pairing = pairing.copy()
    certified = certified.copy()
    # Sequential fix-up, in speed order, only where needed: steps without a certified pairing get an
    # assignment on the branch-ordered cost (exactly as a step-by-step tracker would), and a step whose
    # predecessor's pairing changed is rebuilt with the new slope.
    identity = np.arange(modes)
    reach = np.empty((steps, modes), dtype=int)         # reach[p] = order[p + 1], valid for p < valid
    valid = 0

    def order_before(p):
        nonlocal valid
        while valid < p:
            reach[valid] = pairing[valid][reach[valid - 1] if valid else identity]
            valid += 1
        return reach[p - 1] if p else identity

    stale = np.concatenate([[False], np.any(used[1:] != pairing[:-1], axis=1)])
    pending = sorted(np.flatnonzero(~certified | stale).tolist())
    queued = set(pending)
    while pending:
        p = pending.pop(0)
        queued.discard(p)
        before = pairing[p].copy()
        if p > 0 and not np.array_equal(used[p], pairing[p - 1]):
            used[p] = pairing[p - 1]
            cost[p] = _costs(eigenvalues, scales, shape_cost, used[p:p + 1], np.array([p]), period)[0]
            best, ok = certified_argmin(cost[p:p + 1])
            certified[p] = ok[0]
            if ok[0]:
                pairing[p] = best[0]
        if not certified[p]:
            from rotorstab.analysis.scipy_parts import linear_sum_assignment   # scipy's, without scipy.optimize

            branches = order_before(p)
            rows, cols = linear_sum_assignment(cost[p][branches])          # rows: tracked branches at j − 1
            pairing[p][branches[rows]] = cols
        if not np.array_equal(before, pairing[p]):
            valid = min(valid, p)
        if p + 1 < steps and p + 1 not in queued and not np.array_equal(used[p + 1], pairing[p]):
            # the next step was built on another slope: re-examine it (pending stays sorted)
            queued.add(p + 1)
            pending.insert(int(np.searchsorted(pending, p + 1)), p + 1)
    order_before(steps)
    order[1:] = reach
    margin[1:] = _margins(eigenvalues[1:], scales[1:], cost, pairing)
    return order, margin


#: Rounds of the batched pairing before the sequential pass (each round carries the slopes one step further
#: where they changed; the sequential pass makes the result exact whatever remains).
_BATCH_ITERATIONS = 4


def _wrap(z, period):
    """``z`` with its imaginary part reduced to [−P/2, P/2) (``period`` broadcast; inf: unchanged)."""
    if period is None:
        return z
    period = np.asarray(period, dtype=float)
    finite = np.isfinite(period)
    p = np.where(finite, period, 1.0)
    im = np.where(finite, (z.imag + p / 2) % p - p / 2, z.imag)
    return z.real + 1j * im


def _costs(eigenvalues, scales, shape_cost, previous_pairing, steps, period=None):
    """Cost matrices (k, a, b) of the given steps (p = j − 1), rows the raw modes at j − 1.

    ``previous_pairing[i]`` is the pairing of step ``steps[i] − 1`` (raw j−2 → raw j−1). The prediction
    is the linear extrapolation ``λ_{j−1} + (λ_{j−1} − λ_{j−2})`` of each branch (no slope at j = 1).
    With ``period`` the differences are taken modulo ``i period`` (see :func:`track_modes`).
    """
    j = steps + 1
    tracked = eigenvalues[j - 1]                                                  # (k, a)
    inverse = np.argsort(previous_pairing, axis=1)                                # raw j−1 → raw j−2
    before = np.take_along_axis(eigenvalues[np.maximum(j - 2, 0)], inverse, axis=1)
    if period is None:
        slope = np.where((j > 1)[:, None], tracked - before, 0.0)
        prediction = tracked + slope
        cost = np.abs(prediction[:, :, None] - eigenvalues[j][:, None, :]) / scales[j][:, None, None]
    else:
        slope = np.where((j > 1)[:, None], _wrap(tracked - before, period[j - 1][:, None]), 0.0)
        gap = _wrap((tracked + slope)[:, :, None] - eigenvalues[j][:, None, :], period[j][:, None, None])
        cost = np.abs(gap) / scales[j][:, None, None]
    if shape_cost is not None:
        cost = cost + shape_cost[steps]
    return cost


def _margins(current, scales, cost, pairing):
    """Relative gap between the best and the second-best match of the most ambiguous branch, per step."""
    k, n, _ = cost.shape
    best = np.take_along_axis(cost, pairing[:, :, None], axis=2)[..., 0]          # (k, a)
    chosen = np.take_along_axis(current, pairing, axis=1)                         # λ_j of each match
    # exactly repeated roots (e.g. the collective and differential lag) are interchangeable, not ambiguous
    repeated = np.abs(current[:, None, :] - chosen[:, :, None]) <= 1e-9 * scales[:, None, None]
    second = np.where(repeated, np.inf, cost).min(axis=2)
    finite = np.isfinite(second)
    with np.errstate(invalid="ignore", divide="ignore"):       # rows without a runner-up are masked next
        gap = np.abs((second - best) / (np.abs(best) + np.abs(second) + 1e-12))
    out = np.where(finite, gap, np.inf).min(axis=1)
    return np.where(finite.any(axis=1), out, 1.0)


def held_from(hold) -> np.ndarray:
    """(m, n) row each entry takes its value from: itself, or where ``hold`` the row it holds from.

    A forward fill along the sweep: a run of held entries copies the last row before it.

    >>> held_from(np.array([[False], [True], [True], [False], [True]]))[:, 0].tolist()
    [0, 0, 0, 3, 3]
    """
    steps = np.arange(hold.shape[0])[:, None]
    return np.maximum.accumulate(np.where(hold, 0, steps), axis=0)
