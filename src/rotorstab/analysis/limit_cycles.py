"""Amplitude-dependent stability: σ(A) sweeps, their zero crossings (limit cycles), and stability.

Describing-function (first-harmonic balance) prediction of limit cycles
(Gelb & Vander Velde 1968, ch. 2–3): each nonlinear element is replaced by its
equivalent linear coefficients at amplitude A, so the system becomes a family
of *linear* systems S(θ(A)). The least-damped growth rate σ(A) of that family
is zero at a limit cycle; the cycle is **stable** when σ falls through zero as
A grows (a smaller motion grows towards it, a larger one decays) and
**unstable** when σ rises (it is the threshold above which a disturbance grows).

This module knows nothing of rotors. It works with

* plain arrays or a callable ``σ(amplitude, column)`` (:func:`find_limit_cycles`);
* an :class:`AffineFamily`: linear periodic systems whose damping and stiffness
  are affine in a parameter vector θ, ``C = C₀ + Σθ_jC_j``, ``K = K₀ + Σθ_jK_j``
  with M independent of θ. Each (rotor speed, θ) pair of a batch is one
  variant; :meth:`AffineFamily.growth` returns max Re λ and the least-damped
  exponent for the whole batch at once — one batched ``eigvals`` for
  time-invariant families (the MBC eigen sweep), a batched monodromy for
  periodic ones (Floquet), and :meth:`AffineFamily.monodromies` the monodromy
  matrices themselves with chosen rows of Φ(ψ) sampled at every step.

The batched monodromy is the fixed-step explicit RK8 (DOP853 tableau) of
:mod:`rotorstab.analysis.monodromy`, run by its kernel
(:func:`rotorstab.analysis.kernels.integrate_blend`): each variant's table
−M⁻¹[K | C] at the stage nodes is a blend of one basis per step count (the base
system's M⁻¹K_p, M⁻¹C_p by power of Ω, and the non-zero columns of the parameter
terms — an element acting on one coordinate adds one column), kept between
calls. Steps per period follow the same phase rule, with the spectral radius
of each variant's frozen A(ψ = 0); the step counts of a batch are merged where one larger count costs less
(:func:`rotorstab.analysis.monodromy.merge_bands_by_cost`).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from rotorstab.analysis.system import LinearPeriodicSystem
from rotorstab.errors import NumericalError



# -- zero crossings ------------------------------------------------------------------------------

@dataclass(frozen=True)
class LimitCycle:
    """A zero crossing of σ(A) in one column (e.g. one rotor speed).

    Attributes
    ----------
    column : index of the column
    amplitude : A at σ = 0 (units of the amplitude axis)
    stable : True when σ falls through zero with A, False when it rises
    slope : dσ/dA at the crossing (finite difference of the last bracket)
    bracket : (A_low, A_high) of the last bracket
    """

    column: int
    amplitude: float
    stable: Optional[bool]
    slope: float
    bracket: tuple[float, float]


def find_limit_cycles(amplitudes, growth, evaluate: Optional[Callable] = None, iterations: int = 4,
                      tolerance: float = 0.0) -> list[LimitCycle]:
    """Zero crossings of σ(A) along axis 0 of ``growth``, refined by batched regula falsi (Illinois).

    Parameters
    ----------
    amplitudes : (a,) increasing
    growth : (a, m) σ at each amplitude and column; NaN marks an unknown value
    evaluate : optional callable ``(amplitude (k,), column (k,)) → σ (k,)``, called once
        per iteration for all brackets together
    iterations : refinement passes (each shrinks every bracket)
    tolerance : |σ| at or below this is treated as zero (e.g. a relative round-off floor)

    Returns
    -------
    list of LimitCycle, ordered by column then amplitude. A bracket touching a NaN gives
    no crossing (it is not silently called stable or unstable).

    Examples
    --------
    σ(A) = (A − 1)(3 − A): an unstable cycle at A = 1, a stable one at A = 3.

    >>> A = np.linspace(0.0, 4.0, 9)
    >>> f = lambda a, col: (a - 1) * (3 - a)
    >>> [(round(c.amplitude, 9), c.stable) for c in find_limit_cycles(A, f(A, 0)[:, None], f)]
    [(1.0, False), (3.0, True)]
    """
    amplitudes = np.asarray(amplitudes, dtype=float)
    growth = np.asarray(growth, dtype=float)
    if growth.ndim == 1:
        growth = growth[:, None]
    g = np.where(np.abs(growth) <= tolerance, 0.0, growth)
    sign = np.sign(g)
    lo_i, col = [], []
    for j in range(g.shape[1]):
        s = sign[:, j]
        for i in range(s.size - 1):
            if not (np.isfinite(g[i, j]) and np.isfinite(g[i + 1, j])):
                continue
            if s[i] * s[i + 1] < 0 or (s[i] == 0 and i == 0 and s[i + 1] != 0):
                lo_i.append(i)
                col.append(j)
            elif s[i + 1] == 0 and i + 2 < s.size and np.isfinite(g[i + 2, j]) and s[i] * s[i + 2] < 0:
                lo_i.append(i)
                col.append(j)
    if not lo_i:
        return []
    lo_i, col = np.array(lo_i), np.array(col)
    a0, a1 = amplitudes[lo_i], amplitudes[lo_i + 1]
    f0, f1 = g[lo_i, col], g[lo_i + 1, col]
    # A zero exactly at a grid node between two opposite signs: bracket the two neighbours.
    on_node = (f1 == 0) & (lo_i + 2 < amplitudes.size)
    a1 = np.where(on_node, amplitudes[np.minimum(lo_i + 2, amplitudes.size - 1)], a1)
    f1 = np.where(on_node, g[np.minimum(lo_i + 2, amplitudes.size - 1), col], f1)
    rising = f1 > f0
    slope0 = (f1 - f0) / (a1 - a0)
    side = np.zeros(lo_i.size, dtype=int)
    for _ in range(iterations if evaluate is not None else 0):
        w0, w1 = f0.copy(), f1.copy()
        # Illinois: halve the retained end's value when the same end was kept twice.
        w0[side == -1] *= 0.5
        w1[side == 1] *= 0.5
        denom = np.where(w1 - w0 != 0, w1 - w0, np.inf)
        trial = np.clip(a0 - w0 * (a1 - a0) / denom, a0, a1)
        trial = np.where(np.isfinite(trial), trial, 0.5 * (a0 + a1))
        ft = np.asarray(evaluate(trial, col), dtype=float)
        ft = np.where(np.abs(ft) <= tolerance, 0.0, ft)
        left = np.sign(ft) == np.sign(f0)
        ok = np.isfinite(ft)
        new_side = np.where(left, 1, -1)          # which end was replaced (+1: the low end)
        a0 = np.where(ok & left, trial, a0)
        f0 = np.where(ok & left, ft, f0)
        a1 = np.where(ok & ~left, trial, a1)
        f1 = np.where(ok & ~left, ft, f1)
        side = np.where(ok, np.where(new_side == side * -1, 0, new_side), side)
        done = ok & (ft == 0)
        a0 = np.where(done, trial, a0)
        a1 = np.where(done, trial, a1)
        f0 = np.where(done, 0.0, f0)
        f1 = np.where(done, 0.0, f1)
    span = a1 - a0
    root = np.where(span > 0, a0 - f0 * span / np.where(f1 - f0 != 0, f1 - f0, np.inf), a0)
    root = np.where(np.isfinite(root), root, 0.5 * (a0 + a1))
    slope = np.where(span > 0, (f1 - f0) / np.where(span > 0, span, 1.0), slope0)
    out = []
    for k in range(lo_i.size):
        stable = bool(not rising[k])
        out.append(LimitCycle(int(col[k]), float(root[k]), stable, float(slope[k]), (float(a0[k]), float(a1[k]))))
    out.sort(key=lambda c: (c.column, c.amplitude))
    return out


# -- affine families of linear systems ------------------------------------------------------------

@dataclass(frozen=True)
class FamilyGrowth:
    """Growth of a batch of variants.

    Attributes
    ----------
    max_real_part : (B,) 1/s, NaN where the computation failed
    least_damped : (B,) complex, the eigenvalue (or principal Floquet exponent) with that real part
    step_error : float, step-doubling estimate of the relative monodromy error (periodic families;
        0 for time-invariant ones), max over a sample of the batch
    """

    max_real_part: np.ndarray
    least_damped: np.ndarray
    step_error: float


class AffineFamily:
    """Linear periodic systems S(θ) with damping and stiffness affine in θ ∈ ℝᴾ and M independent of θ.

    Parameters
    ----------
    system_for : callable θ (P,) → LinearPeriodicSystem (with ``polynomial_fn`` for periodic systems)
    size : P

    Affinity is checked at construction at a random θ (a wrong family would give silent nonsense).

    Examples
    --------
    One oscillator q̈ + θ₀ q̇ + (4 + θ₁) q = 0: σ = −θ₀/2.

    >>> def sys_for(theta):
    ...     def poly(psi):
    ...         k = np.atleast_1d(psi).size
    ...         one = np.ones((k, 1, 1))
    ...         return one, np.stack([theta[0] * one]), np.stack([(4.0 + theta[1]) * one])
    ...     return LinearPeriodicSystem.from_polynomial(("q",), poly, time_invariant=True)
    >>> fam = AffineFamily(sys_for, 2)
    >>> g = fam.growth(np.array([1.0, 1.0]), np.array([[0.2, 0.0], [-0.4, 5.0]]))
    >>> np.round(g.max_real_part, 12).tolist(), np.round(g.least_damped.imag, 6).tolist()
    ([-0.1, 0.2], [1.997498, 2.993326])
    """

    def __init__(self, system_for: Callable[[np.ndarray], LinearPeriodicSystem], size: int):
        self.system_for = system_for
        self.size = int(size)
        self.base = system_for(np.zeros(self.size))
        self.units = [system_for(np.eye(self.size)[j]) for j in range(self.size)]
        self.time_invariant = self.base.time_invariant
        rng = np.random.default_rng(12345)
        theta = rng.uniform(0.5, 2.0, self.size)
        probe = system_for(theta)
        speed, psi = np.array([1.3]), np.array([0.0, 0.7, 2.1])
        m0, c0, k0 = self.base.matrices(speed, psi)
        mp, cp, kp = probe.matrices(speed, psi)
        c_lin, k_lin = c0.copy(), k0.copy()
        for t, unit in zip(theta, self.units):
            _, cu, ku = unit.matrices(speed, psi)
            c_lin += t * (cu - c0)
            k_lin += t * (ku - k0)
        scale = max(np.abs(cp).max(), np.abs(kp).max(), 1e-300)
        if not (np.allclose(mp, m0, rtol=1e-12, atol=0) and np.abs(c_lin - cp).max() <= 1e-10 * scale
                and np.abs(k_lin - kp).max() <= 1e-10 * scale):
            raise ValueError("system_for is not affine in θ with θ-independent mass")

    #: Diagonal increments ``[(kind, coordinate index)]`` (kind "K" or "C") of :meth:`diagonal`, else None.
    increments = None

    @classmethod
    def diagonal(cls, base: LinearPeriodicSystem, stiffness=(), damping=()) -> "AffineFamily":
        """The family ``K = K_base + Σ θ_j e_i e_iᵀ`` (``stiffness`` indices i, first) and
        ``C = C_base + Σ θ_j e_i e_iᵀ`` (``damping`` indices): a spring or damper on one
        coordinate each, added to a fixed base system. Exact (no differencing of systems), and the
        base may be any periodic system (with or without ``polynomial_fn``).

        Examples
        --------
        One oscillator q̈ + 0.2 q̇ + 4 q = 0 and a damper θ on it: σ = −(0.2 + θ)/2.

        >>> def mats(speed, psi):
        ...     shape = (speed.size, psi.size, 1, 1)
        ...     return np.ones(shape), 0.2 * np.ones(shape), 4.0 * np.ones(shape)
        >>> fam = AffineFamily.diagonal(LinearPeriodicSystem(("q",), mats, time_invariant=True), damping=[0])
        >>> np.round(fam.growth(np.array([1.0, 1.0]), np.array([[0.0], [0.4]])).max_real_part, 12).tolist()
        [-0.1, -0.3]
        """
        self = cls.__new__(cls)
        self.system_for = None
        self.base = base
        self.increments = [("K", int(i)) for i in stiffness] + [("C", int(i)) for i in damping]
        self.size = len(self.increments)
        self.units = None
        self.time_invariant = base.time_invariant
        return self

    def _inverse_mass(self, speeds, psi):
        mass = self.base.matrices(speeds, psi)[0]
        try:
            return np.linalg.inv(mass)
        except np.linalg.LinAlgError:
            raise NumericalError("mass matrix M(ψ) is singular at some azimuth") from None

    def _unit_state_deltas(self, speeds, psi0):
        """dA_j (m, 2n, 2n) of each parameter at ψ0 (time-invariant or frozen), the base A0 too."""
        A0 = self.base.state_matrix(speeds, psi0)[:, 0]
        if self.increments is None:
            return A0, [unit.state_matrix(speeds, psi0)[:, 0] - A0 for unit in self.units]
        n = self.base.n_dof
        inverse = self._inverse_mass(speeds, psi0)[:, 0]
        deltas = []
        for kind, i in self.increments:
            d = np.zeros_like(A0)
            d[:, n:, i if kind == "K" else n + i] = -inverse[:, :, i]
            deltas.append(d)
        return A0, deltas

    # time-invariant ----------------------------------------------------------------------------
    def state_matrices(self, rotor_speed: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """A(Ω_b; θ_b), (B, 2n, 2n), for a time-invariant family."""
        speeds, inverse = np.unique(rotor_speed, return_inverse=True)
        A0, deltas = self._unit_state_deltas(speeds, np.zeros(1))
        A = A0[inverse].copy()
        for j, dA in enumerate(deltas):
            A += theta[:, j, None, None] * dA[inverse]
        return A

    def growth(self, rotor_speed, theta, chunk: int = 4096) -> FamilyGrowth:
        """max Re λ and the least-damped eigenvalue of each variant (Ω_b, θ_b).

        Parameters
        ----------
        rotor_speed : (B,) rad/s (> 0 for periodic families)
        theta : (B, P)
        """
        rotor_speed = np.asarray(rotor_speed, dtype=float)
        theta = np.asarray(theta, dtype=float).reshape(rotor_speed.size, self.size)
        if self.time_invariant:
            values = np.empty((rotor_speed.size, 2 * self.base.n_dof), dtype=complex)
            for s in range(0, rotor_speed.size, chunk):
                A = self.state_matrices(rotor_speed[s:s + chunk], theta[s:s + chunk])
                ok = np.all(np.isfinite(A), axis=(1, 2))
                v = np.full((A.shape[0], A.shape[1]), np.nan + 0j)
                if ok.any():
                    v[ok] = np.linalg.eigvals(A[ok])
                values[s:s + chunk] = v
            return FamilyGrowth(*_least_damped(values), 0.0)
        exponents, error = self._floquet_exponents(rotor_speed, theta)
        return FamilyGrowth(*_least_damped(exponents), error)

    # periodic ----------------------------------------------------------------------------------
    def _tables(self, nodes, rotor_speed=None):
        """Per node: T0 (p, K, n, 2n) = M⁻¹[K_p | C_p] of the base, and the parameter columns.

        Without ``polynomial_fn`` (``rotor_speed`` given, diagonal families only) the tables hold
        the full matrices at that speed as a degree-0 polynomial."""
        if self.base.polynomial_fn is None:
            if rotor_speed is None or self.increments is None:
                raise ValueError("periodic families without polynomial_fn need diagonal increments and a speed")
            mass, damping, stiffness = (a[0] for a in self.base.matrices(np.array([rotor_speed]), nodes))
            try:
                inverse = np.linalg.inv(mass)
            except np.linalg.LinAlgError:
                raise NumericalError("mass matrix M(ψ) is singular at some azimuth") from None
            n = mass.shape[-1]
            T0 = np.matmul(inverse, np.concatenate([stiffness, damping], axis=-1))[None]
            return self._diagonal_columns(T0, inverse[None])
        if self.increments is not None:
            mass, c_coeffs, k_coeffs = self.base.polynomial_fn(nodes)
            k, n = nodes.size, mass.shape[-1]
            mass = np.broadcast_to(mass, (k, n, n))
            p = max(c_coeffs.shape[0], k_coeffs.shape[0])
            raw = np.zeros((p, k, n, 2 * n))
            for j in range(k_coeffs.shape[0]):
                raw[j, :, :, :n] = np.broadcast_to(k_coeffs[j], (k, n, n))
            for j in range(c_coeffs.shape[0]):
                raw[j, :, :, n:] = np.broadcast_to(c_coeffs[j], (k, n, n))
            try:
                inverse = np.linalg.inv(mass)
            except np.linalg.LinAlgError:
                raise NumericalError("mass matrix M(ψ) is singular at some azimuth") from None
            T0 = np.matmul(inverse[None], raw)
            inv_p = np.zeros((p,) + inverse.shape)
            inv_p[0] = inverse
            return self._diagonal_columns(T0, inv_p)

        def raw(system):
            mass, c_coeffs, k_coeffs = system.polynomial_fn(nodes)
            k, n = nodes.size, system.n_dof
            p = max(c_coeffs.shape[0], k_coeffs.shape[0])
            out = np.zeros((p, k, n, 2 * n))
            for j in range(k_coeffs.shape[0]):
                out[j, :, :, :n] = np.broadcast_to(k_coeffs[j], (k, n, n))
            for j in range(c_coeffs.shape[0]):
                out[j, :, :, n:] = np.broadcast_to(c_coeffs[j], (k, n, n))
            return np.broadcast_to(mass, (k, n, n)), out

        mass, base = raw(self.base)

        def solve(rhs):
            try:
                return np.linalg.solve(mass[None], rhs)
            except np.linalg.LinAlgError:
                raise NumericalError("mass matrix M(ψ) is singular at some azimuth") from None

        T0 = solve(base)
        # Differences of the raw coefficients are exact (one entry changes), so solve them
        # directly rather than subtracting solved tables (which would cancel digits).
        deltas = []
        for unit in self.units:
            r = raw(unit)[1]
            if r.shape != base.shape:
                raise ValueError("parameter systems must share the polynomial degree of the base system")
            deltas.append(r - base)
        columns = [np.flatnonzero(np.any(d != 0, axis=(0, 1, 2))) for d in deltas]
        deltas = [solve(d) for d in deltas]
        width = max(1, max(c.size for c in columns))
        cols = -np.ones((self.size, width), dtype=np.int64)
        D = np.zeros((self.size,) + T0.shape[:3] + (width,))
        for j, (d, c) in enumerate(zip(deltas, columns)):
            cols[j, :c.size] = c
            D[j, ..., :c.size] = d[..., c]
        return np.ascontiguousarray(T0), np.ascontiguousarray(D), cols

    def _diagonal_columns(self, T0, inverse):
        """T0 and the parameter columns of a diagonal family: column i of M⁻¹ at p = 0."""
        n = T0.shape[2]
        cols = -np.ones((self.size, 1), dtype=np.int64)
        D = np.zeros((self.size,) + T0.shape[:3] + (1,))
        for j, (kind, i) in enumerate(self.increments):
            cols[j, 0] = i if kind == "K" else n + i
            D[j, :, :, :, 0] = inverse[:, :, :, i]
        return np.ascontiguousarray(T0), np.ascontiguousarray(D), cols

    def _frozen(self, speeds):
        """A₀ (m, 2n, 2n) of the base at ψ = 0 and the parameter terms dA_j at the unique ``speeds``,
        remembered per speed set (a study asks for the same speeds at every amplitude)."""
        memo = self.__dict__.setdefault("_frozen_memo", OrderedDict())
        key = speeds.tobytes()
        if key not in memo:
            memo[key] = self._unit_state_deltas(speeds, np.zeros(1))
            if len(memo) > 64:
                memo.popitem(last=False)
        memo.move_to_end(key)
        return memo[key]

    def _steps(self, rotor_speed, theta, scheme="rk8"):
        """Steps per period of each variant: the phase rule of
        :func:`~rotorstab.analysis.monodromy.default_steps` with the spectral radius of the variant's own
        frozen A(ψ = 0; Ω_b, θ_b) (as the monodromy takes it for any system); −1 where it is not finite."""
        from rotorstab.analysis.monodromy import _STEP_PHASE

        speeds, inverse = np.unique(rotor_speed, return_inverse=True)
        A0, deltas = self._frozen(speeds)
        A = A0[inverse]
        for j, dA in enumerate(deltas):
            A = A + theta[:, j, None, None] * dA[inverse]
        ok = np.all(np.isfinite(A), axis=(1, 2))
        rho = np.full(rotor_speed.size, np.nan)
        if ok.any():
            rho[ok] = np.max(np.abs(np.linalg.eigvals(A[ok])), axis=1)
        phase = (rho / rotor_speed + 1.0) * 2.0 * np.pi
        with np.errstate(invalid="ignore"):
            steps = np.ceil(phase / _STEP_PHASE[scheme])
            quantum = np.where(steps > 64, 8, 4)
            steps = np.maximum(8, np.ceil(steps / quantum) * quantum)
        return np.where(np.isfinite(steps), steps, -1).astype(int)

    def monodromies(self, rotor_speed, theta, rows=None, check_every: Optional[int] = 97):
        """Φ(2π) of each variant (Ω_b, θ_b) of a periodic family, by one batched kernel per step count.

        Parameters
        ----------
        rotor_speed : (B,) rad/s, > 0
        theta : (B, P)
        rows : state rows to sample, optional: Φ(ψ_j)[rows] at the start of every step,
            ψ_j = 2πj/K (j = 0 … K − 1, K the variant's step count)
        check_every : the step-doubling check at every ``check_every``-th variant (one per speed group
            for families without ``polynomial_fn``); None: no check (the estimate is NaN)

        Returns
        -------
        phi : (B, 2n, 2n)
        step_error : float, the largest step-doubling estimate ‖Φ_K − Φ_{K/2}‖/((2⁸ − 1)‖Φ_K‖)
        samples : list of (items, (L, K, r, 2n) array) per step count K (empty without ``rows``)

        Examples
        --------
        One oscillator q̈ + 4q = 0 (rows: q): Φ(ψ)[q] = (cos 2ψ, sin 2ψ / 2).

        >>> def mats(speed, psi):
        ...     shape = (speed.size, psi.size, 1, 1)
        ...     return np.ones(shape), np.zeros(shape), 4.0 * np.ones(shape)
        >>> fam = AffineFamily.diagonal(LinearPeriodicSystem(("q",), mats), damping=[0])
        >>> phi, _, [(items, q)] = fam.monodromies(np.array([1.0]), np.zeros((1, 1)), rows=[0], check_every=None)
        >>> K = q.shape[1]; psi = 2 * np.pi * np.arange(K) / K
        >>> bool(np.allclose(q[0, :, 0, 0], np.cos(2 * psi), atol=1e-9)), bool(np.allclose(phi[0], np.eye(2)))
        (True, True)
        """
        from rotorstab.analysis.monodromy import merge_bands_by_cost, tableau

        rotor_speed = np.asarray(rotor_speed, dtype=float)
        theta = np.asarray(theta, dtype=float).reshape(rotor_speed.size, self.size)
        if np.any(~(rotor_speed > 0)):
            raise ValueError("periodic families need rotor speeds > 0")
        order = tableau("rk8")[3]
        steps = self._steps(rotor_speed, theta)
        bad = steps < 0                                  # a non-finite variant: integrated as the base, NaN
        steps[bad] = 8
        theta = np.where(bad[:, None], 0.0, theta)
        polynomial = self.base.polynomial_fn is not None
        if polynomial:
            steps = merge_bands_by_cost(steps, *self.BAND_COST)
        if steps.max() > 20000:
            raise NumericalError(f"a variant needs {steps.max()} steps per period (stiff parameters); "
                                 "reduce the amplitude range or the damper's stiffness")
        n2 = 2 * self.base.n_dof
        rows = np.asarray([] if rows is None else rows, dtype=np.int64)
        phi = np.empty((rotor_speed.size, n2, n2))
        error = 0.0 if check_every else np.nan
        sample = np.zeros(rotor_speed.size, dtype=bool)
        groups = ([(k, None) for k in np.unique(steps)] if polynomial else
                  sorted({(int(k), float(w)) for k, w in zip(steps, rotor_speed)}))
        if check_every and polynomial:
            sample[::check_every] = True
        elif check_every:
            # one table per speed: the step-doubling sample is taken per speed group
            seen = set()
            for i, w in enumerate(rotor_speed.tolist()):
                if w not in seen and len(seen) % check_every == 0:
                    sample[i] = True
                seen.add(w)
        sampled = []
        for k, speed in groups:
            idx = np.flatnonzero((steps == k) & (True if speed is None else rotor_speed == speed))
            for count, items in ((int(k), idx), (int(k) // 2, idx[sample[idx]])):
                if items.size == 0:
                    continue
                full_count = count == int(k)
                out, store = self._integrate(count, speed, rotor_speed[items], theta[items],
                                             rows if full_count else rows[:0])
                if full_count:
                    phi[items] = out
                    full = out
                    if rows.size:
                        sampled.append((items, store))
                else:
                    ref = full[sample[idx]]
                    err = np.linalg.norm(ref - out, axis=(1, 2)) / np.linalg.norm(ref, axis=(1, 2))
                    error = worst_error(error, float(np.max(err)) / (2.0 ** order - 1.0))
        phi[bad] = np.nan
        return phi, error, sampled

    #: (per step, fixed) cost of one more step count in a batch, in lane-steps of the kernel
    #: (:func:`~rotorstab.analysis.monodromy.merge_bands_by_cost`): its tables read once per step, and the
    #: call. Measured on the limit-cycle study of ``hammond-elastomeric`` (damper 1 out, 11 speeds, 4 interleaved
    #: rounds): 7.9 s CPU without merging, 6.5–6.6 s anywhere from (2, 50) to (16, 400).
    BAND_COST = (4.0, 100.0)
    #: Bytes of tables kept between calls (the step counts of a study recur at every amplitude).
    TABLE_MEMORY = 128 * 2 ** 20
    #: Bytes of full Φ(ψ_j) samples held at once when rows are sampled (variants are integrated in chunks).
    SAMPLE_MEMORY = 64 * 2 ** 20

    def _memo_tables(self, count, speed):
        """:func:`_table_basis` of :meth:`_tables` at the stage nodes of ``count`` steps over 2π (and
        ``speed``), kept in a least-recently-used memo of :attr:`TABLE_MEMORY` bytes."""
        from rotorstab.analysis.monodromy import tableau

        memo = self.__dict__.setdefault("_table_memo", OrderedDict())
        key = (count, speed)
        if key in memo:
            memo.move_to_end(key)
            return memo[key]
        c = tableau("rk8")[2]
        h = 2.0 * np.pi / count
        basis = _table_basis(*self._tables((np.arange(count)[:, None] * h + c[None, :] * h).ravel(), speed))
        if basis[0].nbytes <= self.TABLE_MEMORY:
            memo[key] = basis
            while sum(v[0].nbytes for v in memo.values()) > self.TABLE_MEMORY:
                memo.popitem(last=False)
        return basis

    def _integrate(self, count, speed, speeds, theta, rows):
        """Φ(2π) (L, 2n, 2n) of L variants with ``count`` steps, and Φ(ψ_j)[rows] (L, count, r, 2n): each
        variant's table −M⁻¹[K | C](ψ, Ω_b; θ_b) is a blend of the family's basis (:func:`_table_basis`),
        integrated by :func:`rotorstab.analysis.kernels.integrate_blend`."""
        from rotorstab.analysis import kernels
        from rotorstab.analysis.monodromy import tableau

        a, b = tableau("rk8")[:2]
        basis, which, power = self._memo_tables(count, speed)
        L, n2 = speeds.size, 2 * self.base.n_dof
        weights = speeds[:, None] ** power[None, :] * np.where(which < 0, 1.0, theta[:, which])
        out = np.empty((L, n2, n2))
        store = np.empty((L, count, rows.size, n2))
        # the kernel samples all of Φ: at most SAMPLE_MEMORY bytes of it at a time, of which only ``rows`` is kept
        chunk = max(1, int(self.SAMPLE_MEMORY // (count * n2 * n2 * 8))) if rows.size else L
        for lo in range(0, L, chunk):
            part = slice(lo, min(L, lo + chunk))
            lanes = speeds[part].size
            samples = np.empty((lanes * count if rows.size else 0, n2, n2))
            kernels.integrate_blend(basis, weights[part], speeds[part], count, 2.0 * np.pi, a, b, samples, out[part])
            if rows.size:
                store[part] = samples.reshape(lanes, count, n2, n2)[:, :, rows]
        return out, store

    def _floquet_exponents(self, rotor_speed, theta, check_every: int = 97):
        phi, error, _ = self.monodromies(rotor_speed, theta, check_every=check_every)
        n2 = phi.shape[-1]
        mu = np.full((rotor_speed.size, n2), np.nan + 0j)
        ok = np.all(np.isfinite(phi), axis=(1, 2))
        if ok.any():
            mu[ok] = np.linalg.eigvals(phi[ok])
        with np.errstate(divide="ignore"):
            exponents = np.log(mu) * (rotor_speed[:, None] / (2.0 * np.pi))
        exponents = np.where(np.isfinite(exponents), exponents, np.where(mu == 0, -np.inf + 0j, np.nan))
        return exponents, error


def worst_error(*errors: float) -> float:
    """The largest of accuracy estimates, NaN if any is NaN (an estimate that failed is never hidden by
    ``max``, which keeps its first argument against a NaN).

    >>> worst_error(0.0, 1e-12), worst_error(0.0, float("nan"), 1e-12)
    (1e-12, nan)
    """
    values = np.asarray(errors, dtype=float)
    return float("nan") if np.any(np.isnan(values)) else float(np.max(values, initial=0.0))


def _least_damped(values: np.ndarray):
    """(max Re λ, that λ) per row over the significant values (|λ| > 1e-6 max|λ|); NaN rows stay NaN.

    A value with Re = −∞ (a multiplier of exactly 0) is infinitely damped and ignored; among
    equal real parts the member with Im ≥ 0 of a conjugate pair is returned.
    """
    bad = np.any(np.isnan(values), axis=1)
    dead = np.isneginf(values.real)
    v = np.where(dead | np.isnan(values), 0j, values)
    mag = np.abs(v)
    significant = (mag > 1e-6 * mag.max(axis=1, keepdims=True)) & ~dead
    re = np.where(significant, v.real, -np.inf)
    top = re.max(axis=1)
    near = re >= (top - 1e-12 * np.abs(top))[:, None]
    j = np.argmax(np.where(near, np.where(v.imag >= 0, 2, 1), 0), axis=1)
    least = v[np.arange(v.shape[0]), j]
    return np.where(bad, np.nan, top), np.where(bad, np.nan + 0j, least)


def _table_basis(T0, D, cols):
    """The kernel tables of a family as a basis: each variant's table −M⁻¹[K | C](ψ, Ω; θ) at the nodes
    is Σ_r w_r B_r with w_r = Ω^power[r] (``which[r]`` = −1) or θ_which[r] Ω^power[r]; all-zero terms are
    left out (a diagonal family's parameter columns have only Ω⁰ terms).

    T0 (p, K, n, 2n) = M⁻¹[K_p | C_p] at the K nodes, D (P, p, K, n, w) the parameter columns ``cols``
    (P, w) (−1 pads). Returns B (R, K, n, 2n), which (R,), power (R,).

    >>> T0 = np.arange(8.0).reshape(1, 1, 2, 4); D = np.ones((1, 1, 1, 2, 1))
    >>> B, which, power = _table_basis(T0, D, np.array([[3]]))
    >>> which.tolist(), power.tolist(), B[1, 0].tolist()
    ([-1, 0], [0, 0], [[0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 0.0, -1.0]])
    """
    p, nodes, n, n2 = T0.shape
    terms, which, power = [], [], []
    for q in range(p):
        if np.any(T0[q]) or q == 0:
            terms.append(-T0[q])
            which.append(-1)
            power.append(q)
    for j in range(cols.shape[0]):
        for q in range(p):
            term = np.zeros((nodes, n, n2))
            for w, col in enumerate(cols[j]):
                if col < 0:
                    break
                term[..., col] = -D[j, q, ..., w]
            if np.any(term):
                terms.append(term)
                which.append(j)
                power.append(q)
    return np.ascontiguousarray(terms), np.array(which, dtype=np.int64), np.array(power)
