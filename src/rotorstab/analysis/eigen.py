"""Constant-coefficient eigenanalysis, vectorised over rotor speed.

For a time-invariant :class:`~rotorstab.analysis.system.LinearPeriodicSystem`
(e.g. multiblade coordinates with identical blades, N ≥ 3) the eigenvalues of
the state matrix A(Ω) (thesis eq. 3.10) give the modes directly in the fixed
frame. One batched :func:`numpy.linalg.eig` serves the whole sweep.
"""

from __future__ import annotations

import numpy as np

from rotorstab.analysis.stability import growth_threshold, instability_ranges
from rotorstab.analysis.system import LinearPeriodicSystem
from rotorstab.analysis.tracking import track_modes
from rotorstab.errors import NumericalError
from rotorstab.units import rotor_speeds


def select_modes(eigenvalues: np.ndarray, vectors: np.ndarray, n_modes: int):
    """Keep one eigenvalue per mode from the 2n eigenvalues of a real system.

    Complex-conjugate pairs give the member with positive imaginary part; an
    overdamped mode (a pair of real eigenvalues) gives its less damped root.
    ``max Re λ`` is therefore unchanged by the selection.

    Parameters
    ----------
    eigenvalues : (m, 2n) complex
    vectors : (m, 2n, 2n) complex, columns are eigenvectors
    n_modes : int

    Returns
    -------
    (m, n) eigenvalues, (m, 2n, n) eigenvectors

    Examples
    --------
    >>> lam = np.array([[-1 + 2j, -1 - 2j, -0.5, -3.0]])
    >>> sel, _ = select_modes(lam, np.eye(4)[None].astype(complex), 2)
    >>> sel
    array([[-1. +2.j, -0.5+0.j]])
    """
    return _gather(eigenvalues, vectors, _selection(eigenvalues, n_modes))


def _selection(eigenvalues, n_modes):
    """Indices (m, n) of :func:`select_modes`: the positive-imaginary member of each complex pair,
    then the real roots by decreasing real part."""
    im = eigenvalues.imag
    tol = 1e-9 * (np.abs(eigenvalues) + 1e-300)
    key = np.where(im > tol, np.inf, np.where(np.abs(im) <= tol, eigenvalues.real, -np.inf))
    return np.argsort(-key, axis=-1, kind="stable")[..., :n_modes]


def _gather(eigenvalues, vectors, idx):
    chosen = np.take_along_axis(eigenvalues, idx, axis=-1)
    chosen = np.where(np.abs(chosen.imag) <= 1e-9 * np.abs(chosen), chosen.real + 0j, chosen)
    chosen_vectors = np.take_along_axis(vectors, idx[:, None, :], axis=-1)
    return chosen, chosen_vectors


def select_modes_along(eigenvalues: np.ndarray, vectors: np.ndarray, n_modes: int):
    """:func:`select_modes` along a sweep (rows in speed order), keeping a mode whose complex
    pair splits into two real roots.

    Ranked by real part alone, the real roots of a row give their largest members, so a pair
    that has just split on the real axis can be pushed out by other real roots above it, e.g.
    the structural zero roots of the integral coordinates of first-order states (dynamic inflow):
    the branch then vanishes from the results and its label passes to another mode. Here a
    complex pair that disappears between two rows is followed: its two roots are the pair of new
    real roots nearest to it, later rows follow those two roots by proximity, and the pair stays
    one mode, reported by its less damped root, until it turns complex again. The other real
    roots fill the remaining modes as in :func:`select_modes`; rows without such a pair are
    unchanged, and so is max Re λ (each pair still gives its less damped root). Limits: a pair
    already real at the first row, or one that splits in the same step as another merges (equal
    counts of complex modes), is ranked as in :func:`select_modes`.

    >>> lam = np.array([[-2 + 0.5j, -2 - 0.5j, 0j, 0j, 0j, -5 + 0j],
    ...                 [-1.9 + 0j, -2.3 + 0j, 0j, 0j, 0j, -5 + 0j]])
    >>> select_modes(lam, np.eye(6)[None].repeat(2, 0).astype(complex), 3)[0].real.tolist()
    [[-2.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    >>> select_modes_along(lam, np.eye(6)[None].repeat(2, 0).astype(complex), 3)[0].real.tolist()
    [[-2.0, 0.0, 0.0], [0.0, 0.0, -1.9]]
    """
    idx = _selection(eigenvalues, n_modes)
    m = eigenvalues.shape[0]
    tol = 1e-9 * (np.abs(eigenvalues) + 1e-300)
    upper = eigenvalues.imag > tol
    real = np.abs(eigenvalues.imag) <= tol
    pairs: list = []                                   # raw (a, b) indices at the previous row
    for j in range(1, m):
        prev, cur = eigenvalues[j - 1], eigenvalues[j]
        reals = np.flatnonzero(real[j])
        gone, born = _unmatched(prev[upper[j - 1]], cur[upper[j]])
        targets = [(prev[a], prev[b]) for a, b in pairs]
        # a complex pair that turned complex again ends the real pair nearest to it
        for z in born:
            if targets:
                targets.pop(int(np.argmin([abs(x + y - 2 * z.real) for x, y in targets])))
        targets += [(z, z) for z in gone]              # a pair that just split: both roots near it
        pairs = []
        free = list(reals)
        for x0, y0 in targets:
            if len(free) < 2:
                break
            best = min(((abs(cur[a] - x0) + abs(cur[b] - y0), a, b) for a in free for b in free if a != b))
            pairs.append((best[1], best[2]))
            free = [i for i in free if i not in best[1:]]
        if not pairs:
            continue
        complex_idx = [i for i in idx[j] if upper[j, i]]
        slots = n_modes - len(complex_idx)
        if len(pairs) > slots:
            pairs = []
            continue
        reps = [a if cur[a].real >= cur[b].real else b for a, b in pairs]
        rest = sorted(free, key=lambda i: -cur[i].real)[: slots - len(reps)]
        row = complex_idx + sorted(reps + rest, key=lambda i: -cur[i].real)
        if len(row) == n_modes:
            idx[j] = row
    return _gather(eigenvalues, vectors, idx)


def _unmatched(before, after):
    """Members of ``before`` and of ``after`` left over by the nearest one-to-one matching
    (complex modes that vanished, and that appeared, between two rows)."""
    if before.size == after.size:
        return [], []
    from rotorstab.analysis.scipy_parts import linear_sum_assignment

    cost = np.abs(before[:, None] - after[None, :])
    r, c = linear_sum_assignment(cost)
    return ([z for i, z in enumerate(before) if i not in set(r)],
            [z for i, z in enumerate(after) if i not in set(c)])


def coupling_blocks(A: np.ndarray) -> list[np.ndarray]:
    """Groups of coordinates that are coupled in a stack of state matrices (m, 2n, 2n).

    Coordinate i (displacement i and rate n+i) is coupled to j when any entry
    linking their states is non-zero at any speed; the groups are the connected
    components of that graph (:func:`scipy.sparse.csgraph.connected_components`).

    >>> A = np.zeros((1, 4, 4)); A[0, 0, 2] = A[0, 1, 3] = 1.0; A[0, 2, 0] = A[0, 3, 1] = -1.0
    >>> [b.tolist() for b in coupling_blocks(A)]
    [[0], [1]]
    """
    from scipy.sparse.csgraph import connected_components

    n = A.shape[-1] // 2
    nonzero = np.any(A != 0, axis=0)
    pattern = nonzero[:n, :n] | nonzero[:n, n:] | nonzero[n:, :n] | nonzero[n:, n:]
    count, membership = connected_components(pattern | pattern.T, directed=False)
    return [np.flatnonzero(membership == b) for b in range(count)]


def block_eig(A: np.ndarray):
    """Batched eigen-decomposition exploiting decoupled blocks (e.g. collective and
    differential lag, which do not couple with the hub). Same output as
    :func:`numpy.linalg.eig` up to ordering; eigenvectors are zero outside their block."""
    n = A.shape[-1] // 2
    blocks = coupling_blocks(A)
    if len(blocks) == 1:
        return np.linalg.eig(A)
    m = A.shape[0]
    values = np.empty((m, 2 * n), dtype=complex)
    vectors = np.zeros((m, 2 * n, 2 * n), dtype=complex)
    col = 0
    for block in blocks:
        states = np.concatenate([block, block + n])
        w, v = np.linalg.eig(A[:, states[:, None], states[None, :]])
        k = states.size
        values[:, col:col + k] = w
        vectors[:, states[:, None], np.arange(col, col + k)[None, :]] = v
        col += k
    return values, vectors


def normalise_shapes(shapes: np.ndarray) -> np.ndarray:
    """Unit-norm shapes (…, k) with the largest component real and positive."""
    norm = np.linalg.norm(shapes, axis=-1, keepdims=True)
    shapes = shapes / np.where(norm > 0, norm, 1.0)
    big = np.take_along_axis(shapes, np.argmax(np.abs(shapes), axis=-1)[..., None], axis=-1)
    size = np.abs(big)
    phase = np.where(size > 0, big / np.where(size > 0, size, 1.0), 1.0)   # an all-zero shape stays zero
    return shapes / phase


def eigen_sweep(system: LinearPeriodicSystem, rotor_speed, track: bool = True, refine_tracking: bool = True):
    """Eigenvalues and fixed-frame shapes of a time-invariant system at each rotor speed.

    Parameters
    ----------
    system : LinearPeriodicSystem
        Must be ``time_invariant``.
    rotor_speed : array_like, rad/s
    track : bool
        Order the modes into continuous branches (:func:`track_modes`).
    refine_tracking : bool
        Where a step is ambiguous (best and second-best matches close), track
        through extra speeds inside it.

    Returns
    -------
    eigenvalues : (m, n) complex, 1/s
    shapes : (m, n, n) complex, displacement part of the eigenvectors
    margin : (m,) tracking margin

    Examples
    --------
    A 1-DOF oscillator, ω_n = 2 rad/s, ζ = 0.1:

    >>> def mats(rotor_speed, psi):
    ...     shape = (rotor_speed.size, psi.size, 1, 1)
    ...     return np.ones(shape), 0.4 * np.ones(shape), 4.0 * np.ones(shape)
    >>> sys = LinearPeriodicSystem(("q",), mats, time_invariant=True)
    >>> lam, _, _ = eigen_sweep(sys, [1.0, 2.0])
    >>> np.round(lam[0], 6)
    array([-0.2+1.989975j])
    """
    if not system.time_invariant:
        raise ValueError("eigen_sweep needs a time-invariant system; use Floquet analysis")
    rotor_speed = np.atleast_1d(np.asarray(rotor_speeds(rotor_speed), dtype=float))
    raw = _raw_modes(system, rotor_speed)
    eigenvalues, shapes = _chosen_modes(system, *raw, along=track)
    margin = np.ones(rotor_speed.size)
    if track and rotor_speed.size > 1:
        order, margin = track_modes(eigenvalues, shapes)
        ambiguous = np.flatnonzero(margin[1:] < AMBIGUOUS_MARGIN) + 1
        if ambiguous.size and refine_tracking:
            order, margin, eigenvalues, shapes = _track_with_refinement(system, rotor_speed, raw, ambiguous)
        eigenvalues = np.take_along_axis(eigenvalues, order, axis=1)
        shapes = np.take_along_axis(shapes, order[:, :, None], axis=1)
    return eigenvalues, shapes, margin


#: A tracking step whose best and second-best matches are closer than this
#: (relative cost gap) is re-tracked through :data:`REFINEMENT_POINTS` extra speeds.
AMBIGUOUS_MARGIN = 0.2
REFINEMENT_POINTS = 8


def _raw_modes(system: LinearPeriodicSystem, rotor_speed: np.ndarray):
    """All 2n eigenvalues and eigenvectors of the state matrix at each speed."""
    A = system.state_matrix(rotor_speed, np.zeros(1))[:, 0]
    values, vectors = block_eig(A)
    if not np.all(np.isfinite(values)):
        raise NumericalError("eigenvalues are not finite")
    return values, vectors


def _chosen_modes(system, values, vectors, along: bool = True):
    """One eigenvalue and unit fixed-frame shape per mode (untracked); ``along``: the rows are a
    sweep in speed order (:func:`select_modes_along`)."""
    n = system.n_dof
    eigenvalues, chosen = (select_modes_along if along else select_modes)(values, vectors, n)
    return eigenvalues, normalise_shapes(np.swapaxes(chosen[:, :n, :], 1, 2))


def _modes_at(system: LinearPeriodicSystem, rotor_speed: np.ndarray):
    """One eigenvalue and unit fixed-frame shape per mode at each speed (untracked)."""
    return _chosen_modes(system, *_raw_modes(system, rotor_speed), along=False)


def _track_with_refinement(system, rotor_speed, raw, ambiguous):
    """Track again on a grid with extra speeds inside the ambiguous steps, keep the
    assignment at the original speeds (numerical-methods.md: refine where the best and
    second-best matches are close). The modes are chosen along the refined grid, and those of
    the original speeds are returned with the order."""
    extra = np.concatenate([np.linspace(rotor_speed[j - 1], rotor_speed[j], REFINEMENT_POINTS + 2)[1:-1]
                            for j in ambiguous])
    values_extra, vectors_extra = _raw_modes(system, extra)
    speeds = np.concatenate([rotor_speed, extra])
    sort = np.argsort(speeds, kind="stable")
    values = np.concatenate([raw[0], values_extra])[sort]
    vectors = np.concatenate([raw[1], vectors_extra])[sort]
    lam_all, shapes_all = _chosen_modes(system, values, vectors)
    order_all, margin_all = track_modes(lam_all, shapes_all)
    original = np.flatnonzero(sort < rotor_speed.size)      # positions of the original speeds
    return order_all[original], margin_all[original], lam_all[original], shapes_all[original]


def max_significant_real_part(eigenvalues: np.ndarray) -> np.ndarray:
    """max Re λ at each speed over modes that are not degenerate neutral (|λ| ≈ 0), (m,).

    >>> max_significant_real_part(np.array([[1e-12 + 0j, -0.5 + 3j]]))
    array([-0.5])
    """
    from rotorstab.analysis.stability import max_growth_rate

    # Survives −inf (underflowed multipliers: decaying) and NaN (unknown, stays NaN).
    return max_growth_rate(eigenvalues)


def eigen_stability_sweep(system: LinearPeriodicSystem, rotor_speed, refine: bool = True):
    """:func:`eigen_sweep` plus labels and instability ranges (brentq-refined to ~1e-5 rad/s).

    Returns
    -------
    eigenvalues, shapes, labels (or None), ranges (list of (low, high) rad/s), margin
    """
    rotor_speed = np.asarray(rotor_speeds(rotor_speed), dtype=float)
    eigenvalues, shapes, margin = eigen_sweep(system, rotor_speed)
    labels = system.mode_labeler(shapes, eigenvalues, rotor_speed) if system.mode_labeler else None

    def evaluate(speed: float) -> float:
        lam, _, _ = eigen_sweep(system, [speed], track=False)
        return float(max_significant_real_part(lam)[0])

    ranges = instability_ranges(rotor_speed, max_significant_real_part(eigenvalues), evaluate if refine else None,
                                threshold=growth_threshold(eigenvalues), xtol=1e-5)
    return eigenvalues, shapes, labels, ranges, margin
