"""The vectorised reporting passes of ``continuous_modes`` equal their speed-by-speed definitions.

``_reported_members`` (which member of each pair is reported) and ``_pair_columns`` (which column a
pair keeps) were loops over the speeds; they are now forward fills with only the speeds where a pair
turns real, or the pairing changes, taken one by one. ``_pairs`` (the pairing itself) fills the
partner each branch will have backwards in one pass and takes only the speeds with a real branch one
by one; its step at one speed (``_pair_speed``) is unchanged, and the physics of the pairing is
tested in test_floquet_branches.py. The references below are the loops they
replaced, kept as the definition (a refactor-equivalence check, not a physics route: the physics of
the branches is tested in test_floquet_branches.py and test_floquet_order_invariance.py). Equality is
exact, on hypothesis-generated pairings with persistence, ties, near-double roots, conjugate pairs
turning real and coarse steps.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings, strategies as st

from rotorstab.analysis.floquet_frequency import NEAR_DOUBLE, _pair_columns, _pair_speed, _pairs, _reported_members


def reference_members(eta, lam, pair, partners, resolved):
    m, n2 = eta.shape
    rep = np.empty((m, n2), dtype=bool)
    for j in range(m):
        a, b = np.arange(n2), pair[j]
        sa, sb = eta[j].real, eta[j, b].real
        tie = sa == sb
        pick = np.where(tie, lam[j].imag >= 0, sa > sb)
        if j > 0 and resolved[j]:
            same = pair[j - 1] == b
            close = np.abs(sa - sb) <= NEAR_DOUBLE * np.maximum(np.abs(sa), np.abs(sb))
            keep = rep[j - 1]
            turned = same & (partners[j - 1] != a) & (partners[j] == a)
            if np.any(turned):
                before = np.abs(lam[j - 1, np.where(rep[j - 1], a, b)].imag)
                da = np.abs(np.abs(lam[j].imag) - before)
                db = np.abs(np.abs(lam[j, b].imag) - before)
                equal = np.abs(da - db) <= 1e-9 * (1.0 + before)
                keep = np.where(turned, np.where(equal, sa > sb, da < db), keep)
            pick = np.where((tie | close) & same, keep, pick)
        pick = np.where(a < b, pick, ~pick[b])
        rep[j] = pick
    return rep


def reference_columns(lam, pair, rep):
    from scipy.optimize import linear_sum_assignment

    m, n2 = pair.shape
    n = n2 // 2
    column = np.empty((m, n), dtype=int)
    first = np.flatnonzero(rep[0])
    column[0] = first[np.argsort(np.abs(lam[0, first].imag), kind="stable")]
    for j in range(1, m):
        reported = np.flatnonzero(rep[j])
        members = {frozenset((int(a), int(pair[j, a]))): int(a) for a in reported}
        out = np.full(n, -1)
        free = []
        for c in range(n):
            prev = int(column[j - 1, c])
            key = frozenset((prev, int(pair[j - 1, prev])))
            if key in members:
                out[c] = members.pop(key)
            else:
                free.append(c)
        if free:
            left = np.array(list(members.values()))
            prev_lam = lam[j - 1, column[j - 1, free]]
            prev_lam = prev_lam.real + 1j * np.abs(prev_lam.imag)
            new_lam = lam[j, left].real + 1j * np.abs(lam[j, left].imag)
            r, c = linear_sum_assignment(np.abs(prev_lam[:, None] - new_lam[None, :]))
            out[np.array(free)[r]] = left[c]
        column[j] = out
    return column


def reference_pairs(partners, real_part, frozen=None, resolved=None):
    """The loop ``_pairs`` replaced: the look-ahead partner filled backwards one speed at a time, and
    every speed paired in turn (the step at one speed, :func:`_pair_speed`, is unchanged and shared)."""
    m, n2 = partners.shape
    own = np.arange(n2)
    future = np.full((m, n2), -1)
    nxt = np.full(n2, -1)
    if resolved is None:
        resolved = np.ones(m, dtype=bool)
    for j in range(m - 1, -1, -1):
        if j + 1 < m and not resolved[j + 1]:
            nxt = np.full(n2, -1)
        nxt = np.where(partners[j] != own, partners[j], nxt)
        future[j] = nxt
    pair = np.full((m, n2), -1)
    for j in range(m):
        pair[j] = _pair_speed(partners[j], pair[j - 1] if j > 0 else None, future[j], real_part[j],
                              frozen is not None and frozen[j], j > 0 and resolved[j])
    return pair


@st.composite
def pairings(draw):
    """Branches 0 … 2n−1 paired at m speeds; pairs persist or are re-drawn, each pair is a conjugate
    pair (complex, partners each other) or two real roots (own partners), with tied, near-double and
    distinct real parts and frequencies on a coarse grid (so that equal frequencies occur)."""
    n = draw(st.integers(1, 4))
    m = draw(st.integers(1, 25))
    n2 = 2 * n
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    keep_pairs, keep_kind = draw(st.floats(0.3, 1.0)), draw(st.floats(0.3, 1.0))
    pair = np.empty((m, n2), dtype=int)
    partners = np.empty((m, n2), dtype=int)
    complex_pair = np.zeros((m, n2), dtype=bool)
    for j in range(m):
        if j == 0 or rng.random() > keep_pairs:
            order = rng.permutation(n2)
            pair[j, order[0::2]], pair[j, order[1::2]] = order[1::2], order[0::2]
        else:
            pair[j] = pair[j - 1]
        for a in range(n2):
            b = pair[j, a]
            if a < b:
                kind = complex_pair[j - 1, a] if j and pair[j - 1, a] == b and rng.random() < keep_kind \
                    else rng.random() < 0.5
                complex_pair[j, a] = complex_pair[j, b] = kind
        partners[j] = np.where(complex_pair[j], pair[j], np.arange(n2))
    sigma = -rng.integers(1, 6, (m, n2)).astype(float)
    sigma *= 1.0 + rng.choice([0.0, 0.01, 0.2], (m, n2))                # ties, near-doubles, distinct
    eta = sigma + 1j * rng.integers(-2, 3, (m, n2)) * 0.5
    rows = np.arange(m)[:, None]
    conj = complex_pair & (np.arange(n2)[None, :] > pair)                # the upper member of a conjugate pair
    eta = np.where(conj, np.conj(eta[rows, pair]), eta)
    eta = np.where(complex_pair & ~conj, eta.real + 1j * np.where(eta.imag == 0, 0.5, eta.imag), eta)
    eta = np.where(conj, np.conj(eta[rows, pair]), eta)
    lam = eta + 1j * rng.integers(-1, 2, (m, n2))
    resolved = rng.random(m) < 0.9
    return eta, lam, pair, partners, resolved


@settings(max_examples=300, deadline=None)
@given(pairings())
def test_vectorised_passes_equal_their_definitions(case):
    eta, lam, pair, partners, resolved = case
    rep = _reported_members(eta, lam, pair, partners, resolved)
    expected = reference_members(eta, lam, pair, partners, resolved)
    assert np.array_equal(rep, expected)
    assert np.all(rep.sum(axis=1) == pair.shape[1] // 2)             # one member of each pair
    assert np.array_equal(_pair_columns(lam, pair, rep), reference_columns(lam, pair, rep))


@settings(max_examples=300, deadline=None)
@given(pairings(), st.integers(0, 2 ** 32 - 1), st.sampled_from([0.0, 0.1, 0.5]))
def test_the_pairing_equals_its_definition(case, seed, frozen_share):
    """``_pairs`` against the speed-by-speed loops it replaced: conjugates, real pairs that persist or
    split, a real branch taking its future partner, unresolved steps cutting the look-ahead, and frozen
    (Ω = 0) speeds; with and without the optional masks."""
    eta, _, _, partners, resolved = case
    frozen = np.random.default_rng(seed).random(partners.shape[0]) < frozen_share
    for args in ((frozen, resolved), (None, resolved), (frozen, None), (None, None)):
        expected = reference_pairs(partners, eta.real, *args)
        got = _pairs(partners, eta.real, *args)
        assert np.array_equal(got, expected)
        assert np.array_equal(got[np.arange(got.shape[0])[:, None], got], np.broadcast_to(np.arange(got.shape[1]), got.shape))
