"""Nonlinear wheel-rail contact on real profiles (issue 6, item 4) and its small-amplitude limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vehicle_mbs.mbs.integrate import MemorySink, simulate
from vehicle_mbs.mbs.nonlinear_contact import FLANGE_STIFFNESS, linearisation_check, nonlinear_contact, profile_table
from vehicle_mbs.scenario import load_scenario


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("type2", {"wheel_rail": {"contact": "profiles"}})


def test_small_amplitude_matches_linear_model(scenario):
    """Must show: Exudyn linearisation of the profile model at the centre = the linear model with the
    implied conicity and creep coefficients, hunting eigenvalue within 1 % (gravity and spin off)."""
    r = linearisation_check(scenario)
    assert r["relative_difference"] < 0.01
    assert r["relative_difference"] < 1e-4  # measured 1.1e-6
    assert 0.05 < r["implied"]["conicity"] < 0.5


@pytest.mark.parametrize("law", ["kalker-linear", "shen-hedrick-elkins", "polach"])
def test_forces_antisymmetric_and_saturated(scenario, law):
    c = nonlinear_contact(scenario.with_changes(wheel_rail={"creep": law}), 1)
    for u in (1e-3, 3e-3, 5e-3):
        F1, M1 = c.forces(u, 1e-3, 0.01, 0.02, 0.0)
        F2, M2 = c.forces(-u, -1e-3, -0.01, -0.02, 0.0)
        assert F1 == pytest.approx(-F2, rel=1e-9, abs=1e-6) and M1 == pytest.approx(-M2, rel=1e-9, abs=1e-6)
    assert c.forces(0.0, 0.0, 0.0, 0.0, 0.0) == pytest.approx((0.0, 0.0), abs=1e-6)
    if law != "kalker-linear":
        (FxL, FyL, FxR, FyR), (_, _, _, _, _, _, NL, NR) = c.wheel_forces(2e-3, 0.02, 0.5, 0.5, 50.0)
        assert math.hypot(FxL, FyL) <= c.mu * NL * (1 + 1e-12) and math.hypot(FxR, FyR) <= c.mu * NR * (1 + 1e-12)


def test_gravitational_stiffness_and_flange_spring(scenario):
    c = nonlinear_contact(scenario, 1, spin=False)
    tab = profile_table(scenario)
    F, _ = c.forces(2e-3, 0.0, 0.0, 0.0, 0.0)
    assert F < 0.0  # restoring: N_L sin d_L > N_R sin d_R
    c.gravity = False
    assert c.forces(2e-3, 0.0, 0.0, 0.0, 0.0)[0] == pytest.approx(0.0, abs=1e-6)
    u = tab.y_fL + 1e-4
    assert c.forces(u, 0.0, 0.0, 0.0, 0.0)[0] == pytest.approx(-FLANGE_STIFFNESS * 1e-4, rel=1e-9)
    assert 3e-3 < tab.y_fL < 10e-3


def test_profile_run_completes_with_signals(scenario):
    sc = scenario.with_changes(track={"kick": 3e-3}, run={"speed": 300 / 3.6})
    sink = MemorySink()
    result = simulate(sc, sink, duration=0.5, progress=False)
    assert result.status == "complete"
    data = sink.arrays()
    assert np.all(np.isfinite(data["creep_force_y"]))
    assert data["wheelset_y_rel"][0, 0] == pytest.approx(3e-3)


def test_cycle_amplitudes_and_hdf5(tmp_path):
    import h5py

    from vehicle_mbs.analysis.bifurcation import Bifurcation, cycle_amplitudes, final_amplitude
    from vehicle_mbs.results.bifurcation import write_hdf5

    t = np.linspace(0.0, 10.0, 10001)
    a = 1e-3 * (1.0 - t / 20.0)
    y = a * np.sin(2 * np.pi * 2.0 * t + 0.3)
    V = 100.0 - t
    ct, ca, cv = cycle_amplitudes(t, y, V)
    assert len(ca) == 19
    assert np.allclose(ca, 1e-3 * (1.0 - ct / 20.0), rtol=2e-3)
    assert np.allclose(cv, 100.0 - ct, atol=0.01)
    assert final_amplitude(t, y) == pytest.approx(0.59e-3, rel=0.02)  # max near t = 8.1 s, min near 8.4 s
    r = Bifurcation(t, y, V, ct, ca, cv, np.array([80.0]), np.array([0.0]), np.array([4e-3]), 85.0, 120.0, 95.0, 0.11, 0.4, 1e-3)
    path = write_hdf5(r, tmp_path / "b.h5")
    with h5py.File(path) as f:
        assert f["cycles/amplitude"].attrs["units"] == "m"
        assert f.attrs["v_nl"] == 85.0
        assert np.allclose(f["ramp/y1"][:], y)


def test_bifurcation_command_registered():
    from vehicle_mbs.cli import COMMANDS, build_parser

    assert "bifurcation" in COMMANDS
    args = build_parser().parse_args(["bifurcation", "type2", "--speeds", "250,300"])
    assert args.speeds == "250,300"
