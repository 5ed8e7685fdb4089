"""Limit cycles of ground resonance with real lag dampers: the describing-function study.

At each rotor speed Ω and lag amplitude A every blade's damper is replaced by
its describing function (k_eq, c_eq)(A, ω) (:mod:`rotorstab.models.dampers`),
giving a family of linear systems (:class:`~rotorstab.analysis.limit_cycles.AffineFamily`):

* identical blades, N ≥ 3: the multiblade (MBC) system with θ = (k, c) common
  to all blades — one batched eigenvalue call for the whole amplitude × speed grid;
* dissimilar blades (one damper out, one damper different) or N = 2: the
  rotating-frame periodic system with θ = (k₁…k_N, c₁…c_N), one describing
  function per blade, by batched monodromy (Floquet).

The least-damped growth rate σ(A, Ω) is swept over A; its zero crossings are
the limit cycles (:func:`~rotorstab.analysis.limit_cycles.find_limit_cycles`):
stable where σ falls with A, unstable where it rises.

Assumptions (first-harmonic balance):

* each blade's lag motion is one sinusoid; with identical blades in a cyclic mode
  every blade moves with the same amplitude A (exact); with dissimilar blades A is
  the amplitude of the blade that moves most and blade i's damper sees ρ_i A, ρ_i
  its share of the critical Floquet mode, iterated to a fixed point at each crossing
  (``per_blade_amplitudes=False``: the shared A for every blade, an approximation);
* the lag motion seen by the dampers is at the rotating-frame frequency ω of the
  least-damped mode: ``ω = |Ω − ω_F|`` for the fixed-frame frequency ω_F of a
  cyclic (1/rev) mode (MBC), or the branch ``±Im η + kΩ`` of the least-damped
  Floquet exponent nearest the MBC estimate of the shared-damping rotor
  (Floquet). Since c_eq of a rate law depends on Aω, the frequency is iterated:
  the first pass uses the small-amplitude mode, each further pass the mode at
  (A, Ω) itself (``passes``); the last change of ω is reported.

Examples
--------
>>> import rotorstab as rs
>>> from rotorstab.models.dampers import ReliefValveDamper
>>> p = rs.load_example("hammond").parameters
>>> law = ReliefValveDamper(damping=600.0, relief_rate=0.02, relief_damping=6000.0)
>>> p = p.with_all_blades(lag_damper=600.0, damper=law)
>>> study = limit_cycle_analysis(p, np.array([250.0]) * np.pi / 30, np.radians(np.linspace(0.05, 3, 40)))
>>> [(c["kind"], round(c["amplitude_deg"], 2)) for c in study.cycles]
[('stable', 0.32)]
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from typing import Optional, Sequence

import numpy as np
import xarray as xr

from rotorstab.analysis.limit_cycles import AffineFamily, find_limit_cycles, worst_error
from rotorstab.errors import AccuracyWarning, InputError
from rotorstab.models.dampers import blade_law, supports_dampers  # noqa: F401  (supports_dampers re-exported)
from rotorstab.units import rad_per_s_to_rpm, rotor_speed_value, rotor_speeds, si_values

#: Frequency passes over the whole amplitude × speed grid (crossings are refined with all passes).
GRID_PASSES = 2

#: Under-relaxation of the blade amplitude ratio iteration, and its stopping change (max |Δρ|).
RATIO_RELAXATION = 0.5
RATIO_TOLERANCE = 2e-3

#: A blade ratio changing by more than this factor between two amplitudes of the sweep is a jump of the
#: ratio branch (a fold), bridged by :meth:`_Continuation.bridge`.
BRIDGE_JUMP = 2.0
#: A bridged crossing is accepted when |σ| there is below this fraction of |σ| across the jump.
BRIDGE_TOLERANCE = 1e-3

#: Default amplitude axis when a deck's damper is nonlinear and none is given: 0.02°–10°, geometric.
DEFAULT_AMPLITUDES_DEG = (0.02, 10.0, 40)


def default_amplitudes() -> np.ndarray:
    """Lag amplitudes (rad) of the automatic sweep, geometric 0.02°–10° (40 points)."""
    a, b, n = DEFAULT_AMPLITUDES_DEG
    return np.radians(np.geomspace(a, b, n))


def parse_amplitudes(text: str) -> np.ndarray:
    """``"START:STOP:COUNT UNIT"`` (UNIT ``deg`` or ``rad``, or units on both ends) → amplitudes in rad.

    >>> np.degrees(parse_amplitudes("0.5:2:4 deg")).round(6).tolist()
    [0.5, 1.0, 1.5, 2.0]
    >>> parse_amplitudes("1:2:3")
    Traceback (most recent call last):
    ...
    rotorstab.errors.InputError: --amplitudes: expected START:STOP:COUNT with an angle unit, e.g. '0.1:5:30 deg' or '0.002deg:0.1rad:30'... got '1:2:3'
    """
    from rotorstab.units import ureg

    expected = ("expected START:STOP:COUNT with an angle unit, e.g. '0.1:5:30 deg' or "
                f"'0.002deg:0.1rad:30'... got {text!r}")
    body, _, unit = text.strip().partition(" ")
    parts = body.split(":")
    if len(parts) != 3:
        raise InputError("--amplitudes", expected)
    try:
        count = int(parts[2].strip())
        ends = []
        for part in parts[:2]:
            q = ureg.Quantity(part.strip() + (" " + unit.strip() if unit.strip() else ""))
            if not hasattr(q, "units") or q.dimensionless and str(q.units) == "dimensionless":
                raise ValueError
            ends.append(float(q.to("radian").magnitude))
    except Exception:
        raise InputError("--amplitudes", expected) from None
    if not (0 < ends[0] < ends[1]) or count < 2 or not np.isfinite(ends[1]):
        raise InputError("--amplitudes", f"need 0 < START < STOP and COUNT >= 2, got {text!r}")
    return np.linspace(ends[0], ends[1], count)


@dataclass
class LimitCycleStudy:
    """σ(A, Ω), the limit cycles found in it, and how they were found.

    Attributes
    ----------
    dataset : xarray.Dataset with ``growth`` (amplitude, rotor_speed) 1/s, ``lag_frequency``
        (amplitude, rotor_speed) rad/s, ``linear_growth`` (rotor_speed) 1/s (the small-amplitude
        linearisation, today's linear analysis), coordinates in rad, rad/s and deg, rpm
    cycles : list of dicts (rotor_speed_rpm, amplitude_deg, amplitude_rad, kind, slope, lag_frequency_hz)
    """

    dataset: xr.Dataset
    cycles: list = field(default_factory=list)

    @property
    def amplitudes(self) -> np.ndarray:
        return self.dataset["amplitude"].values

    @property
    def rotor_speed(self) -> np.ndarray:
        return self.dataset["rotor_speed"].values

    def linear_unstable_ranges_rpm(self) -> list[list[float]]:
        """Speed intervals (grid points, rpm) where the small-amplitude system grows."""
        return _ranges(rad_per_s_to_rpm(self.rotor_speed), self.dataset["linear_growth"].values > 0)

    def summary(self) -> dict:
        """The ``limit_cycles`` entry of ``summary.json``."""
        a = np.degrees(self.amplitudes)
        grows = np.asarray(self.dataset["growth"].values)
        everywhere = _ranges(rad_per_s_to_rpm(self.rotor_speed), np.all(grows > 0, axis=0))
        return {
            "amplitude_deg": {"start": float(a[0]), "stop": float(a[-1]), "count": int(a.size)},
            "method": self.dataset.attrs["method"],
            "passes": int(self.dataset.attrs["passes"]),
            "frequency_change_max": float(self.dataset.attrs["frequency_change_max"]),
            "frequency_change_at_cycles": float(self.dataset.attrs["frequency_change_at_cycles"]),
            "step_error_max": float(self.dataset.attrs["step_error_max"]),
            "linear_unstable_ranges_rpm": self.linear_unstable_ranges_rpm(),
            "limit_cycles": self.cycles,
            "grows_at_every_amplitude_rpm": everywhere,
            "grows_at_every_amplitude_note": "speed ranges (grid points) where σ > 0 at every amplitude of the sweep: "
                                             "growth up to at least the largest amplitude",
            "units": {"amplitude_deg": "deg", "rotor_speed_rpm": "rpm", "lag_frequency_hz": "Hz (rotating frame)"},
        }

    def plot(self, ax=None):
        """Limit-cycle amplitude against rotor speed (lco.png): stable ●, unstable ○, σ > 0 tinted,
        the linear instability range shaded."""
        from matplotlib.figure import Figure

        if ax is None:
            fig = Figure(figsize=(8, 5), layout="constrained")
            ax = fig.add_subplot()
        fig = ax.figure
        rpm = rad_per_s_to_rpm(self.rotor_speed)
        a = np.degrees(self.amplitudes)
        grows = self.dataset["growth"].values
        if rpm.size > 1 and a.size > 1:
            ax.contourf(rpm, a, (grows > 0).astype(float), levels=[0.5, 1.5], colors=["#f4c7c3"], alpha=0.7)
        for lo, hi in self.linear_unstable_ranges_rpm():
            ax.axvspan(lo, hi, fill=False, hatch="//", edgecolor="0.55", lw=0, zorder=0)
        for kind, style in (("stable", dict(marker="o", color="tab:blue", ls="none", ms=4)),
                            ("unstable", dict(marker="o", mfc="white", color="tab:red", ls="none", ms=4))):
            pts = [(c["rotor_speed_rpm"], c["amplitude_deg"]) for c in self.cycles if c["kind"] == kind]
            if pts:
                x, y = zip(*pts)
                ax.plot(x, y, label=f"{kind} limit cycle", **style)
        ax.plot([], [], color="#f4c7c3", lw=8, label="σ(A) > 0 (motion grows)")
        from matplotlib.patches import Patch

        handles, labels = ax.get_legend_handles_labels()
        none = "" if self.linear_unstable_ranges_rpm() else " (none in the sweep)"
        handles.append(Patch(fill=False, hatch="//", edgecolor="0.55",
                             label=f"linear (small-amplitude) instability{none}"))
        if a[-1] / a[0] > 20:
            ax.set_yscale("log")
        ax.set_ylim(a[0], a[-1])
        ax.set_xlim(rpm[0], rpm[-1])
        ax.set_xlabel("rotor speed [rpm]")
        ax.set_ylabel("lag amplitude [deg]")
        ax.set_title(f"Limit cycles by describing function ({self.dataset.attrs['method']})", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(handles=handles, fontsize=7, loc="best")
        return fig

    def attach(self, dataset: xr.Dataset) -> xr.Dataset:
        """Add the amplitude data to a results dataset on the same rotor-speed grid (for results.nc)."""
        ds = dataset.copy()
        ds = ds.assign_coords(amplitude=("amplitude", self.amplitudes, {"units": "rad"}),
                              amplitude_deg=("amplitude", np.degrees(self.amplitudes), {"units": "deg"}))
        ds["amplitude_growth"] = (("amplitude", "rotor_speed"), self.dataset["growth"].values,
                                  {"units": "1/s", "long_name": "max Re λ with describing-function dampers"})
        ds["amplitude_lag_frequency"] = (("amplitude", "rotor_speed"), self.dataset["lag_frequency"].values,
                                         {"units": "rad/s", "long_name": "rotating-frame lag frequency used"})
        ds.attrs["limit_cycles"] = json.dumps(self.cycles)
        return ds


def _ranges(x, mask) -> list[list[float]]:
    """[first, last] x of each run of True in ``mask``."""
    out, start = [], None
    for i, flag in enumerate(mask):
        if flag and start is None:
            start = x[i]
        if not flag and start is not None:
            out.append([float(start), float(x[i - 1])])
            start = None
    if start is not None:
        out.append([float(start), float(x[-1])])
    return out


def _laws(params):
    return [blade_law(b) for b in params.blades]


def _mean_lag_reference(params, laws, rotor_speed):
    """Rotating lag frequency of the uncoupled mean blade at small amplitude (rad/s), N = 2 fallback."""
    k = np.mean([base + law.stiffness_0 for law, base in laws])
    I = np.mean([b.lag_inertia for b in params.blades])
    S = np.mean([b.first_moment for b in params.blades])
    return np.sqrt(np.maximum((k + rotor_speed ** 2 * params.hinge_offset * S) / I, 1e-12))


def limit_cycle_analysis(model, rotor_speed, amplitudes, method: str = "auto",
                         damper_out: Sequence[int] = (), passes: int = 3, refine: int = 4,
                         per_blade_amplitudes: bool = True, ratio_iterations: int = 10) -> LimitCycleStudy:
    """σ(A, Ω) of the least-damped mode with describing-function dampers, and its limit cycles.

    Parameters
    ----------
    model : a model (:class:`~rotorstab.models.protocol.RotorModel`), a deck or parameters whose
        blades have ``lag_damper``/``lag_spring`` (and may carry nonlinear ``damper`` laws)
    rotor_speed : (m,) rad/s, > 0
    amplitudes : (a,) lag amplitudes, rad, > 0, increasing
    method : ``auto`` (MBC for identical blades with N ≥ 3, else Floquet), ``mbc`` or ``floquet``
    damper_out : 1-based blades whose damper is inoperative
    passes : frequency passes at the crossings (≥ 1; 1 keeps the small-amplitude frequency); the
        grid uses ``min(passes, GRID_PASSES)``
    refine : regula-falsi passes on each crossing (each a batched evaluation)
    per_blade_amplitudes : dissimilar blades (Floquet): each blade's damper sees its own lag
        amplitude A_i = ρ_i A, ρ_i its share of the critical Floquet mode (RMS of the periodic part
        over a revolution, relative to the largest blade), so that A is the amplitude of the
        blade that moves most, and ω_i the dominant harmonic of blade i's motion in that mode. (ρ, ω)
        is a fixed point (up to ``ratio_iterations`` under-relaxed passes: the mode of the
        describing-function system at (ρA, ω)) continued along A from the small-amplitude critical
        mode at each speed, a jump of that branch bridged (:class:`_Continuation`). False: one
        amplitude shared by every blade.

    Returns
    -------
    LimitCycleStudy
    """
    from rotorstab.study import as_model

    rotor_speed = np.atleast_1d(np.asarray(rotor_speeds(rotor_speed), dtype=float))
    amplitudes = np.atleast_1d(np.asarray(si_values(amplitudes, "angle", "amplitudes"), dtype=float))
    if rotor_speed.ndim != 1 or np.any(~np.isfinite(rotor_speed)) or np.any(rotor_speed <= 0):
        raise InputError("rotor_speed", "must be finite speeds > 0 for an amplitude sweep")
    if amplitudes.ndim != 1 or amplitudes.size < 2 or np.any(~(amplitudes > 0)) or np.any(np.diff(amplitudes) <= 0):
        raise InputError("--amplitudes", "must be at least 2 increasing lag amplitudes > 0")
    model = as_model(model)
    if not supports_dampers(model):
        raise InputError("--amplitudes", f"amplitude (limit-cycle) studies need blade lag dampers; the {model.name} "
                         "model has none")
    model = model.damper_out(damper_out)
    chosen = model.choose_method(method)
    laws = _laws(model.parameters)
    n_blades = model.blade_count
    engine = _Engine(model, laws, chosen)
    m = rotor_speed.size
    # Small-amplitude linearisation: today's linear analysis, exactly the blade's lag_damper/lag_spring.
    small = engine.growth(rotor_speed, None, None)
    reference = engine.reference_frequency(rotor_speed, small)
    A = np.repeat(amplitudes, m)
    W = np.tile(rotor_speed, amplitudes.size)
    ref = np.tile(reference, amplitudes.size)
    # The grid needs σ to the accuracy of a sign; two frequency passes give the crossing amplitude
    # to ~0.5 % (measured against 5 passes on the examples), and every crossing is then refined
    # with all ``passes``.
    per_blade = bool(per_blade_amplitudes) and chosen == "floquet" and not _same_laws(laws)
    cycles = []
    change_at = 0.0
    ratio_change = 0.0
    scale = 1.0
    if per_blade:
        branch = _Continuation(engine, amplitudes, rotor_speed, ratio_iterations)
        growth, freq, change = branch.growth, branch.lag_frequency, branch.change
        scale = np.nanmax(np.abs(growth)) if np.any(np.isfinite(growth)) else 1.0
        crossings = find_limit_cycles(amplitudes, growth, branch.evaluate if refine else None,
                                      iterations=refine, tolerance=1e-12 * scale)
        if crossings:
            amp = np.array([c.amplitude for c in crossings])
            col = np.array([c.column for c in crossings])
            _, at_ratios, w_blades, ratio_change, change_at = branch.solve(amp, col)
            for k, c in enumerate(crossings):
                bridged = branch.bridge(c)
                if bridged is not None:
                    a, at_ratios[k], w_blades[k] = bridged
                    crossings[k] = replace(c, amplitude=a)
        for k, c in enumerate(crossings):
            main = int(np.nanargmax(at_ratios[k]))
            cycles.append(_cycle(rotor_speed, c, w_blades[k, main]))
            cycles[-1]["blade_amplitude_ratio"] = [float(x) for x in at_ratios[k]]
            cycles[-1]["blade_amplitude_deg"] = [float(np.degrees(c.amplitude * x)) for x in at_ratios[k]]
            cycles[-1]["blade_lag_frequency_hz"] = [float(w / (2 * np.pi)) for w in w_blades[k]]
    else:
        growth, freq, change = engine.harmonic_balance(A, W, ref, min(passes, GRID_PASSES))
        growth = growth.reshape(amplitudes.size, m)
        freq = freq.reshape(amplitudes.size, m)

        def evaluate(amp, col):
            return engine.harmonic_balance(amp, rotor_speed[col], reference[col], passes)[0]

        scale = np.nanmax(np.abs(growth)) if np.any(np.isfinite(growth)) else 1.0
        crossings = find_limit_cycles(amplitudes, growth, evaluate if refine else None, iterations=refine,
                                      tolerance=1e-12 * scale)
        if crossings:
            amp = np.array([c.amplitude for c in crossings])
            col = np.array([c.column for c in crossings])
            _, w_at, change_at = engine.harmonic_balance(amp, rotor_speed[col], reference[col], passes)
            cycles = [_cycle(rotor_speed, c, w) for c, w in zip(crossings, w_at)]
    _warn_step_error(engine.step_error)
    ds = xr.Dataset(
        {"growth": (("amplitude", "rotor_speed"), growth, {"units": "1/s"}),
         "lag_frequency": (("amplitude", "rotor_speed"), freq, {"units": "rad/s"}),
         "linear_growth": (("rotor_speed",), small.max_real_part, {"units": "1/s"})},
        coords={"amplitude": ("amplitude", amplitudes, {"units": "rad"}),
                "amplitude_deg": ("amplitude", np.degrees(amplitudes), {"units": "deg"}),
                "rotor_speed": ("rotor_speed", rotor_speed, {"units": "rad/s"}),
                "rotor_speed_rpm": ("rotor_speed", rad_per_s_to_rpm(rotor_speed), {"units": "rpm"})},
        attrs={"method": chosen, "passes": passes, "frequency_change_max": change,
               "amplitudes": ("per blade (critical-mode ratios, fixed point continued in amplitude)" if per_blade
                              else "one for every blade"),
               "ratio_change_at_cycles": ratio_change,
               "frequency_change_at_cycles": change_at,
               "step_error_max": engine.step_error, "blade_count": n_blades,
               "dampers": json.dumps([law.kind for law, _ in laws])})
    return LimitCycleStudy(ds, cycles)


def _warn_step_error(step_error: float) -> None:
    """An :class:`~rotorstab.errors.AccuracyWarning` when the step-doubling estimate of the study's batched
    monodromies exceeds the monodromy's tolerance, or failed (NaN)."""
    from rotorstab.analysis.monodromy import STEP_TOLERANCE

    if not step_error <= STEP_TOLERANCE:
        import warnings

        warnings.warn(f"limit-cycle study: step-doubling error of the batched monodromy {step_error:.2g} "
                      f"(tolerance {STEP_TOLERANCE:g}); the growth rates may be inaccurate", AccuracyWarning,
                      stacklevel=3)


def _cycle(rotor_speed, c, w) -> dict:
    return {"rotor_speed_rpm": float(rad_per_s_to_rpm(rotor_speed[c.column])),
            "amplitude_deg": float(np.degrees(c.amplitude)), "amplitude_rad": c.amplitude,
            "kind": {True: "stable", False: "unstable", None: "unknown"}[c.stable],
            "slope_per_s_per_rad": c.slope if np.isfinite(c.slope) else None,
            "lag_frequency_hz": float(w / (2 * np.pi)) if np.isfinite(w) else None}


class _Continuation:
    """Dissimilar blades: the blade amplitude ratios ρ and per-blade frequencies ω of the critical Floquet
    mode, followed continuously in A from the small-amplitude mode at each speed.

    At each amplitude of the (increasing) axis the fixed point (ρ, ω) ← mode of the describing-function
    system at (ρA, ω) is iterated from the previous amplitude's solution (ρ under-relaxed, up to
    ``iterations`` passes); σ(A) is then the growth of that system. Following one branch of fixed points
    (rather than solving each crossing from the small-amplitude ρ) keeps the crossings' kinds alternating
    along A, and picks the pattern a motion growing from a small disturbance takes (e.g. friction
    dampers that stay stuck while the blade without a damper moves)."""

    def __init__(self, engine, amplitudes, rotor_speed, iterations):
        self.engine, self.amplitudes, self.rotor_speed = engine, amplitudes, rotor_speed
        self.iterations = max(1, int(iterations))
        m, n_b = rotor_speed.size, len(engine.laws)
        rho, omega = engine.critical_modes(rotor_speed)
        rho, omega = _fill(rho, 1.0), _fill(omega, rotor_speed[:, None])
        self.start = (rho, omega)
        self.rho = np.empty((amplitudes.size, m, n_b))
        self.omega = np.empty((amplitudes.size, m, n_b))
        self.change = 0.0
        growth = np.empty((amplitudes.size, m))
        for k, a in enumerate(amplitudes):
            g, rho, omega, _, dw = self._fixed_point(np.full(m, a), rotor_speed, rho, omega)
            self.rho[k], self.omega[k], growth[k] = rho, omega, g
            self.change = max(self.change, dw)
        self.growth = growth
        main = np.argmax(self.rho, axis=2)
        self.lag_frequency = np.take_along_axis(self.omega, main[..., None], axis=2)[..., 0]

    def _fixed_point(self, amplitude, speed, rho, omega):
        d_rho = d_omega = 0.0
        for _ in range(self.iterations):
            new_rho, new_omega = self.engine.critical_modes(speed, amplitude, omega, rho)
            new_rho, new_omega = _fill(new_rho, rho), _fill(new_omega, omega)
            d_rho = float(np.max(np.abs(new_rho - rho)))
            d_omega = float(np.max(np.abs(new_omega - omega) / omega))
            # under-relaxed: the plain map ρ → ρ(ρ) can alternate (small ratios soften a bleed damper, …)
            rho = rho + RATIO_RELAXATION * (new_rho - rho)
            omega = new_omega
            if d_rho < RATIO_TOLERANCE and d_omega < RATIO_TOLERANCE:
                break
        g = self.engine.growth(speed, amplitude, omega, rho).max_real_part
        return g, rho, omega, d_rho, d_omega

    def _state_below(self, amplitude, column):
        k = np.clip(np.searchsorted(self.amplitudes, amplitude) - 1, 0, self.amplitudes.size - 1)
        return self.rho[k, column], self.omega[k, column]

    def solve(self, amplitude, column):
        """σ, ρ, ω and the last changes of ρ and ω at (A, column), continued from the grid point below A."""
        rho, omega = self._state_below(amplitude, column)
        return self._fixed_point(amplitude, self.rotor_speed[column], rho, omega)

    def bridge(self, crossing, steps: int = 8, iterations: int = 6):
        """A crossing across a jump of the ratio branch (a fold: e.g. a friction blade that breaks away
        from sticking), or None when there is no jump. The fixed points between the two sides are
        followed with the ratio ρ_j of the blade that jumps most as the parameter (p geometric from the
        lower to the upper side; A solved for R_j(A) = p by secant in log A, the other ratios relaxed),
        and σ = 0 is found on that connecting branch. Returns (A, ρ, ω), or None when there is no jump or
        the connecting branch gives no consistent crossing (|σ| at the result above ``BRIDGE_TOLERANCE``
        times the σ across the jump, or a ratio above 1: the blade taken as the reference is no longer
        the one that moves most); the grid's crossing then stands."""
        k = int(np.clip(np.searchsorted(self.amplitudes, crossing.amplitude) - 1, 0, self.amplitudes.size - 2))
        col = crossing.column
        lo, hi = self.rho[k, col], self.rho[k + 1, col]
        jump = np.abs(np.log(np.maximum(hi, 1e-12)) - np.log(np.maximum(lo, 1e-12)))
        if not np.max(jump) > np.log(BRIDGE_JUMP):
            return None
        j = int(np.argmax(jump))
        speed = self.rotor_speed[col:col + 1]
        state = {"rho": lo.copy(), "omega": self.omega[k, col].copy(), "A": float(self.amplitudes[k])}

        def point(p):
            rho, omega, A = state["rho"].copy(), state["omega"].copy(), state["A"]
            rho[j] = p
            x0, f0 = None, None
            x = np.log(A)
            sigma = np.nan
            for _ in range(iterations):
                r, w, g = self.engine.critical_modes(speed, np.array([np.exp(x)]), omega[None], rho[None],
                                                     with_growth=True)
                r, w = _fill(r[0], rho), _fill(w[0], omega)
                r = r / r[np.argmax(rho)]
                f, sigma = np.log(r[j]) - np.log(p), float(g[0])
                others = np.arange(rho.size) != j
                rho[others] = rho[others] + RATIO_RELAXATION * (r[others] - rho[others])
                omega = w
                if abs(f) < 1e-4:
                    break
                step = -f if f0 is None or f == f0 else -f * (x - x0) / (f - f0)   # R_j ∝ A at first
                x0, f0 = x, f
                x = x + float(np.clip(step, -0.5, 0.5))
            state.update(rho=rho, omega=omega, A=float(np.exp(x)))
            return sigma, float(np.exp(x)), rho.copy(), omega.copy()

        ps = np.geomspace(max(lo[j], 1e-6), max(hi[j], 1e-6), steps)
        previous = point(ps[0]) + (ps[0],)
        for p in ps[1:]:
            current = point(p) + (p,)
            if np.sign(previous[0]) != np.sign(current[0]) and np.isfinite(previous[0] * current[0]):
                a, b = previous, current
                for _ in range(iterations):              # regula falsi in log p
                    la, lb = np.log(a[4]), np.log(b[4])
                    lp = lb - b[0] * (lb - la) / (b[0] - a[0])
                    state.update(rho=a[2].copy(), omega=a[3].copy(), A=a[1])
                    trial = point(np.exp(lp)) + (np.exp(lp),)
                    if np.sign(trial[0]) == np.sign(a[0]):
                        a = trial
                    else:
                        b = trial
                best = a if abs(a[0]) <= abs(b[0]) else b
                jump = max(abs(previous[0]), abs(current[0]))
                if not (abs(best[0]) <= BRIDGE_TOLERANCE * jump and np.max(best[2]) <= 1.0 + RATIO_TOLERANCE):
                    # σ did not reach 0 on the connecting branch, or another blade outgrew the reference one:
                    # not a fold of one pattern (e.g. a switch of the critical mode); keep the grid's crossing
                    return None
                return best[1], best[2], best[3]
            previous = current
        return None

    def evaluate(self, amplitude, column):
        """σ at (A, column) (the crossing refinement)."""
        rho, omega = self._state_below(amplitude, column)
        return self._fixed_point(amplitude, self.rotor_speed[column], rho, omega)[0]


def _fill(values, fallback):
    """``values`` with non-finite entries replaced by ``fallback`` (broadcast)."""
    return np.where(np.isfinite(values), values, np.broadcast_to(fallback, values.shape))


class _Engine:
    """The family of describing-function systems of one rotor (through the model protocol), and
    the frequency passes.

    The family's parameters are *increments* over the rotor's linear (small-amplitude) system:
    per blade, Δk = k_eq(A, ω) − k_0 on the model's :attr:`~rotorstab.models.protocol.RotorModel.damper_stiffness_field`
    and Δc = c_eq(A, ω) − c_0 on ``lag_damper``, so θ = 0 is today's linear system exactly (a
    linear damper, or a relief valve that never opens, gives Δ = 0). The multiblade family (identical
    blades) varies the blade fields through ``with_all_blades``; the rotating-frame family adds
    Δk, Δc to the lag diagonal of the model's own rotating system
    (:meth:`~rotorstab.analysis.limit_cycles.AffineFamily.diagonal`), so a model whose matrices
    depend on a trim is not re-trimmed (the damper acts on the motion about the trim).
    """

    def __init__(self, model, laws, method):
        self.model, self.laws, self.method = model, laws, method
        self.params = model.parameters
        self.step_error = 0.0
        n = model.blade_count
        field_name = model.damper_stiffness_field
        self.damping_0 = [float(v) for v in model.blade_values("lag_damper")]
        if method == "mbc":
            if not model.identical_blades:
                raise InputError("--method", "mbc needs identical blades; use floquet")
            s0 = float(model.blade_values(field_name)[0])
            c0 = self.damping_0[0]

            def system_for(theta):
                return model.with_all_blades(**{field_name: s0 + float(theta[0]),
                                                "lag_damper": c0 + float(theta[1])}).mbc_system()

            self.family = AffineFamily(system_for, 2)
        else:
            system = model.rotating_system()
            lag = [system.coordinates.index(model.blade_coordinates(i)["lag"]) for i in range(n)]
            self.family = AffineFamily.diagonal(system, stiffness=lag, damping=lag)
            self.shared = None
            if n >= 3:
                shared, law = _shared(model, laws)
                if shared.has_mbc and not shared.requires_floquet:
                    self.shared = _Engine(shared, [law] * n, "mbc")

    def theta(self, amplitude, frequency, ratios=None):
        """Per-blade increments (Δk, Δc) of the describing function over the small-amplitude values;
        blade i at amplitude ``amplitude · ratios[:, i]`` when ``ratios`` (B, N) is given."""
        n = len(self.laws)
        if amplitude is None:
            return None, [0.0] * n, [0.0] * n
        ks, cs = [], []
        cache = {}
        for i, ((law, _), c0) in enumerate(zip(self.laws, self.damping_0)):
            a = amplitude if ratios is None else amplitude * ratios[:, i]
            w = frequency
            if np.ndim(frequency) == 2:                      # (B, N): each blade its own frequency
                w = frequency[:, i]
            key = id(law) if ratios is None and np.ndim(frequency) < 2 else (id(law), i)
            if key not in cache:
                cache[key] = law.describing(a, w)
            k, c = cache[key]
            ks.append(k - law.stiffness_0)
            cs.append(c - c0)
        return amplitude.size, ks, cs

    def mode_ratios(self, rotor_speed, amplitude=None, frequency=None, ratios=None):
        """ρ (m, N): each blade's lag amplitude in the critical (largest-|μ|) Floquet mode, relative to
        the largest; the RMS of the periodic part |Φ(t) v e^{−η t}| over one revolution. At the
        describing-function system of (amplitude, frequency, ratios) per item, or the small-amplitude
        system (``amplitude`` None)."""
        return self.critical_modes(rotor_speed, amplitude, frequency, ratios)[0]

    def critical_modes(self, rotor_speed, amplitude=None, frequency=None, ratios=None, with_growth=False):
        """(ρ, ω), both (m, N), of the critical (largest-|μ|) Floquet mode of each item: ρ_i blade i's
        lag amplitude relative to the largest (RMS over a revolution of the periodic part
        p_i(t) = (Φ(t) v)_i e^{−η t}, η = ln μ / T), ω_i blade i's rotating-frame lag frequency, the
        dominant harmonic |Im η + kΩ| of p_i(t) (largest Fourier coefficient). At the
        describing-function system of (amplitude, frequency, ratios) per item, or the small-amplitude
        system (``amplitude`` None). The frequency is the blade's own motion, so it does not depend on a
        reference (a friction damper's small-amplitude value c + F/v_ε would make any reference rotor
        meaningless)."""
        lag = np.array([kind_index[1] for kind_index in self.family.increments[len(self.laws):]])
        rotor_speed = np.atleast_1d(np.asarray(rotor_speed, dtype=float))
        m, n_b = rotor_speed.size, len(self.laws)
        rho = np.full((m, n_b), np.nan)
        omega = np.full((m, n_b), np.nan)
        sigma = np.full(m, np.nan)
        if amplitude is None:
            theta = np.zeros((m, self.family.size))
        else:
            _, ks, cs = self.theta(np.atleast_1d(amplitude), frequency, ratios)
            theta = np.column_stack([np.broadcast_to(k, m) for k in ks] + [np.broadcast_to(c, m) for c in cs])
        # one batched monodromy (no step doubling: the growth of the chosen system is checked), the lag
        # rows sampled at every step
        phi, _, sampled = self.family.monodromies(rotor_speed, theta, rows=lag, check_every=None)
        for items, samples in sampled:                                          # (L, S, N, 2n) per step count
            ok = np.all(np.isfinite(phi[items]), axis=(1, 2)) & np.all(np.isfinite(samples), axis=(1, 2, 3))
            items, samples = items[ok], samples[ok]
            if items.size == 0:
                continue
            mu, vectors = np.linalg.eig(phi[items])
            pick = np.argmax(np.abs(mu), axis=1)
            top = mu[np.arange(items.size), pick]
            good = np.isfinite(top) & (np.abs(top) > 0)
            items, samples, top = items[good], samples[good], top[good]
            v = vectors[np.flatnonzero(good), :, pick[good]]                    # (L, 2n)
            count = samples.shape[1]
            period = 2.0 * np.pi / rotor_speed[items]
            eta = np.log(top + 0j) / period
            t = np.arange(count)[None, :] / count * period[:, None]              # (L, S)
            p = (samples @ v[:, None, :, None])[..., 0] * np.exp(-eta[:, None] * t)[..., None]   # (L, S, N)
            amp = np.sqrt(np.mean(np.abs(p) ** 2, axis=1))
            rho[items] = amp / np.max(amp, axis=1, keepdims=True)
            harmonic = np.fft.fftfreq(count, 1.0 / count)                      # k of each coefficient
            k = harmonic[np.argmax(np.abs(np.fft.fft(p, axis=1)), axis=1)]      # (L, N)
            omega[items] = np.abs(eta.imag[:, None] + k * rotor_speed[items, None])
            sigma[items] = eta.real
        if with_growth:
            return rho, omega, sigma
        return rho, omega

    def growth(self, rotor_speed, amplitude, frequency, ratios=None):
        size, ks, cs = self.theta(amplitude, frequency, ratios)
        count = rotor_speed.size
        if self.method == "mbc":
            theta = np.column_stack([np.broadcast_to(ks[0], count), np.broadcast_to(cs[0], count)])
        else:
            theta = np.column_stack([np.broadcast_to(k, count) for k in ks] + [np.broadcast_to(c, count) for c in cs])
        g = self.family.growth(rotor_speed, theta)
        self.step_error = worst_error(self.step_error, g.step_error)
        return g

    def rotating_frequency(self, rotor_speed, least, reference):
        """Rotating-frame lag frequency of the least-damped mode, rad/s."""
        if self.method == "mbc":
            return np.abs(rotor_speed - np.abs(least.imag))
        # Floquet: candidates ±Im η + kΩ; the one nearest the reference.
        im = np.abs(least.imag)
        k = np.round((reference - im) / rotor_speed)
        up = np.abs(im + k * rotor_speed)
        k2 = np.round((reference + im) / rotor_speed)
        down = np.abs(-im + k2 * rotor_speed)
        return np.where(np.abs(up - reference) <= np.abs(down - reference), up, down)

    def reference_frequency(self, rotor_speed, small):
        if self.method == "mbc":
            return self.rotating_frequency(rotor_speed, small.least_damped, None)
        if self.shared is not None:
            g = self.shared.growth(rotor_speed, None, None)
            return self.shared.rotating_frequency(rotor_speed, g.least_damped, None)
        return np.maximum(_rotating_lag_reference(self.model, self.laws, rotor_speed), 1e-6 * rotor_speed)

    def harmonic_balance(self, amplitude, rotor_speed, reference, passes, ratios=None):
        """σ and ω after ``passes`` frequency passes; also the last relative change of ω (max)."""
        omega = np.asarray(reference, dtype=float).copy()
        change = 0.0
        g = None
        for k in range(max(1, passes)):
            g = self.growth(rotor_speed, amplitude, omega, ratios)
            new = self.rotating_frequency(rotor_speed, g.least_damped, omega)
            new = np.where(np.isfinite(new) & (new > 0), new, omega)
            if k == max(1, passes) - 1:
                change = float(np.nanmax(np.abs(new - omega) / omega)) if omega.size else 0.0
                break
            omega = new
        return g.max_real_part, omega, change


def _same_laws(laws) -> bool:
    """True when every blade has the same law (the cyclic-mode amplitude is common to all blades)."""
    return all(law == laws[0][0] for law, _ in laws)


def _fixed_point_ratios(engine, crossings, rotor_speed, reference, passes, refine, ratios, w_at, iterations,
                        tolerance):
    """Iterate each crossing's blade amplitude ratios to a fixed point: ρ ← ρ of the describing-function
    system at (ρA, ω); A ← the crossing of σ(A; ρ) near the previous A (local geometric bracket
    0.6A…1.6A, same kind). Returns the crossings, frequencies, ratios and the last max |Δρ|."""
    amp = np.array([c.amplitude for c in crossings])
    col = np.array([c.column for c in crossings])
    change = 0.0
    for _ in range(max(0, iterations)):
        new = engine.mode_ratios(rotor_speed[col], amp, w_at, ratios)
        new = np.where(np.isfinite(new), new, ratios)
        change = float(np.max(np.abs(new - ratios)))
        # under-relaxed: the plain map ρ → ρ(ρ) can alternate (small ratios soften a bleed damper,
        # which raises the ratios, …); the mean of two passes converges where the map's slope is > −3
        ratios = ratios + RATIO_RELAXATION * (new - ratios)
        if change < RATIO_TOLERANCE:
            break
        crossings, amp, w_at = _relocate(engine, crossings, amp, rotor_speed, reference, passes, ratios, col, 0,
                                         tolerance)
    if iterations > 0:
        # the iterations move each crossing on its local grid (interpolated); the converged one is refined
        crossings, amp, w_at = _relocate(engine, crossings, amp, rotor_speed, reference, passes, ratios, col,
                                         refine, tolerance)
    return crossings, w_at, ratios, change


def _relocate(engine, crossings, amp, rotor_speed, reference, passes, ratios, col, refine, tolerance):
    """Each crossing re-found on a local geometric bracket 0.6A…1.6A of σ(A; ρ) (same kind, nearest to A),
    refined by ``refine`` regula-falsi passes (0: interpolated on the bracket's 11 points).
    Returns the crossings, their amplitudes and frequencies."""
    from rotorstab.analysis.limit_cycles import LimitCycle

    local = np.geomspace(0.6, 1.6, 11)
    grid_a = amp[None, :] * local[:, None]                                  # (11, k)
    g, _, _ = engine.harmonic_balance(grid_a.ravel(), np.tile(rotor_speed[col], local.size),
                                      np.tile(reference[col], local.size), passes,
                                      np.tile(ratios, (local.size, 1)))
    g = g.reshape(local.size, amp.size)
    updated = []
    for k, c in enumerate(crossings):
        def evaluate(a, _, k=k):
            return engine.harmonic_balance(a, rotor_speed[col[k]] + 0 * a, reference[col[k]] + 0 * a, passes,
                                           np.tile(ratios[k], (a.size, 1)))[0]

        found = [f for f in find_limit_cycles(grid_a[:, k], g[:, k][:, None], evaluate, refine, tolerance)
                 if f.stable == c.stable]
        if found:
            best = min(found, key=lambda f: abs(np.log(f.amplitude / c.amplitude)))
            c = LimitCycle(c.column, best.amplitude, best.stable, best.slope, best.bracket)
        updated.append(c)
    amp = np.array([c.amplitude for c in updated])
    _, w_at, _ = engine.harmonic_balance(amp, rotor_speed[col], reference[col], passes, ratios)
    return updated, amp, w_at


def _rotating_lag_reference(model, laws, rotor_speed):
    """Rotating lag frequency of the uncoupled blade (rad/s): the model's ``"lag rotating"`` line, or
    its parameters' ``rotating_lag_frequency``, or the mean simple blade (N = 2 fallback)."""
    lines = getattr(model, "uncoupled_frequencies", None)
    if lines is not None:
        table = lines(rotor_speed)
        if "lag rotating" in table:
            return table["lag rotating"]
    rotating = getattr(model.parameters, "rotating_lag_frequency", None)
    if rotating is not None:
        return np.asarray(rotating(rotor_speed), dtype=float)
    return _mean_lag_reference(model.parameters, laws, rotor_speed)


def _clear(params):
    """Field changes that drop the nonlinear law (the family carries it through θ)."""
    return {"damper": None} if "damper" in params.blades[0].__dataclass_fields__ else {}


def _shared(model, laws):
    """Identical-blade rotor with the mean blade and the mean small-amplitude damper, linear
    (the reference frequencies of the Floquet passes), and its (law, base spring)."""
    import dataclasses

    from rotorstab.models.dampers import LinearDamper

    blades = model.parameters.blades
    k = float(np.mean([base + law.stiffness_0 for law, base in laws]))
    c = float(np.mean([law.damping_0 for law, _ in laws]))
    mean = {}
    for f in dataclasses.fields(blades[0]):
        values = [getattr(b, f.name) for b in blades]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            mean[f.name] = float(np.mean(values))
    mean.update(lag_spring=k, lag_damper=c, **_clear(model.parameters))
    return model.with_all_blades(**mean), (LinearDamper(c), k)


def mode_initial_state(model, rotor_speed: float, amplitude: float,
                       lag_frequency: Optional[float] = None) -> np.ndarray:
    """Rotating-frame state (hub, lags, rates) of the least-damped mode of the describing-function
    system at lag amplitude A (identical blades, N ≥ 3), scaled to that amplitude.

    The MBC eigenvector v (z = Re v e^{λt}) is taken to the rotating frame by q = T(ψ)z,
    q̇ = T ż + Ω T′(ψ) z at ψ = 0, and scaled so that the cyclic lag amplitude
    √((|v_cos|² + |v_sin|²)/2) equals A (the blade amplitude of a circular whirl).
    For starting simulations just above or below an unstable limit cycle.
    """
    from rotorstab.study import as_model

    model = as_model(model)
    laws = _laws(model.parameters)
    engine = _Engine(model, laws, "mbc")
    W = np.array([float(rotor_speed_value(rotor_speed, "rotor_speed"))])
    if lag_frequency is None:
        small = engine.growth(W, None, None)
        ref = engine.reference_frequency(W, small)
        _, omega, _ = engine.harmonic_balance(np.array([amplitude]), W, ref, 3)
    else:
        omega = np.array([lag_frequency])
    _, ks, cs = engine.theta(np.array([amplitude]), omega)
    theta = np.array([[np.ravel(ks[0])[0], np.ravel(cs[0])[0]]])
    A = engine.family.state_matrices(W, theta)[0]
    values, vectors = np.linalg.eig(A)
    mag = np.abs(values)
    key = np.where(mag > 1e-6 * mag.max(), values.real, -np.inf) + np.where(values.imag >= 0, 0, -1e-9)
    j = int(np.argmax(key))
    lam, v = values[j], vectors[:, j]
    system = engine.family.base
    n = system.n_dof
    names = system.coordinates
    c, s = names.index("lag_cos_1"), names.index("lag_sin_1")
    v = v * (amplitude / np.sqrt((abs(v[c]) ** 2 + abs(v[s]) ** 2) / 2))
    z, zd = v[:n].real, (lam * v[:n]).real
    transform = model.rotating_system().fixed_frame
    h = 1e-6
    T0 = transform(np.array([0.0]))[0]
    dT = (transform(np.array([h]))[0] - transform(np.array([-h]))[0]) / (2 * h)
    return np.concatenate([T0 @ z, T0 @ zd + rotor_speed * dT @ z])
