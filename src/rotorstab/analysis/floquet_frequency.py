"""Fixed-frame frequency of a Floquet mode by its harmonic content.

A Floquet exponent is defined only up to ``i k Ω`` (thesis eq. 3.14, the integer n).
Following Peters, Lieb & Ahaus (2011) and Skjoldan & Hansen (2009), each mode
``x_j(t) = Φ(t) v_j`` is written ``x_j(t) = p_j(t) e^{η_j t}`` with the
principal exponent ``η_j = ln μ_j / T`` and the T-periodic part
``p_j(t) = Φ(t) v_j e^{−η_j t}``. Its displacement rows, expressed in the
non-rotating coordinates ``z = T(ψ)⁻¹ q``, are expanded in a Fourier series
``Σ_k c_k e^{i k Ω t}``. The harmonic k* with the largest (mass-weighted) energy
``E_k = Σ_r w_r |c_{k,r}|²`` gives the fixed-frame eigenvalue
``λ = η + i k* Ω``; its energy share ``E_{k*} / Σ_k E_k`` is the participation
(≈ 1 when a single frequency describes the mode, markedly less for two-bladed
rotors). With identical blades and N ≥ 3 the fixed-frame response is a single
harmonic, so λ equals the multiblade (MBC) eigenvalue.
"""

from __future__ import annotations

import numpy as np

from rotorstab.analysis.tracking import held_from, track_modes


def harmonic_content(samples: np.ndarray, vectors: np.ndarray, exponents: np.ndarray, rotor_speed: np.ndarray,
                     to_fixed: np.ndarray | None = None, weights: np.ndarray | None = None):
    """Fourier coefficients and energies of the periodic parts of Floquet modes.

    Parameters
    ----------
    samples : (m, S, 2n, 2n)
        Φ(t_j) at ``t_j = j T / S``, j = 0…S−1, T = 2π/Ω.
    vectors : (m, 2n, modes) complex
        Eigenvectors of the monodromy matrix (columns).
    exponents : (m, modes) complex
        Exponents η with ``e^{ηT}`` the multiplier of each vector, 1/s.
    rotor_speed : (m,) rad/s
    to_fixed : (S, n_fixed, n) or (m, S, n_fixed, n), optional
        ``T(ψ_j)⁻¹`` mapping the displacements to fixed-frame coordinates
        (identity when omitted).
    weights : (n_fixed,) or (m, n_fixed), optional
        Energy weights of the fixed-frame coordinates (e.g. their modal masses).

    Returns
    -------
    coefficients : (m, S, modes, n_fixed) complex, c_k for k = ``harmonics``
    energy : (m, S, modes) float
    harmonics : (S,) int, the harmonic index k of each coefficient (FFT order)
    """
    m, S, n2, _ = samples.shape
    n = n2 // 2
    modes = vectors.shape[-1]
    period = 2.0 * np.pi / rotor_speed
    t = np.arange(S)[None, :] * period[:, None] / S                          # (m, S)
    top = samples[:, :, :n, :]
    if to_fixed is not None:                                                 # real, before the modes
        top = (to_fixed if to_fixed.ndim == 4 else to_fixed[None]) @ top     # (m, S, n_fixed, 2n)
    n_fixed = top.shape[2]
    # Φ v as one real product per speed, with the columns Re v, Im v interleaved so that the product is
    # the complex Φ v in place (numpy would cast Φ to complex)
    interleaved = np.stack([vectors.real, vectors.imag], axis=-1).reshape(m, n2, 2 * modes)
    q = (np.ascontiguousarray(top).reshape(m, S * n_fixed, n2) @ interleaved).view(complex)
    q = q.reshape(m, S, n_fixed, modes)
    q *= np.exp(-exponents[:, None, :] * t[:, :, None])[:, :, None, :]
    coefficients = np.fft.fft(q, axis=1)                                       # (m, S, n_fixed, modes)
    coefficients *= 1.0 / S
    coefficients = np.swapaxes(coefficients, 2, 3)                             # (m, S, modes, n_fixed)
    w = np.ones(n_fixed) if weights is None else np.asarray(weights, dtype=float)
    power = coefficients.real ** 2 + coefficients.imag ** 2
    energy = power @ w if w.ndim == 1 else np.sum(power * w[:, None, None, :], axis=-1)
    harmonics = np.rint(np.fft.fftfreq(S) * S).astype(int)
    return coefficients, energy, harmonics


def identify_frequencies(samples, vectors, exponents, rotor_speed, to_fixed=None, weights=None):
    """Fixed-frame eigenvalues, dominant-harmonic shapes and participation.

    Parameters are those of :func:`harmonic_content`.

    Returns
    -------
    eigenvalues : (m, modes) complex, ``η + i k* Ω`` (1/s; imaginary part rad/s)
    shapes : (m, modes, n_fixed) complex, the coefficient vector c_{k*}
    participation : (m, modes) float in (0, 1], ``E_{k*} / Σ_k E_k``
    harmonic : (m, modes) int, k*

    References
    ----------
    Peters, Lieb & Ahaus (2011), "Interpretation of Floquet eigenvalues and
    eigenvectors for periodic systems", J. AHS 56(3); Skjoldan & Hansen (2009),
    "On the similarity of the Coleman and Lyapunov–Floquet transformations for
    modal analysis of bladed rotor structures", J. Sound Vib. 327.

    Examples
    --------
    A time-invariant oscillator, ω = 2.5 rad/s, sampled at Ω = 1 rad/s: the
    principal exponent has Im η = 2.5 − 2 = 0.5, and the harmonic content
    restores the frequency 2.5 with participation 1.

    >>> S, omega = 16, 2.5
    >>> t = np.arange(S) * 2 * np.pi / S
    >>> c, s = np.cos(omega * t), np.sin(omega * t)
    >>> samples = np.stack([np.array([[ci, si / omega], [-omega * si, ci]]) for ci, si in zip(c, s)])[None]
    >>> v = np.array([[1.0], [1j * omega]])
    >>> eta = np.array([[0.5j]])
    >>> lam, shapes, part, k = identify_frequencies(samples, v[None], eta, np.array([1.0]))
    >>> complex(np.round(lam[0, 0], 12)), float(np.round(part[0, 0], 12)), int(k[0, 0])
    (2.5j, 1.0, 2)
    """
    rotor_speed = np.asarray(rotor_speed, dtype=float)
    coefficients, energy, harmonics = harmonic_content(samples, vectors, exponents, rotor_speed, to_fixed, weights)
    lam, shapes, participation, harmonic = dominant_harmonics(coefficients, energy, harmonics, exponents,
                                                              rotor_speed, count=1)
    return lam[..., 0], shapes[..., 0, :], participation[..., 0], harmonic[..., 0]


def dominant_harmonics(coefficients, energy, harmonics, exponents, rotor_speed, count: int = 2):
    """The ``count`` most energetic harmonics of each mode, best first.

    Parameters are the outputs of :func:`harmonic_content` plus its ``exponents``
    and ``rotor_speed``. Returns eigenvalues (m, modes, count), shapes
    (m, modes, count, n_fixed), participation (m, modes, count) and harmonic
    (m, modes, count), as in :func:`identify_frequencies`. The runner-up lets a
    caller resolve near-ties (participation ≈ 0.5, where no single frequency
    exists) by continuity along a sweep.
    """
    order = np.argsort(-energy, axis=1, kind="stable")[:, :count]                # (m, count, modes)
    total = np.sum(energy, axis=1)[:, None, :]
    top = np.take_along_axis(energy, order, axis=1)
    participation = np.where(total > 0, top / np.where(total > 0, total, 1.0), 0.0)
    harmonic = harmonics[order]
    eigenvalues = exponents[:, None, :] + 1j * harmonic * rotor_speed[:, None, None]
    shapes = np.take_along_axis(coefficients, order[..., None], axis=1)          # (m, count, modes, n_fixed)
    return (np.swapaxes(eigenvalues, 1, 2), np.moveaxis(shapes, 1, 2), np.swapaxes(participation, 1, 2),
            np.swapaxes(harmonic, 1, 2))


# --- continuous branches -------------------------------------------------------------------------------------
#
# The reduction from the 2n characteristic exponents of Φ(T) to n reported modes, with frequencies
# continuous along each branch:
#
# 1. all 2n exponents are tracked over the sweep on the cylinder Im η mod P (P = NΩ with the blade
#    symmetry, Ω without), so both members of each conjugate pair, and each of a pair of real
#    multipliers, have their own continuous branch;
# 2. each branch is unwrapped (η_u = η + i l P continuous) and its harmonic k (λ = η_u + i k Ω) is chosen
#    by dynamic programming: the most energetic harmonics along the branch, changing k only where the two
#    candidate frequencies |Im η_u + kΩ| cross (so the frequency never jumps by a multiple of Ω), or
#    where a single harmonic dominates the branch at both speeds (it changed mode: the dominant-harmonic
#    rule, see :func:`_choose_harmonics`);
# 3. branches are paired: conjugate partners where the multipliers are complex; a pair that turns real
#    stays a pair (its less damped root is reported, as for an overdamped mode of a constant system);
# 4. each pair is one mode (one column), whose real part is continuous wherever its exponents are.

#: Harmonics kept per exponent (most energetic first) for the continuity choice.
KEEP_HARMONICS = 6
#: Price, in units of participation, of changing harmonic where two candidate frequencies cross.
SWITCH_COST = 0.05
#: At most this many candidate harmonics per branch in the continuity choice.
MAX_STATES = 12
#: Frequency bins of the spectral signature used as the shape part of the 2n-exponent tracking.
SIGNATURE_BINS = 48
#: A rotor-speed step larger than this fraction of Ω is too coarse to follow a branch across (a 2-rpm step
#: at 10 rpm is 0.17; the three speeds 6, 20, 38 rad/s of a quick check are 0.7 and 0.47).
COARSE = 0.25
#: Two real roots of one pair this close (relative) count as a double root (see :func:`continuous_modes`).
NEAR_DOUBLE = 0.05
#: A change of harmonic that moves the frequency by at most this multiple of the rotor-speed step is
#: within the resolution of the grid (a branch's frequency moves by up to ~ N/2·ΔΩ per step anyway).
RESOLUTION = 2.0
#: A branch whose harmonic content is this much one harmonic at two consecutive speeds takes those
#: harmonics even where they differ (the dominant-harmonic rule of Peters, Lieb & Ahaus 2011): the branch
#: changed mode (an exchange by the tracking), it is no near-tie for continuity to settle. Measured shares
#: of single-frequency modes: 1 − 1e-9 with identical blades in hover, ≥ 0.96 at μ = 0.2 (bousman-config2).
DOMINANT = 0.9


def top_harmonics(coefficients, energy, harmonics, count: int = KEEP_HARMONICS):
    """The ``count`` most energetic harmonics of each mode.

    Parameters are the outputs of :func:`harmonic_content`. Returns ``harmonic``
    (m, modes, count) int, ``share`` (m, modes, count) energy fractions (0 where
    fewer harmonics exist) and ``coefficient`` (m, modes, count, n_fixed).
    """
    m, S, modes, n_fixed = coefficients.shape
    kept = min(count, S)
    order = np.argsort(-energy, axis=1, kind="stable")[:, :kept]                  # (m, kept, modes)
    total = np.sum(energy, axis=1)[:, None, :]
    top = np.take_along_axis(energy, order, axis=1)
    share = np.where(total > 0, top / np.where(total > 0, total, 1.0), 0.0)
    harmonic = np.zeros((m, modes, count), dtype=int)
    out_share = np.zeros((m, modes, count))
    out_coef = np.zeros((m, modes, count, n_fixed), dtype=complex)
    harmonic[:, :, :kept] = np.swapaxes(harmonics[order], 1, 2)
    out_share[:, :, :kept] = np.swapaxes(share, 1, 2)
    out_coef[:, :, :kept] = np.moveaxis(np.take_along_axis(coefficients, order[..., None], axis=1), 1, 2)
    return harmonic, out_share, out_coef


def conjugate_partners(multipliers: np.ndarray, norm=None) -> np.ndarray:
    """Index of each multiplier's complex conjugate at every speed; a real multiplier is its own.

    With ``norm`` (m,) = ‖Φ‖, a multiplier with ``|Im μ| ≤ √ε ‖Φ‖`` counts as real: a double real
    root is split by round-off into a pair with an imaginary part of about √(ε‖Φ‖·‖Φ‖) (a defective
    double eigenvalue moves by the square root of a perturbation), which is no conjugate pair.

    >>> conjugate_partners(np.array([[1 + 2j, 0.5, 1 - 2j, -0.2]])).tolist()
    [[2, 1, 0, 3]]
    >>> conjugate_partners(np.array([[0.3 + 1e-12j, 0.3 - 1e-12j]]), norm=np.array([1.0])).tolist()
    [[0, 1]]
    """
    mu = np.asarray(multipliers, dtype=complex)
    m, n2 = mu.shape
    own = np.tile(np.arange(n2), (m, 1))
    is_complex = (mu.imag != 0) & np.isfinite(mu)
    if norm is not None:
        floor = np.sqrt(np.finfo(float).eps) * np.asarray(norm, dtype=float).reshape(-1, 1)
        is_complex &= np.abs(mu.imag) > floor
    with np.errstate(invalid="ignore"):
        d = np.abs(mu[:, :, None] - np.conj(mu)[:, None, :])
    d = np.where(is_complex[:, :, None] & is_complex[:, None, :] & np.isfinite(d), d, np.inf)
    d[:, np.arange(n2), np.arange(n2)] = np.inf
    best = np.argmin(d, axis=2)
    mutual = np.take_along_axis(best, best, axis=1) == own
    return np.where(is_complex & mutual & np.isfinite(np.min(d, axis=2)), best, own)


def spectral_signature(exponents, rotor_speed, harmonic, coefficient, bins: int = SIGNATURE_BINS):
    """(m, modes, bins·n_fixed) fixed-frame shape of each Floquet mode over frequency.

    Each kept harmonic's coefficient vector c_h (fixed-frame coordinates) is placed at its frequency
    |Im η + hΩ| (linear binning on one grid for the whole sweep). The MAC of two such signatures is
    the overlap of both the harmonic content and the fixed-frame shape: it tells the collective from
    the differential lag mode at one frequency, and a hub mode from a lag mode whose exponents veer
    past each other modulo Ω (they exchange this character, which the tracking follows).
    """
    m, modes, K, n_fixed = coefficient.shape
    freq = np.abs(exponents.imag[:, :, None] + harmonic * rotor_speed[:, None, None])
    present = np.any(coefficient != 0, axis=-1)
    top = float(np.max(np.where(present, freq, 0.0))) if freq.size else 0.0
    width = max(top, 1e-12) / (bins - 2)
    x = freq / width
    lower = np.clip(np.floor(x).astype(int), 0, bins - 2)
    frac = np.clip(x - lower, 0.0, 1.0)
    out = np.zeros((m, modes, bins, n_fixed), dtype=complex)
    rows = np.arange(m)[:, None, None]
    cols = np.arange(modes)[None, :, None]
    np.add.at(out, (rows, cols, lower), coefficient * (1 - frac)[..., None])
    np.add.at(out, (rows, cols, lower + 1), coefficient * frac[..., None])
    return out.reshape(m, modes, bins * n_fixed)


def resolved_steps(rotor_speed) -> np.ndarray:
    """(m,) bool: the step from speed j − 1 to j is fine enough to follow a branch (``|ΔΩ| ≤ COARSE·Ω``).

    Across a coarser step the modes are identified at each speed on their own (dominant harmonic,
    multiblade convention for real roots), as a sweep of two or three speeds needs.
    """
    rotor_speed = np.asarray(rotor_speed, dtype=float)
    out = np.ones(rotor_speed.size, dtype=bool)
    step = np.abs(np.diff(rotor_speed))
    out[1:] = step <= COARSE * np.maximum(rotor_speed[1:], rotor_speed[:-1])
    return out


def _choose_harmonics(unwrapped, rotor_speed, harmonic, share, continuous: bool):
    """Harmonic k of each branch (λ = η_u + i k Ω) at each speed, continuous along the branch.

    ``unwrapped`` (m, B) continuous exponents; ``harmonic`` (m, B, K) candidate k relative to them and
    ``share`` their energy shares. Maximises the summed share along each branch (Viterbi), allowing a
    change of k only between speeds where the two candidate frequencies |Im η_u + kΩ| cross, or
    between two harmonics that each dominate the branch at their speed.

    The rule is the dominant-harmonic (participation) rule of Peters, Lieb & Ahaus (2011) and
    Skjoldan & Hansen (2009), with continuity for near-ties only: where a harmonic holds at least
    :data:`DOMINANT` of the energy at speed j − 1 and another one at speed j, each is that speed's
    frequency. The branch then changed mode (the tracking exchanged two branches across the step;
    following the previous speed's harmonic would put e.g. the progressing flap of a 3-bladed
    rotor at |ω − 3Ω| instead of ω, off by NΩ), so a single-frequency mode (identical blades,
    N ≥ 3: the multiblade eigenvalue) is reported at its own fixed-frame frequency at every
    speed, whatever the step. Where no harmonic dominates (a two-bladed rotor, the blade modes of
    a dissimilar rotor, the undamped blade seen at ω and Ω − ω) continuity decides, and keeps a
    frequency from jumping by Ω; the override needs dominance at both ends, so it never carries a
    harmonic into speeds where it holds little of the energy.
    Returns k (m, B) and its share (m, B) (0 where k is not among the kept harmonics).
    """
    m, B, K = harmonic.shape
    if not continuous or m == 1:
        return harmonic[:, :, 0], share[:, :, 0]
    states = np.zeros((B, MAX_STATES), dtype=int)
    valid = np.zeros((B, MAX_STATES), dtype=bool)
    for b in range(B):
        ks, inverse = np.unique(harmonic[:, b, :], return_inverse=True)
        weight = np.bincount(inverse.ravel(), weights=share[:, b, :].ravel(), minlength=ks.size)
        keep = ks[np.argsort(-weight, kind="stable")[:MAX_STATES]]
        states[b, :keep.size] = keep
        valid[b, :keep.size] = True
    # score[j, b, s]: share of state s's harmonic at speed j
    hit = harmonic[:, :, None, :] == states[None, :, :, None]                         # (m, B, S, K)
    score = np.sum(np.where(hit, share[:, :, None, :], 0.0), axis=-1)
    score = np.where(valid[None], score, -np.inf)
    freq = np.abs(unwrapped.imag[:, :, None] + states[None] * rotor_speed[:, None, None])   # (m, B, S)
    diff = freq[:, :, :, None] - freq[:, :, None, :]                                  # (m, B, S, S')
    crossed = np.zeros_like(diff, dtype=bool)
    crossed[1:] = (np.sign(diff[1:]) != np.sign(diff[:-1])) | (np.abs(diff[1:]) <= 1e-9 * (1.0 + np.abs(freq[1:, :, :, None])))
    # a step too coarse to tell: the change of harmonic moves the frequency no more than a branch can
    # move between the two speeds anyway
    step = np.abs(np.diff(rotor_speed, prepend=rotor_speed[0]))
    crossed[1:] |= np.abs(freq[1:, :, None, :] - freq[:-1, :, :, None]) <= RESOLUTION * step[1:, None, None, None]
    crossed |= ~resolved_steps(rotor_speed)[:, None, None, None]          # no continuity across a coarse step
    same = np.eye(MAX_STATES, dtype=bool)[None]
    penalty = np.where(same, 0.0, SWITCH_COST)
    dominant = score >= DOMINANT                                                      # (m, B, S)
    allowed = crossed
    allowed[1:] |= dominant[:-1, :, :, None] & dominant[1:, :, None, :]
    allowed |= same
    allowed &= valid[None, :, :, None] & valid[None, :, None, :]       # padding states hold no harmonic
    # Viterbi over the speeds. Where no branch may change harmonic (only the diagonal is allowed, most
    # speeds) each state just adds its score: those runs are one cumulative sum, the same additions in
    # the same order as the step-by-step recursion, and their back-pointers are the identity.
    switch = np.any(allowed & ~same, axis=(1, 2, 3))
    switch[0] = True
    back = np.zeros((m, B, MAX_STATES), dtype=np.int16)
    back[~switch] = np.arange(MAX_STATES, dtype=np.int16)
    values = np.empty((m, B, MAX_STATES))
    values[0] = score[0]
    starts = np.flatnonzero(switch)
    for j, stop in zip(starts, np.append(starts[1:], m)):
        if j > 0:
            candidate = np.where(allowed[j], values[j - 1][:, :, None] - penalty, -np.inf)   # (B, from, to)
            back[j] = np.argmax(candidate, axis=1)
            values[j] = np.max(candidate, axis=1) + score[j]
        if stop > j + 1:
            run = score[j + 1:stop].copy()
            run[0] += values[j]
            values[j + 1:stop] = np.add.accumulate(run, axis=0)
    value = values[-1]
    path = np.empty((m, B), dtype=int)
    path[-1] = np.argmax(value, axis=1)
    for j in range(m - 1, 0, -1):
        path[j - 1] = back[j, np.arange(B), path[j]]
    k = np.take_along_axis(states[None].repeat(m, 0), path[:, :, None], axis=2)[..., 0]
    chosen = np.take_along_axis(score, path[:, :, None], axis=2)[..., 0]
    return k, np.maximum(chosen, 0.0)


def _pairs(partners, real_part, frozen=None, resolved=None):
    """Pair the 2n tracked branches into n modes at every speed (``pair`` (m, 2n): the other member).

    Complex conjugates are always a pair. A real branch keeps the partner it had at the previous
    speed while both are real (a conjugate pair that reached the real axis stays one mode); otherwise
    it takes the partner it will have where it next becomes complex, and the remaining real branches
    are paired the least damped with the first of the more damped half (so those are reported).
    At ``frozen`` speeds (Ω = 0, a constant system) only the last rule applies, which is the
    multiblade convention (each overdamped root pair gives its less damped root).
    """
    m, n2 = partners.shape
    own = np.arange(n2)
    if resolved is None:
        resolved = np.ones(m, dtype=bool)
    cplx = partners != own
    # future[j, a]: a's partner at the first speed ≥ j where a is complex, looking no further than the
    # next speed whose step is not resolved (a backward fill within runs of resolved steps)
    rows = np.arange(m)
    ahead = np.minimum.accumulate(np.where(cplx, rows[:, None], m)[::-1], axis=0)[::-1]
    run = np.cumsum(np.concatenate([[False], ~resolved[1:]]))             # a new run at each unresolved step
    valid = ahead < m
    ahead = np.where(valid, ahead, 0)
    future = np.where(valid & (run[ahead] == run[:, None]), partners[ahead, own], -1)
    # a speed where every branch is complex pairs the conjugates and nothing else: only the speeds with a
    # real branch are taken one by one (each may read the pairing of the speed before)
    pair = np.where(cplx.all(axis=1)[:, None], partners, -1)
    for j in np.flatnonzero(~cplx.all(axis=1)):
        pair[j] = _pair_speed(partners[j], pair[j - 1] if j > 0 else None, future[j], real_part[j],
                              frozen is not None and frozen[j], j > 0 and resolved[j])
    return pair


def _pair_speed(partners, previous, future, real_part, frozen: bool, carry: bool):
    """The pairing at one speed (see :func:`_pairs`): ``partners`` (2n,) of this speed, ``previous``
    the pairing of the speed before, ``future`` each branch's partner where it next becomes complex
    (−1: none), ``carry`` whether the step from the speed before is resolved (its pairs may persist)."""
    own = np.arange(partners.size)
    cur = np.where(partners != own, partners, -1)
    real = cur < 0
    if not frozen and carry:
        for a in np.flatnonzero(real):
            q = previous[a]
            if cur[a] < 0 and q != a and real[q] and cur[q] < 0 and previous[q] == a:
                cur[a], cur[q] = q, a
    for a in np.flatnonzero(real & (cur < 0) & (not frozen)):
        q = future[a]
        if cur[a] < 0 and q >= 0 and q != a and real[q] and cur[q] < 0 and future[q] == a:
            cur[a], cur[q] = q, a
    rest = np.flatnonzero(cur < 0)
    rest = rest[np.argsort(-real_part[rest], kind="stable")]
    half = rest.size // 2
    for a, q in zip(rest[:half], rest[half:2 * half]):
        cur[a], cur[q] = q, a
    return cur

def continuous_modes(exponents, partners, rotor_speed, period, segments, harmonic, share, coefficient,
                     amplitude, vectors=None, track: bool = True):
    """One mode per conjugate pair, with continuous branches (see the comment above this function).

    Parameters
    ----------
    exponents : (m, 2n) complex, principal characteristic exponents η, 1/s
    partners : (m, 2n) int, :func:`conjugate_partners` of the multipliers
    rotor_speed : (m,) rad/s
    period : (m,) rad/s, P (Im η is defined modulo P; inf where it is exact, e.g. Ω = 0)
    segments : (m,) int, N when P = NΩ
    harmonic, share, coefficient : from :func:`top_harmonics` (harmonic h: λ = η + i h Ω)
    amplitude : (m, 2n, n_fixed) RMS amplitude of each exponent's fixed-frame coordinates
    vectors : (m, 2n, 2n), eigenvectors of Φ(T) (columns), for the shape part of tracking
    track : bool

    Returns
    -------
    eigenvalues (m, n), shapes (m, n, n_fixed), participation (m, n), harmonic (m, n),
    amplitude (m, n, n_fixed), margin (m,)
    """
    m, n2 = exponents.shape
    rows = np.arange(m)[:, None]
    margin = np.ones(m)
    # Each exponent is tracked through its dominant-harmonic representative η + i h₁Ω: the distances are
    # taken modulo P anyway, but its slope is that of a fixed-frame frequency (small), whereas the
    # principal exponent itself may turn by more than P/2 per step at low rotor speed.
    dominant = exponents + 1j * harmonic[:, :, 0] * rotor_speed[:, None]
    if track and m > 1:
        # distances in units of the principal exponents' size (the representatives' |h₁Ω| would
        # make every distance small against the shape term)
        order, margin = track_modes(dominant, spectral_signature(exponents, rotor_speed, harmonic, coefficient),
                                    period=period, scale=np.median(np.abs(exponents), axis=1))
    else:
        order = np.tile(np.arange(n2), (m, 1))
    inverse = np.argsort(order, axis=1)
    eta = exponents[rows, order]
    partners = inverse[rows, partners[rows, order]]
    harmonic, share = harmonic[rows, order], share[rows, order]
    coefficient, amplitude = coefficient[rows, order], amplitude[rows, order]
    segments = np.asarray(segments, dtype=int)

    # unwrap each branch, η_u = η + i l P, so that its dominant harmonic k₁ (λ = η_u + i k₁ Ω) gives
    # a continuous frequency from one speed to the next
    wraps = np.zeros((m, n2), dtype=int)
    unwrapped = eta.copy()
    if track:
        finite = np.isfinite(period)
        for j in range(1, m):
            if finite[j]:
                k_prev = harmonic[j - 1, :, 0] - wraps[j - 1] * segments[j - 1]
                target = unwrapped[j - 1].imag - k_prev * (rotor_speed[j] - rotor_speed[j - 1])
                wraps[j] = np.rint((target - eta[j].imag) / period[j]).astype(int)
                unwrapped[j] = eta[j] + 1j * wraps[j] * period[j]
    shift = wraps * segments[:, None]                                                # h = k + l N
    k, chosen_share = _choose_harmonics(unwrapped, rotor_speed, harmonic - shift[:, :, None], share, track)
    h = k + shift
    lam = eta + 1j * h * rotor_speed[:, None]                                        # fixed-frame, per branch
    slot = harmonic == h[:, :, None]
    found = slot.any(axis=2)
    index = np.where(found, np.argmax(slot, axis=2), 0)
    shape = np.take_along_axis(coefficient, index[:, :, None, None], axis=2)[:, :, 0]

    resolved = resolved_steps(rotor_speed) if track else np.zeros(m, dtype=bool)
    pair = _pairs(partners, eta.real, ~np.isfinite(period), resolved)
    rep = _reported_members(eta, lam, pair, partners, resolved)
    column = _pair_columns(lam, pair, rep)
    take = lambda a: a[rows, column]
    value = take(lam)
    flip = value.imag < 0
    eigenvalues = np.where(flip, value.conj(), value)
    shapes = take(shape)
    shapes = np.where(flip[..., None], shapes.conj(), shapes)
    harmonics = np.where(flip, -take(h), take(h))
    return eigenvalues, shapes, take(chosen_share), harmonics, take(amplitude), margin


def _reported_members(eta, lam, pair, partners, resolved):
    """(m, 2n) bool: the member of each pair that is reported, exactly one per pair at every speed.

    The less damped root; a conjugate pair keeps the member it had (both are equally damped). The
    same pair also keeps its reported member while its two real roots are (nearly) equally damped:
    a near-double real root whose members sit at different harmonics must not flip between them
    (the reported σ is then within NEAR_DOUBLE·|σ| of the larger, and of the same sign). Where a
    conjugate pair has just turned real, which branch got which root is a tie of the tracking
    (round-off): the root nearer the frequency reported at j − 1 continues the branch, and at equal
    frequencies the less damped root is reported.

    The holds are a forward fill along the sweep; only the speeds where a pair turns real are taken
    one by one (their choice reads the member reported just before).
    """
    m, n2 = eta.shape
    a = np.arange(n2)
    sa = eta.real
    sb = np.take_along_axis(sa, pair, axis=1)
    tie = sa == sb
    own = np.where(tie, lam.imag >= 0, sa > sb)                                   # without any hold
    lower = a[None, :] < pair

    def one_per_pair(pick):
        return np.where(lower, pick, ~np.take_along_axis(pick, pair, axis=1))

    fresh = one_per_pair(own)
    same = np.zeros((m, n2), dtype=bool)
    same[1:] = pair[1:] == pair[:-1]
    close = np.abs(sa - sb) <= NEAR_DOUBLE * np.maximum(np.abs(sa), np.abs(sb))
    hold = (tie | close) & same & resolved[:, None]
    hold[0] = False
    turned = np.zeros((m, n2), dtype=bool)
    turned[1:] = (partners[:-1] != a) & (partners[1:] == a)
    turned &= hold
    rep = np.empty((m, n2), dtype=bool)

    def fill(lo, hi):                       # rows lo … hi − 1; row lo − 1 is known
        if hi <= lo:
            return
        start = max(lo - 1, 0)
        held = hold[start:hi].copy()
        held[0] = False
        values = fresh[start:hi].copy()
        if lo > 0:
            values[0] = rep[lo - 1]
        filled = np.take_along_axis(values, held_from(held), axis=0)
        rep[lo:hi] = filled[lo - start:]

    lo = 0
    for t in np.flatnonzero(turned.any(axis=1)):
        fill(lo, t)
        b = pair[t]
        before = np.abs(lam[t - 1, np.where(rep[t - 1], a, b)].imag)
        da = np.abs(np.abs(lam[t].imag) - before)
        db = np.abs(np.abs(lam[t, b].imag) - before)
        equal = np.abs(da - db) <= 1e-9 * (1.0 + before)
        keep = np.where(turned[t], np.where(equal, sa[t] > sb[t], da < db), rep[t - 1])
        pick = np.where(hold[t], keep, own[t])
        rep[t] = np.where(a < b, pick, ~pick[b])
        lo = t + 1
    fill(lo, m)
    return rep


def _pair_columns(lam, pair, rep):
    """(m, n) reported branch of each output column: a pair keeps its column while it persists, new
    pairs take freed columns by proximity (an assignment on the eigenvalues).

    Between speeds where the pairing changes every column keeps its pair, and shows whichever
    member is reported; only the changes are taken one by one.
    """
    m, n2 = pair.shape
    n = n2 // 2
    column = np.empty((m, n), dtype=int)
    first = np.flatnonzero(rep[0])
    column[0] = first[np.argsort(np.abs(lam[0, first].imag), kind="stable")]
    changes = np.flatnonzero(np.any(pair[1:] != pair[:-1], axis=1)) + 1
    start = 0
    for t in [*changes.tolist(), m]:
        if t > start + 1:                   # rows start + 1 … t − 1: the pairs of row start persist
            p = column[start]
            q = pair[start, p]
            column[start + 1:t] = np.where(rep[start + 1:t][:, p], p, q)
        if t == m:
            break
        # a pair is known by (lower member, upper member); columns whose pair still exists show its member
        reported = np.flatnonzero(rep[t])
        now = np.minimum(reported, pair[t, reported]) * n2 + np.maximum(reported, pair[t, reported])
        prev = column[t - 1]
        was = np.minimum(prev, pair[t - 1, prev]) * n2 + np.maximum(prev, pair[t - 1, prev])
        kept = np.isin(was, now)
        out = np.full(n, -1)
        out[kept] = reported[np.argsort(now)[np.searchsorted(np.sort(now), was[kept])]]
        free = np.flatnonzero(~kept)
        if free.size:
            from rotorstab.analysis.scipy_parts import linear_sum_assignment   # scipy's, without scipy.optimize

            left = reported[~np.isin(now, was)]
            prev_lam = lam[t - 1, prev[free]]
            prev_lam = prev_lam.real + 1j * np.abs(prev_lam.imag)
            new_lam = lam[t, left].real + 1j * np.abs(lam[t, left].imag)
            r, c = linear_sum_assignment(np.abs(prev_lam[:, None] - new_lam[None, :]))
            out[free[r]] = left[c]
        column[t] = out
        start = t
    return column
