"""Shared fixtures. Tiers are markers: unit, integration, validation (slow ones also `slow`)."""

import os

import matplotlib
import pytest

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_SCENARIO = os.path.join(REPO, "scenarios", "paper_350kmh.toml")


@pytest.fixture
def default_scenario_path():
    return DEFAULT_SCENARIO


@pytest.fixture(scope="session")
def profile_run_3d(tmp_path_factory):
    """The trace (xarray Dataset) of `vehicle-mbs run` on the 3-D vehicle with the per-wheel profile
    contact (Shen-Hedrick-Elkins), 1 s at 300 km/h on TB/T 3352, run once for the tests that read it."""
    import xarray as xr

    from vehicle_mbs.cli import main

    out = tmp_path_factory.mktemp("profile_run_3d") / "p3d.h5"
    status = main(["run", "--set", "run.model=multibody", "--set", "wheel_rail.contact=profiles", "--set", "wheel_rail.creep=shen-hedrick-elkins",
                   "--set", 'run.duration="1 s"', "--set", 'run.speed="300 km/h"', "--set", "track.irregularity=tbt3352", "-o", str(out),
                   "--no-progress"])
    assert status == 0
    return xr.load_dataset(out, engine="h5netcdf")
