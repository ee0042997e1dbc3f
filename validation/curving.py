"""Quasi-static curving of the 3-D vehicle against closed forms (issue 15, item 5); report:
validation/curving.md.

1. A free rigid wheelset (conicity contact, linear creep, no suspension) in a curve: the pure-rolling
   lateral shift y = l0 r0 / (lambda R) (Wickens; Iwnicki, Handbook of Railway Vehicle Dynamics,
   2006, ch. 8), at two radii; goal 1 %.
2. The full vehicle (default scenario, full physics) in R = 3000 m with 150 mm cant, over speed: the
   car body's lateral acceleration in the track plane against (V^2/R) cos(phi) - g sin(phi),
   phi = atan(e / RAIL_SPACING) (goal 0.005 m/s^2, a tenth of the EN 14363 resolution of 0.05), its
   zero against the balance speed V_b = sqrt(g R e / RAIL_SPACING) (goal 1 %), the lateral force
   balance sum of all Y = M a_q (goal 2 % of M g sin(phi)).
3. At 200 km/h: the radius sweep, and the cant at which a_q vanishes against the equilibrium cant
   e = RAIL_SPACING V^2 / (g R) (goal 2 mm).
4. The step: 4 ms against 2 ms at one point; the same point with the profile contact.
5. Published references (the Manchester benchmarks): what they need and why they are not reproduced.

Run: python validation/curving.py
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from vehicle_mbs.analysis.curving import curving, free_wheelset, sweep
from vehicle_mbs.io import save_figure
from vehicle_mbs.multibody.crosscheck import description_of
from vehicle_mbs.multibody.track import RAIL_SPACING
from vehicle_mbs.plots.curving import plot_curving_sweep
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import OUTPUTS, SCENARIO, header, run, write_report  # noqa: E402

PATHS = ("vehicle_mbs/multibody", "vehicle_mbs/analysis/curving.py", "vehicle_mbs/track", "vehicle_mbs/vehicle", "vehicle_mbs/parameters",
         "scenarios")
WHEELSET_CASES = ((1000.0, 20.0), (3000.0, 20.0))  # radius [m], speed [m/s]; no cant (at 40 m/s the free wheelset hunts)
RADIUS, CANT = 3000.0, 0.15
SPEEDS_KMH = (150.0, 180.0, 200.0, 220.0, 250.0)
RADII = (2000.0, 3000.0, 4500.0, 7000.0)
V_SWEEP = 200 / 3.6
CANTS = (0.12, 0.18)
TOL_SHIFT, TOL_AQ, TOL_VB, TOL_CANT = 0.01, 0.005, 0.01, 0.002


def main() -> int:
    start = time.perf_counter()
    sc = load_scenario(SCENARIO)
    d = description_of(sc)
    g = sc.vehicle.params.g
    lam = sc.wheel_rail.conicity
    fw = free_wheelset(d)
    w = fw.wheelsets[0]
    wheelset = []
    for R, V in WHEELSET_CASES:
        r = curving(sc, R, 0.0, V, description=fw)
        wheelset.append((R, V, -r.y[0], w.l0 * w.r0 / (lam * R), r))
    speeds = sweep(sc, RADIUS, CANT, speeds=[v / 3.6 for v in SPEEDS_KMH])
    radii = sweep(sc, RADIUS, CANT, radii=RADII, speed=V_SWEEP)
    cants = [curving(sc, RADIUS, e, V_SWEEP) for e in CANTS]
    fine = curving(sc, RADIUS, CANT, V_SWEEP, step=2e-3)
    profiles = curving(sc.with_changes(wheel_rail={"contact": "profiles"}), RADIUS, CANT, V_SWEEP)
    base = next(r for r in speeds if abs(r.speed - V_SWEEP) < 1e-9)
    seconds = time.perf_counter() - start
    mass = sum(b.mass for b in d.bodies)
    phi = math.atan(CANT / RAIL_SPACING)

    # balance speed: zero of the simulated a_q over speed (linear interpolation between the bracketing runs)
    aq = np.array([r.carbody_lateral_acceleration for r in speeds])
    vs = np.array([r.speed for r in speeds])
    i = int(np.flatnonzero(np.diff(np.sign(aq)))[0])
    v_zero = vs[i] - aq[i] * (vs[i + 1] - vs[i]) / (aq[i + 1] - aq[i])
    v_b = speeds[0].balance_speed
    # equilibrium cant: zero of a_q over cant at 200 km/h
    ce = sorted([(CANT, base.carbody_lateral_acceleration)] + [(r.cant, r.carbody_lateral_acceleration) for r in cants])
    ee, ea = np.array(ce).T
    e_zero = float(np.interp(0.0, ea[::-1], ee[::-1]))
    e_eq = RAIL_SPACING * V_SWEEP ** 2 / (g * RADIUS)

    runs = [r for *_, r in wheelset] + speeds + radii + cants + [fine, profiles]
    ok_runs = all(r.status == "complete" for r in runs)
    ok_shift = all(abs(y - yc) / yc <= TOL_SHIFT for _, _, y, yc, _ in wheelset)
    ok_aq = all(abs(r.carbody_lateral_acceleration - r.lateral_acceleration_closed_form) <= TOL_AQ for r in speeds + radii + cants + [profiles])
    ok_vb = abs(v_zero - v_b) / v_b <= TOL_VB
    ok_cant = abs(e_zero - e_eq) <= TOL_CANT
    balance = [(r, sum(r.Y.sum(axis=1)), mass * r.lateral_acceleration_closed_form) for r in speeds]
    ok_force = all(abs(sy - ma) <= 0.02 * mass * g * math.sin(phi) for _, sy, ma in balance)
    OUTPUTS.mkdir(exist_ok=True)
    fig_v = save_figure(plot_curving_sweep(speeds, "speed"), OUTPUTS / "curving_speed.png")
    fig_r = save_figure(plot_curving_sweep(radii, "radius"), OUTPUTS / "curving_radius.png")

    L = header("Quasi-static curving of the 3-D vehicle against closed forms", "curving.py", seconds, sc.vehicle.params, paths=PATHS)
    L += ["Method (vehicle_mbs/analysis/curving.py): the vehicle runs from its static equilibrium on a straight through a "
          "clothoid with a linear cant ramp (4 s of running) into the circular curve; the steady state is the Hann-weighted "
          "mean over 6 s after every wheelset has been 6 s on the circle. Full physics (gravity with levelled preloads, elastic "
          "conicity contact, k_r per wheel, gyroscopic moment), linear Kalker creep (the paper's contact), generalized-alpha "
          "(spectral radius 0.9), step 4 ms. Centrifugal and gravity effects come from the rigid-body equations in absolute "
          "coordinates: the bodies are held to the track only by kinematic trolleys moving along the centre line "
          "(longitudinal for the car body, pitch for the non-spinning wheelsets; vehicle_mbs/multibody/trolley.py).\n",
          f"## 1. Free rigid wheelset: y = l0 r0 / (lambda R) (goal {TOL_SHIFT:.0%})\n",
          f"l0 = {w.l0:g} m, r0 = {w.r0:g} m, lambda = {lam:g}; no cant. The shift is outwards (to the right in a left curve).\n",
          "| R [m] | V [m/s] | simulated shift [mm] | closed form [mm] | relative difference | angle of attack [mrad] | sum Y [kN] | m V^2/R [kN] |",
          "|---|---|---|---|---|---|---|---|"]
    for R, V, y, yc, r in wheelset:
        L.append(f"| {R:g} | {V:g} | {y * 1e3:.4f} | {yc * 1e3:.4f} | {abs(y - yc) / yc:.1e} | {r.attack[0] * 1e3:+.4f} | "
                 f"{r.Y.sum() * 1e-3:.4f} | {fw.bodies[0].mass * V ** 2 / R * 1e-3:.4f} |")
    L += ["\nA free wheelset has no yaw stiffness: it hunts at low speed (at 40 m/s on this wheelset the run diverged within 4 s), "
          "so the cases run at 20 m/s. The lateral force the rails give the free wheelset equals its mass times V^2/R: with no suspension, the lateral "
          "creep force that carries it comes from a small angle of attack, and the longitudinal creepages vanish only at the "
          "pure-rolling shift.\n",
          f"## 2. Vehicle over speed, R = {RADIUS:g} m, cant {CANT * 1e3:g} mm (goals: a_q within {TOL_AQ} m/s^2, balance speed "
          f"{TOL_VB:.0%}, force balance 2 % of M g sin(phi))\n",
          f"Vehicle mass M = {mass / 1e3:.2f} t. a_q: the car body's lateral specific force in the track plane, positive "
          "outwards (cant deficiency).\n",
          "| V [km/h] | cant deficiency [mm] | a_q simulated [m/s^2] | closed form [m/s^2] | difference | sum of all Y [kN] | M a_q [kN] | "
          "wheelset 1 shift [mm] | attack [mrad] | sum Y [kN] | Q outer / inner [kN] |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r, sy, ma in balance:
        L.append(f"| {r.speed * 3.6:.0f} | {r.cant_deficiency * 1e3:.1f} | {r.carbody_lateral_acceleration:+.4f} | "
                 f"{r.lateral_acceleration_closed_form:+.4f} | {r.carbody_lateral_acceleration - r.lateral_acceleration_closed_form:+.4f} | "
                 f"{sy * 1e-3:+.3f} | {ma * 1e-3:+.3f} | {r.y[0] * 1e3:+.3f} | {r.attack[0] * 1e3:+.3f} | {r.Y[0].sum() * 1e-3:+.2f} | "
                 f"{r.Q[0, 1] * 1e-3:.1f} / {r.Q[0, 0] * 1e-3:.1f} |")
    L += [f"\nBalance speed: closed form sqrt(g R e / RAIL_SPACING) = {v_b * 3.6:.2f} km/h (exact for the roll atan(e / "
          f"RAIL_SPACING) of the rail plane: a_q = (V^2/R - g tan(phi)) cos(phi)); zero of the simulated a_q "
          f"{v_zero * 3.6:.2f} km/h, difference {abs(v_zero - v_b) / v_b:.2%}.\n",
          f"![speed sweep]({Path(fig_v).relative_to(OUTPUTS.parent)})\n",
          f"## 3. Vehicle over radius at {V_SWEEP * 3.6:.0f} km/h, cant {CANT * 1e3:g} mm; equilibrium cant (goal {TOL_CANT * 1e3:g} mm)\n",
          "| R [m] | cant deficiency [mm] | a_q simulated [m/s^2] | closed form [m/s^2] | wheelset 1 shift [mm] | attack [mrad] | "
          "sum Y [kN] | Y/Q outer |", "|---|---|---|---|---|---|---|---|"]
    for r in radii:
        L.append(f"| {r.radius:g} | {r.cant_deficiency * 1e3:.1f} | {r.carbody_lateral_acceleration:+.4f} | "
                 f"{r.lateral_acceleration_closed_form:+.4f} | {r.y[0] * 1e3:+.3f} | {r.attack[0] * 1e3:+.3f} | {r.Y[0].sum() * 1e-3:+.2f} | "
                 f"{r.Y[0, 1] / r.Q[0, 1]:.3f} |")
    L += [f"\nEquilibrium cant at {V_SWEEP * 3.6:.0f} km/h in R = {RADIUS:g} m: RAIL_SPACING V^2 / (g R) = {e_eq * 1e3:.2f} mm; "
          f"zero of the simulated a_q over the cants {', '.join(f'{e * 1e3:g}' for e in ee)} mm: {e_zero * 1e3:.2f} mm "
          f"(difference {abs(e_zero - e_eq) * 1e3:.2f} mm).\n",
          f"![radius sweep]({Path(fig_r).relative_to(OUTPUTS.parent)})\n",
          "## 4. Step\n",
          f"At {V_SWEEP * 3.6:.0f} km/h, R = {RADIUS:g} m, {CANT * 1e3:g} mm: step 4 ms / 2 ms: a_q {base.carbody_lateral_acceleration:+.5f} / "
          f"{fine.carbody_lateral_acceleration:+.5f} m/s^2, wheelset 1 shift {base.y[0] * 1e3:+.4f} / {fine.y[0] * 1e3:+.4f} mm, "
          f"attack {base.attack[0] * 1e3:+.4f} / {fine.attack[0] * 1e3:+.4f} mrad, sum Y {base.Y[0].sum() * 1e-3:+.3f} / "
          f"{fine.Y[0].sum() * 1e-3:+.3f} kN. Steadiness of that run (change between the halves of the averaging window): "
          f"{base.drift}.\n",
          "## 5. What the conicity contact gives and does not give\n",
          "- Y per wheel is the whole contact force in the track plane, including the lateral component of the normal force on "
          f"the cone, N sin(gamma) with tan(gamma) = lambda = {lam:g}: about 17 degrees, where a real tread has 2-3 degrees. Y/Q "
          "per wheel is therefore about 0.25-0.35 on a straight already and is not a Nadal quantity with this contact; the sum "
          "Y_L + Y_R per axle (the normal-force components cancel but for the load difference) and the car body acceleration "
          "are. Y/Q needs the profile contact (next item, same track frame).\n",
          f"- The same curve ({V_SWEEP * 3.6:.0f} km/h, R = {RADIUS:g} m, {CANT * 1e3:g} mm) with the profile contact (S1002 / 60E1, "
          f"{sc.wheel_rail.creep}, the lead's per-wheel kernel on the same track frame; not an anchor, the comparison of the two "
          "contacts): a_q " + f"{profiles.carbody_lateral_acceleration:+.4f} m/s^2 (closed form {profiles.lateral_acceleration_closed_form:+.4f}).\n\n"
          "  Each cell: conicity / profiles.\n\n  | wheelset | shift [mm] | attack [mrad] | Y/Q outer | Y/Q inner | sum Y [kN] |\n  |---|---|---|---|---|---|\n"
          + "".join(f"  | {n} | {base.y[k] * 1e3:+.3f} / {profiles.y[k] * 1e3:+.3f} | {base.attack[k] * 1e3:+.3f} / {profiles.attack[k] * 1e3:+.3f} | "
                    f"{base.Y[k, 1] / base.Q[k, 1]:+.3f} / {profiles.Y[k, 1] / profiles.Q[k, 1]:+.3f} | "
                    f"{base.Y[k, 0] / base.Q[k, 0]:+.3f} / {profiles.Y[k, 0] / profiles.Q[k, 0]:+.3f} | "
                    f"{base.Y[k].sum() * 1e-3:+.2f} / {profiles.Y[k].sum() * 1e-3:+.2f} |\n" for k, n in enumerate(base.wheelsets))
          + "\n",
          "- Linear creep does not saturate: in tight curves (R below about 1000 m, where real wheelsets flange) the creep "
          "forces and angles of attack are overestimated; the radii here stay at 2000 m and above.\n",
          "## 6. Published reference cases\n",
          "The Manchester benchmarks for rail vehicle simulation (S. Iwnicki (ed.), The Manchester Benchmarks for Rail Vehicle "
          "Simulation, Supplement to Vehicle System Dynamics 31, 1999) define two benchmark vehicles (a passenger coach on bogies "
          "and a two-axle freight wagon) with their wheel and rail profiles and a set of straight and curved track cases, and "
          "compare the results of several commercial codes. Their vehicle data, profiles and results are in that supplement and are not in this repository or in the packages "
          "available here. validation/_manchester.py and tests/validation/test_manchester_benchmark.py concern the other "
          "Manchester benchmark, the wheel-rail contact benchmark (Shackleton and Iwnicki 2006: S1002 on UIC60 1:40, contact "
          "points and rolling radii against lateral shift), whose data files (MBench_S1002_v3.prw, MBench_UIC60_v3.prr and "
          "CONTACT's mbench_a22_*.ref_out) are read from the folder VEHICLE_MBS_MBENCH_DATA names; they are not here, so that "
          "test is skipped. Neither can be reproduced with the conicity contact: the vehicle benchmark needs the profile "
          "contact on the 3-D vehicle (flange contact in the 600 m and 1200 m curves) and the benchmark vehicles' data. What "
          "is reproduced here are the closed forms above.\n"]
    write_report(__file__, "\n".join(L) + "\n")
    ok = ok_runs and ok_shift and ok_aq and ok_vb and ok_cant and ok_force
    print(f"{seconds:.0f} s; runs {'complete' if ok_runs else 'NOT ALL COMPLETE'}, shift {'ok' if ok_shift else 'FAIL'}, a_q {'ok' if ok_aq else 'FAIL'}, balance speed {'ok' if ok_vb else 'FAIL'}, "
          f"cant {'ok' if ok_cant else 'FAIL'}, force balance {'ok' if ok_force else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    run(main)
