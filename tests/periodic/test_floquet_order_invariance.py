"""The reported Floquet modes do not depend on the order in which ``eig`` returns the exponents.

Where a conjugate pair of multipliers turns real (an overdamped lag root pair, or a frequency locked
to a multiple of Ω), which tracked branch receives which real root is a tie that round-off breaks.
The reported member must not follow that tie: at equal frequencies it is the less damped root (the
conservative one), so every permutation of the raw exponents at every speed gives the same modes.
The case is the Hammond rotor with one damper out, 10–400 rpm, whose pairs turn real near 29 and
105 rpm.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from rotorstab.analysis import floquet as fl
from rotorstab.io.deck import load_example
from rotorstab.models.simple import SimpleModel


@pytest.fixture(scope="module")
def captured():
    system = SimpleModel(load_example("hammond-si").parameters.with_blade(0, lag_damper=0.0)).rotating_system()
    speeds = np.linspace(10.0, 400.0, 391) * np.pi / 30.0
    calls = []
    original = fl.continuous_modes

    def capture(*args, **kwargs):
        calls.append((args, kwargs))
        return original(*args, **kwargs)

    fl.continuous_modes = capture
    try:
        sweep = fl.floquet_sweep(system, speeds)
    finally:
        fl.continuous_modes = original
    return sweep, calls[0]


def _permuted(args, perm):
    exponents, partners, rotor_speed, period, segments, harmonic, share, coefficient, amplitude, vectors = args
    rows = np.arange(perm.shape[0])[:, None]
    inverse = np.argsort(perm, axis=1)
    return (exponents[rows, perm], inverse[rows, partners[rows, perm]], rotor_speed, period, segments,
            harmonic[rows, perm], share[rows, perm], coefficient[rows, perm], amplitude[rows, perm],
            vectors[rows[:, :, None], np.arange(vectors.shape[1])[None, :, None], perm[:, None, :]])


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1))
def test_reported_modes_do_not_depend_on_the_raw_order(captured, seed):
    sweep, (args, kwargs) = captured
    m, n2 = args[0].shape
    perm = np.argsort(np.random.default_rng(seed).random((m, n2)), axis=1)
    eigenvalues = fl.continuous_modes(*_permuted(args, perm), **kwargs)[0]
    reference = np.sort_complex(sweep.eigenvalues)
    assert np.allclose(np.sort_complex(eigenvalues), reference, rtol=0, atol=1e-9)


def _one_mode(real_roots):
    """Inputs of ``continuous_modes`` for one mode: a conjugate pair at two speeds, then a real pair
    ``real_roots`` (in that raw order) at two more, all at harmonic 0 with a single harmonic."""
    from rotorstab.analysis.floquet_frequency import KEEP_HARMONICS

    exponents = np.array([[-1 + 1j, -1 - 1j], [-1 + 0.5j, -1 - 0.5j], real_roots[0], real_roots[1]], dtype=complex)
    partners = np.array([[1, 0], [1, 0], [0, 1], [0, 1]])
    rotor_speed = np.array([10.0, 10.1, 10.2, 10.3])
    m = rotor_speed.size
    harmonic = np.zeros((m, 2, KEEP_HARMONICS), dtype=int)
    share = np.zeros((m, 2, KEEP_HARMONICS))
    share[:, :, 0] = 1.0
    coefficient = np.zeros((m, 2, KEEP_HARMONICS, 1), dtype=complex)
    coefficient[:, :, 0, 0] = 1.0
    return (exponents, partners, rotor_speed, rotor_speed.copy(), np.ones(m, dtype=int), harmonic, share,
            coefficient, np.ones((m, 2, 1)), np.broadcast_to(np.eye(2, dtype=complex), (m, 2, 2)).copy())


@pytest.mark.parametrize("swap", [False, True])
def test_a_pair_turned_real_reports_its_less_damped_root(swap):
    """The tracking cannot tell which branch of the conjugate pair each real root continues (both
    predictions are −1): whichever it gives them, the reported root is the less damped one, at the
    first real speed and after it (a near-double real root, within NEAR_DOUBLE, then keeps it)."""
    roots = [[-0.98, -1.02], [-0.97, -1.03]]
    if swap:
        roots = [r[::-1] for r in roots]
    eigenvalues = fl.continuous_modes(*_one_mode(np.array(roots)))[0]
    assert eigenvalues[:, 0].tolist() == [-1 + 1j, -1 + 0.5j, -0.98, -0.97]
