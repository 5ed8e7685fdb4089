"""Monodromy matrix of a linear periodic system, vectorised over rotor speed.

For ``ẋ = A(t) x`` with ``A(t + T) = A(t)``, ``T = 2π/Ω``, the state-transition
matrix obeys ``Φ̇ = A(t) Φ``, ``Φ(0) = I``; the monodromy matrix is Φ(T) and
its eigenvalues are the characteristic multipliers (thesis §3.2.1, eqs.
3.11–3.13; Peters, Lieb & Ahaus 2011).

The equations are integrated in azimuth ψ = Ωt, ``dx/dψ = A(ψ, Ω) x / Ω``, so
that for models with polynomial Ω-dependence
(``C = Σ Ω^j C_j(ψ)``, ``K = Σ Ω^j K_j(ψ)``) the products ``M⁻¹K_j`` and
``M⁻¹C_j`` are tabulated once per sweep (:class:`SweepIntegrator`: the nodes
of every step count in one batch). The scheme is a fixed-step explicit
Runge–Kutta method run by the kernel of :mod:`rotorstab.analysis.kernels`
(one lane per rotor speed, each with its own step count, so no lane is padded
or integrated twice), with the block structure
``A = [[0, I], [−M⁻¹K, −M⁻¹C]]`` exploited (half a matrix product per stage).
The default, ``"rk8"``, is the 12-stage 8th-order tableau of Dormand & Prince
(DOP853, Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5); ``"rk4"`` is the
classical 4th-order one. ``benchmarks/bench_floquet.py`` measures both: for
Hammond's rotor with one damper out (12 states, 1000 speeds, 100–400 rpm) RK8
with 24–40 steps per revolution gives multipliers within 3e-11 of a DOP853
rtol 1e-12 reference, RK4 with 320–592 steps only 1.3e-8. Magnus and Hsu
schemes were not implemented: by the team's measurements
(``numerical-methods.md``) 4th-order Magnus costs 2–5× RK4 for 4–16× less
error, still far from RK8 at 1e-8, and piecewise-constant (Hsu) schemes are
not competitive there.

With identical blades, ``A(ψ + 2π/N) = P A(ψ) Pᵀ`` gives
``Φ(t + jT/N) = P^j Φ(t) Q^j`` with ``Q = Pᵀ Φ(T/N)``, hence
``Φ(T) = Q^N``: only one N-th of the period is integrated.

Self-checks, stored per rotor speed:

* Liouville: ``det Φ(T) = exp(∫₀ᵀ tr A dt)``; the relative error
  ``|ln det Φ(T) − ∫ tr A dt|`` (the integral by the periodic trapezoidal
  rule, spectrally accurate);
* step doubling: the same integration with half the steps; for a scheme of
  order p the error of Φ(T) is estimated as ``‖Φ_K − Φ_{K/2}‖ / ((2^p − 1)‖Φ_K‖)``.
  By default it runs at a subset of speeds per step-count band and at every
  speed as soon as a checked speed comes within 1/100 of the tolerance or any
  Liouville check fails (:func:`check_subset`, :data:`CHECK_SAFETY`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import lru_cache
from typing import Optional

import numpy as np

from rotorstab.analysis import kernels
from rotorstab.analysis.system import LinearPeriodicSystem
from rotorstab.errors import AccuracyWarning, NumericalError
from rotorstab.units import rotor_speeds

#: Default accuracy tolerances of the self-checks (relative). The Liouville
#: identity is dominated by the most damped modes, whose multipliers carry a
#: round-off error of about ε‖Φ‖/|μ|: at low rotor speed (long periods,
#: cond Φ(T) ~ 1e11 for Hammond at 10 rpm) its floor reaches ~1e-8 although
#: the integration error is ~1e-13. Hence the looser tolerance; the
#: step-doubling estimate is the check of the integration error.
LIOUVILLE_TOLERANCE = 1e-6
STEP_TOLERANCE = 1e-8


def _rk4_tableau():
    a = np.zeros((4, 4))
    a[1, 0], a[2, 1], a[3, 2] = 0.5, 0.5, 1.0
    return a, np.array([1, 2, 2, 1]) / 6.0, np.array([0.0, 0.5, 0.5, 1.0]), 4


def _dop853_coefficients():
    """scipy's DOP853 coefficient module (Hairer's coefficients, ``scipy/integrate/_ivp``).

    The module needs only numpy, but importing it through ``scipy.integrate`` costs
    ~0.5 s of CPU (the whole of scipy.integrate and what it imports) on every run,
    so it is loaded alone (:func:`~rotorstab.analysis.scipy_parts.scipy_module`).
    """
    from rotorstab.analysis.scipy_parts import scipy_module

    return scipy_module("scipy.integrate._ivp.dop853_coefficients")


@lru_cache(maxsize=None)
def _dop853():
    return _dop853_coefficients()            # loaded once per process


def _rk8_tableau():
    d = _dop853()
    s = d.N_STAGES
    return d.A[:s, :s].copy(), d.B.copy(), d.C[:s].copy(), 8


_TABLEAUS = {"rk4": _rk4_tableau, "rk8": _rk8_tableau}
#: Per-step phase h·(ρ + Ω) (rad) that keeps the error of Φ(T) near 1e-10
#: for Hammond-like systems; measured, see the benchmark.
_STEP_PHASE = {"rk4": 0.03, "rk8": 0.45}


def tableau(scheme: str):
    """Butcher tableau ``(a, b, c, order)`` of a named explicit scheme.

    >>> a, b, c, order = tableau("rk4")
    >>> order, float(b.sum())
    (4, 1.0)
    """
    try:
        return _TABLEAUS[scheme]()
    except KeyError:
        raise ValueError(f"unknown scheme {scheme!r}; choose from {sorted(_TABLEAUS)}") from None


@dataclass(frozen=True)
class MonodromyResult:
    """Monodromy matrices and their self-checks at m rotor speeds.

    Attributes
    ----------
    rotor_speed : (m,) rad/s
    monodromy : (m, 2n, 2n) Φ(T), T = 2π/Ω
    segment : (m, 2n, 2n) the matrix Q whose ``segments``-th power is Φ(T)
        (``Pᵀ Φ(T/N)`` with blade symmetry, else Φ(T) itself)
    segments : int, N with blade symmetry, else 1
    steps : (m,) int, integration steps per segment
    liouville_error : (m,) relative error of the Liouville identity
    step_error : (m,) step-doubling estimate of the relative error of Φ(T)
    samples : (m, S, 2n, 2n) or None, Φ(t_j) at t_j = j T / S over the full period
        (only when ``samples=True``; S = steps · segments)
    step_checked : (m,) bool, where the step-doubling check ran (elsewhere
        ``step_error`` is the band's largest checked estimate)
    """

    rotor_speed: np.ndarray
    monodromy: np.ndarray
    segment: np.ndarray
    segments: int
    steps: np.ndarray
    liouville_error: np.ndarray
    step_error: np.ndarray
    samples: Optional[np.ndarray] = None
    step_checked: Optional[np.ndarray] = None

    @property
    def period(self) -> np.ndarray:
        """T = 2π/Ω, s."""
        return 2.0 * np.pi / self.rotor_speed

    @property
    def multipliers(self) -> np.ndarray:
        """Characteristic multipliers μ = eig Φ(T), (m, 2n), from eig Q to the N-th power."""
        return np.linalg.eigvals(self.segment) ** self.segments

    @property
    def characteristic_exponents(self) -> np.ndarray:
        """Principal-branch exponents η = ln μ / T, 1/s (thesis eq. 3.14, n = 0 for Q)."""
        from rotorstab.analysis.stability import principal_exponents

        mu_q = np.linalg.eigvals(self.segment)
        return principal_exponents(mu_q, self.segments, self.period, np.linalg.norm(self.segment, axis=(-2, -1)))


def _check_symmetry(system: LinearPeriodicSystem, rotor_speed: float) -> None:
    """Verify A(ψ + 2π/N) = P A(ψ) Pᵀ at one azimuth; a wrong P would be silent otherwise."""
    sym = system.symmetry
    psi = np.array([0.37, 0.37 + 2 * np.pi / sym.order])
    A = system.state_matrix(np.array([rotor_speed]), psi)[0]
    P = sym.permutation
    if not np.allclose(A[1], P @ A[0] @ P.T, rtol=1e-10, atol=1e-12 * np.max(np.abs(A))):
        raise NumericalError("system.symmetry does not satisfy A(ψ + 2π/N) = P A(ψ) Pᵀ")


def _spectral_scale(system: LinearPeriodicSystem, rotor_speed: np.ndarray) -> np.ndarray:
    """Spectral radius of the frozen A(ψ=0, Ω), rad/s, at each speed.

    Computed at ≤ 24 speeds and interpolated (it is smooth in Ω).
    """
    m = rotor_speed.size
    pick = np.unique(np.linspace(0, m - 1, min(m, 24)).round().astype(int))
    A = system.state_matrix(rotor_speed[pick], np.zeros(1))[:, 0]
    rho = np.max(np.abs(np.linalg.eigvals(A)), axis=-1)
    if pick.size == 1:
        return np.full(m, rho[0])
    order = np.argsort(rotor_speed[pick])
    return np.interp(rotor_speed, rotor_speed[pick][order], rho[order])


def default_steps(system: LinearPeriodicSystem, rotor_speed, scheme: str = "rk8", segments: int = 1) -> np.ndarray:
    """Steps per segment so that each step covers a phase h·(ρ + Ω) ≤ the scheme's bound.

    ρ is the spectral radius of A(0, Ω); the total phase over one segment is
    ``(ρ/Ω + 1)·2π/segments``. Rounded up to an even number ≥ 8 so step
    doubling can halve it, quantised (multiples of 4, of 8 above 64), and a
    band of fewer than :data:`MIN_BAND` speeds joins the next larger step
    count (:func:`merge_small_bands`), so a sweep has few bands: one
    frequency identification each. Steps only ever grow by this.
    """
    rotor_speed = np.atleast_1d(np.asarray(rotor_speed, dtype=float))
    rho = _spectral_scale(system, rotor_speed)
    phase = (rho / rotor_speed + 1.0) * 2.0 * np.pi / segments
    steps = np.ceil(phase / _STEP_PHASE[scheme])
    quantum = np.where(steps > 64, 8, 4)
    steps = np.maximum(8, (np.ceil(steps / quantum) * quantum)).astype(int)
    return merge_bands_by_cost(merge_small_bands(steps, MIN_BAND))


#: A step-count band with fewer speeds than this is merged into the next larger one.
MIN_BAND = 8


def merge_small_bands(steps, min_band: int = MIN_BAND) -> np.ndarray:
    """Promote the speeds of bands smaller than ``min_band`` to the next larger step count.

    Bands are taken in increasing step count and gathered until they hold at
    least ``min_band`` speeds; the gathered speeds take the largest step count
    of the gathering (so no speed gets fewer steps than asked for).

    >>> merge_small_bands(np.array([8, 12, 24, 28, 32, 40, 40]), 3).tolist()
    [24, 24, 24, 40, 40, 40, 40]
    """
    steps = np.asarray(steps, dtype=int)
    values, counts = np.unique(steps, return_counts=True)
    target = values.copy()
    group, total = [], 0
    for i, count in enumerate(counts):
        group.append(i)
        total += count
        if total >= min_band or i == values.size - 1:
            target[group] = values[i]
            group, total = [], 0
    return target[np.searchsorted(values, steps)]


#: Measured CPU costs (benchmarks/bench_floquet.py, default damper-out sweep, 12 states) in units of one
#: lane-step of the kernel: a band of K steps costs about BAND_COST_PER_STEP · K lane-steps (its
#: table for K and K/2 steps, the step-doubling runs at 3 speeds) plus BAND_COST_FIXED (per-band work
#: of the frequency identification).
BAND_COST_PER_STEP = 13.0
BAND_COST_FIXED = 250.0


def merge_bands_by_cost(steps, per_step: float = BAND_COST_PER_STEP, fixed: float = BAND_COST_FIXED) -> np.ndarray:
    """Promote whole bands to a larger step count where that costs less work in total.

    A band with step count K costs ``per_step · K + fixed`` (table, checks,
    identification) plus K per speed (the kernel), all in lane-steps. Bands taken
    in increasing K are split into runs; each run takes its largest K. The split
    of least total cost is found by dynamic programming over the bands (B²
    work for B bands). No speed gets fewer steps, and only existing step counts
    are used.

    >>> merged = merge_bands_by_cost(np.array([24] * 100 + [200] * 10 + [204] * 10))
    >>> np.unique(merged, return_counts=True)              # the 200-step band joins the 204-step one
    (array([ 24, 204]), array([100,  20]))
    """
    steps = np.asarray(steps, dtype=int)
    values, counts = np.unique(steps, return_counts=True)
    if values.size < 2:
        return steps
    bands = values.size
    best = np.full(bands + 1, np.inf)
    best[0] = 0.0
    start = np.zeros(bands + 1, dtype=int)
    total = np.concatenate([[0], np.cumsum(counts)])
    for j in range(1, bands + 1):                      # bands i … j−1 merged into band j−1
        k = values[j - 1]
        cost = best[:j] + per_step * k + fixed + k * (total[j] - total[:j])
        start[j] = int(np.argmin(cost))
        best[j] = cost[start[j]]
    target = values.copy()
    j = bands
    while j > 0:
        i = start[j]
        target[i:j] = values[j - 1]
        j = i
    return target[np.searchsorted(values, steps)]


def _tables(system: LinearPeriodicSystem, nodes: np.ndarray, rotor_speed: Optional[float] = None):
    """M⁻¹K_j and M⁻¹C_j at the azimuth nodes, (p, k, n, n) each.

    With ``polynomial_fn`` the tables hold the coefficients of Ω^j; otherwise
    (``rotor_speed`` given) they hold the full matrices as a degree-0 polynomial.
    """
    if rotor_speed is None:
        mass, c_coeffs, k_coeffs = system.polynomial_fn(nodes)
        k, n = nodes.size, mass.shape[-1]
        mass = np.broadcast_to(mass, (k, n, n))
        if not np.all(np.isfinite(mass)):
            raise NumericalError("system matrices contain NaN or infinite entries")
        try:
            inverse = np.linalg.inv(mass)              # one small inverse per node, then products
        except np.linalg.LinAlgError:
            raise NumericalError("mass matrix M(ψ) is singular at some azimuth") from None
        mc = np.matmul(inverse[None], c_coeffs)
        mk = np.matmul(inverse[None], k_coeffs)
    else:
        mass, damping, stiffness = system.matrices(np.array([rotor_speed]), nodes)
        try:
            solved = np.linalg.solve(mass[0], np.concatenate([damping[0], stiffness[0]], axis=-1))
        except np.linalg.LinAlgError:
            raise NumericalError("mass matrix M(ψ) is singular at some azimuth") from None
        n = mass.shape[-1]
        mc, mk = solved[None, ..., :n], solved[None, ..., n:]
    if not (np.all(np.isfinite(mk)) and np.all(np.isfinite(mc))):
        raise NumericalError("system matrices contain NaN or infinite entries")
    return np.ascontiguousarray(mk), np.ascontiguousarray(mc)


def _polynomial_table(system: LinearPeriodicSystem, nodes: np.ndarray) -> np.ndarray:
    """``−[M⁻¹K_j, M⁻¹C_j]`` at the nodes, (nodes, p, n, 2n) (the kernel's layout), in one batch.

    Same values as :func:`_tables` followed by :func:`~rotorstab.analysis.kernels.combined_table`.
    """
    mass, c_coeffs, k_coeffs = system.polynomial_fn(nodes)
    k, n = nodes.size, mass.shape[-1]
    mass = np.broadcast_to(mass, (k, n, n))
    p_c, p_k = c_coeffs.shape[0], k_coeffs.shape[0]
    p = max(p_c, p_k)
    # laid out (node, row, power, column) so that one (n × n) @ (n × 2np) product per node serves every power
    stacked = np.zeros((k, n, p, 2 * n))
    stacked[:, :, :p_k, :n] = np.broadcast_to(k_coeffs, (p_k, k, n, n)).transpose(1, 2, 0, 3)
    stacked[:, :, :p_c, n:] = np.broadcast_to(c_coeffs, (p_c, k, n, n)).transpose(1, 2, 0, 3)
    if not (np.all(np.isfinite(mass)) and np.all(np.isfinite(stacked))):
        raise NumericalError("system matrices contain NaN or infinite entries")
    try:
        inverse = np.linalg.inv(mass)              # one small inverse per node, then products
    except np.linalg.LinAlgError:
        raise NumericalError("mass matrix M(ψ) is singular at some azimuth") from None
    np.negative(inverse, out=inverse)
    table = np.matmul(inverse, stacked.reshape(k, n, p * 2 * n)).reshape(k, n, p, 2 * n)
    table = np.ascontiguousarray(table.transpose(0, 2, 1, 3))
    if not np.all(np.isfinite(table)):
        raise NumericalError("system matrices contain NaN or infinite entries")
    return table


class SweepIntegrator:
    """Tables of M⁻¹K_j, M⁻¹C_j built once for a sweep, and the kernel run over lanes.

    A lane is one (rotor speed, step count) integration over ``span`` radians
    of azimuth. For systems with a polynomial Ω-dependence one table (all step
    counts' nodes, one batched solve) serves every speed; otherwise each lane
    gets its own table.

    Parameters
    ----------
    system : LinearPeriodicSystem
    span : float, rad of azimuth integrated (2π/N with blade symmetry)
    scheme : {"rk8", "rk4"}
    step_counts : iterable of int, the step counts the lanes will use (polynomial systems)
    """

    def __init__(self, system: LinearPeriodicSystem, span: float, scheme: str, step_counts):
        self.system = system
        self.span = float(span)
        self.a, self.b, self.c, self.order = tableau(scheme)
        if self.c[0] != 0.0:  # the trace integral reads the stage-0 nodes
            raise ValueError("the tableau's first node must be 0")
        self.polynomial = system.polynomial_fn is not None
        self._offset = {}
        self._trace = {}
        if self.polynomial:
            counts = sorted({int(k) for k in np.atleast_1d(step_counts)})
            nodes, base = [], 0
            for k in counts:
                h = self.span / k
                nodes.append((np.arange(k)[:, None] * h + self.c[None, :] * h).ravel())
                self._offset[k] = base
                base += k * self.b.size
            self.table = _polynomial_table(system, np.concatenate(nodes))
            s, n = self.b.size, system.n_dof
            for k in counts:
                o = self._offset[k]
                # tr(M⁻¹C_j) at the step grid ψ = j h (stage-0 nodes), (p, k); the table holds −M⁻¹C_j
                self._trace[k] = -np.einsum("kpii->pk", self.table[o:o + k * s:s, :, :, n:])

    def run(self, rotor_speed: np.ndarray, steps: np.ndarray, store: bool = False):
        """Φ(span/Ω) per lane, ∫₀^{span/Ω} tr A dt per lane, and (``store``) the samples.

        Returns out (m, 2n, 2n), trace_integral (m,), samples (Σ steps, 2n, 2n)
        or None, sample_offset (m,) (lane i's Φ(t_j) is ``samples[sample_offset[i] + j]``).
        """
        system, s = self.system, self.b.size
        n2 = system.n_states
        rotor_speed = np.ascontiguousarray(rotor_speed, dtype=float)
        steps = np.ascontiguousarray(steps, dtype=np.int64)
        m = rotor_speed.size
        sample_offset = np.concatenate([[0], np.cumsum(steps)[:-1]]).astype(np.int64)
        samples = np.empty((int(steps.sum()) if store else 0, n2, n2))
        out = np.empty((m, n2, n2))
        trace_integral = np.empty(m)
        if self.polynomial:
            missing = set(np.unique(steps).tolist()) - set(self._offset)
            if missing:
                raise ValueError(f"no tables for step counts {sorted(missing)}")
            offset = np.array([self._offset[int(k)] for k in steps], dtype=np.int64)
            table = self.table
            for k in np.unique(steps):
                lanes = np.flatnonzero(steps == k)
                tr = self._trace[int(k)]                                   # (p, k)
                powers = rotor_speed[lanes, None] ** np.arange(tr.shape[0])[None, :]
                h = self.span / k
                # −(1/Ω)∫ tr(M⁻¹C(ψ, Ω)) dψ: periodic integrand, the rectangle rule is the trapezoid rule
                trace_integral[lanes] = -(powers @ tr).sum(axis=1) * h / rotor_speed[lanes]
        else:
            tables, offset, base = [], np.empty(m, dtype=np.int64), 0
            for i, (om, k) in enumerate(zip(rotor_speed, steps)):
                h = self.span / k
                nodes = (np.arange(k)[:, None] * h + self.c[None, :] * h).ravel()
                mk_i, mc_i = _tables(system, nodes, rotor_speed=float(om))
                tables.append(kernels.combined_table(mk_i, mc_i))
                offset[i] = base
                base += k * s
                trace_integral[i] = -np.einsum("kii->", mc_i[0, ::s]) * h / om
            table = np.concatenate(tables, axis=0)
        kernels.integrate(table, offset, rotor_speed, steps, self.span, self.a, self.b, sample_offset,
                          samples, out)
        return out, trace_integral, (samples if store else None), sample_offset


#: Step doubling runs at a subset of speeds per band (:func:`check_subset`)
#: unless one of them exceeds this fraction of the step tolerance, or any
#: accuracy check fails: then it runs at every speed.
CHECK_SAFETY = 0.01


def check_subset(rotor_speed: np.ndarray, steps: np.ndarray, phase_per_step: np.ndarray) -> np.ndarray:
    """Speeds where the step-doubling check runs (boolean mask).

    In each band of equal step count: the slowest and the fastest speed and
    the speed with the largest phase per step h·(ρ + Ω) (the largest local
    error of an explicit scheme), so every band is checked at its ends and at
    its worst point.

    >>> check_subset(np.arange(6.0), np.array([8, 8, 8, 8, 12, 12]), np.array([1., 3, 2, 1, 5, 4])).tolist()
    [True, True, False, True, True, True]
    """
    mask = np.zeros(rotor_speed.size, dtype=bool)
    for k in np.unique(steps):
        lanes = np.flatnonzero(steps == k)
        mask[lanes[np.argmin(rotor_speed[lanes])]] = True
        mask[lanes[np.argmax(rotor_speed[lanes])]] = True
        mask[lanes[np.argmax(phase_per_step[lanes])]] = True
    return mask


def monodromy(system: LinearPeriodicSystem, rotor_speed, steps=None, *, scheme: str = "rk8",
              use_symmetry: bool = True, samples: bool = False, check=True,
              liouville_tolerance: float = LIOUVILLE_TOLERANCE,
              step_tolerance: float = STEP_TOLERANCE, integrator: Optional[SweepIntegrator] = None,
              _ragged_samples: bool = False, _warn: bool = True) -> MonodromyResult:
    """Monodromy matrix Φ(T) of ``system`` at each rotor speed.

    Parameters
    ----------
    system : LinearPeriodicSystem
    rotor_speed : (m,) array_like, rad/s, > 0
    steps : int or (m,) ints, optional
        Steps per integrated segment (the full period, or T/N with blade
        symmetry). Default: :func:`default_steps`.
    scheme : {"rk8", "rk4"}
    use_symmetry : bool
        Use ``system.symmetry`` (identical blades) to integrate T/N only.
    samples : bool
        Also return Φ(t) sampled over the full period (for frequency identification).
    check : bool or "all"
        Step-doubling check (the integration again with half the steps).
        ``True``: at a subset of speeds per step-count band
        (:func:`check_subset`), extended to every speed when any checked speed
        exceeds ``CHECK_SAFETY · step_tolerance`` or any Liouville check fails
        (rule tested in ``tests/periodic/test_monodromy_kernel.py``); the
        unchecked speeds report their band's largest checked estimate.
        ``"all"``: at every speed. ``False``: none (``step_error`` is NaN).
        An :class:`~rotorstab.errors.AccuracyWarning` is issued when a check
        exceeds its tolerance.
    integrator : SweepIntegrator, optional
        Tables already built for this sweep (must cover the step counts used).

    Returns
    -------
    MonodromyResult

    References
    ----------
    Thesis §3.2.1, eqs. 3.11–3.13; Hammond (1974); Peters, Lieb & Ahaus (2011).

    Examples
    --------
    A Mathieu-like oscillator ``q̈ + (4 + cos ψ) q = 0`` at Ω = 1 is
    conservative, so det Φ(T) = 1:

    >>> def mats(rotor_speed, psi):
    ...     shape = (rotor_speed.size, psi.size, 1, 1)
    ...     k = 4.0 + np.cos(psi)[None, :, None, None]
    ...     return np.ones(shape), np.zeros(shape), np.broadcast_to(k, shape)
    >>> sys = LinearPeriodicSystem(("q",), mats)
    >>> res = monodromy(sys, [1.0], steps=64)
    >>> round(float(np.linalg.det(res.monodromy[0])), 10)
    1.0
    """
    rotor_speed = np.atleast_1d(np.asarray(rotor_speeds(rotor_speed), dtype=float))
    if rotor_speed.ndim != 1 or rotor_speed.size == 0 or np.any(~np.isfinite(rotor_speed)) or np.any(rotor_speed <= 0):
        raise ValueError("rotor_speed must be a non-empty 1-D array of finite speeds > 0 rad/s")
    if check not in (True, False, "all"):
        raise ValueError("check must be True, False or 'all'")
    order = tableau(scheme)[3]
    symmetry = system.symmetry if (use_symmetry and system.symmetry is not None and not system.time_invariant) else None
    segments = symmetry.order if symmetry is not None else 1
    if symmetry is not None:
        _check_symmetry(system, float(rotor_speed[0]))
    if steps is None:
        steps = default_steps(system, rotor_speed, scheme, segments)
    steps = np.broadcast_to(np.asarray(steps, dtype=int), rotor_speed.shape).copy()
    if np.any(steps < 2):
        raise ValueError("steps must be >= 2")
    if check:
        steps = steps + steps % 2
    span = 2.0 * np.pi / segments
    if integrator is None:
        counts = np.unique(steps)
        integrator = SweepIntegrator(system, span, scheme, np.concatenate([counts, counts // 2]) if check else counts)

    m, n2 = rotor_speed.size, system.n_states
    seg, trace_integral, flat, sample_offset = integrator.run(rotor_speed, steps, store=samples)
    trace_integral = trace_integral * segments
    if not np.all(np.isfinite(seg)):
        raise NumericalError("monodromy integration produced NaN or infinite values")

    Pt = symmetry.permutation.T if symmetry is not None else None

    def full(segment):
        if symmetry is None:
            return segment
        return np.linalg.matrix_power(Pt @ segment, segments)

    Q = Pt @ seg if symmetry is not None else seg
    phi = full(seg)
    with np.errstate(divide="ignore"):      # det Q underflows to 0 for very damped modes: the check reports it
        sign, logdet = np.linalg.slogdet(Q)
    liouville = np.abs(segments * logdet - trace_integral) + (sign <= 0)
    step_error = np.full(m, np.nan)
    step_checked = np.zeros(m, dtype=bool)
    if check:
        if check == "all":
            step_checked[:] = True
        else:
            phase = (_spectral_scale(system, rotor_speed) + rotor_speed) / rotor_speed * span / steps
            step_checked = check_subset(rotor_speed, steps, phase)
        step_error = _step_doubling(integrator, rotor_speed, steps, step_checked, phi, full, order, step_error)
        escalate = (np.any(step_error[step_checked] > CHECK_SAFETY * step_tolerance)
                    or np.any(~(liouville <= liouville_tolerance)) or np.any(~np.isfinite(step_error[step_checked])))
        if escalate and not np.all(step_checked):
            rest = ~step_checked
            step_error = _step_doubling(integrator, rotor_speed, steps, rest, phi, full, order, step_error)
            step_checked[:] = True
        if not np.all(step_checked):
            # unchecked speeds: the band's largest checked estimate
            for k in np.unique(steps):
                band = steps == k
                step_error[band & ~step_checked] = np.max(step_error[band & step_checked])

    sample_array = None
    if samples:
        if _ragged_samples:
            sample_array = (flat, sample_offset)
        else:
            sample_array = _full_period_samples(flat, sample_offset, steps, segments, symmetry, Q)

    if check and _warn:
        _warn_accuracy(rotor_speed, liouville, step_error, liouville_tolerance, step_tolerance)
    return MonodromyResult(rotor_speed=rotor_speed, monodromy=phi, segment=Q, segments=segments,
                           steps=steps, liouville_error=liouville, step_error=step_error,
                           samples=sample_array, step_checked=step_checked)


def _step_doubling(integrator, rotor_speed, steps, mask, phi, full, order, step_error):
    """Step-doubling estimate ‖Φ_K − Φ_{K/2}‖ / ((2^p − 1)‖Φ_K‖) at the masked speeds."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return step_error
    half = integrator.run(rotor_speed[idx], steps[idx] // 2)[0]
    phi_half = full(half)
    scale = np.linalg.norm(phi[idx], axis=(1, 2))
    step_error = step_error.copy()
    step_error[idx] = np.linalg.norm(phi[idx] - phi_half, axis=(1, 2)) / scale / (2.0 ** order - 1.0)
    return step_error


def full_period_samples(flat, sample_offset, steps, segments, symmetry, Q, lanes):
    """Φ(t_j), t_j = j T/(K N), over the full period for ``lanes`` sharing one step count K.

    From the per-segment samples: Φ(t + jT/N) = P^j Φ(t) Q^j. Returns (L, K N, 2n, 2n).
    """
    k = int(steps[lanes[0]])
    if np.any(steps[lanes] != k):
        raise ValueError("full_period_samples needs lanes with one step count")
    n2 = Q.shape[-1]
    smp = flat[sample_offset[lanes][:, None] + np.arange(k)[None, :]]          # (L, k, n2, n2)
    full = np.empty((lanes.size, k * segments, n2, n2))
    full[:, :k] = smp
    if segments > 1:
        P = symmetry.permutation
        Ql = Q[lanes][:, None]
        cur = smp
        for j in range(1, segments):
            cur = P @ cur @ Ql                 # P^j Φ(t) Q^j = P (P^{j−1} Φ(t) Q^{j−1}) Q
            full[:, j * k:(j + 1) * k] = cur
    return full


def _full_period_samples(flat, sample_offset, steps, segments, symmetry, Q):
    if np.unique(steps).size > 1:
        raise ValueError("samples=True needs one step count for all speeds (pass steps=int)")
    return full_period_samples(flat, sample_offset, steps, segments, symmetry, Q, np.arange(steps.size))


def _warn_accuracy(rotor_speed, liouville, step_error, liouville_tolerance, step_tolerance):
    bad_l = ~(liouville <= liouville_tolerance)          # a NaN estimate is a failed check, not a pass
    bad_s = ~(step_error <= step_tolerance)
    if np.any(bad_l) or np.any(bad_s):
        from rotorstab.units import rad_per_s_to_rpm

        worst = np.argmax(np.maximum(liouville / liouville_tolerance, step_error / step_tolerance))
        if np.any(bad_s):
            advice = "pass more steps"
        else:
            advice = ("the integration itself is accurate (step doubling); Φ(T) is ill-conditioned because some "
                      "modes decay by many orders of magnitude in one revolution, so only their exponents are "
                      "inaccurate and the least-damped ones (stability) are not affected")
        warnings.warn(
            f"Floquet monodromy accuracy check exceeded at {int(np.sum(bad_l | bad_s))} of {rotor_speed.size} "
            f"rotor speeds (worst at {float(rad_per_s_to_rpm(rotor_speed[worst])):.1f} rpm: Liouville error "
            f"{liouville[worst]:.2g}, step-doubling error {step_error[worst]:.2g}); {advice}",
            AccuracyWarning, stacklevel=3)
