"""Sweeps of acceptance runs (vehicle_mbs.acceptance_sweep, `vehicle-mbs sweep`): one labelled
dataset whose values equal single runs; percentiles over the seeds; resuming skips finished runs;
a worker killed mid-sweep (local pool) and a killed parent lose no finished run; the same sweep
through a Dask scheduler gives the same numbers."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from vehicle_mbs.acceptance_sweep import definition, load_existing, parse_axes, run_one, run_sweep
from vehicle_mbs.errors import ScenarioError

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[2]
#: 2.1 s runs at 4 ms steps: 0.1 s (4.4 m at 160 km/h) after the 2 s settling, enough for the 2 m means and dQ/Q.
SETS = ["run.model=multibody", "run.duration=2.1 s", "run.step=4 ms", "track.irregularity=tbt3352"]
SOURCE = "paper_350kmh"


def axes(speeds=("160 km/h", "200 km/h"), seeds=2):
    return parse_axes([f"run.speed={','.join(speeds)}"], SOURCE, SETS, seeds)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "s.nc"
    summary = run_sweep(SOURCE, SETS, axes(), out, workers=1, progress=False)
    return out, summary


def test_dataset_holds_the_runs(sweep):
    out, summary = sweep
    assert summary["runs"] == 4 and summary["ran"] == 4 and summary["complete"] == 4
    ds = xr.load_dataset(out, engine="h5netcdf")
    assert ds.y_over_q_2m_max.dims == ("speed", "seed", "wheel") and ds.sum_y_2m_max.dims == ("speed", "seed", "axle")
    np.testing.assert_allclose(ds.speed.values, [160 / 3.6, 200 / 3.6])
    assert ds.speed.attrs["units"] == "m/s" and list(ds.speed.attrs["labels"]) == ["160 km/h", "200 km/h"]
    assert list(ds.seed.values) == [1, 2] and ds.seed.attrs["scenario_key"] == "track.seed"
    assert (ds.run_status.values == "complete").all() and ds.attrs["finished_runs"] == 4
    # the dataset's numbers are those of a single run of that grid point (an independent call)
    one = run_one((SOURCE, tuple(SETS), ("run.speed=200 km/h", "track.seed=2")))
    cell = ds.sel(speed=200 / 3.6, seed=2)
    np.testing.assert_allclose(cell.y_over_q_2m_max.values, list(one["acceptance"]["y_over_q"]["values"].values()), rtol=1e-12)
    np.testing.assert_allclose(cell.sum_y_2m_max.values, list(one["acceptance"]["sum_y"]["values"].values()), rtol=1e-12)
    np.testing.assert_allclose(cell.wheel_unloading_max.values, list(one["acceptance"]["wheel_unloading"]["values"].values()), rtol=1e-12)
    assert str(cell.y_over_q_verdict.values) == one["acceptance"]["y_over_q"]["verdict"]
    assert str(cell.stability_verdict.values).startswith("not assessed: needs 100 m")
    assert np.isnan(cell.stability_rms_max.values).all()
    assert str(cell.ride_nmv_verdict.values).startswith("not assessed: needs 5 s")
    # seeds differ, and the percentiles over them are numpy's of the two runs
    assert not np.allclose(ds.y_over_q_2m_max.sel(seed=1), ds.y_over_q_2m_max.sel(seed=2))
    p = np.percentile(ds.sum_y_2m_max.values, [0.15, 50, 99.85], axis=1)
    np.testing.assert_allclose(ds.sum_y_2m_max_over_seeds.transpose("seed_percentile", ...).values, p, rtol=1e-12)
    assert (ds.runs_over_seeds.values == 2).all()


def test_rerun_skips_finished_runs_and_another_sweep_is_refused(sweep):
    out, _ = sweep
    before = out.read_bytes()
    again = run_sweep(SOURCE, SETS, axes(), out, workers=1, progress=False)
    assert again["skipped"] == 4 and again["ran"] == 0
    assert out.read_bytes() == before  # nothing rewritten
    with pytest.raises(ScenarioError, match="another sweep"):
        load_existing(out, definition(SOURCE, SETS, axes(speeds=("160 km/h", "250 km/h"))))


def _children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(entry.name))
    return out


def _finished(path: Path) -> int:
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return int(ds.attrs["finished_runs"])
    except (OSError, ValueError, KeyError):
        return 0


def _start(out: Path, seeds: int):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    args = [sys.executable, "-m", "vehicle_mbs.cli", "sweep", SOURCE, *[a for s in SETS for a in ("--set", s)],
            "--axis", "run.speed=160 km/h", "--seeds", str(seeds), "--workers", "2", "--no-progress", "--json", "-o", str(out)]
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT)


def _wait_for(proc, out: Path, runs: int, timeout: float = 300.0) -> None:
    end = time.monotonic() + timeout
    while _finished(out) < runs:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < end, "sweep too slow"
        time.sleep(0.2)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_killed_worker_loses_no_run(tmp_path):
    out = tmp_path / "k.nc"
    proc = _start(out, 6)
    _wait_for(proc, out, 1)
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        first = ds.load()
    workers = _children(proc.pid)
    assert workers, "no pool worker found"
    os.kill(workers[0], signal.SIGKILL)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    result = json.loads(stdout)
    assert result["complete"] == 6 and result["failed"] == 0
    ds = xr.load_dataset(out, engine="h5netcdf")
    assert (ds.run_status.values == "complete").all()
    done = first.run_status.values == "complete"
    np.testing.assert_array_equal(ds.y_over_q_2m_max.values[done], first.y_over_q_2m_max.values[done])


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_killed_sweep_resumes(tmp_path):
    out = tmp_path / "r.nc"
    proc = _start(out, 6)
    _wait_for(proc, out, 2)
    proc.kill()  # SIGKILL: the pool workers die with their parent
    proc.communicate()
    finished = _finished(out)
    assert 2 <= finished < 6
    proc = _start(out, 6)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    result = json.loads(stdout)
    assert result["skipped"] == finished and result["ran"] == 6 - finished and result["complete"] == 6


def test_dask_scheduler_gives_the_local_numbers(sweep, tmp_path):
    from dask.distributed import LocalCluster

    out, _ = sweep
    local = xr.load_dataset(out, engine="h5netcdf")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0") as cluster:
        summary = run_sweep(SOURCE, SETS, axes(), tmp_path / "d.nc", scheduler=cluster.scheduler_address, progress=False)
    assert summary["complete"] == 4 and summary["scheduler"].startswith("tcp://")
    remote = xr.load_dataset(tmp_path / "d.nc", engine="h5netcdf")
    for name in ("y_over_q_2m_max", "sum_y_2m_max", "wheel_unloading_max", "Q_section"):
        np.testing.assert_array_equal(remote[name].values, local[name].values)


def test_cant_deficiency_is_an_axis_and_each_run_gets_its_cant():
    """track.cant_deficiency as an axis (curve_r3000): SI values in m; each grid point's curve has the cant
    1.5 V^2 / (g R) - I of its speed; a value that needs a cant outside 0..300 mm is refused, naming the key."""
    from vehicle_mbs.acceptance_sweep import check_runs, grid
    from vehicle_mbs.scenario import load_scenario

    ax = parse_axes(["run.speed=200 km/h,250 km/h", "track.cant_deficiency=0 mm,90 mm"], "curve_r3000", [])
    assert ax[1].dim == "cant_deficiency" and ax[1].unit == "m" and ax[1].values == pytest.approx((0.0, 0.09))
    for _, overrides in grid(ax):
        sc = load_scenario("curve_r3000", overrides, command_line=True)
        V, I = sc.run.speed, sc.track.cant_deficiency
        curve = sc.track.sections[-1]
        assert curve.cant == pytest.approx(1.5 * V ** 2 / (9.81 * curve.radius) - I, abs=1e-12)
    assert check_runs("curve_r3000", [], ax) == 4
    # 200 mm is fine at the scenario's 250 km/h (cant 46 mm), not at 200 km/h (-43 mm): found when the grid is checked
    bad = parse_axes(["run.speed=200 km/h,250 km/h", "track.cant_deficiency=0 mm,200 mm"], "curve_r3000", [])
    with pytest.raises(ScenarioError, match=r"track\.cant_deficiency.*-42\.7 mm.*at 200 km/h; allowed there"):
        check_runs("curve_r3000", [], bad)
