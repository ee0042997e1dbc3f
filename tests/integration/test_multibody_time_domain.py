"""Time integration of the 3-D vehicle: kicked runs against its linearisation, mirror symmetry,
wheel loads, and the four components of the track input (references: the 3-D model's own
linearisation; the weight of the vehicle; mirror symmetry of a symmetric vehicle)."""

import numpy as np
import pytest

from vehicle_mbs.multibody.builder import FULL
from vehicle_mbs.multibody.crosscheck import hunting_3d
from vehicle_mbs.multibody import track
from vehicle_mbs.multibody.simulate import simulate
from vehicle_mbs.analysis.multibody_growth import growth_rate, kicked_model
from vehicle_mbs.scenario import load_scenario
from vehicle_mbs.track.irregularity import TrackIrregularity

pytestmark = pytest.mark.integration
SPEED = 450 / 3.6  # below the 3-D model's critical speed (482 km/h), lightly damped hunting


@pytest.fixture(scope="module")
def sc():
    return load_scenario("scenarios/paper_350kmh.toml")


def test_kicked_run_decays_with_the_linearised_hunting_eigenvalue(sc):
    """Step 2 ms, no numerical damping; validation/multibody_time_domain.md: 4.5e-4 at 2 ms."""
    s_lin, _ = hunting_3d(sc, FULL, SPEED)
    g = growth_rate(sc, FULL, SPEED, duration=3.0, step=2e-3)
    s_fit = g.fit.nearest(s_lin)
    assert abs(s_fit - s_lin) / abs(s_lin) < 1e-3
    assert abs(s_fit.imag - s_lin.imag) / abs(s_lin.imag) < 1e-3


def test_mirrored_kick_gives_the_mirrored_response(sc):
    runs = []
    for kick in (1e-3, -1e-3):
        model = kicked_model(sc, FULL, SPEED)
        runs.append(simulate(model, 0.5, 2e-3, 100.0, kick=kick))
    a, b = runs
    for label in ("wheelset1.y", "frame1.psi", "carbody.phi", "wheelset3.y"):
        assert np.allclose(a.series(label), -b.series(label), atol=1e-9 * np.abs(a.series(label)).max() + 1e-15)
    assert np.allclose(a.series("carbody.z"), b.series("carbody.z"), atol=1e-12)  # symmetric motions unchanged
    # the loads of the left wheels of one run are those of the right wheels of the other
    assert np.allclose(a.wheel_load[:, :, 0], b.wheel_load[:, :, 1], rtol=1e-7)
    assert abs(a.wheel_load[0, 0, 0] - a.wheel_load[0, 0, 1]) < 1e-3 * a.wheel_load[0, 0, 0]  # the kick keeps the loads


def test_wheel_loads_at_rest_carry_the_weight(sc):
    model = kicked_model(sc, FULL, SPEED)
    rec = simulate(model, 0.1, 2e-3, 100.0)
    p = sc.vehicle.params
    weight = (p.m_c + 2 * p.m_f + 4 * (p.m_m + p.m_w)) * p.g
    assert abs(rec.wheel_load[0].sum() - weight) / weight < 1e-6
    moving = [i for i, label in enumerate(rec.labels) if not label.endswith(".x")]  # x: the running motion V t
    assert np.abs(rec.q[-1, moving] - rec.q[0, moving]).max() < 1e-6  # starts in equilibrium: nothing else moves


def _track(model, **profiles):
    x = np.linspace(-50.0, 400.0, 9001)
    irr = TrackIrregularity(x, {k: v(x) for k, v in profiles.items()}, description="test")
    lead = max(model.description.wheelsets, key=lambda w: model.description.body(w.body).cg[0])
    model.contact.set_track(track.straight(irr, model.speed, -40.0, 400.0, model.description.body(lead.body).cg[0]))


def test_the_track_input_reaches_every_wheel(sc):
    """Alignment steers the wheelsets; cross level shifts load from one wheel to the other, vertical level
    changes both alike, gauge widening lowers the wheelset (both rolling radii shrink)."""
    wave = lambda x: 2e-3 * np.sin(2 * np.pi * x / 25.0)  # noqa: E731
    cases = {"alignment": "y", "cross_level": "dQ", "vertical": "Q", "gauge": "z"}
    for component, what in cases.items():
        model = kicked_model(sc, FULL, SPEED)
        _track(model, **{component: wave})
        rec = simulate(model, 1.5, 2e-3, 100.0)
        assert rec.status == "complete"
        late = rec.time > 1.0
        if what == "y":
            assert np.abs(rec.wheelset_y_rel[late, 0]).max() > 1e-4
            assert np.abs(rec.series("wheelset1.y")[late]).max() > 1e-3
        elif what == "dQ":
            dq = rec.wheel_load[late, 0, 0] - rec.wheel_load[late, 0, 1]
            assert np.abs(dq).max() > 1e3
        elif what == "Q":
            total = rec.wheel_load[late, 0].sum(axis=1)
            assert np.ptp(total) > 1e3
            assert np.abs(rec.wheel_load[late, 0, 0] - rec.wheel_load[late, 0, 1]).max() < 1e-3 * np.ptp(total)
        else:
            assert np.abs(rec.series("wheelset1.z")[late]).max() > 1e-5


def test_run_command_integrates_the_3d_model(tmp_path):
    """`vehicle-mbs run --set run.model=multibody`: a trace with the per-wheel outputs, the wheel
    loads carrying the vehicle's weight, and the summary of the lateral model's trace."""
    import xarray as xr

    from vehicle_mbs.cli import main

    out = tmp_path / "r3d.h5"
    status = main(["run", "--set", "run.model=multibody", "--set", 'run.duration="1 s"', "--set", "track.irregularity=tbt3352",
                   "-o", str(out), "--no-progress"])
    assert status == 0
    ds = xr.load_dataset(out, engine="h5netcdf")
    assert ds.attrs["status"] == "complete" and ds.attrs["model"].startswith("multibody")
    assert list(ds.wheel.values) == [f"w{k}{s}" for k in (1, 2, 3, 4) for s in "LR"]
    sc = load_scenario("scenarios/paper_350kmh.toml")
    p = sc.vehicle.params
    weight = (p.m_c + 2 * p.m_f + 4 * (p.m_m + p.m_w)) * p.g
    assert abs(float(ds.wheel_load.isel(time=0).sum()) - weight) / weight < 1e-6
    assert float(abs(ds.wheelset_y_rel).max()) > 1e-5  # the track moved it
    assert ds.wheel_load.attrs["units"] == "N" and "carbody_acc_front" in ds


def test_multibody_with_profile_contact_is_refused_before_any_work():
    from vehicle_mbs.errors import ScenarioError

    with pytest.raises(ScenarioError, match="wheel_rail.contact"):
        load_scenario("scenarios/paper_350kmh.toml", ["run.model=multibody", "wheel_rail.contact=profiles"])
