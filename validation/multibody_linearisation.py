"""The 3-D multibody vehicle linearised by Exudyn against the eigen model (issue 12, item 3);
report: validation/multibody_linearisation.md.

1. `--physics paper`: the 3-D model (rigid bodies and connectors from the vehicle description,
   nonlinear kinematics, linearised numerically by Exudyn) reduced to the paper's assumptions; its
   lateral eigenvalues against the eigen model's (an independent hand-written assembly of the same
   parameters) at 12 operating points (both vehicle types, conicity, speed, k, c, b), tolerance
   1e-6 relative on every mode below 20 Hz, hunting MAC >= 0.999.
2. Vertical modes against closed forms: car body bounce and pitch on the secondary suspension,
   frame bounce and pitch on the primary (the other bodies held), tolerance 1e-6 relative.
3. `--physics full`: the hunting eigenvalue at 350 km/h and the linear critical speed with each
   effect the paper leaves out switched on alone, then all.

Run: python validation/multibody_linearisation.py
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

from vehicle_mbs.multibody.linearize import eigen
from vehicle_mbs.multibody.builder import build
from vehicle_mbs.multibody.physics import PAPER
from vehicle_mbs.multibody.crosscheck import crosscheck_paper, description_of, physics_terms
from vehicle_mbs.multibody.linearize import linearize, split
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import SCENARIO, header, run, write_report  # noqa: E402

PATHS = ("vehicle_mbs/multibody", "vehicle_mbs/vehicle", "vehicle_mbs/linear", "vehicle_mbs/parameters", "scenarios")
TOLERANCE = 1e-6
POINTS = [
    ("type2", []), ("type1", []), ("type2", ["wheel_rail.conicity=0.05"]), ("type1", ["wheel_rail.conicity=0.5"]),
    ("type2", ["run.speed='200 km/h'"]), ("type1", ["run.speed='450 km/h'"]), ("type2", ["yaw_damper.k_series='12 kN/mm'"]),
    ("type2", ["yaw_damper.c='300 kN*s/m'"]), ("type2", ["yaw_damper.b='0 kg'"]),
    ("type1", ["yaw_damper.b='30000 kg'", "yaw_damper.c='500 kN*s/m'"]),
    ("type2", ["wheel_rail.creep_scale=0.5", "run.speed='300 km/h'"]),
    ("type1", ["wheel_rail.conicity=0.15", "yaw_damper.k_series='2 kN/mm'", "run.speed='250 km/h'"]),
    ("bogie", []), ("wheelset", []), ("type2", ["yaw_damper.model='pure-damping'"]), ("type2", ["yaw_damper.model='pure-stiffness'"]),
]


def quadratic(m, c, k):
    return (-c + np.sqrt(complex(c * c - 4 * m * k))) / (2 * m)


def vertical_cases(sc):
    """(name, closed-form root, nearest 3-D root) for car body and frame bounce and pitch."""
    p = sc.vehicle.params
    d = description_of(sc)
    elements = tuple(e for e in d.elements if e.kind not in ("yaw_damper", "maxwell"))
    out = []
    car = tuple(b if b.name == "carbody" else dataclasses.replace(b, free=()) for b in d.bodies)
    frame = tuple(dataclasses.replace(b, free=("y", "z", "roll", "pitch", "yaw")) if b.name == "frame1"
                  else b if b.name.startswith("motor") else dataclasses.replace(b, free=()) for b in d.bodies)
    k_car_pitch = 4 * p.k_sz * p.L_c**2 + 4 * p.k_sx * (p.h_s - p.h_c) ** 2 + 2 * p.k_tr * (p.h_tr - p.h_c) ** 2
    k_frame_pitch = 4 * p.k_pz * p.b_w**2 + 4 * p.k_px * (p.h_p - p.h_f) ** 2 + 2 * p.k_sx * (p.h_s - p.h_f) ** 2 + p.k_tr * (p.h_tr - p.h_f) ** 2
    I_frame = p.I_fy + 2 * p.m_m * (p.l_m**2 + (p.h_m - p.h_f) ** 2)
    cases = [
        (car, "car body bounce: m_c s^2 + 4 c_sz s + 4 k_sz = 0", quadratic(p.m_c, 4 * p.c_sz, 4 * p.k_sz)),
        (car, "car body pitch: I_cp s^2 + 4 c_sz L^2 s + (4 k_sz L^2 + 4 k_sx (h_s-h_c)^2 + 2 k_tr (h_tr-h_c)^2) = 0",
         quadratic(p.I_cp, 4 * p.c_sz * p.L_c**2, k_car_pitch)),
        (frame, "frame bounce: (m_f + 2 m_m) s^2 + (4 c_pz + 2 c_sz) s + 4 k_pz + 2 k_sz = 0",
         quadratic(p.m_f + 2 * p.m_m, 4 * p.c_pz + 2 * p.c_sz, 4 * p.k_pz + 2 * p.k_sz)),
        (frame, "frame pitch (x held): I s^2 + 4 c_pz b^2 s + (4 k_pz b^2 + 4 k_px (h_p-h_f)^2 + 2 k_sx (h_s-h_f)^2 + k_tr (h_tr-h_f)^2) = 0",
         quadratic(I_frame, 4 * p.c_pz * p.b_w**2, k_frame_pitch)),
    ]
    for bodies, name, root in cases:
        model = build(dataclasses.replace(d, bodies=bodies, elements=elements), sc.run.speed, 0.3, PAPER)
        M, K, D, N = linearize(model)
        _, (Ms, Ks, Ds, _), _ = split(model, M, K, D, N)
        s, _ = eigen(Ms, Ks, Ds)
        nearest = s[np.argmin(np.abs(s - root))]
        out.append((name, root, nearest))
    return out


def main() -> int:
    start = time.perf_counter()
    rows = []
    for preset, changes in POINTS:
        sc = load_scenario(preset, changes)
        r = crosscheck_paper(sc, TOLERANCE)
        rows.append((preset, changes, r))
    vertical = vertical_cases(load_scenario("type2"))
    terms = physics_terms(load_scenario(SCENARIO))
    seconds = time.perf_counter() - start
    ok = all(r["passed"] for *_, r in rows) and all(abs(n - c) / abs(c) <= TOLERANCE for _, c, n in vertical)
    L = header("The 3-D multibody vehicle linearised by Exudyn, against the eigen model", "multibody_linearisation.py", seconds,
               load_scenario("type2").vehicle.params, paths=PATHS)
    L += ["## 1. The paper's assumptions (`vehicle-mbs crosscheck --physics paper`)\n",
          "The 3-D model (`vehicle_mbs/multibody`: a NodeRigidBodyRxyz per body, native RigidBodySpringDamper connectors from the "
          "attachment points of the vehicle description, the yaw dampers' virtual masses and inerters as user mass terms, per-wheel "
          "conicity contact) with gravity off, the wheelsets' bounce and roll held by constraints (rigid normal contact) and no "
          "gyroscopic moment, linearised by `ComputeLinearizedSystem` (projected into the constraint nullspace) at the static "
          "equilibrium. Its lateral block (the antisymmetric motions under the mirror y -> -y) is compared with the antisymmetric "
          f"eigenvalues of the eigen model's state matrix, one to one. Tolerance {TOLERANCE:g} relative on every eigenvalue below "
          "20 Hz, hunting MAC >= 0.999 in the eigen model's coordinates. The lateral-vertical coupling is the largest entry of the "
          "linearised matrices between the two blocks, relative to the largest entry.\n",
          "| vehicle | changes | lateral eigenvalues (below 20 Hz) | max rel. difference below 20 Hz | all modes | hunting MAC | coupling | verdict |",
          "|---|---|---|---|---|---|---|---|"]
    for preset, changes, r in rows:
        mac_text = "-" if r["hunting_mac"] is None else f"{r['hunting_mac']:.9f}"
        L.append(f"| {preset} | {', '.join(changes) or 'default'} | {r['n_lateral_eigenvalues']} ({r['n_compared_below_20_hz']}) | "
                 f"{r['max_relative_difference']:.2e} | {r['max_relative_difference_all']:.2e} | {mac_text} | "
                 f"{r['lateral_vertical_coupling']:.1e} | {'pass' if r['passed'] else 'FAIL'} |")
    L += ["\nThe remaining differences (1e-9 to 3e-7) are those of Exudyn's numerical Jacobian (relative step 1e-6); the "
          "mutation tests in `tests/integration/test_multibody_3d.py` show that moving an attachment point by 1 cm, moving a "
          "motor's centre of gravity by 1 cm, or flipping the sign of the lateral creep force or of the inerter's direction "
          "fails this comparison.\n",
          "## 2. Vertical modes against closed forms\n",
          "One body on its suspension with the others held (no yaw or Maxwell dampers, which act longitudinally at a height); "
          "motors are point masses riding on their frame. Type 2 vehicle.\n",
          "| mode | closed form s [1/s] | 3-D model s [1/s] | rel. difference |", "|---|---|---|---|"]
    for name, c, n in vertical:
        L.append(f"| {name} | {c.real:.6f} {c.imag:+.6f}j | {n.real:.6f} {n.imag:+.6f}j | {abs(n - c) / abs(c):.1e} |")
    L += ["\n## 3. What the paper's assumptions leave out (`vehicle-mbs crosscheck --physics full`)\n",
          f"Default scenario (type 2, configuration 3, conicity 0.3), hunting mode at {terms['speed_m_per_s'] * 3.6:.0f} km/h "
          "(picked by wheelset participation, as in the eigen model) and linear critical speed of the 3-D model (grid of 12 speeds "
          "over 20-800 km/h, then Brent to 0.1 km/h). zeta = Re(s)/|s|, negative = stable.\n",
          "| physics | hunting f [Hz] | zeta | V_crit [km/h] | change of V_crit [km/h] |", "|---|---|---|---|---|"]
    for t in terms["terms"]:
        f = "-" if t["hunting_frequency_hz"] is None else f"{t['hunting_frequency_hz']:.3f}"
        z = "-" if t["hunting_zeta"] is None else f"{t['hunting_zeta']:+.4f}"
        v = "stable" if t["critical_speed_kmh"] is None else f"{t['critical_speed_kmh']:.1f}"
        dv = "-" if t["delta_critical_speed_kmh"] is None else f"{t['delta_critical_speed_kmh']:+.1f}"
        L.append(f"| {t['term']} | {f} | {z} | {v} | {dv} |")
    L += ["\nReading the table:\n",
          "- Gravity with the levelled suspension preloads (the P-delta roll terms of the car body and frames on their springs, "
          "and the motors' weight turning with their frames through the joints that hold them, which `ComputeLinearizedSystem` "
          "leaves out and `linearize.constraint_stiffness` adds) changes the hunting mode very little.\n",
          "- The gyroscopic moment of the spin acts about the roll axis for a yawing wheelset; with the wheelsets' roll held "
          "(rigid contact, the paper's assumption) it has no effect at all.\n",
          "- Letting the wheelsets bounce and roll on the elastic contact (k_r per wheel, the coned tread's normal tilted with "
          "the roll) changes the picture: the wheelset then rolls with its lateral displacement (phi = lambda y / l0), the contact "
          "point's material velocity gains the roll rate times the rolling radius (the lateral creepage becomes "
          "(y' + r0 phi')/V - psi, about 1 + r0 lambda / l0 = 1.18 times the lateral creep damping at lambda 0.3), the roll "
          "inertia adds to the lateral one, and the normal forces on the coned treads turn with the roll. The paper's model (and "
          "the eigen model) has none of these terms. Leaving the roll rate out of the creepages alone (the next row) keeps "
          f"{next(t for t in terms['terms'] if t['term'].strip().startswith('the same without'))['delta_critical_speed_kmh']:+.1f} km/h "
          "of the change: the roll-rate creepage is the larger part, the roll and bounce freedom with the turning normal forces "
          "the rest. An independent check (the same terms added to the eigen model as an option) is still to be done.\n"]
    write_report(__file__, "\n".join(L) + "\n")
    print(f"{seconds:.0f} s; {'all within tolerance' if ok else 'FAILURES'}")
    return 0 if ok else 1


if __name__ == "__main__":
    run(main)
