"""Unit tests of the frequency response (vehicle_mbs.linear.response) and its pseudo-excitation ride index (vehicle_mbs.analysis.ride).
Each test states its reference and tolerance."""

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from vehicle_mbs.analysis.ride import C1_SI, ride_response, scenario_ride, sperling_discrete, sperling_log_grid, sperling_spectral
from vehicle_mbs.errors import ScenarioError
from vehicle_mbs.linear.assembly import LinearModel
from vehicle_mbs.linear.response import (
    alignment_psd,
    excitation_band,
    floor_rows,
    frequency_grid,
    receptance,
    wheelset_delays,
)
from vehicle_mbs.scenario import load_scenario
from vehicle_mbs.track import TrackIrregularity, spectrum

pytestmark = pytest.mark.unit

V = 300 / 3.6


SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "paper_350kmh.toml"


@pytest.fixture(scope="module")
def sc():
    return load_scenario(str(SCENARIO), ["run.speed=300 km/h"])


@pytest.fixture(scope="module")
def lm(sc):
    return LinearModel.from_scenario(sc)


def one_dof_model(m, c, k, f_eta, kl, km, cm):
    """A duck-typed one-DOF 'wheelset1.y' model: mass m, damper c, spring k to ground, creep damping
    2 f_eta / V (track input through ydot_t), creep stiffness kl (input through y_t), and a Maxwell
    element km in series with cm to ground."""
    part = lambda v: np.array([[v]])  # noqa: E731
    parts = {"M0": part(m), "Mb": part(0.0), "C0": part(c), "Cc": part(0.0), "Cv": part(2 * f_eta),
             "K0": part(k), "Kk": part(0.0), "Kl": part(kl), "Kp": part(0.0)}

    def matrices(speed, k=None, c=None, b=None, conicity=None):
        v = np.asarray(speed, float)[..., None, None]
        return (parts["M0"] + 0 * v, parts["C0"] + parts["Cv"] / v, parts["K0"] + parts["Kl"] + 0 * v)

    layout = SimpleNamespace(dofs=("wheelset1.y",), index={"wheelset1.y": 0}, n=1)
    return SimpleNamespace(layout=layout, parts=parts, matrices=matrices, G=np.array([[1.0]]), Km=np.array([km]),
                           rate=np.array([km / cm]), creep_scale=1.0, conicity=1.0,
                           damper=SimpleNamespace(k=0.0, c=0.0, b=0.0), params=SimpleNamespace(L_c=8.0, b_w=1.25))


def test_single_dof_against_closed_form():
    # m q'' + (c + 2 f_eta/V) q' + k_total q + Maxwell = kl y_t (the alignment enters through the
    # conicity term only, docs/model.md "Track input: the creepages"); Maxwell dynamic stiffness
    # km cm jw / (km + cm jw). Closed form H = kl / Z; tolerance 1e-12.
    m, c, k, f_eta, kl, km, cm = 1500.0, 2e3, 1e6, 1e5, 3e5, 2e5, 4e3
    model = one_dof_model(m, c, k, f_eta, kl, km, cm)
    f = np.geomspace(0.1, 50, 200)
    w = 2 * np.pi * f
    jw = 1j * w
    Z = -(w**2) * m + jw * (c + 2 * f_eta / V) + k + kl + km * cm * jw / (km + cm * jw)
    H = kl / Z
    np.testing.assert_allclose(receptance(model, V, f)[:, 0], H, rtol=1e-12)


def test_quasi_static_response_is_rigid_translation_with_delays(lm):
    # Long wavelength: the whole vehicle follows the track. Every lateral DOF moves with amplitude 1
    # (tolerance 1e-4 at f = 1e-3 Hz); yaw, roll and damper DOFs only with the track's slope, of
    # order w/V [rad/m] times at most l_cx for the dampers (bound 2 w/V l_cx). Delay sign: the rear
    # bogie's wheelsets lag the front bogie's by 2 L_c / V (group delay -phase/w; the bogies are
    # alike, tolerance 1e-4 s), and every wheelset follows the alignment under it: its delay is its
    # own tau_j (tolerance 1e-4 s; with the alignment rate in the lateral creepage, as before the
    # correction, the wheelsets lagged in between).
    f = np.array([1e-3])
    w = 2 * np.pi * f[0]
    q = receptance(lm, V, f)[0]
    lateral = np.array([d.endswith(".y") for d in lm.layout.dofs])
    np.testing.assert_allclose(np.abs(q[lateral]), 1.0, atol=1e-4)
    assert np.abs(q[~lateral]).max() < 2 * w / V * lm.params.l_cx
    labels, tau = wheelset_delays(lm, V)
    delay = np.array([-np.angle(q[lm.layout.index[label]]) / w for label in labels])
    np.testing.assert_allclose(delay[2:] - delay[:2], 2 * lm.params.L_c / V, atol=1e-4)
    np.testing.assert_allclose(delay, tau, atol=1e-4)


def test_delays_and_superposition(lm):
    # The combined response is the sum of the single-wheelset responses times e^{-j w tau_j};
    # tau_j = (x_1 - x_j)/V = (0, 2 b_w, 2 L_c, 2 L_c + 2 b_w)/V. Tolerance 1e-10.
    p = lm.params
    labels, tau = wheelset_delays(lm, V)
    assert labels == ["wheelset1.y", "wheelset2.y", "wheelset3.y", "wheelset4.y"]
    np.testing.assert_allclose(tau, np.array([0, 2 * p.b_w, 2 * p.L_c, 2 * p.L_c + 2 * p.b_w]) / V, rtol=1e-14)
    f = np.geomspace(0.3, 30, 37)
    each = receptance(lm, V, f, separate=True)
    combined = receptance(lm, V, f)
    phase = np.exp(-2j * np.pi * f[:, None] * tau[None, :])
    np.testing.assert_allclose(combined, np.einsum("fnj,fj->fn", each, phase), rtol=1e-10, atol=1e-14)


def test_pseudo_excitation_equals_cross_spectral_sum(lm):
    # PEM: G = |sum_j H_j e^{-j w tau_j}|^2 S_f. Direct: G = sum_jk H_j S_jk H_k^*, with the track's
    # cross-spectral matrix S_jk = S_f e^{-j w (tau_j - tau_k)}. Tolerance 1e-10.
    band = (0.5, 30.0)
    r = ride_response(lm, V, "tbt3352", band, points=120)
    Hj = receptance(lm, V, r.f, separate=True)  # (nf, n, nw)
    w2 = (2 * np.pi * r.f) ** 2
    Ha = -w2[:, None, None] * np.einsum("rn,fnj->frj", floor_rows(lm), Hj)  # (nf, 2, nw)
    _, tau = wheelset_delays(lm, V)
    Sjk = r.input_psd[:, None, None] * np.exp(-2j * np.pi * r.f[:, None, None] * (tau[:, None] - tau[None, :]))
    G = np.einsum("frj,fjk,frk->fr", Ha, Sjk, Ha.conj()).real
    np.testing.assert_allclose(r.psd_front, G[:, 0], rtol=1e-10)
    np.testing.assert_allclose(r.psd_rear, G[:, 1], rtol=1e-10)


def test_alignment_psd_conserves_variance():
    # int S_f df over f1..f2 = int S(Omega) dOmega over 2 pi f1/V .. 2 pi f2/V (one-sided both);
    # tolerance 1e-6 (fine trapezoid grids of the same points).
    f = np.geomspace(1.0, 20.0, 20001)
    omega = 2 * np.pi * f / V
    var_f = np.trapezoid(alignment_psd("tbt3352", V, f), f)
    var_omega = np.trapezoid(spectrum("tbt3352", "alignment")(omega), omega)
    assert var_f == pytest.approx(var_omega, rel=1e-6)
    # value at one point: S_f = 2 pi S(Omega) / V
    assert alignment_psd("german-low", V, 2.0) == pytest.approx(2 * np.pi / V * spectrum("german-low", "alignment")(2 * np.pi * 2 / V))


def test_band_is_clipped_like_the_realisation():
    # TB/T 3352 is defined for 0.005-0.5 1/m: at 300 km/h 0.4167-41.7 Hz; the realisation's band of
    # the scenario's 0.3-30 Hz is the same.
    lo, hi = excitation_band("tbt3352", V, 0.3, 30.0)
    assert (lo, hi) == pytest.approx((0.005 * V, 30.0), rel=1e-12)
    irr = TrackIrregularity.realise("tbt3352", 200.0, (V / 30.0, V / 0.3), seed=1)
    lam_min, lam_max = irr.bands["alignment"]
    assert (V / lam_max, V / lam_min) == pytest.approx((lo, hi), rel=1e-12)
    assert excitation_band("german-low", V, 0.3, 30.0) == (0.3, 30.0)
    with pytest.raises(ScenarioError, match="outside the validity"):
        excitation_band("tbt3352", V, 50.0, 60.0)


@pytest.mark.parametrize("f0", [0.8, 2.0, 7.0])
def test_sperling_spectral_equals_discrete_for_a_sinusoid(f0):
    # A sine of peak A [m/s^2] at f0: a PSD peak of area A^2/2 (Gaussian, 0.1 % wide, on the log grid).
    # Eq 17 with C1_SI must equal eq 16 (module ride's consistent constants); tolerance 1e-4.
    A = 0.2
    f = frequency_grid((0.3, 30.0), 20001)
    s = 1e-3 * f0
    G = A**2 / 2 * np.exp(-0.5 * ((f - f0) / s) ** 2) / (s * np.sqrt(2 * np.pi))
    assert sperling_log_grid(f, G) == pytest.approx(sperling_discrete(A, f0), rel=1e-4)


def test_batched_sperling_matches_analysis_module():
    # The batched trapezoid (in ln f) against analysis.ride.sperling_spectral (trapezoid in f) on a
    # smooth PSD; tolerance 1e-5 (both converge on this grid).
    f = frequency_grid((0.4, 30.0), 4000)
    G = np.stack([1e-4 / (1 + (f - 5) ** 2), 2e-4 * np.exp(-f / 4)])
    W = sperling_log_grid(f, G)
    for i in range(2):
        assert W[i] == pytest.approx(sperling_spectral(f, G[i], band=(0.4, 30.0), c1=C1_SI), rel=1e-5)


def test_batch_equals_single(lm):
    # Broadcast (2, 3) batch over k, c, b, conicity equals the loop of scalar calls; tolerance 1e-12.
    k = np.array([5e6, 1.2e7, 2e7])
    c = np.array([[3e5], [2e6]])
    b = np.array([0.0, 5e3, 1e4])
    lam = np.array([[0.05], [0.3]])
    band = (0.5, 30.0)
    r = ride_response(lm, V, "tbt3352", band, k=k, c=c, b=b, conicity=lam, points=60)
    assert r.W_front.shape == (2, 3) and r.psd_rear.shape == (2, 3, 60)
    for i in range(2):
        for j in range(3):
            one = ride_response(lm, V, "tbt3352", band, k=k[j], c=c[i, 0], b=b[j], conicity=lam[i, 0], points=60)
            assert r.W_front[i, j] == pytest.approx(float(one.W_front), rel=1e-12)
            assert r.W_rear[i, j] == pytest.approx(float(one.W_rear), rel=1e-12)
            np.testing.assert_allclose(r.psd_front[i, j], one.psd_front, rtol=1e-12)


def test_scenario_ride_and_grid_convergence(sc):
    # W of the default vehicle at 300 km/h (stable, hunting -zeta = 0.029) changes by < 1e-4 relative
    # from the default 400 to 1600 frequencies; W_max is the larger of front and rear.
    r = scenario_ride(sc)
    fine = scenario_ride(sc, points=1600)
    assert float(r.W_front) == pytest.approx(float(fine.W_front), rel=1e-4)
    assert float(r.W_rear) == pytest.approx(float(fine.W_rear), rel=1e-4)
    assert float(r.W_max) == max(float(r.W_front), float(r.W_rear))
    assert r.band[0] == pytest.approx(0.005 * V) and r.c1 == C1_SI
    assert 1.0 < float(r.W_max) < 4.0


def test_ride_needs_a_spectrum_and_a_car_body(sc):
    with pytest.raises(ScenarioError, match="track.irregularity"):
        scenario_ride(sc.with_changes(track={"irregularity": "none"}))
    bogie = load_scenario("bogie")
    with pytest.raises(ScenarioError, match="car body"):
        floor_rows(LinearModel.from_scenario(bogie))
    assert math.isfinite(float(scenario_ride(sc.with_changes(track={"irregularity": "german-low"})).W_max))


def test_ride_command(tmp_path, capsys):
    # `vehicle-mbs ride --json`: W_front, W_rear, W_max at a stable point; exit 1 and no W where the
    # linear model is unstable (the default scenario at 350 km/h); --scale paper is 0.83 times eq16.
    import json

    from vehicle_mbs.cli import main

    assert main(["ride", str(SCENARIO), "--set", "run.speed=300 km/h", "--json", "--plot", str(tmp_path / "p.png")]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["stable"] and r["W_max"] == max(r["W_front"], r["W_rear"]) and (tmp_path / "p.png").exists()
    assert main(["ride", str(SCENARIO), "--set", "run.speed=300 km/h", "--json", "--scale", "paper"]) == 0
    assert json.loads(capsys.readouterr().out)["W_front"] == pytest.approx(0.83 * r["W_front"], rel=1e-12)
    assert main(["ride", str(SCENARIO), "--json"]) == 1
    r = json.loads(capsys.readouterr().out)
    assert not r["stable"] and r["W_max"] is None and r["least_stable_zeta"] > 0
