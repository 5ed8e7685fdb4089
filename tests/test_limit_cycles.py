"""Amplitude-dependent stability on plain systems: crossings, batched families, a 1-DOF closed form."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from rotorstab.analysis.limit_cycles import AffineFamily, find_limit_cycles
from rotorstab.analysis.system import LinearPeriodicSystem


@settings(max_examples=40, deadline=None)
@given(r1=st.floats(0.5, 4.0), gap=st.floats(0.9, 4.0))
def test_crossings_of_a_known_sigma(r1, gap):
    """σ(A) = (A − r1)(r2 − A): unstable cycle at r1 (σ rises), stable at r2 (σ falls); the roots are
    more than two grid steps apart (two roots inside one step are invisible to any grid)."""
    r2 = r1 + gap
    f = lambda a, col: (a - r1) * (r2 - a)
    A = np.linspace(0.1, 9.0, 23)
    cycles = find_limit_cycles(A, f(A, 0)[:, None], f, iterations=8)
    assert [c.stable for c in cycles] == [False, True]
    assert cycles[0].amplitude == pytest.approx(r1, rel=1e-9)
    assert cycles[1].amplitude == pytest.approx(r2, rel=1e-9)


def test_nan_never_becomes_a_verdict():
    A = np.linspace(1, 5, 5)
    g = np.array([1.0, np.nan, -1.0, -1.0, 1.0])[:, None]
    cycles = find_limit_cycles(A, g)
    assert [(c.bracket, c.stable) for c in cycles] == [((4.0, 5.0), False)]


def _hammond_family(params, mbc):
    from dataclasses import replace

    from rotorstab.models.simple import SimpleModel

    n = params.blade_count
    if mbc:
        return AffineFamily(lambda t: SimpleModel(params.with_all_blades(lag_spring=t[0], lag_damper=t[1])).mbc_system(), 2)
    return AffineFamily(lambda t: SimpleModel(replace(params, blades=tuple(
        replace(b, lag_spring=t[i], lag_damper=t[n + i]) for i, b in enumerate(params.blades)))).rotating_system(), 2 * n)


def test_batched_floquet_family_matches_the_monodromy_of_each_variant(hammond):
    """Per-blade coefficients in one batch against the project's monodromy on each variant built directly."""
    from dataclasses import replace

    from rotorstab.analysis.eigen import max_significant_real_part
    from rotorstab.analysis.monodromy import monodromy
    from rotorstab.models.simple import SimpleModel

    fam = _hammond_family(hammond, mbc=False)
    rng = np.random.default_rng(3)
    speeds = np.array([18.0, 26.0, 26.0, 33.0])
    theta = np.column_stack([rng.uniform(0, 2e4, (4, 4)), rng.uniform(0, 6e3, (4, 4))])
    theta[1, 4] = 0.0                                            # a damper out
    got = fam.growth(speeds, theta)
    assert got.step_error < 1e-9
    for b in range(4):
        variant = replace(hammond, blades=tuple(replace(bl, lag_spring=theta[b, i], lag_damper=theta[b, 4 + i])
                                                for i, bl in enumerate(hammond.blades)))
        ref = monodromy(SimpleModel(variant).rotating_system(), speeds[b:b + 1]).characteristic_exponents
        assert got.max_real_part[b] == pytest.approx(max_significant_real_part(ref)[0], abs=1e-9)


def test_batched_mbc_family_matches_direct_eigenvalues(hammond):
    from rotorstab.models.simple import SimpleModel

    fam = _hammond_family(hammond, mbc=True)
    speeds = np.array([15.0, 25.0, 40.0])
    theta = np.array([[0.0, 500.0], [3e4, 4000.0], [1e3, 9000.0]])
    got = fam.growth(speeds, theta)
    for b in range(3):
        sys = SimpleModel(hammond.with_all_blades(lag_spring=theta[b, 0], lag_damper=theta[b, 1])).mbc_system()
        lam = np.linalg.eigvals(sys.state_matrix(speeds[b:b + 1], np.zeros(1))[0, 0])
        assert got.max_real_part[b] == pytest.approx(lam.real.max(), abs=1e-9)


def test_non_affine_family_is_refused():
    def sys_for(theta):
        def poly(psi):
            one = np.ones((np.atleast_1d(psi).size, 1, 1))
            return one, np.stack([theta[0] ** 2 * one]), np.stack([one])
        return LinearPeriodicSystem.from_polynomial(("q",), poly, time_invariant=True)

    with pytest.raises(ValueError, match="not affine"):
        AffineFamily(sys_for, 1)


def test_one_dof_friction_limit_cycle_closed_form_and_simulation():
    """q̈ − c_n q̇ + ω₀² q + F tanh(q̇/v_ε) = 0 (negative damping held by friction).

    The DF cycle is where 4F/(πAω₀) = c_n: A* = 4F/(π c_n ω₀). Friction's c_eq falls with A, so
    σ rises through zero: an unstable cycle (smaller motions stick, larger ones grow). Checked
    against the closed form and against a time simulation started 15 % below and above it.
    """
    from rotorstab.models.dampers import FrictionDamper

    w0, cn, F = 3.0, 0.2, 0.05
    law = FrictionDamper(friction_moment=F, regularisation_rate=1e-5)

    def sys_for(theta):
        def poly(psi):
            one = np.ones((np.atleast_1d(psi).size, 1, 1))
            return one, np.stack([(theta[0] - cn) * one]), np.stack([w0 ** 2 * one])
        return LinearPeriodicSystem.from_polynomial(("q",), poly, time_invariant=True)

    fam = AffineFamily(sys_for, 1)
    A = np.geomspace(0.01, 1.0, 30)

    def sigma(a, col):
        return fam.growth(np.ones(a.size), law.describing(a, w0)[1][:, None]).max_real_part

    cycles = find_limit_cycles(A, sigma(A, 0)[:, None], sigma, iterations=6)
    assert len(cycles) == 1 and cycles[0].stable is False
    closed = 4 * F / (np.pi * cn * w0)
    assert cycles[0].amplitude == pytest.approx(closed, rel=2e-3)   # frequency shift √(ω₀² − σ²) ≈ 0

    def rhs(t, x):
        return [x[1], cn * x[1] - w0 ** 2 * x[0] - float(law.moment(0.0, x[1]))]

    ends = []
    for f in (0.85, 1.15):
        sol = solve_ivp(rhs, (0, 60), [f * closed, 0.0], method="LSODA", rtol=1e-8, atol=1e-10, max_step=0.05)
        ends.append(np.max(np.abs(sol.y[0][sol.t > 50])))
    assert ends[0] < 0.5 * closed and ends[1] > 2 * closed


@pytest.mark.parametrize("policy", ["numba", "numpy"])
def test_family_monodromies_and_samples_match_the_monodromy_of_each_variant(hammond, policy):
    """The batched monodromy of a diagonal family (springs and dampers added on the lag diagonal, the
    limit-cycle study's family) with the lag rows sampled at every step, against the project's monodromy
    of each variant built as a rotor of its own (the blades' lag_spring and lag_damper changed), with the
    same step count: Φ(2π) and Φ(ψ_j)[lag] to round-off, under both kernels."""
    from dataclasses import replace

    from rotorstab.analysis import kernels
    from rotorstab.analysis.monodromy import monodromy
    from rotorstab.models.simple import SimpleModel

    params = hammond.with_blade(0, lag_damper=0.0)
    model = SimpleModel(params)
    system = model.rotating_system()
    lag = [system.coordinates.index(model.blade_coordinates(i)["lag"]) for i in range(4)]
    fam = AffineFamily.diagonal(system, stiffness=lag, damping=lag)
    rng = np.random.default_rng(7)
    speeds = np.array([12.0, 20.0, 20.0, 27.0, 36.0, 41.0])
    theta = np.column_stack([rng.uniform(0, 3e4, (6, 4)), rng.uniform(0, 4e3, (6, 4))])
    theta[2] = 0.0                                               # the base system itself
    kernels.set_policy(policy)
    try:
        phi, error, sampled = fam.monodromies(speeds, theta, rows=lag, check_every=None)
    finally:
        kernels.set_policy(None)
    assert np.isnan(error)
    assert sorted(np.concatenate([items for items, _ in sampled]).tolist()) == list(range(6))
    for items, samples in sampled:
        for item, got in zip(items, samples):
            variant = replace(params, blades=tuple(
                replace(bl, lag_spring=bl.lag_spring + theta[item, i], lag_damper=bl.lag_damper + theta[item, 4 + i])
                for i, bl in enumerate(params.blades)))
            ref = monodromy(SimpleModel(variant).rotating_system(), speeds[item:item + 1], steps=got.shape[0],
                            samples=True, check=False, use_symmetry=False, _warn=False)
            scale = np.abs(ref.monodromy[0]).max()
            assert np.abs(phi[item] - ref.monodromy[0]).max() < 1e-11 * scale
            assert np.abs(got - ref.samples[0][:, lag]).max() < 1e-11 * np.abs(ref.samples[0]).max()


def test_family_samples_in_chunks_are_the_samples_at_once(hammond, monkeypatch):
    """The kernel samples all of Φ(ψ_j); the family integrates its variants in chunks of SAMPLE_MEMORY bytes of
    samples and keeps only the rows asked for. One variant per chunk gives what one chunk for all gives."""
    from rotorstab.models.simple import SimpleModel

    model = SimpleModel(hammond.with_blade(0, lag_damper=0.0))
    system = model.rotating_system()
    lag = [system.coordinates.index(model.blade_coordinates(i)["lag"]) for i in range(4)]
    fam = AffineFamily.diagonal(system, stiffness=lag, damping=lag)
    rng = np.random.default_rng(11)
    speeds = rng.uniform(15.0, 40.0, 7)
    theta = np.column_stack([rng.uniform(0, 3e4, (7, 4)), rng.uniform(0, 4e3, (7, 4))])
    phi, _, sampled = fam.monodromies(speeds, theta, rows=lag, check_every=None)
    monkeypatch.setattr(AffineFamily, "SAMPLE_MEMORY", 1)
    phi_1, _, sampled_1 = fam.monodromies(speeds, theta, rows=lag, check_every=None)
    np.testing.assert_allclose(phi_1, phi, rtol=0, atol=1e-13 * np.abs(phi).max())
    assert [items.tolist() for items, _ in sampled_1] == [items.tolist() for items, _ in sampled]
    for (_, got), (_, ref) in zip(sampled_1, sampled):
        assert got.shape == ref.shape and got.shape[2] == 4
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-13 * np.abs(ref).max())
