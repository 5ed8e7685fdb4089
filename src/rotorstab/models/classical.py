"""Classical ground-resonance results (thesis ch. 2; Coleman & Feingold 1958; Deutsch 1946).

These closed forms are the engineer's first estimates; the tests check them
against the eigenanalysis of the full model in the limits where they hold.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np


if TYPE_CHECKING:  # annotations only: the model imports this module, not the other way round
    from rotorstab.models.simple import SimpleModelParameters


def _direction(params: SimpleModelParameters, direction: str):
    if direction not in ("x", "y"):
        raise ValueError(f"direction must be 'x' or 'y', got {direction!r}")
    return (getattr(params, f"hub_mass_{direction}"), getattr(params, f"hub_stiffness_{direction}"),
            getattr(params, f"hub_damping_{direction}"))


def coleman_critical_speed(params: SimpleModelParameters, direction: str = "x") -> float:
    """Coleman's critical whirl speed of a hinged rotor on an elastic pylon, rad/s.

    Thesis eq. 2.2 (Coleman 1942)::

        ω² = (k/M) / (1 + μ b / (2a)),   μ = N m_b / M,   M = m_hub + N m_b

    with a the hinge offset and b = S_b/m_b the hinge-to-blade-CG distance.

    Examples
    --------
    >>> from rotorstab.io.deck import load_example
    >>> p = load_example("hammond").parameters
    >>> round(coleman_critical_speed(p, "x") * 60 / (2 * math.pi), 1)
    104.8
    """
    hub_mass, stiffness, _ = _direction(params, direction)
    blade = params.blades[0]
    total = hub_mass + params.rotor_mass
    mu = params.rotor_mass / total
    if params.hinge_offset <= 0:
        return 0.0
    b = blade.first_moment / blade.mass
    return math.sqrt(stiffness / total / (1.0 + mu * b / (2.0 * params.hinge_offset)))


def lag_frequency_ratio(params: SimpleModelParameters, rotor_speed: float) -> float:
    """ν = ω_ζ/Ω with ν² = e S_b/I_b + k/(I_b Ω²) (rotating lag frequency ratio)."""
    blade = params.blades[0]
    return math.sqrt(params.hinge_offset * blade.first_moment / blade.lag_inertia
                     + blade.lag_spring / (blade.lag_inertia * rotor_speed ** 2))


def coalescence_speed(params: SimpleModelParameters, direction: str = "x") -> float:
    """Rotor speed where the regressing lag line Ω(1 − ν) meets the hub frequency ω_s, rad/s.

    Returns NaN when the lines do not meet (ν ≥ 1 at all speeds, or a free hub).
    """
    hub_mass, stiffness, _ = _direction(params, direction)
    omega_s = math.sqrt(stiffness / (hub_mass + params.rotor_mass))
    if omega_s <= 0.0:
        return float("nan")         # a free hub: no support frequency to coalesce with
    f = lambda w: w * (1.0 - lag_frequency_ratio(params, w)) - omega_s
    hi = omega_s
    for _ in range(60):
        hi *= 2.0
        if f(hi) > 0:
            from rotorstab.analysis.scipy_parts import brentq

            return float(brentq(f, 1e-9 * omega_s + 1e-12, hi)) if f(1e-9 * omega_s + 1e-12) < 0 else float("nan")
    return float("nan")


def deutsch_min_lag_damping(params: SimpleModelParameters, direction: str = "x") -> float:
    """Deutsch's minimum lag damper for one support direction, N·m·s/rad.

    Light-damping criterion (Deutsch 1946; reference-cases.md)::

        c_ζ,min = (N/4) · ((1 − ν)/ν) · S_b² ω_s² / c_s

    with ω_s² = k_s/(m_s + N m_b), c_s the hub damper in that direction and ν
    evaluated at the coalescence speed Ω(1 − ν) = ω_s. It holds for a hub that
    moves in that direction only; an isotropic hub needs about twice as much.

    Examples
    --------
    >>> from rotorstab.io.deck import load_example
    >>> p = load_example("hammond").parameters
    >>> round(deutsch_min_lag_damping(p, "x"))
    606
    """
    hub_mass, stiffness, damping = _direction(params, direction)
    if damping <= 0:
        return float("inf")
    blade = params.blades[0]
    omega_s_sq = stiffness / (hub_mass + params.rotor_mass)
    speed = coalescence_speed(params, direction)
    if not np.isfinite(speed):
        return 0.0
    nu = lag_frequency_ratio(params, speed)
    if nu <= 0.0:
        return float("inf")         # no lag restoring moment at all (e = 0, k = 0)
    return params.blade_count / 4.0 * (1.0 - nu) / nu * blade.first_moment ** 2 * omega_s_sq / damping
