"""The acceptance quantities of a 3-D run (analysis.acceptance_run): the trace carries them with
their dimensions, units and limit attributes; the summary's figures equal the acceptance functions
applied to the trace's raw per-wheel signals (an independent path: the sign of Y converted here);
on a vehicle at rest on the design track the wheel loads are the static ones."""

import contextlib
import io
import json

import numpy as np
import pytest
import xarray as xr

from vehicle_mbs.analysis import acceptance as acc
from vehicle_mbs.analysis.summary import SETTLE
from vehicle_mbs.cli import main
from vehicle_mbs.commands.run import render
from vehicle_mbs.contact.geometry import static_wheel_load
from vehicle_mbs.scenario import load_scenario

pytestmark = pytest.mark.integration

SPEED = 200 / 3.6
RUN = ["run", "--set", "run.model=multibody", "--set", 'run.speed="200 km/h"', "--no-progress", "--json", "--plot", "none"]


def run_3d(tmp_path, capsys, name, *sets):
    out = tmp_path / f"{name}.h5"
    args = RUN + [a for s in sets for a in ("--set", s)] + ["-o", str(out)]
    assert main(args) == 0
    return json.loads(capsys.readouterr().out), xr.load_dataset(out, engine="h5netcdf")


@pytest.fixture(scope="module")
def irregular(tmp_path_factory):
    """A 7.5 s run at 200 km/h on TB/T 3352 track: 2 s settling + 305 m, one 5 s comfort block."""
    buf = io.StringIO()
    out = tmp_path_factory.mktemp("acc") / "irregular.h5"
    with contextlib.redirect_stdout(buf):
        assert main(RUN + ["--set", 'run.duration="7.5 s"', "--set", "track.irregularity=tbt3352", "-o", str(out)]) == 0
    return json.loads(buf.getvalue()), xr.load_dataset(out, engine="h5netcdf")


def bogie_mass():
    p = load_scenario("paper_350kmh").vehicle.params
    return p.m_f + 2 * (p.m_w + p.m_m)


def test_trace_carries_the_acceptance_signals(irregular):
    summary, ds = irregular
    wheels = [f"w{k}{s}" for k in (1, 2, 3, 4) for s in "LR"]
    expect = {"wheel_y_over_q": (("time", "wheel"), "1"), "wheel_y_over_q_2m": (("time", "wheel"), "1"),
              "axle_sum_y_2m": (("time", "axle"), "N"), "wheel_unloading": (("time", "wheel"), "1"),
              "frame_acc_above_wheelset": (("time", "wheelset"), "m/s^2"), "carbody_acc_longitudinal": (("time", "floor"), "m/s^2"),
              "carbody_acc_vertical": (("time", "floor"), "m/s^2"), "axle_lateral_force": (("time", "axle"), "N")}
    for name, (dims, units) in expect.items():
        assert ds[name].dims == dims and ds[name].attrs["units"] == units, name
    assert list(ds.wheel.values) == wheels and list(ds.axle.values) == [1, 2, 3, 4] and list(ds.floor.values) == ["front", "rear"]
    a = ds.wheel_y_over_q_2m.attrs
    assert "Nadal" in a["limit_formula"] and a["flange_angle_deg"] == pytest.approx(70.0, abs=1e-4) and a["friction"] == 0.35
    assert a["limit"] == pytest.approx(acc.nadal_limit(np.radians(70.0), 0.35), abs=1e-6)
    s = ds.axle_sum_y_2m.attrs
    assert "Prud'homme" in s["limit_formula"] and s["alpha"] == 1.0
    np.testing.assert_allclose(s["limit"], 10e3 + 2 * np.asarray(s["static_wheel_load_N"]) / 3, rtol=1e-12)
    assert ds.wheel_unloading.attrs["limit"] == 0.6
    assert ds.frame_acc_above_wheelset.attrs["limit"] == pytest.approx((12 - bogie_mass() / 1e3 / 5) / 2, rel=1e-12)
    assert "N_MV" in ds.carbody_acc_longitudinal.attrs["formula"]
    # Y/Q in the trace: Y towards the track centre, i.e. the left wheels' track-frame force negated
    side = np.where(np.char.endswith(ds.wheel.values.astype(str), "L"), -1.0, 1.0)
    np.testing.assert_allclose(ds.wheel_y_over_q.values, side * ds.wheel_lateral_force.values / ds.wheel_load.values, rtol=1e-12)
    # the 2 m mean is NaN where its window leaves the record (1 m at each end) and finite inside
    yq2 = ds.wheel_y_over_q_2m.values
    d = ds.distance.values
    assert np.isnan(yq2[d < 0.99]).all() and np.isfinite(yq2[(d > 1.01) & (d < d[-1] - 1.01)]).all()
    # the stored summary is the printed one (without the run's bookkeeping)
    stored = json.loads(ds.attrs["summary"])
    assert stored["acceptance"] == summary["acceptance"]


def test_summary_equals_the_functions_on_the_trace_signals(irregular):
    summary, ds = irregular
    a = summary["acceptance"]
    fs = 1.0 / float(ds.time[1] - ds.time[0])
    use = ds.time.values >= SETTLE
    side = np.where(np.char.endswith(ds.wheel.values.astype(str), "L"), -1.0, 1.0)
    Y_track = ds.wheel_lateral_force.values[use]
    Y, Q = side * Y_track, ds.wheel_load.values[use]
    Q0 = np.asarray(ds.wheel_unloading.attrs["static_wheel_load_N"])
    g, mu = np.radians(ds.wheel_y_over_q_2m.attrs["flange_angle_deg"]), ds.wheel_y_over_q_2m.attrs["friction"]

    d = acc.assess_derailment(Y, Q, fs, SPEED, g, mu)
    np.testing.assert_allclose(list(a["y_over_q"]["values"].values()), d.max_yq_2m, rtol=1e-12)
    assert a["y_over_q"]["verdict"] == ("EXCEEDED" if d.exceeded.any() else "PASS")
    sum_y = Y_track[:, 0::2] + Y_track[:, 1::2]  # from the wheels, not the trace's axle_lateral_force
    t = acc.assess_track_shift(sum_y, fs, SPEED, 0.5 * (Q0[0::2] + Q0[1::2]))
    np.testing.assert_allclose(list(a["sum_y"]["values"].values()), t.max_abs_sum_y_2m, rtol=1e-12)
    np.testing.assert_allclose(list(a["sum_y"]["limit_N"].values()), t.limit, rtol=1e-12)
    u = acc.assess_wheel_unloading(Q, Q0)
    np.testing.assert_allclose(list(a["wheel_unloading"]["values"].values()), u.max_unloading, rtol=1e-12)
    sec = a["section_values"]
    np.testing.assert_allclose(list(sec["Q"]["quasi_static"].values()), acc.quasi_static_value(Q, fs, 2.0), rtol=1e-12)
    np.testing.assert_allclose(list(sec["Y"]["upper"].values()), acc.section_statistics(Y, fs, 20.0).upper, rtol=1e-12)
    st = acc.assess_running_stability(ds.frame_acc_above_wheelset.values[use], fs, SPEED, bogie_mass(),
                                      f0=a["stability"]["parameters"]["f0_hz"]["wheelset1"], window_m=100.0)
    assert a["stability"]["values"]["wheelset1"] == pytest.approx(st[0].max_rms, rel=1e-12)
    assert a["stability"]["limit"] == pytest.approx(st[0].rms_limit, rel=1e-12)
    for k, where in enumerate(("front", "rear")):
        c = acc.comfort_nmv(ds.carbody_acc_longitudinal.values[use, k], ds[f"carbody_acc_{where}"].values[use],
                            ds.carbody_acc_vertical.values[use, k], fs)
        assert a["ride_nmv"]["values"][where] == pytest.approx(c.n_mv, rel=1e-12)
        assert c.n_mv > 0 and c.n_blocks == 1
    # the printed summary shows each figure with its verdict
    text = render({**summary, "message": "", "removed_stale": []})
    for row in ("Y/Q (2 m)", "SumY (2 m)", "dQ/Q", "section values", "stability", "N_MV"):
        assert row in text
    assert text.count("PASS") + text.count("EXCEEDED") == 4


def test_vehicle_at_rest_carries_its_static_load(tmp_path, capsys):
    """No excitation, straight track, 2.5 s: each wheel load is the vehicle's weight over 8 wheels
    (independent of the model: the parameter set's masses) within 0.1 %, SumY ~ 0. Y/Q is not ~0
    but tan(gamma) = lambda on every wheel: the conicity contact's normal force acts along the
    cone's normal, so a coned wheel at rest is pushed towards the track centre by N sin(gamma)
    (Y/Q = tan(gamma), balanced over the axle); a flat tread would give 0."""
    summary, ds = run_3d(tmp_path, capsys, "rest", 'run.duration="2.5 s"', "track.irregularity=none", "wheel_rail.conicity=0.2")
    capsys.readouterr()
    Q0 = static_wheel_load(load_scenario("paper_350kmh").vehicle.params)
    Q = ds.wheel_load.values
    assert np.abs(Q / Q0 - 1).max() < 1e-3
    assert np.abs(ds.axle_lateral_force.values).max() < 1e-6 * Q0
    np.testing.assert_allclose(ds.wheel_y_over_q.values, 0.2, atol=1e-6)
    a = summary["acceptance"]
    assert max(a["sum_y"]["values"].values()) < 1e-6 * Q0
    assert max(abs(v) for v in a["wheel_unloading"]["values"].values()) < 1e-3
    # a record this short names what it lacks
    na = summary["not_assessed"]
    assert na["stability"]["needs"] == 100.0 and na["stability"]["has"] == pytest.approx(0.5 * 200 / 3.6, rel=0.02)
    assert na["ride_nmv"]["needs"] == 5.0 and "needs 5 s" in na["ride_nmv"]["reason"]
    assert na["section_values"]["needs"] == 1.5 and "y_over_q" in a
