"""The 3-D multibody vehicle in the time domain against its own linearisation (issue 12, item 4);
report: validation/multibody_time_domain.md.

1. Kicked runs (1 mm on the leading wheelset, full physics: gravity, elastic contact, gyroscopic
   moment; generalized-alpha without numerical damping): the fitted hunting eigenvalue against the
   linearised 3-D model's at three speeds; goal 2 % on frequency and decay rate.
2. Step convergence at 450 km/h: the same fit at steps 8, 4, 2, 1 and 0.5 ms; and of a forced
   response (the benchmark run: 350 km/h on a TB/T 3352 track, generalized-alpha with spectral radius
   0.9 as `vehicle-mbs run`): the rms of lateral motions, accelerations and wheel forces at steps 8, 4,
   2 and 1 ms against a 0.5 ms run with Newton tolerance 1e-8.
3. The time-domain critical speed (sign change of the fitted growth rate, Brent) against the linear
   critical speed of the same model; goal 1 %.

Run: python validation/multibody_time_domain.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from vehicle_mbs.multibody.builder import FULL
from vehicle_mbs.multibody.crosscheck import critical_speed_3d, hunting_3d
from vehicle_mbs.analysis.multibody_growth import critical_speed, growth_rate, kicked_model
from vehicle_mbs.multibody.simulate import set_scenario_track, simulate
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import SCENARIO, header, run, write_report  # noqa: E402

PATHS = ("vehicle_mbs/multibody", "vehicle_mbs/vehicle", "vehicle_mbs/parameters", "scenarios")
SPEEDS_KMH = (420.0, 450.0, 475.0)
STEPS = (8e-3, 4e-3, 2e-3, 1e-3, 5e-4)
FORCED_STEPS = (8e-3, 4e-3, 2e-3, 1e-3)
FORCED_DURATION = 10.0  # [s]; rms over t >= FORCED_SKIP [s] (after the 1 s fade-in of the irregularity)
FORCED_SKIP = 2.0


def forced_signals(rec):
    """Signals of a forced run whose rms the step study compares (name -> samples after FORCED_SKIP)."""
    use = rec.time >= FORCED_SKIP
    acc = lambda label: rec.qdd[use, rec.labels.index(label)]  # noqa: E731
    return {"wheelset 1 lateral [m]": rec.series("wheelset1.y")[use], "wheelset 1 yaw [rad]": rec.series("wheelset1.psi")[use],
            "frame 1 lateral [m]": rec.series("frame1.y")[use], "car body lateral [m]": rec.series("carbody.y")[use],
            "frame 1 lateral acceleration [m/s^2]": acc("frame1.y"), "car body lateral acceleration [m/s^2]": acc("carbody.y"),
            "wheel load w1L [N]": rec.wheel_load[use, 0, 0], "lateral wheel force w1L [N]": rec.wheel_lateral_force[use, 0, 0]}


def forced_study(sc_forced):
    """{step: (rms by signal, wall time [s])} at FORCED_STEPS and the 0.5 ms reference (Newton tolerance 1e-8)."""
    out = {}
    for h in (5e-4,) + FORCED_STEPS:
        model = kicked_model(sc_forced, FULL, sc_forced.run.speed)
        set_scenario_track(model, sc_forced, FORCED_DURATION)
        rec = simulate(model, FORCED_DURATION, h, sample_rate=1.0 / h, relative_tolerance=1e-8 if h == 5e-4 else 1e-6)
        if rec.status != "complete":
            raise RuntimeError(f"forced run at step {h}: {rec.status} ({rec.message})")
        out[h] = ({k: float(np.std(v)) for k, v in forced_signals(rec).items()}, rec.wall_time)
    return out


def main() -> int:
    start = time.perf_counter()
    sc = load_scenario(SCENARIO)
    kicked = []
    for kmh in SPEEDS_KMH:
        s_lin, _ = hunting_3d(sc, FULL, kmh / 3.6)
        g = growth_rate(sc, FULL, kmh / 3.6)
        s_fit = g.fit.nearest(s_lin)
        kicked.append((kmh, s_lin, s_fit, g.wall_time))
    s450, _ = hunting_3d(sc, FULL, 450 / 3.6)
    steps = []
    for h in STEPS:
        g = growth_rate(sc, FULL, 450 / 3.6, step=h)
        s_fit = g.fit.nearest(s450)
        steps.append((h, s_fit, abs(s_fit - s450) / abs(s450), g.wall_time))
    forced = forced_study(load_scenario(SCENARIO, ["track.irregularity=tbt3352", f"run.duration={FORCED_DURATION}"]))
    v_lin = critical_speed_3d(sc, FULL)
    v_td, evals = critical_speed(sc, FULL, v_lin - 12 / 3.6, v_lin + 12 / 3.6)
    seconds = time.perf_counter() - start
    ok_kicked = all(abs(f - l) / abs(l) <= 0.02 and abs(f.imag - l.imag) / abs(l.imag) <= 0.02 for _, l, f, _ in kicked)
    ok_vc = abs(v_td - v_lin) / v_lin <= 0.01
    L = header("The 3-D multibody vehicle in the time domain against its linearisation", "multibody_time_domain.py", seconds,
               sc.vehicle.params, paths=PATHS)
    L += ["Speeds near the critical speed, where the hunting mode dominates the kicked response (at 250-350 km/h it decays "
          "at 4-10 1/s and the pencil fit of the decayed record does not resolve it reliably).\n",
          "Default scenario (type 2, configuration 3, conicity 0.3), full physics (gravity with levelled preloads, elastic "
          "wheel-rail contact with k_r per wheel, gyroscopic moment; conicity contact with linear Kalker creep). Runs kick the "
          "leading wheelset by 1 mm and integrate with generalized-alpha at spectral radius 1 (no numerical damping); the fit is "
          "the matrix pencil of the wheelsets' lateral and yaw and the frames' lateral displacements after 0.5 s.\n",
          "## 1. Kicked runs against the linearised hunting eigenvalue (goal 2 % of the eigenvalue and of the frequency)\n",
          "| speed [km/h] | linear s [1/s] | fitted s [1/s] | abs(ds) / abs(s) | frequency error | decay rate difference [1/s] (relative) | wall time of 4 s [s] |",
          "|---|---|---|---|---|---|---|"]
    for kmh, l, f, w in kicked:
        L.append(f"| {kmh:.0f} | {l.real:.4f} {l.imag:+.4f}j | {f.real:.4f} {f.imag:+.4f}j | {abs(f - l) / abs(l):.1e} | "
                 f"{abs(f.imag - l.imag) / abs(l.imag):.1e} | {f.real - l.real:+.4f} ({abs(f.real - l.real) / abs(l.real):.1e}) | {w:.1f} |")
    L += ["\nHow the two were brought together (the finding of issue 12's remnants, one change at a time at 450 km/h, step 1 ms): "
          "before the fix the kicked runs decayed faster than the linearisation by a constant 0.0067 1/s at every speed "
          "(1.7e-4 of abs(s); -0.64002 against -0.63337 1/s). Changing the Maxwell strokes' regularising mass from 1e-4 kg to "
          "1e-6 or 1e-2 kg, the Newton tolerance from 1e-6 to 1e-8, the fit window's start from 0.5 s to 1 or 2 s, or "
          "leaving out the kick's initial roll each left the fitted eigenvalue unchanged to 1e-5 1/s; the step study "
          "(section 2) converges at second order to -0.64027 +39.51492j, not to the linearisation, so neither the integrator "
          "(spectral radius 1, no numerical damping) nor the fit was the cause. Without gravity (the paper's physics, "
          "310 km/h) the difference was +0.0002 1/s, with gravity on rigid contact -0.0029 1/s: the weight was involved. "
          "The cause: `ComputeLinearizedSystem` linearises the ODE2 forces only and leaves out the stiffness of the loaded "
          "joints, -d(C_q^T lambda)/dq, here the ObjectJointGeneric that holds each motor (750 kg) on its frame, whose "
          "7.4 kN reaction turns with the frame. `multibody.linearize.constraint_stiffness` now adds it (forward differences "
          "of the constraint Jacobian at the equilibrium's reactions, 64 ms); the hunting eigenvalue at 450 km/h moved from "
          "-0.63337 +39.51104j to -0.64027 +39.51491j, the time domain's limit. The paper's physics (no gravity) is "
          "unchanged.\n"]
    L += ["\n## 2. Step convergence at 450 km/h\n", "| step [ms] | fitted s [1/s] | error against the linear eigenvalue | wall time of 4 s [s] |",
          "|---|---|---|---|"]
    for h, f, err, w in steps:
        L.append(f"| {h * 1e3:g} | {f.real:.5f} {f.imag:+.5f}j | {err:.2e} | {w:.1f} |")
    errs = [e for _, _, e, _ in steps]
    orders = [np.log2(errs[i] / errs[i + 1]) for i in range(len(errs) - 1) if errs[i + 1] > 0]
    L += [f"\nObserved order between successive steps: {', '.join(f'{o:.2f}' for o in orders)} (generalized-alpha is second "
          "order: with the joint stiffness in the linearisation the error is the integrator's alone, down to the smallest step).\n",
          f"Forced response: the benchmark run (350 km/h, TB/T 3352 track, {FORCED_DURATION:g} s, generalized-alpha with spectral "
          f"radius 0.9 as `vehicle-mbs run`), rms after {FORCED_SKIP:g} s; relative difference from the 0.5 ms run (Newton "
          "tolerance 1e-8; the others 1e-6):\n",
          "| signal | rms at 0.5 ms | " + " | ".join(f"{h * 1e3:g} ms" for h in FORCED_STEPS) + " |",
          "|---|---|" + "---|" * len(FORCED_STEPS)]
    ref = forced[5e-4][0]
    for name, value in ref.items():
        L.append(f"| {name} | {value:.4g} | " + " | ".join(f"{forced[h][0][name] / value - 1:+.1e}" for h in FORCED_STEPS) + " |")
    L += ["| wall time of the run [s] | " + f"{forced[5e-4][1]:.1f} | " + " | ".join(f"{forced[h][1]:.1f}" for h in FORCED_STEPS) + " |\n",
          "## 3. Critical speed (goal 1 %)\n",
          f"Linear critical speed of the 3-D model (full physics): {v_lin * 3.6:.2f} km/h. Time domain (sign change of the fitted "
          f"growth rate, Brent, {len(evals)} runs): {v_td * 3.6:.2f} km/h; difference {abs(v_td - v_lin) / v_lin * 100:.3f} %.\n",
          "| speed [km/h] | fitted growth rate [1/s] | frequency [Hz] |", "|---|---|---|"]
    for g in sorted(evals, key=lambda g: g.speed):
        L.append(f"| {g.speed * 3.6:.2f} | {g.sigma:+.4f} | {g.frequency_hz:.3f} |")
    write_report(__file__, "\n".join(L) + "\n")
    print(f"{seconds:.0f} s; kicked runs {'ok' if ok_kicked else 'FAIL'}, critical speed {'ok' if ok_vc else 'FAIL'}")
    return 0 if ok_kicked and ok_vc else 1


if __name__ == "__main__":
    run(main)
