"""Limit cycles of the rotor: linear limit, MBC vs Floquet, per-blade dampers, prediction vs simulation, CLI."""

import json
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
import xarray as xr

from rotorstab.io.deck import load_example
from rotorstab.lco_study import limit_cycle_analysis, mode_initial_state
from rotorstab.models.dampers import ReliefValveDamper


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "rotorstab.cli", *args], capture_output=True, text=True, cwd=cwd)


RPM = np.pi / 30


def test_relief_valve_that_never_opens_is_todays_damper_exactly(tmp_path):
    """Deck with a relief valve whose relief rate is never reached: the linear pipeline is bitwise
    today's, and σ(A) equals the linear max Re λ at every amplitude."""
    import rotorstab as rs
    from rotorstab.io.deck import example_path

    text = example_path("hammond").read_text().replace(
        'lag_damper = "3000 ft*lbf*s/rad"     # each blade',
        '[rotor.damper]\ntype = "relief-valve"\ndamping = "3000 ft*lbf*s/rad"\nrelief_rate = "1e6 rad/s"')
    deck = tmp_path / "relief.toml"
    deck.write_text(text)
    relief = rs.load_deck(deck)
    linear = rs.load_deck(example_path("hammond"))
    assert relief.parameters.blades[0].lag_damper == linear.parameters.blades[0].lag_damper
    a, b = rs.analyze(relief), rs.analyze(linear)
    assert np.array_equal(a.eigenvalues, b.eigenvalues)
    speeds = np.linspace(150, 350, 11) * RPM
    study = limit_cycle_analysis(relief.parameters, speeds, np.radians([0.1, 1.0, 10.0]))
    growth = study.dataset["growth"].values
    assert np.allclose(growth, study.dataset["linear_growth"].values[None, :], rtol=0, atol=1e-10)
    assert np.allclose(study.dataset["linear_growth"].values, rs.analyze(linear.parameters, speeds).max_real_part(),
                       rtol=0, atol=1e-10)
    assert study.cycles == []


def test_mbc_and_floquet_describing_function_agree():
    """Identical blades: the batched Floquet family (rotating frame, per-blade θ) and the MBC family agree."""
    deck = load_example("hammond-bleed-relief")
    speeds = np.array([200.0, 260.0, 330.0]) * RPM
    A = np.radians(np.geomspace(0.03, 3.0, 12))
    mbc = limit_cycle_analysis(deck.parameters, speeds, A, method="mbc", passes=2, refine=2)
    flo = limit_cycle_analysis(deck.parameters, speeds, A, method="floquet", passes=2, refine=2)
    assert np.allclose(mbc.dataset["growth"].values, flo.dataset["growth"].values, atol=1e-7)
    assert [c["kind"] for c in mbc.cycles] == [c["kind"] for c in flo.cycles]
    for a, b in zip(mbc.cycles, flo.cycles):
        assert a["amplitude_deg"] == pytest.approx(b["amplitude_deg"], rel=1e-5)


def test_damper_out_describing_function_acts_per_blade():
    """One damper out: σ at amplitude A equals the Floquet max Re λ of the linear rotor whose operative
    blades carry c_eq(A, ω) and the inoperative one nothing (the project's Floquet on a hand-built variant)."""
    import rotorstab as rs
    from rotorstab.models.dampers import blade_law

    deck = load_example("hammond-relief-valve")
    speed = np.array([260.0 * RPM])
    A = np.radians(np.array([0.3, 2.0]))
    study = limit_cycle_analysis(deck.parameters, speed, A, damper_out=[1], passes=2, refine=0,
                                 per_blade_amplitudes=False)
    assert study.dataset.attrs["method"] == "floquet"
    law, _ = blade_law(deck.parameters.blades[1])
    for i in range(2):
        w = study.dataset["lag_frequency"].values[i, 0]
        c_eq = float(law.describing(A[i], w)[1])
        variant = deck.parameters.with_all_blades(lag_damper=c_eq, damper=None).with_blade(0, lag_damper=0.0)
        ref = rs.analyze(variant, np.array([speed[0], speed[0] * 1.001]), method="floquet").max_real_part()[0]
        # the passes stop after the last frequency update, so σ was taken at the previous ω: compare
        # at a tolerance covering the reported frequency change
        assert study.dataset["growth"].values[i, 0] == pytest.approx(ref, abs=2e-3)


@pytest.mark.parametrize("rpm", [200.0, 300.0])
def test_stable_limit_cycle_predicted_vs_simulated(rpm):
    """Bleed-and-relief damper inside the linear unstable range: the simulation (nonlinear model, LSODA)
    settles at the predicted amplitude. Tolerance: the describing function assumes a sinusoidal lag
    motion; the simulated motion has a measured harmonic distortion d (the elliptical whirl of the
    anisotropic hub and the damper's harmonics), which perturbs the balance of the first harmonic
    by O(d). We allow 2d + 0.5 % (0.5 % for the amplitude read-out and the geometric nonlinearity,
    sin ζ vs ζ: < 1e-5 at these amplitudes)."""
    from rotorstab.damper_simulation import simulate_dampers

    deck = load_example("hammond-bleed-relief")
    study = limit_cycle_analysis(deck.parameters, np.array([rpm * RPM]), np.radians(np.geomspace(0.02, 0.6, 30)))
    stable = [c for c in study.cycles if c["kind"] == "stable"]
    assert len(stable) == 1
    predicted = np.radians(stable[0]["amplitude_deg"])
    sim = simulate_dampers(deck.parameters, rpm * RPM, 20.0, lag_amplitude=0.3 * predicted, points_per_revolution=32)
    assert sim.outcome == "limit cycle"
    error = abs(sim.mean_amplitude - predicted) / predicted
    assert error <= 2 * sim.distortion + 0.005, (error, sim.distortion)
    assert sim.lag_frequency / (2 * np.pi) == pytest.approx(stable[0]["lag_frequency_hz"], rel=0.02)


def test_unstable_limit_cycle_start_above_and_below():
    """Relief valve (blow-off) on a linearly stable rotor: started in the mode shape 20 % below the
    predicted unstable cycle the motion dies, 25 % above it grows without bound."""
    from rotorstab.damper_simulation import simulate_dampers

    deck = load_example("hammond-relief-valve")
    speed = 250.0 * RPM
    study = limit_cycle_analysis(deck.parameters, np.array([speed]), np.radians(np.geomspace(0.05, 10, 30)))
    (cycle,) = study.cycles
    assert cycle["kind"] == "unstable"
    threshold = np.radians(cycle["amplitude_deg"])
    below = simulate_dampers(deck.parameters, speed, 12.0, initial_state=mode_initial_state(deck.parameters, speed,
                                                                                             0.8 * threshold))
    above = simulate_dampers(deck.parameters, speed, 12.0, initial_state=mode_initial_state(deck.parameters, speed,
                                                                                             1.25 * threshold))
    assert below.outcome in ("decays", "at rest") and below.mean_amplitude < 0.5 * threshold
    assert above.outcome == "unbounded growth"


def test_analyze_writes_amplitude_results(tmp_path):
    out = tmp_path / "o"
    proc = run_cli("analyze", "--example", "hammond-relief-valve", "--out", str(out), "--rpm", "150:350:21",
                   "--amplitudes", "0.05:3:12 deg")
    assert proc.returncode == 0, proc.stderr
    assert (out / "lco.png").stat().st_size > 0
    summary = json.loads((out / "summary.json").read_text())
    lco = summary["limit_cycles"]
    assert lco["amplitude_deg"]["count"] == 12
    assert lco["amplitude_deg"]["start"] == pytest.approx(0.05) and lco["amplitude_deg"]["stop"] == pytest.approx(3.0)
    assert lco["limit_cycles"] and all(c["kind"] == "unstable" for c in lco["limit_cycles"])
    ds = xr.load_dataset(out / "results.nc")
    assert ds["amplitude_growth"].dims == ("amplitude", "rotor_speed")
    assert ds["amplitude_growth"].shape == (12, 21)
    assert "limit cycles" in proc.stdout


@pytest.mark.parametrize("damper, expected", [
    ('type = "table"\nrate = [0, 1, 2]\nmoment = [0, 5, 4]', "not monotonic"),
    ('type = "relief-valve"\ndamping = -3\nrelief_rate = 0.1', "damping: must be > 0"),
    ('type = "table"\ncsv = "missing.csv"', "cannot read CSV"),
    ('type = "relief-valve"\ndamping = 3000\nrelief_rate = "0 deg/s"', "relief_rate: must be > 0"),
])
def test_bad_damper_deck_exits_2_with_one_line(tmp_path, damper, expected):
    from rotorstab.io.deck import example_path

    text = example_path("hammond-relief-valve").read_text()
    start = text.index("[rotor.damper]")
    end = text.index("[hub]")
    deck = tmp_path / "bad.toml"
    deck.write_text(text[:start] + "[rotor.damper]\n" + damper + "\n\n" + text[end:])
    out = tmp_path / "out"
    proc = run_cli("analyze", str(deck), "--out", str(out))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].count("rotor.damper") == 1 and expected in lines[0], proc.stderr
    assert not out.exists()


def test_simulate_with_real_dampers_cli(tmp_path):
    out = tmp_path / "s"
    proc = run_cli("simulate", "--example", "hammond-bleed-relief", "--rpm", "250", "--duration", "12 s",
                   "--lag-amplitude", "0.15 deg", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    s = json.loads((out / "simulation.json").read_text())
    assert s["outcome"] == "limit cycle" and s["integrator"] == "LSODA"
    # second method: the describing-function stable limit cycle at 250 rpm (≈ 0.162 deg); 15 % covers the
    # short 12 s run and the 2d + 0.5 % of test_stable_limit_cycle_predicted_vs_simulated
    deck = load_example("hammond-bleed-relief")
    study = limit_cycle_analysis(deck.parameters, np.array([250.0 * RPM]), np.radians(np.geomspace(0.02, 0.6, 30)))
    (cycle,) = [c for c in study.cycles if c["kind"] == "stable"]
    assert s["mean_lag_amplitude_deg"] == pytest.approx(cycle["amplitude_deg"], rel=0.15)
    assert (out / "time_history.png").stat().st_size > 0


def test_dissimilar_blades_per_blade_amplitudes_predicted_vs_simulated():
    """One damper out (bleed-and-relief dampers on blades 2-4, none on blade 1) at 200 rpm: the blades
    move with different amplitudes. The describing function per blade at A_i = ρ_i A (ρ from the
    critical Floquet mode, a fixed point continued in A from the small-amplitude mode) predicts each
    blade's settled amplitude in a long nonlinear simulation (LSODA). Tolerance 8 %: the blade motion
    of a one-damper-out Floquet mode is not one sinusoid (it holds the harmonics ω ± kΩ in the rotating
    frame; each damper is linearised at the RMS of its blade's motion), measured 4.4 % on the undamped
    blade, 2.0 % on blades 2 and 4 and 1.4 % on blade 3.
    The shared-amplitude rule, by construction, cannot give the undamped blade's 2.3× larger motion."""
    from rotorstab.damper_simulation import simulate_dampers
    from rotorstab.study import as_model

    deck = load_example("hammond-bleed-relief")
    speed = 200.0 * RPM
    A = np.radians(np.geomspace(0.05, 3.0, 24))
    study = limit_cycle_analysis(deck.parameters, np.array([speed]), A, damper_out=[1])
    assert study.dataset.attrs["amplitudes"].startswith("per blade")
    stable = [c for c in study.cycles if c["kind"] == "stable"]
    assert len(stable) == 1
    predicted = np.radians(np.array(stable[0]["blade_amplitude_deg"]))
    assert predicted[0] == pytest.approx(np.radians(stable[0]["amplitude_deg"]))
    sim = simulate_dampers(as_model(deck).damper_out([1]), speed, 40.0, lag_amplitude=np.radians(0.3),
                           points_per_revolution=32)
    assert sim.outcome == "limit cycle"
    error = np.abs(sim.lag_amplitude - predicted) / predicted
    assert np.all(error[1:] <= 0.08), error
    assert error[0] <= 0.08, error
    shared = limit_cycle_analysis(deck.parameters, np.array([speed]), A, damper_out=[1], per_blade_amplitudes=False)
    (common,) = [c for c in shared.cycles if c["kind"] == "stable"]
    assert sim.lag_amplitude[0] > 2 * np.radians(common["amplitude_deg"])


FRICTION_DAMPER_OUT_DECK = """
[rotor]
blade_count = 3
blade_mass = "6.50 slug"
first_moment = "65.0 slug*ft"
lag_inertia = "800.0 slug*ft**2"
hinge_offset = "1.000 ft"
lag_spring = "0 ft*lbf/rad"
damper_inoperative = [2]

[rotor.damper]
type = "friction"
friction_moment = "250 N*m"
damping = "600 N*m*s/rad"

[hub]
mass_x = "550 slug"
mass_y = "225 slug"
stiffness_x = "85000 lbf/ft"
stiffness_y = "85000 lbf/ft"
damping_x = "3500 lbf*s/ft"
damping_y = "1750 lbf*s/ft"
"""


def test_friction_dampers_with_a_damper_out_stuck_pattern_predicted_vs_simulated(tmp_path):
    """Hammond's rotor with 3 blades, friction dampers (F = 250 N·m, c = 600 N·m·s/rad), damper 2 out,
    340 rpm (linearly unstable). The long nonlinear simulation (LSODA, 60 s from blade 2 displaced
    0.7°; 120 s gives the same amplitudes to 4 digits) settles with the undamped blade moving
    (0.739°), friction blade 1 slipping a little (0.057°) and blade 3 nearly stuck (0.004°) at a
    rotating lag frequency of 1.805 Hz. The prediction must find that pattern and frequency (0.066°,
    0.764°, 0.003° at 1.803 Hz): the per-blade frequency from the blade's own motion in the Floquet
    mode (not the branch nearest a reference rotor carrying the friction law's small-amplitude
    c + F/v_ε, which gave Ω + ω = 7.4 Hz), the ratios continued from the small-amplitude (stuck) mode
    and the breakaway jump of the ratio branch bridged (the earlier per-crossing fixed point gives
    every blade moving: stable cycles at 1.42/1.38/0.93° at 7.4 Hz and 2.04/2.03/1.48° at 3.9 Hz).

    Tolerance 2d + 0.5 % as in the other predicted-vs-simulated tests, with d the harmonic distortion of
    blade 1's motion: blade 1's friction damper is the one the describing function linearises (blade 2
    has none, blade 3 is stuck), and its stick-slip motion is far from one sinusoid (d = 9.6 %; the
    moving blade's own d is 0.2 %). Measured: moving blade 3.4 % (also held to 5 %), blade 1 15 %
    (bound 19.7 %: a loose check; the first-harmonic balance assumes pure sliding, and a blade that
    sticks part of the cycle carries a different first-harmonic friction moment). Frequency 1 %,
    measured 0.1 %.

    Not tested at 310 rpm for that reason: there the pattern, the moving blade (0.854° vs 0.846°
    simulated over 100 s and 200 s, 0.9 %) and the frequency (1.637 vs 1.641 Hz, 0.2 %) agree, but
    blade 1 is predicted at 0.228° against 0.202° simulated, 12.7 % error at d = 3.8 %, outside
    2d + 0.5 % = 8.1 %. Widening the bound for that case alone would be fitting it to the result."""
    from rotorstab.analysis.timesim import settled_oscillation
    from rotorstab.damper_simulation import simulate_dampers
    from rotorstab.io.reader import load_deck
    from rotorstab.lco_study import default_amplitudes
    from rotorstab.study import as_model

    path = tmp_path / "friction.toml"
    path.write_text(FRICTION_DAMPER_OUT_DECK)
    deck = load_deck(path)
    speed = 340.0 * RPM
    study = limit_cycle_analysis(deck, np.array([speed]), default_amplitudes())
    stable = [c for c in study.cycles if c["kind"] == "stable"]
    assert len(stable) == 1, study.cycles
    (cycle,) = stable
    predicted = np.radians(np.array(cycle["blade_amplitude_deg"]))
    model = as_model(deck)
    x0 = np.zeros(10)
    x0[3] = np.radians(0.7)                                  # blade 2 (no damper) displaced
    sim = simulate_dampers(model, speed, 60.0, initial_state=x0, points_per_revolution=32)
    assert sim.outcome == "limit cycle"
    assert int(np.argmax(sim.lag_amplitude)) == 1 and int(np.argmax(predicted)) == 1
    system = model.rotating_system()
    blade_1 = system.coordinates.index(model.blade_coordinates(0)["lag"])
    d = settled_oscillation(sim.history.time, sim.history.displacements[:, blade_1],
                            sim.window[1] - sim.window[0]).distortion
    error = np.abs(predicted - sim.lag_amplitude) / sim.lag_amplitude
    assert error[1] <= min(0.05, 2 * d + 0.005), (error, d)
    assert error[0] <= 2 * d + 0.005, (error, d)
    # blade 3 stays (nearly) stuck in both: below 1 % of the moving blade
    assert predicted[2] < 0.01 * predicted[1] and sim.lag_amplitude[2] < 0.01 * sim.lag_amplitude[1]
    assert cycle["lag_frequency_hz"] == pytest.approx(sim.lag_frequency / (2 * np.pi), rel=0.01)
    # crossings along the continued branch alternate in kind
    kinds = [c["kind"] for c in study.cycles]
    assert all(a != b for a, b in zip(kinds, kinds[1:])), kinds


def _relief_engine():
    from rotorstab.lco_study import _Engine, _laws
    from rotorstab.study import as_model

    model = as_model(load_example("hammond-bleed-relief")).damper_out([1])
    return model, _Engine(model, _laws(model.parameters), "floquet")


def test_critical_mode_against_an_independent_integration():
    """ρ and ω of the critical Floquet mode of one describing-function variant (damper 1 out, 250 rpm,
    A = 1.5°, ratios and frequencies given) against the same definition evaluated with solve_ivp DOP853
    (rtol 1e-11) on the variant built as a rotor of its own, sampled at 256 points per revolution:
    the monodromy's critical eigenvector v, p_i(t) = (Φ(t)v)_i e^{−ηt}, ρ_i = RMS p_i / max RMS, ω_i the
    dominant harmonic |Im η + kΩ|."""
    from scipy.integrate import solve_ivp

    from rotorstab.models.simple import SimpleModel

    model, engine = _relief_engine()
    speed = np.array([250.0 * RPM])
    amplitude = np.array([np.radians(1.5)])
    ratios = np.array([[1.0, 0.6, 0.4, 0.6]])
    frequency = np.array([[9.0, 8.5, 8.0, 8.5]])
    rho, omega, sigma = engine.critical_modes(speed, amplitude, frequency, ratios, with_growth=True)
    _, ks, cs = engine.theta(amplitude, frequency, ratios)
    params = model.parameters
    blades = tuple(replace(b, lag_spring=b.lag_spring + float(np.ravel(ks[i])[0]),
                           lag_damper=b.lag_damper + float(np.ravel(cs[i])[0]), **({"damper": None} if hasattr(b, "damper") else {}))
                   for i, b in enumerate(params.blades))
    variant = SimpleModel(replace(params, blades=blades))
    system = variant.rotating_system()
    lag = [system.coordinates.index(variant.blade_coordinates(i)["lag"]) for i in range(4)]
    n2 = system.n_states
    w = float(speed[0])
    period = 2 * np.pi / w

    def rhs(t, y):
        return (system.state_matrix(speed, np.array([w * t]))[0, 0] @ y.reshape(n2, n2)).ravel()

    t_eval = np.arange(256) / 256 * period
    sol = solve_ivp(rhs, (0, period), np.eye(n2).ravel(), method="DOP853", rtol=1e-11, atol=1e-13,
                    t_eval=np.append(t_eval, period))
    phis = sol.y.T.reshape(-1, n2, n2)
    mu, vectors = np.linalg.eig(phis[-1])
    pick = np.argmax(np.abs(mu))
    eta = np.log(mu[pick] + 0j) / period
    p = (phis[:-1][:, lag] @ vectors[:, pick]) * np.exp(-eta * t_eval)[:, None]
    a = np.sqrt(np.mean(np.abs(p) ** 2, axis=0))
    k = np.fft.fftfreq(256, 1 / 256)[np.argmax(np.abs(np.fft.fft(p, axis=0)), axis=0)]
    assert sigma[0] == pytest.approx(eta.real, abs=1e-8)
    np.testing.assert_allclose(rho[0], a / a.max(), rtol=0, atol=1e-7)
    np.testing.assert_allclose(omega[0], np.abs(eta.imag + k * w), rtol=1e-9)
    assert len(set(np.round(rho[0], 3))) > 2                    # the blades really move differently


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2 ** 16))
def test_critical_modes_of_a_batch_are_those_of_each_item_alone(seed):
    """Batching is invisible: the batched critical modes of 5 variants (speeds, amplitudes, ratios and
    frequencies drawn at random; step counts merged across the batch) equal each variant's computed
    alone, in any order (1e-8: a merged step count only shrinks the truncation error)."""
    _, engine = _relief_engine()
    rng = np.random.default_rng(seed)
    speed = rng.uniform(120, 400, 5) * RPM
    amplitude = np.radians(rng.uniform(0.1, 6.0, 5))
    ratios = rng.uniform(0.05, 1.0, (5, 4))
    ratios /= ratios.max(axis=1, keepdims=True)
    frequency = rng.uniform(0.3, 1.2, (5, 4)) * speed[:, None]
    rho, omega, sigma = engine.critical_modes(speed, amplitude, frequency, ratios, with_growth=True)
    order = rng.permutation(5)
    rho_p, omega_p, sigma_p = engine.critical_modes(speed[order], amplitude[order], frequency[order], ratios[order],
                                                    with_growth=True)
    np.testing.assert_allclose(rho_p, rho[order], atol=1e-8)
    np.testing.assert_allclose(omega_p, omega[order], rtol=1e-8)
    for j in range(5):
        r, w, g = engine.critical_modes(speed[j:j + 1], amplitude[j:j + 1], frequency[j:j + 1], ratios[j:j + 1],
                                        with_growth=True)
        np.testing.assert_allclose(r[0], rho[j], atol=1e-8)
        np.testing.assert_allclose(w[0], omega[j], rtol=1e-8)
        assert g[0] == pytest.approx(sigma[j], abs=1e-8)
    assert np.all(np.isclose(rho.max(axis=1), 1.0)) and np.all((rho > 0) & (rho <= 1 + 1e-12))


def test_family_steps_are_enough_and_a_bad_variant_is_unknown(monkeypatch):
    """The batched monodromy takes each variant's steps from its own frozen A(ψ = 0) (not the bound
    ρ(A₀) + Σ|θ_j|‖dA_j‖, up to 3.4× larger for the elastomer's negative increments): doubling every step
    count changes σ by < 1e-9 1/s over the elastomeric example's amplitudes and speeds, and the
    step-doubling estimate is below the monodromy's tolerance. A variant with a non-finite parameter is NaN (unknown), not stable,
    and leaves the others unchanged."""
    from rotorstab.analysis.limit_cycles import AffineFamily
    from rotorstab.analysis.monodromy import STEP_TOLERANCE
    from rotorstab.lco_study import _Engine, _laws
    from rotorstab.study import as_model

    model = as_model(load_example("hammond-elastomeric")).damper_out([1])
    engine = _Engine(model, _laws(model.parameters), "floquet")
    speed = np.tile(np.array([120.0, 250.0, 400.0]) * RPM, 4)
    amplitude = np.repeat(np.radians([0.05, 0.5, 2.0, 8.0]), 3)
    got = engine.growth(speed, amplitude, 0.3 * speed)
    assert got.step_error < STEP_TOLERANCE
    _, ks, cs = engine.theta(amplitude, 0.3 * speed)
    theta = np.column_stack([np.broadcast_to(k, speed.size) for k in ks] + [np.broadcast_to(c, speed.size) for c in cs])
    steps = AffineFamily._steps
    monkeypatch.setattr(AffineFamily, "_steps", lambda self, w, t, scheme="rk8": 2 * steps(self, w, t, scheme))
    fine = engine.family.growth(speed, theta)
    np.testing.assert_allclose(got.max_real_part, fine.max_real_part, rtol=0, atol=1e-9)
    monkeypatch.undo()
    theta[4, 2] = np.nan
    bad = engine.family.growth(speed, theta)
    assert np.isnan(bad.max_real_part[4])
    np.testing.assert_allclose(np.delete(bad.max_real_part, 4), np.delete(got.max_real_part, 4), rtol=0, atol=1e-12)


@pytest.mark.parametrize("error, warns", [(1e-12, False), (1e-6, True), (float("nan"), True)])
def test_study_step_error_warns_when_large_or_failed(error, warns):
    import warnings

    from rotorstab.errors import AccuracyWarning
    from rotorstab.lco_study import _warn_step_error

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _warn_step_error(error)
    assert any(issubclass(w.category, AccuracyWarning) for w in caught) == warns


def test_a_switch_of_the_critical_mode_is_not_bridged_to_a_false_crossing(tmp_path):
    """Eight blades with elastomeric dampers, damper 1 out, 300 rpm: between 1.73° and 2.03° the critical
    mode switches (σ jumps from −0.09 to +0.70 1/s, the ratios from the undamped blade alone to all blades
    moving). The bridge's connecting branch never reaches σ = 0 there (it ended at σ = −0.093 1/s, 0.18°,
    with a 'ratio' of 3.0, and at 0.04–0.08° in a 13-speed sweep, whichever eigenvector the symmetric pair
    gave); the cycle must stay where the grid's σ changes sign, with ratios ≤ 1."""
    from rotorstab.io.reader import example_path, load_deck
    from rotorstab.lco_study import default_amplitudes

    text = example_path("hammond-elastomeric").read_text().replace("blade_count = 4", "blade_count = 8")
    text = text.replace("[rotor.damper]", "damper_inoperative = [1]\n\n[rotor.damper]")
    path = tmp_path / "eight.toml"
    path.write_text(text)
    amplitudes = default_amplitudes()
    study = limit_cycle_analysis(load_deck(path), np.array([300.0 * RPM]), amplitudes)
    growth = study.dataset["growth"].values[:, 0]
    k = int(np.flatnonzero((growth[:-1] < 0) & (growth[1:] > 0))[0])
    assert growth[k] < -0.05 and growth[k + 1] > 0.5                       # the jump
    (cycle,) = study.cycles
    assert cycle["kind"] == "unstable"
    assert amplitudes[k] * (1 - 1e-9) <= cycle["amplitude_rad"] <= amplitudes[k + 1]
    assert max(cycle["blade_amplitude_ratio"]) <= 1 + 1e-12


def test_an_unconverged_bridge_is_not_reported_predicted_vs_simulated():
    """Bleed-and-relief dampers, damper 1 out, 210 rpm: the ratio branch jumps between 0.78° and 0.92°, where
    σ falls through zero (a stable cycle), and the bridge's connecting branch does not reach σ = 0 (it ended
    at σ = −0.012 1/s, against ±0.01 across the jump, at 1.03° alone and at 0.75° in a 31-speed sweep). The
    grid's crossing stands, and it is the one a long nonlinear simulation settles to (LSODA, 50 s from blade 1
    at 0.9°; 80 s from 0.3° gives the same 0.824°): blade 1 at 0.862° predicted against 0.823° simulated
    (4.5 %; the 0.754° the unconverged bridge gave is 8.4 % off), blades 2 and 4 within 3 %; the same 8 % as
    the 200 rpm case."""
    from rotorstab.damper_simulation import simulate_dampers
    from rotorstab.study import as_model

    deck = load_example("hammond-bleed-relief")
    speed = 210.0 * RPM
    study = limit_cycle_analysis(deck, np.array([speed]), np.radians(np.geomspace(0.02, 10.0, 40)), damper_out=[1])
    (stable,) = [c for c in study.cycles if c["kind"] == "stable"]
    assert np.radians(0.7811) <= stable["amplitude_rad"] <= np.radians(0.9161)
    predicted = np.radians(np.array(stable["blade_amplitude_deg"]))
    sim = simulate_dampers(as_model(deck).damper_out([1]), speed, 50.0, lag_amplitude=np.radians(0.9),
                           points_per_revolution=32)
    assert sim.outcome == "limit cycle"
    error = np.abs(sim.lag_amplitude - predicted) / predicted
    assert error[0] <= 0.08 and np.all(error[[1, 3]] <= 0.08), error
