"""`vehicle-mbs run` writes a readable netCDF4-compatible trace in every case (issue 5)."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from vehicle_mbs.results.trace import read_trace

pytestmark = pytest.mark.integration


def cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "vehicle_mbs.cli", *args], capture_output=True, text=True, **kw)


def test_complete_run_opens_in_xarray(tmp_path, default_scenario_path):
    xr = pytest.importorskip("xarray")
    out = tmp_path / "run.h5"
    # 300 km/h: below the linear critical speed of the default scenario (324 km/h)
    r = cli("run", default_scenario_path, "-o", str(out), "--set", "run.duration=3 s", "--set", "run.speed=300 km/h",
            "--json", "--no-progress")
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    # 1 s after the 2 s start transient: too short for Sperling (5 s), said so
    assert summary["status"] == "complete" and summary["not_assessed"]["sperling"]["reason"] == \
        "needs 5 s after the 2 s start transient, has 0.995 s"
    ds = xr.open_dataset(out, engine="h5netcdf")
    assert ds.attrs["status"] == "complete" and "scenario_text" in ds.attrs and "package_versions" in ds.attrs
    assert ds.attrs["Conventions"] == "CF-1.8" and " run " in ds.attrs["history"] and "vehicle_mbs 0." in ds.attrs["history"]
    assert "distance" in ds["frame_acc"].coords and float(ds["distance"][-1]) == pytest.approx(300 / 3.6 * float(ds["time"][-1]))
    assert list(ds["dof"].values[:6]) == [f"carbody.{c}" for c in ("x", "y", "z", "phi", "theta", "psi")]
    assert ds["q"].dims == ("time", "dof") and ds["time"].attrs["units"] == "s"
    for name in ("track_alignment", "track_cross_level", "track_gauge", "carbody_acc_front", "frame_acc", "yaw_damper_force"):
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    assert ds["track_alignment"].attrs["units"] == "m"
    assert float(ds["time"][-1]) == pytest.approx(3.0, abs=0.01)
    ds.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5", "run.png"]


def test_diverging_run_leaves_file_with_status(tmp_path, default_scenario_path):
    out = tmp_path / "div.h5"
    r = cli("run", default_scenario_path, "-o", str(out), "--set", "run.speed=700 km/h", "--set", 'track.irregularity="none"',
            "--set", "track.kick=2 mm", "--set", "run.duration=60 s", "--plot", "none", "--no-progress")
    assert r.returncode == 1
    assert "diverged" in r.stdout and "flange clearance" in r.stdout
    trace = read_trace(out)
    assert trace.status == "diverged" and "flange clearance" in trace.attrs["status_message"]
    assert 0 < trace["time"][-1] < 60.0 and np.isfinite(trace["q"]).all()
    assert [p.name for p in tmp_path.iterdir()] == ["div.h5"]


def test_interrupted_run_leaves_file_with_status(tmp_path, default_scenario_path):
    out = tmp_path / "int.h5"
    proc = subprocess.Popen([sys.executable, "-m", "vehicle_mbs.cli", "run", default_scenario_path, "-o", str(out),
                             "--set", "run.duration=600 s", "--set", "run.speed=300 km/h", "--plot", "none", "--no-progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and not any(p.name.endswith(".tmp") for p in tmp_path.iterdir()):
        time.sleep(0.1)
    time.sleep(1.5)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr  # 128 + SIGINT
    assert "interrupted" in stdout and "Traceback" not in stderr
    trace = read_trace(out)
    assert trace.status == "interrupted"
    assert 0 < trace["time"][-1] < 600.0
    assert [p.name for p in tmp_path.iterdir()] == ["int.h5"]
    assert os.path.getsize(out) > 0
