"""Physics labels for modes: one-to-one assignment to uncoupled branches.

A model describes its uncoupled branches as ``(name, coordinate indices,
frequency (m,) rad/s)``. At each rotor speed the modes are assigned one-to-one
(Hungarian algorithm, :func:`scipy.optimize.linear_sum_assignment`, after a certificate that settles most steps without it) to the
branches at cost::

    cost_ij = −ln(share_ij) + |ω_i − ω_j| / (Ω + max_j ω_j)

where share_ij is the fraction of the mass-weighted amplitude |z_k|² M_kk of
mode i in the coordinates of branch j. Strongly coupled modes near a
coalescence thus still get distinct names.

The modes arrive tracked (column i is one branch along the sweep), so a label
is sticky: keeping the label mode i had at the previous speed earns a bonus of
``STICKINESS`` (ln 1.5: the share must beat the old branch's by 50 % to
switch). Two modes that share their energy almost equally (collective and
differential lag with one damper out, repeated roots) then keep their names
instead of swapping from speed to speed. Three passes follow the assignment:
stray modes, whirl pairs and repeated roots (see their functions and docs/theory.md).
"""

from __future__ import annotations

import numpy as np

from rotorstab.analysis.tracking import held_from


#: Cost bonus for keeping the previous speed's label along a tracked branch (see the module docstring).
STICKINESS = float(np.log(1.5))

#: Below this share of its mass-weighted amplitude in the coordinates of the branch the one-to-one
#: assignment gave it, a mode takes the name of its cheapest branch instead (names may then repeat).
#: The lowest share a mode keeps on the shipped symmetric rotors is 0.076 (N = 6, at a veering).
MIN_SHARE = 0.02

#: ...and its frequency is off that branch's line by more than this fraction of (Ω + max ω_j). A
#: mode near its line keeps the name however little it moves the branch's coordinates (the
#: regressing lag of Bousman's configuration 3 at 455 rpm, 0.45 % lag, the rest inflow).
MIN_FREQUENCY_MISS = 0.05


def assign_branch_labels(vectors, eigenvalues, rotor_speed, weights, branches,
                         stickiness: float = STICKINESS) -> np.ndarray:
    """Label modes by one-to-one assignment to uncoupled branches.

    Parameters
    ----------
    vectors : (m, modes, k) complex or real, fixed-frame displacement shapes
    eigenvalues : (m, modes) complex, fixed-frame
    rotor_speed : (m,) rad/s
    weights : (k,) diagonal mass of the coordinates
    branches : list of (name, indices, frequency (m,) rad/s), as many as modes

    Returns
    -------
    (m, modes) array of str

    Examples
    --------
    >>> v = np.array([[[0.1, 1.0], [1.0, 0.1]]])
    >>> lam = np.array([[1j * 5.0, 1j * 2.0]])
    >>> b = [("hub", [0], np.array([2.0])), ("lag", [1], np.array([5.0]))]
    >>> assign_branch_labels(v, lam, np.array([1.0]), np.ones(2), b).tolist()
    [['lag', 'hub']]
    """
    vectors = np.asarray(vectors)
    rotor_speed = np.atleast_1d(np.asarray(rotor_speed, dtype=float))
    energy = np.abs(vectors) ** 2 * weights
    energy = energy / np.maximum(energy.sum(-1, keepdims=True), 1e-300)
    share = np.stack([energy[..., idx].sum(-1) for _, idx, _ in branches], axis=-1)   # (m, modes, branches)
    branch_freq = np.stack([np.broadcast_to(f, rotor_speed.shape) for _, _, f in branches], axis=-1)
    frequency = np.abs(np.imag(eigenvalues))
    reference = rotor_speed + np.max(branch_freq, axis=-1)
    cost = (-np.log(np.maximum(share, 1e-9))
            + np.abs(frequency[..., :, None] - branch_freq[:, None, :]) / reference[:, None, None])
    names = np.array([name for name, _, _ in branches], dtype=object)
    cols = _sticky_assignments(cost, stickiness)
    # a mode the one-to-one assignment had to give a branch it does not move (one damper out of
    # five or more blades: more lag modes than there are multiblade branches for them) is named
    # for the branch it does move, even if another mode holds that name too
    cols = _name_strays(cols, share, cost, stickiness)
    cols = _order_whirl_pairs(cols, frequency, branch_freq, [idx for _, idx, _ in branches])
    if stickiness > 0:                                   # memory along the sweep, as the bonus
        cols = _settle_repeated(cols, eigenvalues)
    return names[cols].astype(str)


def _name_strays(cols, share, cost, stickiness: float) -> np.ndarray:
    """Rename the modes whose assigned branch holds less than :data:`MIN_SHARE` of them and whose
    frequency misses its line by more than :data:`MIN_FREQUENCY_MISS`.

    Such a mode takes its cheapest branch, with the same stickiness bonus on the name it had at
    the previous speed as the one-to-one assignment, so that a mode between two branches does not
    flip between their names from speed to speed.

    >>> share = np.array([[[0.01, 0.6, 0.39], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]])
    >>> cost = -np.log(np.maximum(share, 1e-9)) + np.array([[[0.5, 0, 0], [0, 0, 0], [0, 0.5, 0]]])
    >>> _name_strays(np.array([[0, 2, 1]]), share, cost, np.log(1.5)).tolist()   # mode 2 moves branch 0
    [[1, 2, 0]]
    """
    cols = np.array(cols, copy=True)
    got = np.take_along_axis(share, cols[..., None], -1)[..., 0]
    miss = np.take_along_axis(cost, cols[..., None], -1)[..., 0] + np.log(np.maximum(got, 1e-9))  # frequency term
    stray = (got < MIN_SHARE) & (miss > MIN_FREQUENCY_MISS)
    if not stray.any():
        return cols
    for j in range(cols.shape[0]):
        for i in np.flatnonzero(stray[j]):
            c = cost[j, i].copy()
            if j > 0:
                c[cols[j - 1, i]] -= stickiness
            cols[j, i] = int(np.argmin(c))
    return cols


def _order_whirl_pairs(cols, frequency, branch_freq, indices) -> np.ndarray:
    """A mode named for one of a regressing/progressing pair takes the one whose line is nearer.

    Two branches on the same coordinates (the cosine and sine multiblade coordinates of one
    harmonic h: regressing at |hΩ − ω|, progressing at hΩ + ω) give a mode the same share, so
    only the frequency can tell them apart, and its term in the cost is smaller than the
    stickiness bonus: names given arbitrarily where both roots sit at hΩ (a blade's overdamped
    roots turning complex) would otherwise stick for the rest of the sweep, putting
    "progressing" on a mode at hΩ − ω. Here the nearer line decides, mode by mode (names may
    repeat: with a damper out two modes can sit near hΩ − ω). Near the midpoint of the two lines
    (within a twentieth of their spacing either side) a mode keeps the name it had at the previous
    speed. Where the lines coincide (an overdamped blade: ω = 0, both at hΩ) the side of hΩ
    decides: below it is regressing (the first of the pair, as models list them).

    >>> cols = np.array([[0, 1]])                       # mode 0 named for branch 0 (the lower line)...
    >>> f = np.array([[5.0, 3.0]])                      # ...but sits at the upper line
    >>> _order_whirl_pairs(cols, f, np.array([[2.0, 6.0]]), [[2, 3], [2, 3]]).tolist()
    [[1, 0]]
    """
    cols = np.array(cols, copy=True)
    keys = [tuple(sorted(int(i) for i in idx)) for idx in indices]
    pairs = [(a, b) for a in range(len(keys)) for b in range(a + 1, len(keys)) if keys[a] == keys[b]]
    for a, b in pairs:
        member = (cols == a) | (cols == b)                                   # (m, modes)
        if not member.any():
            continue
        la, lb = branch_freq[:, a:a + 1], branch_freq[:, b:b + 1]
        mid, spacing = (la + lb) / 2, np.abs(la - lb)
        lower, upper = np.where(lb < la, b, a), np.where(lb < la, a, b)      # tie: a, the regressing
        with np.errstate(invalid="ignore"):
            clear = np.abs(frequency - mid) > 0.05 * spacing                 # NaN frequency: not clear
        nearer = np.where(frequency < mid, lower, upper)
        # clear: the nearer name; not clear and a member at the previous speed too: the previous
        # speed's name (a forward fill along the sweep); otherwise the assignment's name
        fill = member & ~clear
        fill[0] = False
        fill[1:] &= member[:-1]
        cols = np.take_along_axis(np.where(member & clear, nearer, cols), held_from(fill), axis=0)
    return cols


def _settle_repeated(cols, eigenvalues, tol: float = 1e-6) -> np.ndarray:
    """Modes with one repeated eigenvalue keep the names they had when the root became repeated.

    The eigenvectors of a repeated root (the damped blades' modes that neither the hub nor the
    undamped blade moves, with one damper out of six or eight; collective and differential lag
    of a symmetric rotor) are any basis of its eigenspace, so their shares, and the names the
    assignment draws from them, change arbitrarily from speed to speed: only the set of names
    is meaningful, and it cannot change while the root stays repeated. A mode whose group (the
    modes within ``tol`` × max |λ| of it) is the same as at the previous speed copies that
    speed's name; a group that has just formed or changed keeps, column by column, the previous
    names it still holds and hands out the rest.

    >>> lam = np.array([[-1 + 2j, -1 + 2j, -3j], [-1 + 2j, -1 + 2j, -3j]])
    >>> _settle_repeated(np.array([[0, 1, 2], [1, 1, 2]]), lam).tolist()
    [[0, 1, 2], [0, 1, 2]]
    """
    cols = np.array(cols, copy=True)
    lam = np.asarray(eigenvalues)
    m, n = cols.shape
    if m < 2 or n < 2:
        return cols
    with np.errstate(invalid="ignore"):
        scale = np.max(np.where(np.isfinite(lam), np.abs(lam), 0.0), axis=1)       # (m,)
        near = np.abs(lam[:, :, None] - lam[:, None, :]) <= tol * scale[:, None, None]
    near |= np.eye(n, dtype=bool)
    grouped = near.sum(-1) >= 2                                                     # (m, n)
    persist = np.zeros((m, n), dtype=bool)
    persist[1:] = grouped[1:] & np.all(near[1:] == near[:-1], axis=-1)
    src = held_from(persist)                                                      # run starts
    events = np.flatnonzero(np.any(grouped & ~persist, axis=1))
    events = events[events > 0]
    columns = np.arange(n)
    for j in events:                                     # a group formed or changed: rare
        prev = cols[src[j - 1], columns]
        done = persist[j].copy()
        for i in range(n):
            if done[i] or not grouped[j, i]:
                continue
            group = np.flatnonzero(near[j, i] & ~done)
            done[group] = True
            pool = list(cols[j, group])
            keep = {}
            for g in group:                                  # previous names still in the pool
                if prev[g] in pool:
                    pool.remove(prev[g])
                    keep[g] = prev[g]
            for g in group:
                cols[j, g] = keep[g] if g in keep else pool.pop(0)
    return np.take_along_axis(cols, src, axis=0)


def _sticky_assignments(cost, stickiness: float) -> np.ndarray:
    """``cols`` (m, modes): at step j mode i gets branch ``cols[j, i]``, the minimum-cost assignment of
    ``cost[j]`` less ``stickiness`` on the branch each mode had at step j − 1 (none at step 0).

    The steps are sequential through the bonus, but labels are sticky: guess that the last
    assignment persists, which fixes every later step's cost, and certify all of them in one batch
    (:func:`~rotorstab.analysis.assignment.certified_assignment`). The steps that keep it are
    settled; the first that does not is a certified change (its history was the guess) or goes to
    the exact solver; the guess then restarts from there. One batch per label change or tie, and
    the same result as solving every step in turn.

    >>> c = np.array([[[0.0, 1.0], [1.0, 0.0]], [[0.5, 0.4], [0.4, 0.5]]])
    >>> _sticky_assignments(c, np.log(1.5)).tolist()      # the small advantage does not beat the bonus
    [[0, 1], [0, 1]]
    """
    from rotorstab.analysis.assignment import certified_assignment, min_cost_assignment   # scipy only where needed

    m, n, _ = cost.shape
    rows = np.arange(n)
    cols = np.empty((m, n), dtype=int)
    if m == 0:
        return cols

    def solve(j):
        c = cost[j]
        if j > 0 and stickiness > 0:
            c = c.copy()
            c[rows, cols[j - 1]] -= stickiness
        r, k = min_cost_assignment(c)
        cols[j, r] = k

    if stickiness <= 0:                                  # independent steps: one batch, scipy where it fails
        best, ok = certified_assignment(cost)
        cols[ok] = best[ok]
        for j in np.flatnonzero(~ok):
            solve(j)
        return cols
    solve(0)
    j, window = 1, 16
    while j < m:
        # guess: step j − 1's assignment persists; with that history the next steps' costs are known
        end = min(m, j + window)
        stuck = cost[j:end].copy()
        stuck[np.arange(end - j)[:, None], rows[None, :], cols[j - 1][None, :]] -= stickiness
        best, ok = certified_assignment(stuck)
        keep = ok & np.all(best == cols[j - 1], axis=1)
        run = int(np.argmin(keep)) if not keep.all() else keep.size   # steps that keep it, certified
        cols[j:j + run] = cols[j - 1]
        j += run
        if run == keep.size:
            window *= 2                                  # a quiet stretch: look further ahead
            continue
        window = 16
        if ok[run]:
            cols[j] = best[run]                          # certified, and its history was the guess: a change
        else:
            solve(j)                                     # a tie or no certificate: the exact solver
        j += 1
    return cols
