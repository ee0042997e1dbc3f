"""Per-wheel profile contact on the 3-D vehicle (multibody.profile_contact): static loads, mirror
symmetry, continuity across the tread-to-flange transition and where the rigid contact point jumps on
the tread, saturation of the creep forces."""

import numpy as np
import pytest

from vehicle_mbs.contact.geometry import static_wheel_load, table_from_scenario
from vehicle_mbs.multibody.builder import FULL
from vehicle_mbs.multibody.crosscheck import build_scenario
from vehicle_mbs.multibody.profile_contact import ProfileContact
from vehicle_mbs.scenario import load_scenario

pytestmark = pytest.mark.integration
SCENARIO = "scenarios/paper_350kmh.toml"
SPEED = 250 / 3.6


@pytest.fixture(scope="module")
def sc():
    return load_scenario(SCENARIO, ["wheel_rail.contact=profiles", "wheel_rail.creep=shen-hedrick-elkins"])


@pytest.fixture(scope="module")
def contact(sc):
    """One wheelset at the origin carrying 65 kN per wheel (no Exudyn model)."""
    c = ProfileContact([[0.0, 0.0, 0.43]], table_from_scenario(sc), "shen-hedrick-elkins", 0.35, [1200.0], SPEED)
    for side in (0, 1):
        c.set_static_load(0, side, 65e3)
    return c


def _state(y=0.0, z=0.0, phi=0.0, psi=0.0, vy=0.0, vpsi=0.0):
    q = np.array([0.0, y, z, phi, 0.0, psi])
    qd = np.array([SPEED, vy, 0.0, 0.0, 0.0, vpsi])
    return q, qd


def test_the_wheels_carry_the_weight_at_rest(sc):
    """Source: statics. Sum of Q = weight of the 19-body vehicle to 1e-6, left = right to 1e-9."""
    model = build_scenario(sc, FULL, SPEED)
    q = np.asarray(model.mbs.systemData.GetODE2Coordinates())
    qd = np.asarray(model.mbs.systemData.GetODE2Coordinates_t())
    cols = model.state["contact_columns"]
    out = model.contact.evaluate(0.0, q[cols], qd[cols])
    weight = 8 * static_wheel_load(sc.vehicle.params)
    assert abs(out["Qz"].sum() - weight) / weight < 1e-6
    assert np.allclose(out["Qz"][:, 0], out["Qz"][:, 1], rtol=1e-9)
    assert np.allclose(out["Y"][:, 0], -out["Y"][:, 1], rtol=1e-9)


def test_mirrored_state_gives_mirrored_forces(contact):
    """Symmetric profiles: y, roll, yaw and their rates change sign -> lateral force, roll and yaw
    moments change sign, the others stay, left and right wheels swap (rel. 1e-9)."""
    rng = np.random.default_rng(3)
    flip = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
    for _ in range(20):
        q, qd = _state(y=rng.uniform(-6e-3, 6e-3), z=rng.uniform(-3e-5, 3e-5), phi=rng.uniform(-2e-3, 2e-3),
                       psi=rng.uniform(-3e-3, 3e-3), vy=rng.uniform(-0.1, 0.1), vpsi=rng.uniform(-0.05, 0.05))
        a = contact.evaluate(0.0, q, qd)
        b = contact.evaluate(0.0, q * flip, qd * flip)
        scale = np.abs(a["Q"]).max()
        assert np.abs(b["Q"][0] - flip * a["Q"][0]).max() <= 1e-9 * scale
        assert np.allclose(b["Qz"][0], a["Qz"][0][::-1], rtol=1e-9, atol=1e-6)


def test_forces_are_continuous_across_the_tread_to_flange_transition(contact):
    """Lipschitz continuity: the largest change of the generalised forces between neighbouring
    shifts over 5.5-7 mm (the flange comes into contact near 6.2 mm) shrinks in proportion to the
    shift step (a jump would not shrink)."""
    def largest_change(h):
        y = np.arange(5.5e-3, 7.0e-3, h)
        F = np.array([contact.evaluate(0.0, *_state(y=v, z=0.0))["Q"][0] for v in y])
        return np.abs(np.diff(F, axis=0)).max(axis=0)

    coarse, fine = largest_change(4e-6), largest_change(1e-6)
    assert np.all(fine <= 0.5 * coarse + 1e-9 * np.abs(coarse).max())


def test_creep_forces_saturate_at_the_friction_limit(contact):
    """Shen-Hedrick-Elkins: a large lateral slip (0.5 m/s at 250 km/h) gives |F| = mu N per wheel
    (F_x, F_y of the contact point with the larger load; one point on the tread here)."""
    out = contact.evaluate(0.0, *_state(vy=0.5))
    for side in (0, 1):
        F = np.hypot(out["Fx"][0, side], out["Fy"][0, side])
        N = out["N_A"][0, side] + out["N_B"][0, side]
        assert F == pytest.approx(0.35 * N, rel=1e-3)


def test_the_tread_contact_is_continuous_where_the_rigid_contact_point_jumps(contact):
    """S1002/60E1: the rigid contact point jumps from 753 to 742 mm at y = 0.25 mm (two tread minima
    with gaps within 1-3.5 um of the saddle between them). The quasi-elastic tread point moves
    continuously: over y = -1 .. 1 mm and over the roll at y = 0.25 mm the generalised forces are
    Lipschitz (the largest change between neighbouring states shrinks with the step), and the
    largest slope of the left wheel's normal force dN/dy stays below k_n tan(delta) of the wheel
    climbing its rail (k_n = 1.5 N / d = 1.5e9 N/m, tan(delta) <= 0.07 in +-1 mm: 1.1e8 N/m; bound
    1.5e8 N/m). The rigid-point model had 7.6e8 N/m there (the jump smeared over one table step)."""
    def largest_change(h, var, lo, hi, **fixed):
        x = np.arange(lo, hi, h)
        rows = []
        for v in x:
            out = contact.evaluate(0.0, *_state(**{var: v}, **fixed))
            rows.append(np.concatenate([out["Q"][0], [out["N_A"][0, 0] + out["N_B"][0, 0]]]))
        return np.abs(np.diff(np.array(rows), axis=0)).max(axis=0)

    for var, lo, hi, fixed in (("y", -1e-3, 1e-3, {}), ("phi", -2e-3, 2e-3, {"y": 0.25e-3})):
        coarse, fine = largest_change(4e-6, var, lo, hi, **fixed), largest_change(1e-6, var, lo, hi, **fixed)
        assert np.all(fine <= 0.5 * coarse + 1e-9 * np.abs(coarse).max()), var
    assert largest_change(1e-6, "y", -1e-3, 1e-3)[-1] / 1e-6 < 1.5e8


def test_the_trace_carries_contact_position_angle_and_spin(tmp_path):
    """`run` on the profiles: per wheel contact_position [m], contact_angle [rad], creepage_spin [1/m]
    with units and dims (time, wheel). Source: geometry. At the start (centred, at rest on straight
    track before the irregularity fades in) both wheels have the quasi-elastic tread point's angle
    and position at u = 0, and the spin creepage of a wheel rolling at Omega = V / r0 on a contact
    inclined by delta is -sigma sin(delta) / r0 (sigma = +1 left, -1 right)."""
    import xarray as xr

    from vehicle_mbs.cli import main
    from vehicle_mbs.contact.quasi_elastic import points

    out = tmp_path / "p3d.h5"
    status = main(["run", "--set", "run.model=multibody", "--set", "wheel_rail.contact=profiles", "--set", "wheel_rail.creep=shen-hedrick-elkins",
                   "--set", 'run.duration="0.2 s"', "--set", 'run.speed="300 km/h"', "--set", "track.irregularity=tbt3352", "-o", str(out),
                   "--no-progress"])
    assert status == 0
    ds = xr.load_dataset(out, engine="h5netcdf")
    for name, units in (("contact_position", "m"), ("contact_angle", "rad"), ("creepage_spin", "1/m")):
        assert ds[name].dims == ("time", "wheel") and ds[name].attrs["units"] == units
    sc = load_scenario(SCENARIO, ["wheel_rail.contact=profiles"])
    table = table_from_scenario(sc)
    centre = {c: points(table)[("L", "tread")][c][table.y.size // 2] for c in ("delta", "sw", "r")}
    first = ds.isel(time=0)
    np.testing.assert_allclose(first.contact_angle.values[:2], centre["delta"], rtol=1e-3)
    np.testing.assert_allclose(first.contact_position.values[:2], centre["sw"], atol=1e-5)
    np.testing.assert_allclose(first.creepage_spin.values[:2], [-np.sin(centre["delta"]) / centre["r"], np.sin(centre["delta"]) / centre["r"]],
                               rtol=1e-3)


def test_the_wheelset_spins_freely_even_on_its_flange(sc):
    """Free rolling (profile_kernel._free_rolling): with linear creep (friction high enough not to
    saturate) the longitudinal creep forces have no moment about the axle (Q of the pitch
    coordinate; without yaw the lateral and normal forces have none), on the tread and flanging
    (y = +-6.7 mm at the rigid contact pose: the flange rolls on a radius 17 mm larger than the other
    wheel's tread), so a flanging wheel does not brake the wheelset; Omega lies between V / r of the
    largest and of the smallest loaded radius."""
    table = table_from_scenario(sc)
    c = ProfileContact([[0.0, 0.0, 0.43]], table, "kalker-linear", 10.0, [1200.0], SPEED, gyroscopic=False)
    for side in (0, 1):
        c.set_static_load(0, side, 65e3)
    for y in (6.7e-3, -6.7e-3, 3e-3):
        st = table.at(y)
        out = c.evaluate(0.0, *_state(y=y, z=st.z_w, phi=st.phi_w, vy=0.02))
        scale = 0.46 * np.abs(out["Fx"]).max()
        assert scale > 10.0
        assert abs(out["Q"][0, 4]) <= 1e-9 * scale
        r = [st.r_L, st.r_R, st.r2_L, st.r2_R]
        assert SPEED / max(r) <= out["Omega"][0] <= SPEED / min(r)
