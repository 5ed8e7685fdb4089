"""Stability boundaries: rotor-speed intervals where max Re λ > 0.

Boundaries are bracketed on the sweep grid and refined by root finding
(Brent's method, :func:`scipy.optimize.brentq`) on the continuous function max Re λ(Ω).
"""

from __future__ import annotations

from typing import Callable, Optional

import numpy as np


#: Relative size of a "degenerate neutral" root: |λ| below this fraction of the
#: finite spectral scale at that speed (a lag mode without spring at Ω = 0) …
DEGENERATE_RELATIVE = 1e-6
#: … and never above this absolute size, rad/s: a fast root elsewhere in the
#: spectrum must not turn an ordinary growing mode into a "degenerate" one.
DEGENERATE_CAP = 1e-6
#: Relative rounding tolerance on Re λ (fraction of the finite spectral scale) …
GROWTH_RELATIVE = 1e-9
#: … capped at this absolute growth rate, 1/s (doubling time ≈ 8 days), so that a
#: heavily damped or fast root elsewhere in the spectrum can never widen the
#: tolerance enough to hide a real instability.
GROWTH_TOLERANCE_CAP = 1e-6


def spectral_scale(eigenvalues: np.ndarray, axis=None) -> np.ndarray:
    """max |λ| over the finite eigenvalues only (1.0 where there are none).

    A non-finite value (an underflowed multiplier gives Re λ = −inf, a failed
    computation NaN) must never set a scale: a threshold relative to inf is inf.

    >>> float(spectral_scale(np.array([-np.inf + 0j, -2 + 1j, 1e-3])))
    2.23606797749979
    """
    lam = np.asarray(eigenvalues)
    mag = np.where(np.isfinite(lam), np.abs(lam), 0.0)
    if mag.size == 0:
        return np.float64(1.0)
    scale = np.max(mag, axis=axis)
    return np.where(scale > 0, scale, 1.0)


def growth_threshold(eigenvalues: np.ndarray) -> float:
    """Real part below which a mode counts as not growing, 1/s.

    Neutral modes (a lag mode without spring as Ω → 0, rigid-body modes)
    have Re λ ≈ 0 to rounding; this tolerance, ``GROWTH_RELATIVE`` of the
    finite spectral scale (:func:`spectral_scale`), keeps them out of the
    instability ranges. It is capped at the absolute ``GROWTH_TOLERANCE_CAP``
    and is never inf or NaN, whatever the eigenvalues hold.

    >>> growth_threshold(np.array([[-1 + 10j, 1e-12 + 0j]]))
    1.00498756...e-08
    >>> growth_threshold(np.array([[-np.inf + 0j, np.nan, 0.01 + 2j]]))
    2.00002...e-09
    >>> growth_threshold(np.array([[-1e9 + 0j, 0.01 + 2j]]))
    1e-06
    """
    scale = float(spectral_scale(eigenvalues)) if np.size(eigenvalues) else 1.0
    return float(min(GROWTH_RELATIVE * max(scale, 1.0), GROWTH_TOLERANCE_CAP))


def significant_modes(eigenvalues: np.ndarray) -> np.ndarray:
    """Mask (m, modes) of modes that are not degenerate neutral roots (|λ| ≈ 0).

    The scale is the finite spectral scale of each row (speed). A root with
    Re λ = −inf (underflowed multiplier: a decaying mode) is not significant
    for growth; a NaN root is kept, so that it turns a reduction into NaN
    ("unknown") instead of vanishing.

    >>> significant_modes(np.array([[1e-12 + 0j, -0.5 + 3j, -np.inf + 0j, np.nan]])).tolist()
    [[False, True, False, True]]
    """
    lam = np.atleast_2d(np.asarray(eigenvalues))
    scale = spectral_scale(lam, axis=-1)[..., None]
    with np.errstate(invalid="ignore"):
        finite = np.isfinite(lam) & (np.abs(lam) > np.minimum(DEGENERATE_RELATIVE * scale, DEGENERATE_CAP))
    return finite | np.isnan(lam.real)


def max_growth_rate(eigenvalues: np.ndarray) -> np.ndarray:
    """max Re λ at each speed over the significant modes, (m,) 1/s.

    * degenerate neutral roots (|λ| ≈ 0) are excluded;
    * a root with Re λ = −inf (multiplier underflowed to 0) is a decaying mode;
    * a NaN root makes that speed NaN: unknown, never "stable";
    * a speed with no significant root gives −inf (nothing grows).

    >>> max_growth_rate(np.array([[1e-12 + 0j, -0.5 + 3j]]))
    array([-0.5])
    >>> max_growth_rate(np.array([[complex(-np.inf, np.nan), 0.01 + 2j], [np.nan, -1.0]]))
    array([0.01,  nan])
    """
    lam = np.atleast_2d(np.asarray(eigenvalues))
    keep = significant_modes(lam)
    real = np.where(keep, lam.real, -np.inf)
    unknown = np.any(keep & np.isnan(real), axis=-1)
    with np.errstate(invalid="ignore"):
        out = np.max(np.where(np.isnan(real), -np.inf, real), axis=-1)
    return np.where(unknown, np.nan, out)


def principal_exponents(mu, segments, period, segment_norm=None) -> np.ndarray:
    """Characteristic exponents ``η = N ln μ_Q / T`` that survive underflow.

    Parameters
    ----------
    mu : (m, 2n) complex, eigenvalues of the integrated segment matrix Q
        (Φ(T/N) with symmetry, Φ(T) otherwise)
    segments : int, N
    period : (m,) s, T = 2π/Ω
    segment_norm : (m,), optional, ‖Q‖ (2-norm or Frobenius)

    A multiplier is known only to an absolute error of about ε‖Q‖ (the
    rounding floor of the eigensolver). A multiplier below that floor — in
    particular one that underflowed to exactly 0, which would give
    ``ln 0 = −inf`` and, through ``−inf · T``, a NaN — is replaced by the floor
    itself: the mode decays *at least* that fast, and the exponent is finite.
    Its phase is kept.

    Examples
    --------
    >>> mu = np.array([[1.1 + 0j, 0.0 + 0j]])
    >>> eta = principal_exponents(mu, 1, np.array([2.0]), np.array([1.1]))
    >>> bool(np.all(np.isfinite(eta))), round(float(eta[0, 0].real), 6), bool(eta[0, 1].real < -17)
    (True, 0.047655, True)
    """
    mu = np.asarray(mu, dtype=complex)
    period = np.asarray(period, dtype=float).reshape(-1, 1)
    if segment_norm is None:
        segment_norm = np.max(np.where(np.isfinite(mu), np.abs(mu), 0.0), axis=-1)
    floor = np.finfo(float).eps * np.maximum(np.asarray(segment_norm, dtype=float).reshape(-1, 1),
                                             np.finfo(float).tiny)
    mag = np.abs(mu)
    small = np.isfinite(mu) & (mag < floor)
    phase = np.exp(1j * np.angle(mu))       # not μ/|μ|: complex division of subnormals gives NaN
    safe = np.where(small, floor * phase, mu)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.log(safe) * segments / period


def instability_ranges(rotor_speed, max_real_part, evaluate: Optional[Callable[[float], float]] = None,
                       threshold: float = 0.0, xtol: float = 1e-3):
    """Intervals of rotor speed where ``max_real_part > threshold``.

    Parameters
    ----------
    rotor_speed : (m,) increasing, rad/s
    max_real_part : (m,) max Re λ at each speed, 1/s
    evaluate : callable, optional
        ``evaluate(Ω) -> max Re λ(Ω)``; when given each boundary inside the
        sweep is refined by brentq to ``xtol`` (rad/s). Otherwise boundaries are
        linearly interpolated between grid points.
    threshold : float
        Growth rate that counts as unstable, 1/s.

    Returns
    -------
    list of (low, high) in rad/s; an interval touching an end of the sweep is
    reported up to that end.

    Examples
    --------
    >>> w = np.linspace(0, 10, 11)
    >>> instability_ranges(w, 1.0 - (w - 5.0) ** 2 / 4, evaluate=lambda x: 1.0 - (x - 5.0) ** 2 / 4)
    [(3.0..., 7.0...)]
    """
    rotor_speed = np.asarray(rotor_speed, dtype=float)
    g = np.asarray(max_real_part, dtype=float) - threshold
    unstable = g > 0
    ranges = []
    j = 0
    m = rotor_speed.size

    def boundary(i):  # sign change between i and i + 1
        a, b = rotor_speed[i], rotor_speed[i + 1]
        if evaluate is not None:
            from rotorstab.analysis.scipy_parts import brentq      # only where a boundary is refined

            try:
                return float(brentq(lambda w: evaluate(w) - threshold, a, b, xtol=xtol))
            except ValueError:
                pass
        return float(a + (b - a) * g[i] / (g[i] - g[i + 1]))

    while j < m:
        if not unstable[j]:
            j += 1
            continue
        low = rotor_speed[0] if j == 0 else boundary(j - 1)
        k = j
        while k + 1 < m and unstable[k + 1]:
            k += 1
        high = rotor_speed[-1] if k == m - 1 else boundary(k)
        ranges.append((low, high))
        j = k + 1
    return ranges
