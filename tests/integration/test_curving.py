"""Curved track on the 3-D vehicle (issue 15): a free rigid wheelset's pure-rolling shift, the
bodies following the centre line, the curving command and its sweep plot."""

import json
import math

import numpy as np
import pytest

from vehicle_mbs.analysis.curving import curving, free_wheelset
from vehicle_mbs.cli import main
from vehicle_mbs.multibody.crosscheck import description_of
from vehicle_mbs.scenario import load_scenario

pytestmark = pytest.mark.integration


def test_free_wheelset_runs_at_the_pure_rolling_shift_and_carries_its_centrifugal_force():
    """y = l0 r0 / (lambda R) (Wickens; validation/curving.md): 1 % here (a short settle), sum Y = m V^2 / R."""
    sc = load_scenario("paper_350kmh")
    fw = free_wheelset(description_of(sc))
    w = fw.wheelsets[0]
    R, V = 1000.0, 20.0
    r = curving(sc, R, 0.0, V, description=fw, settle=2.0, average=2.0)
    assert r.status == "complete"
    closed = w.l0 * w.r0 / (sc.wheel_rail.conicity * R)
    assert -r.y[0] == pytest.approx(closed, rel=0.01)  # outwards: to the right in a left curve
    assert r.Y.sum() == pytest.approx(fw.bodies[0].mass * V ** 2 / R, rel=0.01)
    assert abs(r.attack[0]) < 1e-4
    # the wheelset really went round: the car body (here the wheelset itself) felt V^2/R in the track plane
    assert r.carbody_lateral_acceleration == pytest.approx(V ** 2 / R, abs=0.01)


@pytest.mark.slow
def test_curving_command_json_and_speed_sweep_plot(tmp_path, capsys):
    argv = ["curving", "--radius", "1500 m", "--cant", "100 mm", "--speed", "100 km/h", "--speeds", "80 km/h,120 km/h",
            "--plot", str(tmp_path / "sweep.png"), "--json", "--no-progress", "--set", f"output.directory={tmp_path}"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    steady = out["steady"]
    assert steady["status"] == "complete" and len(steady["wheelsets"]) == 4
    # balance: 1.5 V^2 / (g R) against the cant
    assert steady["cant_deficiency_mm"] == pytest.approx(1.5e3 * (100 / 3.6) ** 2 / (9.81 * 1500) - 100, abs=0.1)
    assert steady["carbody_lateral_acceleration_m_s2"] == pytest.approx(steady["carbody_lateral_acceleration_closed_form_m_s2"], abs=0.01)
    assert [round(s["speed_kmh"]) for s in out["speed_sweep"]] == [80, 120]
    assert (tmp_path / "sweep.png").stat().st_size > 10_000
    sum_y = [sum(w["sum_Y_kN"] for w in s["wheelsets"]) for s in out["speed_sweep"]]
    assert sum_y[0] < 0 < sum_y[1]  # the rails push the vehicle outwards below the balance speed, inwards above it


def test_run_trace_gives_cant_deficiency_and_track_plane_accelerations(tmp_path, capsys):
    """A curve whose cant comes from track.cant_deficiency: the trace's cant_deficiency is the one asked
    for; the car body floor's accelerations in the design track plane are the closed forms
    a_q = g cos(phi) I / s and a_n = (V^2/R) sin(phi) + g cos(phi) - g (s = 1.5 m; validation/curving.md)."""
    import xarray as xr

    V, R, I = 150 / 3.6, 1500.0, 0.060
    scenario = tmp_path / "curve.toml"
    scenario.write_text('format = 1\n[run]\nmodel = "multibody"\nspeed = "150 km/h"\nduration = "12 s"\n'
                        '[track]\ncant_deficiency = "60 mm"\n'
                        '[[track.sections]]\nkind = "straight"\nlength = "10 m"\n'
                        '[[track.sections]]\nkind = "transition"\nlength = "80 m"\n'
                        '[[track.sections]]\nkind = "curve"\nlength = "600 m"\nradius = "1500 m"\ndirection = "left"\ncant = "0 mm"\n')
    out = tmp_path / "curve.h5"
    assert main(["run", str(scenario), "--no-progress", "--json", "--plot", "none", "-o", str(out)]) == 0
    assert "no excitation" not in capsys.readouterr().err
    ds = xr.load_dataset(out, engine="h5netcdf")
    e = 1.5 * V ** 2 / (9.81 * R) - I
    last = ds.time.values >= ds.time.values[-1] - 4.0  # two periods of the car body's sway (0.5 Hz)
    assert ds.track_cant.values[last] == pytest.approx(e, abs=1e-9)
    assert ds.cant_deficiency.values[last] == pytest.approx(I, abs=1e-4)
    assert ds.cant_deficiency.attrs["units"] == "m" and ds.track_curvature.values[last] == pytest.approx(1 / R)
    phi = math.atan(e / 1.5)
    a_q = float(ds.carbody_acc_front.values[last].mean())
    assert a_q == pytest.approx(9.81 * math.cos(phi) * I / 1.5, abs=0.01)
    a_n = float(ds.carbody_acc_vertical.values[last].mean())
    assert a_n == pytest.approx(V ** 2 / R * math.sin(phi) + 9.81 * math.cos(phi) - 9.81, abs=0.01)
    assert abs(a_n) > 0.03  # the normal part is really there (0.060 m/s^2 here)
