"""The Python API (vehicle_mbs.api, issue 11 item 8): the README's example runs, with_changes is
checked like a scenario file, and simulate's Dataset is the file `vehicle-mbs run` writes."""

import re
from pathlib import Path

import numpy as np
import pytest

import vehicle_mbs as vm
from vehicle_mbs.errors import ScenarioError

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = "scenarios/paper_350kmh.toml"
#: Root attributes that record when or how a file was made, not what it holds.
STAMPS = {"created_utc", "history"}


def test_readme_python_api_block_runs(monkeypatch, capsys):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Python API", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    monkeypatch.chdir(ROOT)
    exec(compile(block, "README.md: Python API", "exec"), {})
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("critical speed 32") and out[1].startswith("hunting ") and out[2].startswith("complete max |y|")


def test_with_changes_is_checked_like_a_scenario_file(monkeypatch):
    monkeypatch.chdir(ROOT)
    sc = vm.load_scenario(SCENARIO)
    changed = sc.with_changes(run={"speed": "300 km/h"}, vehicle={"m_c": "30 t"})
    assert changed.run.speed == pytest.approx(300 / 3.6, rel=1e-12) and changed.vehicle.params.m_c == 30e3
    assert (changed.source, changed.title, changed.yaw_damper) == (sc.source, sc.title, sc.yaw_damper)
    assert sc.with_changes() == sc
    for changes, key in [({"run": {"speed": "-3 km/h"}}, "run.speed"), ({"run": {"sped": 3.0}}, "run.sped"),
                         ({"track": {"f_min": "50 Hz"}}, "track.f_min"), ({"wheel_rail": {"creep": "coulomb"}}, "wheel_rail.creep"),
                         ({"vehicle": {"m_c": -3.0}}, "vehicle.m_c"), ({"runn": {"speed": 3.0}}, "runn")]:
        with pytest.raises(ScenarioError) as e:
            sc.with_changes(**changes)
        assert str(e.value).startswith(f"with_changes: {key}: ") and "\n" not in str(e.value)


def test_simulate_equals_the_run_file(tmp_path, monkeypatch):
    from vehicle_mbs.cli import main

    xarray = pytest.importorskip("xarray")
    monkeypatch.chdir(ROOT)
    sets = ["run.speed=300 km/h", "run.duration=0.3 s", "track.irregularity=tbt3352"]
    path = tmp_path / "run.h5"
    main(["run", SCENARIO, *sum((["--set", s] for s in sets), []), "-o", str(path), "--plot", "none"])
    ds = vm.simulate(vm.load_scenario(SCENARIO, sets))
    with xarray.open_dataset(path, engine="h5netcdf") as file:
        assert set(ds.variables) == set(file.variables) and ds.sizes == file.sizes and ds.sizes["time"] == 60
        for name in file.variables:
            a, b = ds[name].attrs, file[name].attrs  # values may be arrays (a limit per wheel)
            assert ds[name].dims == file[name].dims and set(a) == set(b), name
            assert all(np.array_equal(a[k], b[k]) for k in a), name
            assert np.array_equal(ds[name].values, file[name].values, equal_nan=ds[name].dtype.kind == "f"), name
        assert set(ds.attrs) == set(file.attrs)
        assert {k: v for k, v in ds.attrs.items() if k not in STAMPS} == {k: v for k, v in file.attrs.items() if k not in STAMPS}


def test_modes_and_critical_speed_are_the_linear_results(monkeypatch):
    from vehicle_mbs.linear.modes import Modes
    from vehicle_mbs.linear.stability import CriticalSpeed

    monkeypatch.chdir(ROOT)
    sc = vm.load_scenario(SCENARIO)
    cs, m = vm.critical_speed(sc), vm.modes(sc, speed=300 / 3.6)
    assert isinstance(cs, CriticalSpeed) and isinstance(m, Modes) and m.speed == 300 / 3.6
    # at the critical speed the hunting mode crosses zeta = 0 (tolerance: the search's 0.1 km/h)
    near = vm.modes(sc, speed=cs.speed)
    assert abs(near.zeta[near.hunting]) < 2e-3 and near.frequency_hz[near.hunting] == pytest.approx(cs.frequency_hz, rel=1e-3)
