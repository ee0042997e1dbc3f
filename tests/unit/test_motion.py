"""Speed laws (vehicle_mbs.motion) and the trolleys that follow them."""

import numpy as np
import pytest
from scipy.integrate import quad

from vehicle_mbs.motion import Constant, Ramp
from vehicle_mbs.multibody.trolley import Trolleys

pytestmark = pytest.mark.unit


def test_ramp_distance_is_the_integral_of_its_speed():
    r = Ramp(90.0, 70.0, 0.8, 6.0)  # falls from 6 s to 31 s
    for t in (3.0, 6.0, 10.0, 31.0, 40.0):
        assert r.distance(t) == pytest.approx(quad(r, 0.0, t, points=[6.0, 31.0], limit=200)[0], rel=1e-12)
    assert r(0.0) == 90.0 and r(10.0) == pytest.approx(86.8) and r(40.0) == 70.0
    assert Constant(50.0).distance(2.0) == 100.0 and Constant(50.0)(7.0) == 50.0


def test_trolleys_move_by_the_distance_of_the_speed_law():
    """Straight ideal track: a held body's trolley is at x_b + D(t); without a law, x_b + V t; `place`
    moves its Exudyn ground there."""
    import exudyn as exu

    law = Ramp(80.0, 60.0, 2.0, 1.0)
    mbs = exu.SystemContainer().AddSystem()
    moving, constant = Trolleys(mbs, 80.0, law), Trolleys(mbs, 80.0)
    for tr in (moving, constant):
        tr.add((3.0, 0.0, 1.2))
    for t in (0.5, 4.0, 20.0):
        assert moving.poses(t)[0][0] == pytest.approx([3.0 + law.distance(t), 0.0, 1.2], rel=1e-14)
        assert constant.poses(t)[0][0] == pytest.approx([3.0 + 80.0 * t, 0.0, 1.2], rel=1e-14)
        assert np.array_equal(constant.poses(t)[1][0], np.eye(3))
    moving.place(4.0)
    assert np.asarray(mbs.GetObjectParameter(moving.grounds[0], "referencePosition")) == pytest.approx([3.0 + law.distance(4.0), 0.0, 1.2])
