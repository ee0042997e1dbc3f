"""Time integration of the 3-D vehicle under the paper's assumptions (run.physics = 'paper', whose
linearisation is the eigen model's) against the eigen model (issue 5 'must show'; issue 12, item 4).
Numbers: validation/time_domain.md."""

import numpy as np
import pytest

from vehicle_mbs.analysis.growth import critical_speed_time_domain, growth_rate
from vehicle_mbs.linear.assembly import LinearModel
from vehicle_mbs.linear.modes import compute_modes
from vehicle_mbs.linear.stability import critical_speed
from vehicle_mbs.multibody import signals
from vehicle_mbs.multibody.physics import PAPER
from vehicle_mbs.multibody.simulate import simulate_scenario
from vehicle_mbs.scenario import load_scenario

pytestmark = pytest.mark.integration


def scenario(*sets):
    return load_scenario("scenarios/paper_350kmh.toml", ["run.physics=paper", *sets])


def hunting_eigenvalue(sc):
    m = compute_modes(LinearModel.from_scenario(sc), sc.run.speed)
    return m.eigenvalues[m.hunting]


@pytest.mark.parametrize("sets", [["run.speed=300 km/h"], ["yaw_damper.b=0 kg", "run.speed=280 km/h"],
                                  ["wheel_rail.conicity=0.05", "run.speed=120 km/h"]])
def test_kicked_decay_equals_hunting_eigenvalue(sets):
    # issue 5: decay rate and frequency fitted from a kicked run below the critical speed equal the
    # hunting eigenvalue within 2 %; validation/time_domain.md: 3e-4 or better at the default step of 1 ms
    sc = scenario(*sets)
    s_eig = hunting_eigenvalue(sc)
    s_fit = growth_rate(sc, sc.run.speed, PAPER).fit.nearest(s_eig)
    assert s_fit.real == pytest.approx(s_eig.real, rel=0.02)
    assert s_fit.imag == pytest.approx(s_eig.imag, rel=0.02)


@pytest.mark.slow
def test_second_order_step_convergence():
    # generalized-alpha is second-order: halving the step divides the error of the fitted hunting
    # eigenvalue by about 4 (between 3 and 5 accepted)
    sc = scenario("run.speed=300 km/h")
    s_eig = hunting_eigenvalue(sc)
    errors = []
    for h in (2e-3, 1e-3, 5e-4):
        s_fit = growth_rate(sc, sc.run.speed, PAPER, duration=3.0, step=h).fit.nearest(s_eig)
        errors.append(abs(s_fit - s_eig) / abs(s_eig))
    assert 3.0 < errors[0] / errors[1] < 5.0 and 3.0 < errors[1] / errors[2] < 5.0


def test_time_domain_critical_speed_equals_eigen_near_it():
    # issue 5: within 1 %; bracketed +-10 km/h around the eigen model's critical speed (the full search: below)
    sc = scenario()
    ei = critical_speed(LinearModel.from_scenario(sc), 100 / 3.6, 800 / 3.6)
    td = critical_speed_time_domain(sc, ei.speed - 10 / 3.6, ei.speed + 10 / 3.6, points=2, tol_kmh=0.5)
    assert td.speed == pytest.approx(ei.speed, rel=0.01)
    assert td.frequency_hz == pytest.approx(ei.frequency_hz, rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("sets", [[], ["yaw_damper.b=0 kg"], ["wheel_rail.conicity=0.05", "yaw_damper.b=0 kg"]])
def test_time_domain_critical_speed_equals_eigen(sets):
    # issue 5: within 1 %, searched from 100 to 800 km/h
    sc = scenario(*sets)
    lo, hi = 100 / 3.6, 800 / 3.6
    td = critical_speed_time_domain(sc, lo, hi)
    ei = critical_speed(LinearModel.from_scenario(sc), lo, hi)
    assert td.speed == pytest.approx(ei.speed, rel=0.01)
    assert td.frequency_hz == pytest.approx(ei.frequency_hz, rel=0.01)


@pytest.mark.slow
def test_track_excitation_gives_the_same_critical_speed():
    # the stability of the linear model does not depend on the input: a stretch of irregular track
    # instead of the kick brackets the same speed (within 1 %)
    sc = scenario('track.irregularity="tbt3352"')
    lo, hi = 200 / 3.6, 500 / 3.6
    kick = critical_speed_time_domain(sc, lo, hi, points=4)
    track = critical_speed_time_domain(sc, lo, hi, points=4, excitation="track")
    assert track.speed == pytest.approx(kick.speed, rel=0.01)


def test_unstable_run_stops_as_diverged_with_data():
    sc = scenario("run.speed=700 km/h", "track.kick=2 mm")
    _, rec = simulate_scenario(sc, 30.0)
    assert rec.status == "diverged" and "flange clearance" in rec.message
    assert 0 < rec.time[-1] < 30.0 and np.abs(rec.wheelset_y_rel).max() > 7e-3


@pytest.mark.parametrize("model", ["pure-stiffness", "pure-damping"])
def test_limiting_damper_models_record_yaw_damper_signals(model):
    # the limiting models have no series spring; their strokes are recorded (4 for type2), the force
    # of the pure stiffness too: a spring k between the car body and frame points, F = k * stroke exactly
    sc = scenario(f'yaw_damper.model="{model}"', "run.speed=200 km/h", "track.kick=1 mm")
    m, rec = simulate_scenario(sc, 0.5)
    a = signals.compute(m, rec, slice(None), sc.vehicle.params.h_floor)
    assert a["yaw_damper_stroke"].shape[1] == 4 and np.abs(a["yaw_damper_stroke"]).max() > 0
    if model == "pure-stiffness":
        assert np.allclose(a["yaw_damper_force"], sc.yaw_damper.k_series * a["yaw_damper_stroke"], rtol=1e-12, atol=0)
    else:
        assert "yaw_damper_force" not in a
