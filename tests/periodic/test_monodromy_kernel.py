"""The lane kernel, its numpy fallback, the per-sweep tables, the step-doubling subset rule, the cache directory."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import solve_ivp

from rotorstab.analysis import kernels
from rotorstab.analysis.monodromy import (
    CHECK_SAFETY,
    SweepIntegrator,
    check_subset,
    default_steps,
    merge_bands_by_cost,
    merge_small_bands,
    monodromy,
)
from rotorstab.errors import AccuracyWarning
from rotorstab.io.deck import load_example
from rotorstab.models.simple import SimpleModel


@pytest.fixture(scope="module")
def damper_out():
    return SimpleModel(load_example("hammond-si").parameters.with_blade(0, lag_damper=0.0)).rotating_system()


def _matrix_ode(system, omega):
    n = system.n_dof

    def rhs(t, y):
        A = system.state_matrix(np.array([omega]), np.array([omega * t]))[0, 0]
        return (A @ y.reshape(2 * n, 2 * n)).ravel()

    return rhs


def test_kernel_against_solve_ivp(damper_out):
    """Independent route: scipy's adaptive DOP853 (rtol 1e-12) on Φ̇ = A(t)Φ built from state_matrix."""
    omega = 30.0
    n2 = damper_out.n_states
    sol = solve_ivp(_matrix_ode(damper_out, omega), (0, 2 * np.pi / omega), np.eye(n2).ravel(), method="DOP853",
                    rtol=1e-12, atol=1e-15)
    reference = np.sort_complex(np.linalg.eigvals(sol.y[:, -1].reshape(n2, n2)))
    mu = np.sort_complex(monodromy(damper_out, [omega]).multipliers[0])
    assert np.max(np.abs(mu - reference)) < 1e-10 * np.max(np.abs(reference))


def test_mixed_step_counts_equal_separate_calls(damper_out):
    """Lanes with different step counts in one call give what each gives alone (no cross-talk between lanes)."""
    speeds = np.array([12.0, 20.0, 35.0])
    steps = np.array([96, 40, 24])
    together = monodromy(damper_out, speeds, steps=steps, check=False).monodromy
    for j in range(3):
        alone = monodromy(damper_out, speeds[j:j + 1], steps=int(steps[j]), check=False).monodromy[0]
        assert np.allclose(together[j], alone, rtol=0, atol=1e-13 * np.abs(alone).max())


def test_numpy_fallback_equals_numba_kernel(damper_out, monkeypatch):
    """The batched numpy scheme and the numba kernel are the same arithmetic: agreement to round-off, samples too."""
    speeds = np.array([15.0, 22.0, 33.0, 40.0])
    steps = np.array([64, 48, 48, 32])
    integrator = SweepIntegrator(damper_out, 2 * np.pi, "rk8", np.unique(steps))
    out_numba, tr_numba, smp_numba, _ = integrator.run(speeds, steps, store=True)
    monkeypatch.setenv(kernels.KERNEL_ENV, "numpy")
    out_np, tr_np, smp_np, _ = integrator.run(speeds, steps, store=True)
    scale = np.abs(out_numba).max(axis=(1, 2))[:, None, None]
    assert np.all(np.abs(out_np - out_numba) <= 1e-12 * scale)
    assert np.allclose(smp_np, smp_numba, rtol=0, atol=1e-12 * np.abs(smp_numba).max())
    assert np.array_equal(tr_np, tr_numba)


def test_trace_integral_equals_quadrature(damper_out):
    """∫ tr A dt from the stage-0 table nodes equals an independent fine quadrature of tr A(t)."""
    omega = 25.0
    integrator = SweepIntegrator(damper_out, 2 * np.pi, "rk8", [40])
    _, trace, _, _ = integrator.run(np.array([omega]), np.array([40]))
    t = np.linspace(0, 2 * np.pi / omega, 4001)
    A = damper_out.state_matrix(np.array([omega]), omega * t)[0]
    expected = np.trapezoid(np.trace(A, axis1=1, axis2=2), t)
    assert trace[0] == pytest.approx(expected, rel=1e-9)


def test_check_subset_runs_few_speeds_and_bounds_hold_on_shipped_decks():
    """The subset rule: ≤ 3 checked speeds per band; on shipped decks the reported (band) estimate is within
    10× of each speed's own estimate (measured ≤ 3.1×), well inside the 1/CHECK_SAFETY = 100× escalation margin."""
    speeds = np.linspace(10, 400, 120) * np.pi / 30
    for name, blade in [("hammond", 0), ("two-blade", None), ("hammond-isotropic-damper-out", None)]:
        params = load_example(name).parameters
        if blade is not None:
            params = params.with_blade(blade, lag_damper=0.0)
        system = SimpleModel(params).rotating_system()
        with warnings.catch_warnings():
            warnings.simplefilter("error", AccuracyWarning)
            subset = monodromy(system, speeds)
            full = monodromy(system, speeds, check="all")
        bands = np.unique(subset.steps).size
        assert subset.step_checked.sum() <= 3 * bands < speeds.size
        assert np.all(full.step_checked)
        assert np.all(full.step_error <= 10 * subset.step_error), name
        assert 10 < 1 / CHECK_SAFETY


def test_escalation_when_a_checked_speed_is_close_to_the_tolerance(damper_out):
    """A checked speed above CHECK_SAFETY × tolerance makes the check run everywhere (and warn when exceeded)."""
    speeds = np.linspace(20, 40, 30)
    quiet = monodromy(damper_out, speeds)
    assert not np.all(quiet.step_checked)
    tolerance = np.max(quiet.step_error[quiet.step_checked]) / CHECK_SAFETY / 2      # one checked speed crosses
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        strict = monodromy(damper_out, speeds, step_tolerance=tolerance)
    assert np.all(strict.step_checked)
    with pytest.warns(AccuracyWarning):
        coarse = monodromy(damper_out, speeds, steps=8)          # far too few steps: fails the check
    assert np.all(coarse.step_checked)


def test_escalation_on_a_liouville_failure(damper_out):
    speeds = np.linspace(20, 40, 30)
    with pytest.warns(AccuracyWarning):
        result = monodromy(damper_out, speeds, liouville_tolerance=1e-300)
    assert np.all(result.step_checked)


def test_no_check_reports_nan(damper_out):
    result = monodromy(damper_out, [30.0], check=False)
    assert np.isnan(result.step_error[0]) and not result.step_checked[0]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(4, 40).map(lambda k: 2 * k), min_size=1, max_size=60), st.integers(1, 12))
def test_merge_small_bands_properties(steps, min_band):
    steps = np.array(steps)
    merged = merge_small_bands(steps, min_band)
    assert np.all(merged >= steps)                                   # never fewer steps
    assert set(merged.tolist()) <= set(steps.tolist())               # only existing step counts
    assert np.all(np.diff(merged[np.argsort(steps, kind="stable")]) >= 0)    # order kept
    values, counts = np.unique(merged, return_counts=True)
    assert np.all(counts[:-1] >= min_band)                           # only the top band may be small


def _plan_cost(steps, merged, per_step, fixed):
    values = np.unique(merged)
    return float(np.sum(per_step * values + fixed) + np.sum(merged))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(4, 60).map(lambda k: 2 * k), st.integers(1, 40)), min_size=1, max_size=7),
       st.floats(0.0, 40.0), st.floats(0.0, 500.0))
def test_merge_bands_by_cost_is_the_cheapest_upward_merge(bands, per_step, fixed):
    # independent route: brute force over every way of cutting the sorted bands into runs
    import itertools

    steps = np.concatenate([np.full(n, k) for k, n in bands])
    merged = merge_bands_by_cost(steps, per_step, fixed)
    assert np.all(merged >= steps) and set(merged.tolist()) <= set(steps.tolist())
    assert np.all(np.diff(merged[np.argsort(steps, kind="stable")]) >= 0)
    values = np.unique(steps)
    best = np.inf
    for cuts in itertools.product([False, True], repeat=values.size - 1):
        kept = [v for v, c in zip(values[:-1], cuts) if c] + [values[-1]]
        plan = np.array(kept)[np.searchsorted(kept, steps)]
        best = min(best, _plan_cost(steps, plan, per_step, fixed))
    assert _plan_cost(steps, merged, per_step, fixed) <= best * (1 + 1e-12)


def test_default_steps_are_even_and_banded(damper_out):
    speeds = np.linspace(10, 400, 391) * np.pi / 30
    steps = default_steps(damper_out, speeds)
    assert np.all(steps % 2 == 0) and np.all(steps >= 8)
    _, counts = np.unique(steps, return_counts=True)
    assert np.all(counts[:-1] >= 8)


# -- cache directory selection ------------------------------------------------------------------------------


def test_cache_directory_respects_numba_cache_dir(tmp_path):
    assert kernels.cache_directory(package_dir=tmp_path, environ={"NUMBA_CACHE_DIR": str(tmp_path)}) is None


def test_cache_directory_in_tree_when_writable(tmp_path):
    assert kernels.cache_directory(package_dir=tmp_path, environ={}) is None
    assert (tmp_path / "__pycache__").is_dir()


def test_cache_directory_per_user_when_package_not_writable(tmp_path):
    """A package directory under a regular file can never hold __pycache__ (true even for root)."""
    blocker = tmp_path / "site-packages"
    blocker.write_text("not a directory")
    user = tmp_path / "user-cache" / "numba"
    assert kernels.cache_directory(package_dir=blocker / "rotorstab", user_dir=user, environ={}) == user
    # per-user directory not writable either: a temporary directory
    other = tmp_path / "home-file"
    other.write_text("")
    chosen = kernels.cache_directory(package_dir=blocker / "rotorstab", user_dir=other / "numba", environ={})
    assert chosen is not None and chosen.parent == Path(tempfile.gettempdir())


def test_cli_first_run_on_a_cold_cache_says_compiling_once(tmp_path):
    """The CLI on a cold cache, on a sweep big enough for numba (1600 speeds): one notice line on stderr,
    the analysis runs at once (numpy scheme) while the kernel compiles in the background; after that
    the cache is warm and the next run says nothing."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    env.pop(kernels.KERNEL_ENV, None)
    cli = [sys.executable, "-m", "rotorstab.cli", "analyze", "--example", "hammond", "--damper-out", "1",
           "--rpm", "10:400:1600", "--out"]
    first = subprocess.run(cli + [str(tmp_path / "first")], capture_output=True, text=True, env=env)
    assert first.returncode == 0, first.stderr
    assert first.stderr.count("compiling numerical kernels (once per machine)") == 1
    assert "compiling" not in first.stdout
    probe = [sys.executable, "-c", "import sys; from rotorstab.analysis import kernels; "
             "sys.exit(0 if kernels.cache_is_warm() else 1)"]
    for _ in range(300):                                   # the background compile (≤ 10 min under load)
        if subprocess.run(probe, env=env).returncode == 0:
            break
        time.sleep(2)
    second = subprocess.run(cli + [str(tmp_path / "second")], capture_output=True, text=True, env=env)
    assert second.returncode == 0 and "compiling" not in second.stderr + second.stdout
    # numpy scheme (first run) and numba kernel (second) agree to round-off: the same summary to 1e-8
    a, b = (json.loads((tmp_path / run / "summary.json").read_text()) for run in ("first", "second"))
    _assert_close(a, b)


def _assert_close(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for key in a:
            # round-off estimates (Liouville, step doubling) differ by nature; provenance holds the run's time
            if "error" not in key and key != "provenance":
                _assert_close(a[key], b[key])
    elif isinstance(a, list):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            _assert_close(x, y)
    elif isinstance(a, float):
        assert a == pytest.approx(b, rel=1e-8, abs=1e-10)
    else:
        assert a == b


def test_policy_validation(monkeypatch):
    monkeypatch.delenv(kernels.KERNEL_ENV, raising=False)
    with pytest.raises(ValueError):
        kernels.set_policy("fast")
    kernels.set_policy("numpy")
    try:
        assert kernels.policy() == "numpy" and kernels.use_numpy_kernel()
        monkeypatch.setenv(kernels.KERNEL_ENV, "numba")
        assert kernels.policy() == "numba" and not kernels.use_numpy_kernel()
    finally:
        kernels.set_policy(None)


def test_rk8_tableau_is_scipys_dop853_read_without_scipy_integrate():
    """The RK8 tableau is scipy's DOP853 (read from its file in a fresh process without importing
    scipy.integrate), and meets the order conditions: Σb = 1, c = row sums of A, b·c^k = 1/(k+1) to k = 7."""
    from scipy.integrate._ivp import dop853_coefficients as d

    from rotorstab.analysis.monodromy import tableau

    a, b, c, order = tableau("rk8")
    s = d.N_STAGES
    np.testing.assert_array_equal(a, d.A[:s, :s])
    np.testing.assert_array_equal(b, d.B)
    np.testing.assert_array_equal(c, d.C[:s])
    assert order == 8
    np.testing.assert_allclose(a.sum(axis=1), c, atol=1e-14)
    for k in range(8):
        np.testing.assert_allclose(b @ c ** k, 1 / (k + 1), atol=1e-13)
    probe = ("import sys; from rotorstab.analysis.monodromy import tableau; a, b, c, _ = tableau('rk8'); "
             "print(int('scipy.integrate' in sys.modules), repr(float(b @ c ** 7)))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2] / "src")})
    loaded, moment = out.stdout.split()
    assert loaded == "0" and abs(float(moment) - 1 / 8) < 1e-13


def test_auto_policy_runs_a_small_sweep_in_numpy_without_starting_numba(tmp_path):
    """The default 391-speed sweep costs ~0.4 s in the numpy scheme, less than numba's start-up: the
    front-end policy neither imports numba nor starts a compile, and a sweep predicted to cost more
    than the budget goes to numba (cold cache: numpy now and a background compile)."""
    probe = ("import sys, time; from rotorstab.analysis import kernels; kernels.set_policy('auto'); "
             "calls = []; numpy_scheme = kernels.integrate_numpy\n"
             "def timed(*args):\n"
             "    start = time.process_time(); numpy_scheme(*args); calls.append(time.process_time() - start)\n"
             "kernels.integrate_numpy = timed\n"
             "import rotorstab as rs; rs.analyze(rs.load_example('hammond'), damper_out=[1]); "
             "print('numba' in sys.modules, kernels._background is None, round(kernels._numpy_seconds, 3), "
             "round(calls[-1] if calls else 0.0, 3))")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONPATH": str(Path(__file__).resolve().parents[2] / "src")}
    env.pop(kernels.KERNEL_ENV, None)
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, check=True)
    imported, no_compile, spent, last = out.stdout.split()
    # The policy counts measured CPU time, so on a loaded machine (CI with parallel work) the numpy
    # calls can use the budget up and the rest of the sweep legitimately goes to numba: then the
    # switch must have come after the numpy scheme spent a large part of the budget, never at once.
    # A call is chosen on its predicted cost, so a loaded machine can also carry the last numpy call
    # past the budget (CI once measured 1.001 s): every call must have started within it.
    if imported == "True":
        assert float(spent) > 0.3 * kernels.NUMBA_START_SECONDS, out.stdout
    else:
        assert no_compile == "True" and 0 < float(last) <= float(spent), out.stdout
        assert float(spent) - float(last) < kernels.NUMBA_START_SECONDS, out.stdout
    # the rule itself: within the budget numpy, beyond it numba (warm) — with the process's spent time counted
    old = (kernels._policy, kernels._numpy_seconds, kernels._compiled)
    try:
        kernels.set_policy("auto")
        kernels._compiled = True                      # as if the kernel were loaded: beyond the budget, numba
        kernels._numpy_seconds = 0.0
        assert not kernels.use_numpy_kernel(1.0)      # already running in this process: always numba
        kernels._compiled = False
        small = 0.5 * kernels.NUMBA_START_SECONDS / kernels.NUMPY_SECONDS_PER_WORK
        assert kernels.use_numpy_kernel(small)
        kernels._numpy_seconds = 0.6 * kernels.NUMBA_START_SECONDS   # earlier calls used the budget up
        if kernels.cache_is_warm():
            assert not kernels.use_numpy_kernel(small)
    finally:
        kernels._policy, kernels._numpy_seconds, kernels._compiled = old


def test_a_short_run_starts_its_background_compile_when_it_exits(monkeypatch):
    """Cold cache, front-end policy: a run whose numpy kernels pass numba's start-up budget but stay short
    (< LONG_RUN_SECONDS) says it is compiling now and starts the compile at exit (not competing with its
    own figures); a long run starts it at once."""
    import atexit
    import subprocess as sp

    from rotorstab.analysis import notices

    started, registered = [], []
    monkeypatch.setattr(kernels, "cache_is_warm", lambda: False)
    monkeypatch.setattr(kernels, "_numba_available", lambda: True)
    monkeypatch.setattr(kernels, "_background", None)
    monkeypatch.setattr(kernels, "_deferred", False)
    monkeypatch.setattr(kernels, "_compiled", False)
    monkeypatch.setattr(kernels, "_policy", "auto")
    monkeypatch.delenv(kernels.KERNEL_ENV, raising=False)
    monkeypatch.setattr(notices, "_done", False)
    monkeypatch.setattr(atexit, "register", lambda fn: registered.append(fn))
    monkeypatch.setattr(sp, "Popen", lambda *a, **k: started.append(a) or object())
    monkeypatch.setattr(kernels, "_numpy_seconds", 1.5 * kernels.NUMBA_START_SECONDS)
    assert kernels.use_numpy_kernel(1.0)
    assert registered == [kernels.compile_in_background] and not started and kernels._background is None
    assert kernels.use_numpy_kernel(1.0) and len(registered) == 1          # registered once
    registered[0]()                                                         # the exit hook
    assert len(started) == 1 and kernels._background is not None
    # a long run: at once
    monkeypatch.setattr(kernels, "_background", None)
    monkeypatch.setattr(kernels, "_deferred", False)
    monkeypatch.setattr(kernels, "_numpy_seconds", kernels.LONG_RUN_SECONDS + 1.0)
    assert kernels.use_numpy_kernel(1.0)
    assert len(started) == 2 and len(registered) == 1


def test_a_nan_accuracy_estimate_warns():
    """A NaN step-doubling or Liouville estimate is a failed check: it warns, and names the speed
    (``nan > tolerance`` is False, so a plain comparison would pass it silently)."""
    import warnings as _warnings

    from rotorstab.analysis.monodromy import _warn_accuracy

    speeds = np.array([10.0, 20.0, 30.0])
    fine = np.array([1e-12, 1e-12, 1e-12])
    with _warnings.catch_warnings():
        _warnings.simplefilter("error", AccuracyWarning)
        _warn_accuracy(speeds, fine, fine, 1e-6, 1e-8)                     # all within tolerance: silent
    for liouville, step in ((fine, np.array([1e-12, np.nan, 1e-12])), (np.array([np.nan, 1e-12, 1e-12]), fine)):
        with pytest.warns(AccuracyWarning, match="1 of 3"):
            _warn_accuracy(speeds, liouville, step, 1e-6, 1e-8)
