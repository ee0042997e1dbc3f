"""The fast linear path (vehicle_mbs/linear/discrete.py) against the 3-D vehicle under the paper's
assumptions (run.physics = 'paper', whose linearisation is the eigen model's; conicity contact, linear
Kalker creep), at small amplitude: the same scenario on the same irregular track (TB/T 3352, seed 1,
faded in over 1 s), 250 km/h (below the linear critical speed of 324 km/h), 5 s, step 1 ms, 200 Hz
output (issue 12, item 5).

The discrete path is exact for the held input; the 3-D run carries the error of generalized-alpha,
second order in the step: the relative phase error of a mode of frequency f is about (2 pi f h)^2 / 12,
3e-3 at the top of the excitation band (30 Hz) at 1 ms, where the frame accelerations have their
content; the car body and wheelset signals lie lower. Beyond that the two differ by what the 3-D model
adds to the linear equations (large-rotation kinematics: second order in the amplitude, mm and mrad
here) and by the track input: the 3-D model reads the irregularity sampled every 5 cm along the track
(multibody.simulate.TRACK_STEP), the discrete path the feed sampled in time (track_alignment: 1.8e-4).

Both take the alignment through the rolling-radius difference only: the lateral creepage is that of
a wheel on a rail fixed in space, eta = ydot/V - psi, without the alignment rate (docs/model.md,
"Track input: the creepages"; before that correction the eigen model carried (ydot - ydot_t)/V and
the signals differed by 1.2-2.1 times their maxima). The eigen model has the alignment as its only
track input; the 3-D vehicle's rigid normal contact holds the wheelsets' bounce and roll at the
track's, so it also feels the cross level (imposed wheelset roll, passed on by the suspension): the
3-D runs here take the alignment alone, and test_cross_level_is_felt_by_the_3d_model measures the
rest. Measured at 1 ms: 7.4e-4, 9.3e-4 (car body front, rear), 5.3e-3 (frames) and 4.3e-4
(wheelsets) of each signal's maximum, 3.95-4.03 times that at 2 ms: the generalized-alpha error.
"""

import numpy as np
import pytest


from vehicle_mbs.analysis.ride import sperling_time_domain
from vehicle_mbs.analysis.stability_criteria import assess_bogie_stability
from vehicle_mbs.linear.discrete import simulate_linear
from vehicle_mbs.multibody import signals
from vehicle_mbs.multibody.simulate import simulate_scenario
from vehicle_mbs.analysis.summary import SETTLE
from vehicle_mbs.scenario import load_scenario

pytestmark = pytest.mark.integration

DURATION = 5.0  # s
SIGNALS = ("carbody_acc_front", "carbody_acc_rear", "frame_acc", "wheelset_y_rel")


def scenario(step="1 ms"):
    return load_scenario("scenarios/paper_350kmh.toml", ["run.speed=250 km/h", "track.irregularity=tbt3352",
                                                         f"run.step={step}"])


def exudyn(sc, duration=DURATION, components=("alignment",)):
    """The 3-D vehicle under the paper's assumptions over the scenario's track (its irregularity
    `components`: by default the alignment, the eigen model's only input): time, status, message and
    the signals."""
    model, rec = simulate_scenario(sc.with_changes(run={"model": "multibody", "physics": "paper"}), duration, components=components)
    return {"time": rec.time, "status": rec.status, "message": rec.message,
            **signals.compute(model, rec, slice(None), sc.vehicle.params.h_floor)}


def difference(fast, ref, name):
    """max |fast - ref| / max |ref| [-]."""
    return np.abs(fast[name] - ref[name]).max() / np.abs(ref[name]).max()


@pytest.fixture(scope="module")
def runs():
    return {h: (simulate_linear(scenario(h), duration=DURATION), exudyn(scenario(h))) for h in ("1 ms", "2 ms")}


def test_same_samples_and_input(runs):
    fast, ref = runs["1 ms"]
    assert len(fast["time"]) == len(ref["time"])
    assert np.abs(fast["time"] - ref["time"]).max() < 1e-9
    assert difference(fast, ref, "track_alignment") < 5e-4  # the same track, sampled in time and in distance (measured 1.8e-4)
    assert fast["status"] == "complete" and fast["message"] == ""


@pytest.mark.parametrize("name, tolerance", [("carbody_acc_front", 4e-3), ("carbody_acc_rear", 4e-3),
                                             ("frame_acc", 1e-2), ("wheelset_y_rel", 3e-3)])
def test_signals_agree_at_1ms(runs, name, tolerance):
    fast, ref = runs["1 ms"]
    assert difference(fast, ref, name) < tolerance


def test_difference_is_the_integrators_second_order_error(runs):
    # halving Exudyn's step divides the difference by about 4 (measured 3.96-4.0): it is the
    # generalized-alpha error, which vanishes as h^2, not a modelling difference
    for name in SIGNALS:
        ratio = difference(*runs["2 ms"], name) / difference(*runs["1 ms"], name)
        assert 3.5 < ratio < 4.5, name


def test_ride_check_agrees(runs):
    # time-domain Sperling index (as vehicle_mbs.analysis.summary.summarise: after SETTLE, band 0.5-40 Hz)
    # within 1e-3 relative (measured 4e-5 front, 6e-6 rear), and the EN 14363 sliding rms of the
    # frame acceleration (f0 from the spectrum) within 1e-2 (measured 3.4e-3, 3.1e-3). One sample
    # mask for both, from the fast path's exact times: a record starting one sample later (a mask on
    # Exudyn's times, 1e-13 s early, gives that) moves W by 5e-4 and the first-window frame rms by 5 %.
    fast, ref = runs["1 ms"]
    use = fast["time"] >= SETTLE - 1e-9
    fs = 200.0
    sc = scenario()
    for name in ("carbody_acc_front", "carbody_acc_rear"):
        w_fast, w_ref = (sperling_time_domain(r[name][use], fs, (0.5, 40.0)) for r in (fast, ref))
        assert w_fast == pytest.approx(w_ref, rel=1e-3), name
    p = sc.vehicle.params
    for k in (0, 1):
        a_fast, a_ref = (assess_bogie_stability(r["frame_acc"][use, k], fs, sc.run.speed, p.m_f + 2 * (p.m_w + p.m_m))
                         for r in (fast, ref))
        assert a_fast.max_rms == pytest.approx(a_ref.max_rms, rel=1e-2)


def test_stops_at_the_flange_clearance_like_exudyn():
    # above the linear critical speed (the default 350 km/h) both runs stop as diverged at the same
    # sample (measured: t = 2.875 s, 8.2 mm, the same message), the sample beyond the clearance kept
    sc = load_scenario("scenarios/paper_350kmh.toml")
    fast = simulate_linear(sc, duration=6.0)
    ref = exudyn(sc, 6.0)
    assert fast["status"] == ref["status"] == "diverged"
    assert fast["message"] == ref["message"]
    assert len(fast["time"]) == len(ref["time"])


def test_cross_level_is_felt_by_the_3d_model(runs):
    # with every component of the TB/T 3352 realisation the 3-D run differs from the fast path (which has
    # the alignment only) by far more than the integrator's error (measured 0.25 car body front, 0.67
    # frames, 0.16 wheelsets of each maximum; 0.36 car body rear); without the cross level (alignment
    # and gauge: measured 7.1e-4 car body front, 5.3e-3 frames) it agrees as on the alignment alone
    fast, _ = runs["1 ms"]
    ref = exudyn(scenario(), components=None)
    assert difference(fast, ref, "frame_acc") > 0.1 and difference(fast, ref, "carbody_acc_front") > 0.05
    ref = exudyn(scenario(), components=("alignment", "gauge", "vertical"))
    assert difference(fast, ref, "carbody_acc_front") < 4e-3 and difference(fast, ref, "frame_acc") < 1e-2
