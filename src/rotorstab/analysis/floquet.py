"""Floquet analysis of a linear periodic system over a rotor-speed sweep.

At each rotor speed: the monodromy matrix Φ(T) (:mod:`rotorstab.analysis.monodromy`),
its multipliers μ and eigenvectors, and the harmonic content of every one of the
2n Floquet modes (:mod:`rotorstab.analysis.floquet_frequency`). Over the sweep,
:func:`~rotorstab.analysis.floquet_frequency.continuous_modes` then tracks all 2n
exponents on the cylinder Im η mod NΩ, chooses each branch's harmonic k·Ω
continuously (it changes only where two candidate frequencies cross, so a
frequency never jumps by Ω, or where one harmonic dominates the branch at both
speeds of a step: the dominant-harmonic rule, which puts a single-frequency mode
at its own frequency even across a step where the tracking exchanged two
branches), and reports one mode per conjugate pair: a pair
that turns real (an overdamped mode) stays one mode and reports its less
damped root, so max Re λ is unchanged. Where two harmonics nearly tie (e.g. a
mode of the undamped blade, seen equally at ω and Ω − ω) the continuous one is
reported; its participation stays low, so the ambiguity remains visible.

The modal damping is ``Re λ = ln|μ| / T`` (thesis eq. 3.14); the system is
unstable at a speed where any ``|μ| > 1``.

Accuracy limit: a multiplier is computed with an absolute error of about
ε‖Φ(T)‖ (ε the machine precision), so a mode that decays by many orders of
magnitude in one period (|μ| ≲ 1e-8 ‖Φ‖) has a less accurate Re λ and an
unreliable harmonic, flagged by a low participation. Such modes are far from
the stability boundary and do not affect max Re λ.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from rotorstab.analysis.eigen import normalise_shapes
from rotorstab.analysis.floquet_frequency import (KEEP_HARMONICS, conjugate_partners, continuous_modes,
                                                  harmonic_content, top_harmonics)
from rotorstab.analysis.monodromy import (
    LIOUVILLE_TOLERANCE,
    STEP_TOLERANCE,
    SweepIntegrator,
    _warn_accuracy,
    default_steps,
    full_period_samples,
    monodromy,
)
from rotorstab.analysis.stability import growth_threshold, instability_ranges, max_growth_rate, principal_exponents
from rotorstab.analysis.system import LinearPeriodicSystem
from rotorstab.errors import InputError
from rotorstab.units import rotor_speed_value, rotor_speeds

#: At most this many doubles of sampled Φ(t) are held at once (~64 MB); a sweep
#: is integrated in as few chunks as fit (one for the default sweeps).
_SAMPLE_BUDGET = 8_000_000


@dataclass(frozen=True)
class FloquetSweep:
    """Floquet results at m rotor speeds for a system with n degrees of freedom.

    Attributes
    ----------
    rotor_speed : (m,) rad/s
    multipliers : (m, 2n) complex, eigenvalues of Φ(T)
    characteristic_exponents : (m, 2n) complex, principal ``ln μ / T``, 1/s
    eigenvalues : (m, n) complex, one per mode, tracked: real part the modal
        damping (1/s), imaginary part the identified fixed-frame frequency (rad/s, ≥ 0)
    shapes : (m, n, n_fixed) complex, fixed-frame displacement shape of the dominant harmonic
    participation : (m, n), energy share of the dominant harmonic
    harmonic : (m, n) int, the harmonic k* added to the principal exponent
    labels : (m, n) str or None, from ``system.mode_labeler``
    liouville_error, step_error : (m,) self-checks (see :func:`~rotorstab.analysis.monodromy.monodromy`)
    steps : (m,) int, steps per integrated segment
    segments : int, N when the blade symmetry was used, else 1
    tracking_margin : (m,)
    shape_coordinates : names of the fixed-frame coordinates
    """

    rotor_speed: np.ndarray
    multipliers: np.ndarray
    characteristic_exponents: np.ndarray
    eigenvalues: np.ndarray
    shapes: np.ndarray
    participation: np.ndarray
    harmonic: np.ndarray
    labels: Optional[np.ndarray]
    liouville_error: np.ndarray
    step_error: np.ndarray
    steps: np.ndarray
    segments: int
    tracking_margin: np.ndarray
    shape_coordinates: tuple[str, ...] = ()
    system: Optional[LinearPeriodicSystem] = field(default=None, repr=False, compare=False)
    options: dict = field(default_factory=dict, repr=False, compare=False)

    def max_real_part(self) -> np.ndarray:
        """max Re λ over the modes at each speed, 1/s (degenerate neutral modes excluded)."""
        from rotorstab.analysis.eigen import max_significant_real_part

        return max_significant_real_part(self.eigenvalues)

    def max_real_part_at(self, rotor_speed: float) -> float:
        """max Re λ at one rotor speed (rad/s), recomputed; for brentq refinement."""
        if self.system is None:
            raise ValueError("this FloquetSweep carries no system to re-evaluate")
        return max_real_part_at(self.system, float(rotor_speed), **self.options)

    def unstable_ranges(self, threshold: Optional[float] = None, refine: bool = True,
                        xtol: float = 1e-5) -> list[tuple[float, float]]:
        """Rotor-speed intervals (rad/s) where max Re λ > threshold, boundaries refined by brentq to ``xtol``."""
        if threshold is None:
            threshold = growth_threshold(self.eigenvalues)
        evaluate = self.max_real_part_at if (refine and self.system is not None) else None
        return instability_ranges(self.rotor_speed, self.max_real_part(), evaluate=evaluate, threshold=threshold,
                                  xtol=xtol)

    def to_results(self, **kwargs):
        """A :class:`~rotorstab.results.ModalResults` (method ``"floquet"``); kwargs go to ``from_arrays``."""
        from rotorstab.results import ModalResults

        attrs = {"liouville_error_max": float(np.max(self.liouville_error)),
                 "step_error_max": float(np.nanmax(self.step_error)) if np.any(np.isfinite(self.step_error)) else None,
                 "segments": self.segments, "scheme": self.options.get("scheme", "rk8"),
                 "participation_min": float(np.min(self.participation))}
        attrs.update(kwargs.pop("attrs", {}) or {})
        kwargs.setdefault("method", "floquet")
        if "unstable_ranges" not in kwargs:
            kwargs["unstable_ranges"] = self.unstable_ranges()
        return ModalResults.from_arrays(self.rotor_speed, self.eigenvalues, labels=self.labels, shapes=self.shapes,
                                        shape_coordinates=self.shape_coordinates, participation=self.participation,
                                        attrs=attrs, **kwargs)


def _fixed_frame(system: LinearPeriodicSystem, psi: np.ndarray, rotor_speed: float):
    """T(ψ)⁻¹ on the sample grid and the modal-mass weights diag(mean Tᵀ M T)."""
    mass = system.matrices(np.array([rotor_speed]), psi)[0][0]
    if system.fixed_frame is None:
        T = np.broadcast_to(np.eye(system.n_dof), mass.shape)
        return None, np.mean(np.einsum("kii->ki", mass), axis=0)
    T = system.fixed_frame(psi)
    weights = np.mean(np.einsum("kai,kab,kbi->ki", T, mass, T), axis=0)
    return np.linalg.inv(T), weights


def _floquet_chunk(system, rotor_speed, steps, options, integrator, frames, tolerances):
    """Monodromy (one kernel call) and harmonic identification for speeds of any step counts."""
    res = monodromy(system, rotor_speed, steps=steps, samples=True, integrator=integrator, _ragged_samples=True,
                    _warn=False, liouville_tolerance=tolerances[0], step_tolerance=tolerances[1], **options)
    flat, sample_offset = res.samples
    n = system.n_dof
    m = rotor_speed.size
    mu_q, vectors = np.linalg.eig(res.segment)
    exponents_all = principal_exponents(mu_q, res.segments, res.period,
                                        np.linalg.norm(res.segment, axis=(-2, -1)))   # finite even if μ underflows
    symmetry = system.symmetry if res.segments > 1 else None
    n_fixed = len(system.fixed_frame_coordinates) if system.fixed_frame is not None else n
    K = KEEP_HARMONICS
    harmonic = np.empty((m, 2 * n, K), dtype=int)
    share = np.empty((m, 2 * n, K))
    coefficient = np.empty((m, 2 * n, K, n_fixed), dtype=complex)
    amplitude = np.empty((m, 2 * n, n_fixed))
    for k in np.unique(res.steps):
        lanes = np.flatnonzero(res.steps == k)
        samples = full_period_samples(flat, sample_offset, res.steps, res.segments, symmetry, res.segment, lanes)
        S = samples.shape[1]
        if S not in frames:
            psi = 2.0 * np.pi * np.arange(S) / S
            frames[S] = _fixed_frame(system, psi, float(rotor_speed[0]))
        to_fixed, weights = frames[S]
        # every exponent (both members of each conjugate pair, every real one): the continuous choice
        # of branches and harmonics is made afterwards, along the sweep
        coefficients, energy, harmonics = harmonic_content(samples, vectors[lanes], exponents_all[lanes],
                                                           rotor_speed[lanes], to_fixed, weights)
        harmonic[lanes], share[lanes], coefficient[lanes] = top_harmonics(coefficients, energy, harmonics, K)
        # RMS amplitude of each fixed-frame coordinate over all harmonics: a mode's
        # make-up independent of which harmonic is reported (used for labels).
        amplitude[lanes] = np.sqrt(np.sum(coefficients.real ** 2 + coefficients.imag ** 2, axis=1))
    multipliers = mu_q ** res.segments
    partners = conjugate_partners(mu_q, np.linalg.norm(res.segment, axis=(-2, -1)))
    return (multipliers, exponents_all, partners, vectors, harmonic, share, coefficient,
            res.liouville_error, res.step_error, res.steps, res.segments, amplitude)


def _standstill(system: LinearPeriodicSystem, count: int, segments: int):
    """Ω = 0: the coefficients are frozen at ψ = 0, so the eigenvalues of A(0, 0) are the modes."""
    n = system.n_dof
    A = system.state_matrix(np.zeros(1), np.zeros(1))[0, 0]
    values, vectors = np.linalg.eig(A)
    q = vectors[:n, :]
    if system.fixed_frame is not None:
        q = np.linalg.solve(system.fixed_frame(np.zeros(1))[0], q)
    q = q.T                                                             # (2n, n_fixed)
    K = KEEP_HARMONICS
    harmonic = np.zeros((2 * n, K), dtype=int)
    share = np.zeros((2 * n, K))
    share[:, 0] = 1.0                                                   # a single frequency, exactly
    coefficient = np.zeros((2 * n, K, q.shape[1]), dtype=complex)
    coefficient[:, 0] = q
    rep = lambda a: np.broadcast_to(a, (count,) + np.shape(a))
    return (rep(np.full(2 * n, np.nan + 0j)), rep(values), rep(conjugate_partners(values[None])[0]), rep(vectors),
            rep(harmonic), rep(share), rep(coefficient), rep(0.0), rep(0.0), rep(0), 1, rep(np.abs(q)))


def floquet_sweep(system: LinearPeriodicSystem, rotor_speed, *, steps=None, scheme: str = "rk8",
                  use_symmetry: bool = True, track: bool = True,
                  progress: Optional[Callable[[int, int], None]] = None,
                  liouville_tolerance: float = LIOUVILLE_TOLERANCE,
                  step_tolerance: float = STEP_TOLERANCE) -> FloquetSweep:
    """Floquet eigenvalues with identified fixed-frame frequencies over a rotor-speed sweep.

    Parameters
    ----------
    system : LinearPeriodicSystem
    rotor_speed : (m,) array_like, rad/s, ≥ 0 (at Ω = 0 the frozen A(0, 0) gives the modes;
        multipliers are NaN there)
    steps : int or (m,) ints, optional
        Integration steps per segment; default :func:`~rotorstab.analysis.monodromy.default_steps`.
    scheme : {"rk8", "rk4"}
    use_symmetry : bool
        Integrate T/N only when the system has blade symmetry.
    track : bool
        Order the modes into continuous branches.
    progress : callable, optional
        ``progress(done, total)`` called after each chunk of rotor speeds.
    liouville_tolerance, step_tolerance : float
        An :class:`~rotorstab.errors.AccuracyWarning` is issued when exceeded.

    Returns
    -------
    FloquetSweep

    References
    ----------
    Thesis §3.2.1, eqs. 3.11–3.14; Hammond (1974); Peters, Lieb & Ahaus (2011);
    Skjoldan & Hansen (2009).

    Examples
    --------
    >>> from rotorstab.io.deck import load_example
    >>> from rotorstab.models.simple import SimpleModel
    >>> p = load_example("hammond-si").parameters.with_blade(0, lag_damper=0.0)
    >>> sweep = floquet_sweep(SimpleModel(p).rotating_system(), [20.0, 30.0])
    >>> sweep.eigenvalues.shape, bool(sweep.liouville_error.max() < 1e-8)
    ((2, 6), True)
    """
    rotor_speed = np.atleast_1d(np.asarray(rotor_speeds(rotor_speed), dtype=float))
    if rotor_speed.ndim != 1 or rotor_speed.size == 0 or np.any(~np.isfinite(rotor_speed)) or np.any(rotor_speed < 0):
        raise InputError("rotor_speed", "must be a non-empty 1-D array of finite speeds >= 0 rad/s")
    options = {"scheme": scheme, "use_symmetry": use_symmetry}
    segments = system.symmetry.order if (use_symmetry and system.symmetry is not None
                                         and not system.time_invariant) else 1
    moving = rotor_speed > 0
    if np.any(moving):
        # one evaluation at every speed first: a model with per-speed set-up (the complex model's trim)
        # then does it for the whole sweep at once instead of once per integration chunk
        system.matrices(rotor_speed[moving], np.zeros(1))
    if steps is None:
        steps = np.zeros(rotor_speed.size, dtype=int)
        if np.any(moving):
            steps[moving] = default_steps(system, rotor_speed[moving], scheme, segments)
    steps = np.broadcast_to(np.asarray(steps, dtype=int), rotor_speed.shape)
    m, n = rotor_speed.size, system.n_dof
    parts = {}
    batches = []
    integrator = None
    moving_idx = np.flatnonzero(moving)
    if moving_idx.size:
        # one table for the whole sweep (all step counts and their halves for the step-doubling check)
        steps = steps.copy()
        steps[moving] = steps[moving] + steps[moving] % 2
        counts = np.unique(steps[moving])
        integrator = SweepIntegrator(system, 2.0 * np.pi / segments, scheme, np.concatenate([counts, counts // 2]))
        # chunks of speeds (in step-count order) whose samples fit the memory budget
        by_steps = moving_idx[np.argsort(steps[moving_idx], kind="stable")]
        per_speed = steps[by_steps] * segments * system.n_states ** 2
        budget = max(_SAMPLE_BUDGET, int(per_speed.max()))
        start = 0
        while start < by_steps.size:
            end = start + max(1, int(np.searchsorted(np.cumsum(per_speed[start:]), budget, side="right")))
            batches.append(np.sort(by_steps[start:end]))
            start = end
    if not np.all(moving):
        parts[tuple(np.flatnonzero(~moving))] = _standstill(system, int(np.count_nonzero(~moving)), segments)
    done = 0
    frames = {}
    for idx in batches:
        parts[tuple(idx)] = _floquet_chunk(system, rotor_speed[idx], steps[idx], options, integrator, frames,
                                           (liouville_tolerance, step_tolerance))
        done += idx.size
        if progress is not None:
            progress(done, m)

    def gather(j, shape, dtype):
        out = np.empty((m,) + shape, dtype=dtype)
        for idx, values in parts.items():
            out[list(idx)] = values[j]
        return out

    n_fixed = len(system.fixed_frame_coordinates) if system.fixed_frame is not None else n
    K = KEEP_HARMONICS
    multipliers = gather(0, (2 * n,), complex)
    exponents = gather(1, (2 * n,), complex)
    partners = gather(2, (2 * n,), int)
    vectors = gather(3, (2 * n, 2 * n), complex)
    harmonic, share = gather(4, (2 * n, K), int), gather(5, (2 * n, K), float)
    coefficient = gather(6, (2 * n, K, n_fixed), complex)
    liouville = gather(7, (), float)
    step_error = gather(8, (), float)
    steps_used = gather(9, (), int)
    segments = max(values[10] for values in parts.values())
    amplitude = gather(11, (2 * n, n_fixed), float)
    per_speed_segments = np.where(moving, segments, 1)
    period = np.where(moving, per_speed_segments * rotor_speed, np.inf)       # Im η is known modulo this
    eigenvalues, shapes, participation, harmonic, amplitude, margin = continuous_modes(
        exponents, partners, rotor_speed, period, per_speed_segments, harmonic, share, coefficient, amplitude,
        vectors, track=track)
    shapes = normalise_shapes(shapes)
    labels = None
    if system.mode_labeler is not None:
        labels = np.asarray(system.mode_labeler(_label_shapes(system, shapes, amplitude), eigenvalues, rotor_speed))
    _warn_accuracy(rotor_speed, liouville, step_error, liouville_tolerance, step_tolerance)
    coordinates = tuple(system.fixed_frame_coordinates) if system.fixed_frame is not None else tuple(system.coordinates)
    return FloquetSweep(rotor_speed=rotor_speed, multipliers=multipliers, characteristic_exponents=exponents,
                        eigenvalues=eigenvalues, shapes=shapes, participation=participation, harmonic=harmonic,
                        labels=labels, liouville_error=liouville, step_error=step_error, steps=steps_used,
                        segments=segments, tracking_margin=margin, shape_coordinates=coordinates,
                        system=system, options=options)


def _label_shapes(system: LinearPeriodicSystem, shapes, amplitude):
    """The fixed-frame make-up (m, n, n_fixed) a mode is named by.

    With three or more blades every multiblade coordinate but the differential is
    non-rotating, and what moves at the reported frequency names the mode: at a
    frequency that two branches share (cyclic 1 and 2 of N = 5 with a damper out),
    the RMS over all harmonics cannot tell them apart, and the label then flips
    between them. A two-bladed rotor has no non-rotating lag coordinate: its
    differential lag is seen by the hub at Ω ± ω, so the reported harmonic of a
    lag mode may be a hub harmonic, and the make-up over all harmonics is the better
    guide. ``blade_count`` comes from the system's metadata (absent: over all harmonics).
    """
    if int(system.metadata.get("blade_count", 0) or 0) >= 3:
        return np.abs(shapes)
    return amplitude


def max_real_part_at(system: LinearPeriodicSystem, rotor_speed: float, *, scheme: str = "rk8",
                     use_symmetry: bool = True, steps=None) -> float:
    """max Re λ = max ln|μ| / T at one rotor speed (rad/s), without identification.

    >>> from rotorstab.io.deck import load_example
    >>> from rotorstab.models.simple import SimpleModel
    >>> sys = SimpleModel(load_example("hammond-si").parameters).rotating_system()
    >>> max_real_part_at(sys, 30.0) < 0
    True
    """
    rotor_speed = rotor_speed_value(rotor_speed, "rotor_speed")
    if rotor_speed == 0:
        return float(max_growth_rate(np.linalg.eigvals(system.state_matrix(np.zeros(1), np.zeros(1))[0, 0])[None])[0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = monodromy(system, np.array([rotor_speed]), steps=steps, scheme=scheme, use_symmetry=use_symmetry,
                        check=False)
    return float(max_growth_rate(res.characteristic_exponents)[0])
