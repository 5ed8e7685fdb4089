"""A map's verdict line and its grid units, on a 2-bladed rotor with one damper out.

The 2-bladed deck below (SI equivalents of an English-unit trial deck) is not monotonic in the
lag damper with blade 1's damper out: 4745 N·m·s/rad is stable over 220–280 rpm, 20000 is not
(the damped blade locks and the undamped one is left alone on the anisotropic hub). Independent
route: the linear time simulation's fitted growth rate at 250 rpm has the same sign as the
map's verdict for each value. The map therefore has no "minimum stable value", yet one value
passes, and its verdict line must say so instead of "no value meets".
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorstab.errors import InputError
from rotorstab.models.simple import Blade, SimpleModelParameters
from rotorstab.parameter_map import plot_stability_map, stability_map, verdict_text
from rotorstab.simulation import run_simulation
from rotorstab.study import as_model
from rotorstab.units import rpm_to_rad_per_s, ureg

SLUG, FT, LBF = 14.5939029, 0.3048, 4.4482216152605
SPEEDS = rpm_to_rad_per_s(np.linspace(220.0, 280.0, 13))


def _two_bladed(lag_damper):
    blade = Blade(mass=8.0 * SLUG, first_moment=75.0 * SLUG * FT, lag_inertia=900.0 * SLUG * FT ** 2,
                  lag_spring=0.0, lag_damper=lag_damper)
    return SimpleModelParameters(blades=(blade, blade), hinge_offset=1.1 * FT,
                                 hub_mass_x=500.0 * SLUG, hub_mass_y=240.0 * SLUG,
                                 hub_stiffness_x=85000.0 * LBF / FT, hub_stiffness_y=75000.0 * LBF / FT,
                                 hub_damping_x=3500.0 * LBF / FT, hub_damping_y=1750.0 * LBF / FT)


@pytest.fixture(scope="module")
def non_monotonic():
    return stability_map(_two_bladed(4745.0), "lag_damper", np.array([4745.0, 20000.0]), SPEEDS, damper_out=[1])


def test_the_map_is_not_monotonic_and_the_time_simulation_agrees(non_monotonic):
    assert non_monotonic["verdict"].values.tolist() == ["pass", "fail"]
    assert np.isnan(non_monotonic.attrs["minimum_stable_value"])
    # 30 s of simulation: the fitted rates equal those of 60 s to 1 % (-0.2310 against -0.2309 1/s at
    # c = 4745, 0.0449 against 0.0452 1/s at c = 20000), and cost half as much
    for c, grows in ((4745.0, False), (20000.0, True)):
        model = as_model(_two_bladed(c)).damper_out([1])
        sim = run_simulation(model, rpm_to_rad_per_s(250.0), 30.0)
        assert (sim.fit.rate > 0) is grows, (c, sim.fit.rate)


def test_verdict_line_names_the_passing_value(non_monotonic):
    text = verdict_text(non_monotonic)
    assert "no lag_damper" not in text and "4745" in text and "met only at" in text
    title = plot_stability_map(non_monotonic).axes[0].get_title()
    assert "no value" not in title and "4745" in title


def test_grid_quantity_is_converted_not_stripped():
    """3000 ft·lbf·s/rad is 3000 × 1.3558 N·m·s/rad (pint's own conversion, not the code's)."""
    q = ureg.Quantity([3000.0, 6000.0], "ft*lbf*s/rad")
    result = stability_map(_two_bladed(4745.0), "lag_damper", q, SPEEDS[:3], damper_out=[1])
    np.testing.assert_allclose(result["parameter"].values, q.to("N*m*s/rad").magnitude, rtol=1e-12)
    with pytest.raises(InputError, match="values"):
        stability_map(_two_bladed(4745.0), "lag_damper", ureg.Quantity([1.0], "m"), SPEEDS[:3])
