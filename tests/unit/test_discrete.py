"""Exact discretisation of the eigen model (vehicle_mbs/linear/discrete.py): exactness against the
matrix exponential and an accurate ODE solution, step independence, the run loop's reordering, the
input matrix against the frequency response, and bad input."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from vehicle_mbs.errors import ScenarioError
from vehicle_mbs.linear.assembly import LinearModel
from vehicle_mbs.linear.discrete import DiscreteLinear, propagate, simulate_linear
from vehicle_mbs.linear.response import receptance, wheelset_delays
from vehicle_mbs.scenario import load_scenario

pytestmark = pytest.mark.unit

SPEED = 250 / 3.6  # m/s, below the linear critical speed (324 km/h) of the default vehicle


def scenario(*sets):
    return load_scenario("scenarios/paper_350kmh.toml", ["run.speed=250 km/h", *sets])


@pytest.fixture(scope="module")
def model():
    return DiscreteLinear(LinearModel.from_scenario(scenario()), SPEED, 1e-3)


class PiecewiseLinear:
    """A track feed (TrackFeed.inputs convention) linear between knots [s]: alignment [m] and rate
    [m/s] per wheelset, each interpolated on its own."""

    def __init__(self, knots, alignment, rate):
        self.knots, self.alignment, self.rate = knots, alignment, rate

    def inputs(self, t):
        t = np.asarray(t, dtype=float)
        a = np.array([np.interp(t, self.knots, v) for v in self.alignment])
        r = np.array([np.interp(t, self.knots, v) for v in self.rate])
        return a, r

    def w(self, t):
        """The discrete model's input at time t [s]: the alignments (the rate does not enter)."""
        return self.inputs(np.atleast_1d(t))[0][:, 0]


def test_free_response_equals_matrix_exponential():
    # a kicked run (no track) sampled at 200 Hz equals expm(A t) x0 at the sample times; the
    # recursion composes Phi^5 per sample, so only round-off separates them (measured 6e-15, required 1e-10)
    sc = scenario("track.irregularity=none", "track.kick=1 mm")
    out = simulate_linear(sc, duration=2.0, states=True)
    lm = LinearModel.from_scenario(sc)
    A = lm.state_matrix(SPEED)
    x0 = np.zeros(lm.layout.n_states)
    x0[lm.layout.index["wheelset1.y"]] = 1e-3
    exact = np.array([expm(A * t) @ x0 for t in out["time"][::20]])[:, : lm.layout.n]
    got = out["q"][::20]
    assert np.abs(got - exact).max() <= 1e-10 * np.abs(exact).max()


def test_first_order_hold_is_exact_for_a_ramp(model):
    # x' = A x + B w with w linear in t: the FOH recursion equals an accurate ODE solution
    # (DOP853, rtol 1e-10, atol 1e-15 m) at the sample times; measured 2.7e-10 relative, required 1e-8
    # (a zero-order hold, Gamma1 = 0, is 1.3e-3 off)
    rng = np.random.default_rng(3)
    nw = len(model.wheelsets)
    start, slope = rng.normal(0, 1e-3, 2 * nw), rng.normal(0, 2e-3, 2 * nw)
    knots = np.array([0.0, 1.0])
    feed = PiecewiseLinear(knots, [[start[j], start[j] + slope[j]] for j in range(nw)],
                           [[start[nw + j], start[nw + j] + slope[nw + j]] for j in range(nw)])
    out = model.run(feed, 1000, 10, states=True)
    sol = solve_ivp(lambda t, x: model.A @ x + model.B @ feed.w(t), (0.0, 0.99), np.zeros(len(model.A)),
                    method="DOP853", t_eval=out["time"], rtol=1e-10, atol=1e-15)
    n = model.lm.layout.n
    ref = sol.y[:n].T
    assert np.abs(out["q"] - ref).max() <= 1e-8 * np.abs(ref).max()


def test_step_independent_for_input_linear_at_the_coarse_step():
    # an input piecewise linear with knots every 2 ms is held exactly at 2 ms and at 1 ms: the two
    # discretisations agree at the common samples (every 10 ms) to round-off (measured 8e-15, required 1e-10)
    lm = LinearModel.from_scenario(scenario())
    rng = np.random.default_rng(5)
    knots = np.arange(0.0, 1.0001, 2e-3)
    feed = PiecewiseLinear(knots, rng.normal(0, 1e-3, (4, len(knots))), rng.normal(0, 5e-2, (4, len(knots))))
    coarse = DiscreteLinear(lm, SPEED, 2e-3).run(feed, 500, 5)
    fine = DiscreteLinear(lm, SPEED, 1e-3).run(feed, 1000, 10)
    assert np.array_equal(coarse["time"].round(12), fine["time"].round(12))
    for name in ("carbody_acc_front", "frame_acc", "wheelset_y_rel"):
        assert np.abs(coarse[name] - fine[name]).max() <= 1e-10 * np.abs(fine[name]).max(), name


def test_sample_recursion_equals_step_recursion(model):
    # the recursion from sample to sample (Phi^stride, composed input matrices) equals stepping every
    # step and keeping every stride-th state
    rng = np.random.default_rng(7)
    knots = np.linspace(0.0, 0.5, 40)
    feed = PiecewiseLinear(knots, rng.normal(0, 1e-3, (4, 40)), rng.normal(0, 5e-2, (4, 40)))
    every = model.run(feed, 500, 1)
    lifted = model.run(feed, 500, 5)
    for name in ("carbody_acc_rear", "wheelset_y_rel"):
        assert np.abs(every[name][::5] - lifted[name]).max() <= 1e-11 * np.abs(every[name]).max(), name


def test_stretches_side_by_side_equal_the_plain_loop():
    # propagate reorders the recursion into stretches run side by side (N not a multiple of them)
    rng = np.random.default_rng(11)
    n = 6
    Phi = expm(rng.normal(0, 0.3, (n, n)) - 2 * np.eye(n)) * 0.9
    F = rng.normal(size=(1001, n))
    x = rng.normal(size=n)
    X, end = propagate(Phi, x, F)
    ref = np.empty((1002, n))
    ref[0] = x
    for k in range(1001):
        ref[k + 1] = Phi @ ref[k] + F[k]
    assert np.abs(X - ref[:-1]).max() <= 1e-12 * np.abs(ref).max()
    assert np.abs(end - ref[-1]).max() <= 1e-12 * np.abs(ref).max()


def test_input_matrix_agrees_with_the_frequency_response(model):
    # (j w I - A)^-1 B e^{-j w tau} is the receptance of response.py (delays tau_j): the same track
    # input in both paths
    lm, n = model.lm, model.lm.layout.n
    f = np.array([0.7, 2.3, 8.0])
    ref = receptance(lm, SPEED, f)
    tau = wheelset_delays(lm, SPEED)[1]
    for fk, q_ref in zip(f, ref):
        jw = 2j * math.pi * fk
        delay = np.exp(-jw * tau)
        x = np.linalg.solve(jw * np.eye(len(model.A)) - model.A, model.B @ delay)
        assert np.abs(x[:n] - q_ref).max() <= 1e-9 * np.abs(q_ref).max()


def test_accelerations_from_the_state_equation(model):
    # the floor acceleration output (state equation) equals the second difference of the floor
    # displacement of the sampled states (central differences at 1 ms on a response below 30 Hz:
    # error of order (2 pi 30 Hz * 1 ms)^2 / 12 = 3e-3; required 1e-2)
    rng = np.random.default_rng(13)
    knots = np.linspace(0.0, 1.0, 11)
    feed = PiecewiseLinear(knots, rng.normal(0, 1e-3, (4, 11)), np.zeros((4, 11)))
    out = model.run(feed, 1000, 1, states=True)
    p, ix = model.lm.params, model.lm.layout.index
    q = out["q"]
    y = q[:, ix["carbody.y"]] + p.L_c * q[:, ix["carbody.psi"]] - (p.h_floor - p.h_c) * q[:, ix["carbody.phi"]]
    diff = (y[2:] - 2 * y[1:-1] + y[:-2]) / 1e-3**2
    a = out["carbody_acc_front"][1:-1]
    assert np.abs(diff - a).max() <= 1e-2 * np.abs(a).max()


@pytest.mark.parametrize("sets, key", [(["wheel_rail.contact=profiles"], "wheel_rail.contact"),
                                       (["yaw_damper.blow_off_force=2 kN"], "yaw_damper.blow_off_force"),
                                       (["yaw_damper.stroke_limit=20 mm"], "yaw_damper.stroke_limit")])
def test_refuses_what_the_linear_model_does_not_have(sets, key):
    with pytest.raises(ScenarioError, match=key):
        simulate_linear(scenario(*sets), duration=1.0)
