"""Time integration of the 3-D vehicle against the linear models, and the choice of the default step
(issue 5; issue 12, item 4). Report: validation/time_domain.md, plot outputs/time_domain_step.png.

The 3-D model (vehicle_mbs.multibody) under the paper's assumptions (builder.PAPER: its
linearisation equals the eigen model's, `crosscheck --physics paper`) is checked against the eigen
model; with full physics (gravity and levelled preloads, elastic contact, gyroscopic moment) against
its own linearisation.

1. Step convergence (paper physics): kicked runs at 300 km/h (below the critical speed),
   generalized-alpha (the 3-D vehicle refuses the trapezoidal rule, docs/model.md), steps 4 ... 0.5 ms:
   error of the hunting eigenvalue fitted from the response (matrix pencil) against the eigen model,
   and the Sperling index of a 10 s run over the default irregular track against the finest step;
   real-time factor of each. With full physics, kicked runs at 450 km/h against the 3-D linearisation
   at steps 8 ... 0.5 ms, and the forced response of the benchmark run (350 km/h, TB/T 3352, 10 s) at
   8 ... 1 ms against a 0.5 ms run.
2. Decay fits: the hunting eigenvalue of kicked runs at the default step against the eigen model at
   six operating points (paper physics), and against the 3-D linearisation near the full-physics
   critical speed (goal 2 %).
3. Critical speed from the growth rate of kicked runs against the linear critical speed (goal 1 %):
   the three damper configurations of section 4.3 at two conicities (paper physics, eigen model),
   and the default vehicle with full physics (3-D linearisation).

Run: python validation/time_domain.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from vehicle_mbs.analysis.growth import KICK, critical_speed_time_domain, growth_rate, kicked_model
from vehicle_mbs.io import save_figure
from vehicle_mbs.linear.assembly import LinearModel
from vehicle_mbs.linear.modes import compute_modes
from vehicle_mbs.linear.stability import critical_speed
from vehicle_mbs.multibody.crosscheck import critical_speed_3d, hunting_3d
from vehicle_mbs.multibody.physics import FULL, PAPER
from vehicle_mbs.multibody.simulate import set_scenario_track, simulate
from vehicle_mbs.runner import run_to_file
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import OUTPUTS, SCENARIO, header, run, write_report  # noqa: E402

PATHS = ("vehicle_mbs/multibody", "vehicle_mbs/analysis/growth.py", "vehicle_mbs/vehicle", "vehicle_mbs/parameters", "scenarios")
STEPS_MS = (4.0, 2.0, 1.0, 0.5)
INTEGRATORS = ("generalized-alpha",)  # the 3-D vehicle refuses TrapezoidalIndex2 (its trolleys stand still there)
FULL_STEPS_MS = (8.0, 4.0, 2.0, 1.0, 0.5)
FORCED_STEPS = (8e-3, 4e-3, 2e-3, 1e-3)
FORCED_DURATION = 10.0  # [s]; rms over t >= FORCED_SKIP [s] (after the 1 s fade-in of the irregularity)
FORCED_SKIP = 2.0
RIDE_SECONDS = 10.0
CONFIGS = {  # paper section 4.3, c = 1000 kN*s/m
    "1: k 5 kN/mm, b 0": ["yaw_damper.k_series=5 kN/mm", "yaw_damper.b=0 kg"],
    "2: k 12 kN/mm, b 0": ["yaw_damper.k_series=12 kN/mm", "yaw_damper.b=0 kg"],
    "3: k 5 kN/mm, b 10 t": ["yaw_damper.k_series=5 kN/mm", "yaw_damper.b=10000 kg"],
}
FULL_SPEEDS_KMH = (420.0, 450.0, 475.0)


def hunting_eigenvalue(sc):
    m = compute_modes(LinearModel.from_scenario(sc), sc.run.speed)
    return m.eigenvalues[m.hunting]


def step_convergence():
    base = load_scenario(SCENARIO, ["run.speed=300 km/h", "run.model=multibody", "run.physics=paper"])
    s_eig = hunting_eigenvalue(base)
    rows = []
    for integrator in INTEGRATORS:
        for h in STEPS_MS:
            sc = base.with_changes(run={"step": h * 1e-3, "integrator": integrator})
            g = growth_rate(sc, sc.run.speed, PAPER)
            s_fit = g.fit.nearest(s_eig)
            ride = run_to_file(sc.with_changes(run={"duration": RIDE_SECONDS}), OUTPUTS / "time_domain_step.h5", progress=False)
            rows.append({"integrator": integrator, "h_ms": h, "err": abs(s_fit - s_eig) / abs(s_eig),
                         "err_sigma": abs(s_fit.real / s_eig.real - 1), "err_f": abs(s_fit.imag / s_eig.imag - 1),
                         "W_front": ride["sperling_front"], "rtf": ride["real_time_factor"]})
    for integrator in INTEGRATORS:
        group = [r for r in rows if r["integrator"] == integrator]
        ref = group[-1]["W_front"]
        for r in group:
            r["W_err"] = abs(r["W_front"] / ref - 1)
    return s_eig, rows


def decay_window(s) -> float:
    """Duration [s] of a decay fit's record: ten time constants of the mode s [1/s], at least 2 s and at
    most 6 s. Beyond that the free response lies in the noise of the Newton tolerance, and the pencil
    fitted to the noise misses a strongly damped mode (configuration 2 at 350 km/h, sigma -4.54 1/s:
    over 6 s it found -23.74 +33.76j; over 2 s -4.5417 +33.7689j)."""
    return float(np.clip(10.0 / abs(s.real), 2.0, 6.0))


def decay_fits():
    rows = []
    points = [("3", "300 km/h", 0.3), ("1", "280 km/h", 0.3), ("2", "350 km/h", 0.3), ("1", "350 km/h", 0.05),
              ("3", "200 km/h", 0.05), ("2", "120 km/h", 0.05)]
    for cfg, speed, lam in points:
        sets = next(v for k, v in CONFIGS.items() if k.startswith(cfg)) + [f"run.speed={speed}", f"wheel_rail.conicity={lam}"]
        sc = load_scenario(SCENARIO, sets)
        s_eig = hunting_eigenvalue(sc)
        g = growth_rate(sc, sc.run.speed, PAPER, duration=decay_window(s_eig))
        s_fit = g.fit.nearest(s_eig)
        rows.append({"config": cfg, "speed": speed, "conicity": lam, "s_eig": s_eig, "s_fit": s_fit, "wall": g.wall_time,
                     "err_sigma": abs(s_fit.real / s_eig.real - 1), "err_f": abs(s_fit.imag / s_eig.imag - 1)})
    return rows


def full_physics_fits(sc):
    rows = []
    for kmh in FULL_SPEEDS_KMH:
        s_lin, _ = hunting_3d(sc, FULL, kmh / 3.6)
        g = growth_rate(sc, kmh / 3.6, FULL)
        s_fit = g.fit.nearest(s_lin)
        rows.append({"kmh": kmh, "s_lin": s_lin, "s_fit": s_fit, "wall": g.wall_time,
                     "err_sigma": abs(s_fit.real / s_lin.real - 1), "err_f": abs(s_fit.imag / s_lin.imag - 1)})
    return rows


def full_step_convergence(sc):
    """Kicked runs at 450 km/h with full physics at every step of FULL_STEPS_MS: (linear s, [(step, fitted s, error)])."""
    s_lin, _ = hunting_3d(sc, FULL, 450 / 3.6)
    rows = []
    for h in FULL_STEPS_MS:
        s_fit = growth_rate(sc, 450 / 3.6, FULL, step=h * 1e-3).fit.nearest(s_lin)
        rows.append((h, s_fit, abs(s_fit - s_lin) / abs(s_lin)))
    return s_lin, rows


def forced_signals(rec):
    """Signals of a forced run whose rms the step study compares (name -> samples after FORCED_SKIP)."""
    use = rec.time >= FORCED_SKIP
    acc = lambda label: rec.qdd[use, rec.labels.index(label)]  # noqa: E731
    return {"wheelset 1 lateral [m]": rec.series("wheelset1.y")[use], "wheelset 1 yaw [rad]": rec.series("wheelset1.psi")[use],
            "frame 1 lateral [m]": rec.series("frame1.y")[use], "car body lateral [m]": rec.series("carbody.y")[use],
            "frame 1 lateral acceleration [m/s^2]": acc("frame1.y"), "car body lateral acceleration [m/s^2]": acc("carbody.y"),
            "wheel load w1L [N]": rec.wheel_load[use, 0, 0], "lateral wheel force w1L [N]": rec.wheel_lateral_force[use, 0, 0]}


def forced_study():
    """{step: (rms by signal, wall time [s])} of the full-physics benchmark run at FORCED_STEPS and the 0.5 ms
    reference (Newton tolerance 1e-8)."""
    sc = load_scenario(SCENARIO, ["track.irregularity=tbt3352", f"run.duration={FORCED_DURATION}"])
    out = {}
    for h in (5e-4,) + FORCED_STEPS:
        model = kicked_model(sc, FULL, sc.run.speed)
        set_scenario_track(model, sc, FORCED_DURATION)
        rec = simulate(model, FORCED_DURATION, h, sample_rate=1.0 / h, relative_tolerance=1e-8 if h == 5e-4 else 1e-6)
        if rec.status != "complete":
            raise RuntimeError(f"forced run at step {h}: {rec.status} ({rec.message})")
        out[h] = ({k: float(np.std(v)) for k, v in forced_signals(rec).items()}, rec.wall_time)
    return out


def critical_speeds():
    rows = []
    for name, sets in CONFIGS.items():
        for lam in (0.05, 0.3):
            sc = load_scenario(SCENARIO, sets + [f"wheel_rail.conicity={lam}"])
            lo, hi = 100 / 3.6, 800 / 3.6
            start = time.perf_counter()
            td = critical_speed_time_domain(sc, lo, hi, physics=PAPER)
            wall = time.perf_counter() - start
            ei = critical_speed(LinearModel.from_scenario(sc), lo, hi)
            rows.append({"config": name, "conicity": lam, "td": td, "lin": ei.speed, "f_lin": ei.frequency_hz, "wall": wall})
    return rows


def full_critical_speed(sc):
    start = time.perf_counter()
    v_lin = critical_speed_3d(sc, FULL)
    td = critical_speed_time_domain(sc, v_lin - 12 / 3.6, v_lin + 12 / 3.6, points=2, tol_kmh=0.2, physics=FULL)
    return {"td": td, "lin": v_lin, "wall": time.perf_counter() - start}


def plot(rows):
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for integrator, marker in zip(INTEGRATORS, "os"):
        g = [r for r in rows if r["integrator"] == integrator]
        h = [r["h_ms"] for r in g]
        ax[0].loglog(h, [r["err"] for r in g], marker=marker, label=integrator)
        ax[1].loglog(h[:-1], [max(r["W_err"], 1e-8) for r in g[:-1]], marker=marker, label=integrator)
    h = np.array(STEPS_MS)
    ax[0].loglog(h, rows[2]["err"] * (h / 1.0) ** 2, "k:", label="slope 2")
    ax[0].set(xlabel="Step [ms]", ylabel="Hunting eigenvalue error [-]", title="3-D model (paper physics), kick at 300 km/h")
    ax[1].set(xlabel="Step [ms]", ylabel=f"Sperling W difference to {STEPS_MS[-1]:g} ms [-]", title=f"{RIDE_SECONDS:g} s over TB/T 3352 track")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _s(s) -> str:
    return f"{s.real:.4f} {s.imag:+.4f}j"


def main() -> int:
    start = time.perf_counter()
    sc = load_scenario(SCENARIO)
    s_eig, steps = step_convergence()
    fits = decay_fits()
    full_fits = full_physics_fits(sc)
    s450, full_steps = full_step_convergence(sc)
    forced = forced_study()
    crit = critical_speeds()
    full_crit = full_critical_speed(sc)
    seconds = time.perf_counter() - start
    save_figure(plot(steps), OUTPUTS / "time_domain_step.png")
    L = header("Time integration of the 3-D vehicle against the linear models", "time_domain.py", seconds, sc.vehicle.params, paths=PATHS)
    L += ["The 3-D vehicle (`vehicle_mbs/multibody`) under the paper's assumptions (no gravity, rigid normal contact, no "
          "gyroscopic moment; its linearisation equals the eigen model's to 1e-7, `crosscheck --physics paper`) against the "
          "eigen model, and with full physics (gravity with levelled preloads, elastic contact with k_r per wheel, gyroscopic "
          "moment) against its own linearisation. Conicity contact with linear Kalker creep; Maxwell strokes carry 1e-4 kg "
          f"in time integration. Kicked runs: {KICK * 1e3:g} mm on the leading wheelset, generalized-alpha at spectral radius 1 "
          "(no numerical damping) unless said; fit: matrix pencil of the wheelsets' lateral and yaw displacements "
          "from 0.3 s on (`vehicle_mbs/analysis/growth.py`). Plot: `outputs/time_domain_step.png`.\n",
          "## 1. Step convergence and the default step (paper physics)\n",
          f"Kicked run at 300 km/h, default damper (k 5 kN/mm, c 1000 kN*s/m, b 10 t), conicity 0.3; hunting eigenvalue of the "
          f"eigen model s = {_s(s_eig)} 1/s ({s_eig.imag / 2 / np.pi:.3f} Hz). W: Sperling index (front) of a {RIDE_SECONDS:g} s "
          f"run (`vehicle-mbs run`, spectral radius 0.9) over the default TB/T 3352 track, against the {STEPS_MS[-1]:g} ms run "
          "of the same integrator. Real-time factor: that run's.\n",
          "| integrator | step [ms] | eigenvalue error | sigma error | frequency error | order | W front | W difference | real-time factor |",
          "|---|---|---|---|---|---|---|---|---|"]
    for integrator in INTEGRATORS:
        g = [r for r in steps if r["integrator"] == integrator]
        for i, r in enumerate(g):
            order = f"{np.log2(g[i - 1]['err'] / r['err']):.2f}" if i else "-"
            L.append(f"| {integrator} | {r['h_ms']:g} | {r['err']:.2e} | {r['err_sigma']:.2e} | {r['err_f']:.2e} | {order} | "
                     f"{r['W_front']:.4f} | {r['W_err']:.1e} | {r['rtf']:.1f} |")
    default = next(r for r in steps if r["integrator"] == "generalized-alpha" and r["h_ms"] == 1.0)
    L += ["", "The trapezoidal rule (TrapezoidalIndex2) is not offered on the 3-D vehicle: Exudyn 1.13.6 has no velocity offset "
          "for the trolleys' generic joints at velocity level, so the trolleys stand still there (docs/model.md).\n",
          f"**Default: generalized-alpha (spectral radius 0.9), step 1 ms.** At 1 ms the hunting eigenvalue is reproduced to "
          f"{default['err']:.1e} relative and W to {default['W_err']:.1e} of the {STEPS_MS[-1]:g} ms value, at {default['rtf']:.1f} "
          "times real time on this machine (shared with other jobs: the real-time factors are for comparison within the table; "
          "`make bench` measures speed).\n",
          f"Full physics (the configuration `make bench` times), kicked runs at 450 km/h against the 3-D linearisation "
          f"s = {_s(s450)} 1/s:\n", "| step [ms] | fitted s [1/s] | eigenvalue error | order |", "|---|---|---|---|"]
    for i, (h, f, err) in enumerate(full_steps):
        order = f"{np.log2(full_steps[i - 1][2] / err):.2f}" if i else "-"
        L.append(f"| {h:g} | {_s(f)} | {err:.2e} | {order} |")
    L += ["", "Second order down to the smallest step: the linearisation includes the stiffness of the loaded joints, "
          "-d(C_q^T lambda)/dq (`multibody.linearize.constraint_stiffness`: the generic joints that hold each 750 kg motor on "
          "its frame, whose reaction turns with the frame). Without it the kicked runs decayed faster than the linearisation "
          "by a constant 0.0067 1/s at every speed and step, an offset that was the linearisation's, not the integrator's.\n",
          f"Forced response, full physics: the benchmark run (350 km/h, TB/T 3352 track, {FORCED_DURATION:g} s, generalized-alpha "
          f"with spectral radius 0.9 as `vehicle-mbs run`), rms after {FORCED_SKIP:g} s; relative difference from the 0.5 ms run "
          "(Newton tolerance 1e-8; the others 1e-6):\n",
          "| signal | rms at 0.5 ms | " + " | ".join(f"{h * 1e3:g} ms" for h in FORCED_STEPS) + " |",
          "|---|---|" + "---|" * len(FORCED_STEPS)]
    ref = forced[5e-4][0]
    for name, value in ref.items():
        L.append(f"| {name} | {value:.4g} | " + " | ".join(f"{forced[h][0][name] / value - 1:+.1e}" for h in FORCED_STEPS) + " |")
    L += ["| wall time of the run [s] | " + f"{forced[5e-4][1]:.1f} | " + " | ".join(f"{forced[h][1]:.1f}" for h in FORCED_STEPS) + " |",
          "", "## 2. Decay rate and frequency of kicked runs against the hunting eigenvalue (goal 2 %)\n",
          "Paper physics against the eigen model, default step; each record ten time constants of the eigen model's "
          "hunting mode long, 2 to 6 s (`decay_window`: beyond, the free response lies in the noise of the Newton "
          "tolerance and the pencil fitted to the noise missed the strongly damped mode of configuration 2 at 350 km/h):\n",
          "| configuration | speed | conicity | eigen s [1/s] | record [s] | fitted s [1/s] | sigma error | frequency error | within 2 % | wall [s] |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    ok_fits = True
    for r in fits:
        ok = r["err_sigma"] < 0.02 and r["err_f"] < 0.02
        ok_fits &= ok
        L.append(f"| {r['config']} | {r['speed']} | {r['conicity']} | {_s(r['s_eig'])} | {decay_window(r['s_eig']):.1f} | {_s(r['s_fit'])} | {r['err_sigma']:.1e} | "
                 f"{r['err_f']:.1e} | {'yes' if ok else 'NO'} | {r['wall']:.1f} |")
    L += ["", "Full physics against the 3-D model's linearisation (default vehicle; speeds near its critical speed, where the "
          "hunting mode dominates the kicked response), 4 s runs:\n",
          "| speed [km/h] | linear s [1/s] | fitted s [1/s] | sigma error | frequency error | within 2 % | wall [s] |",
          "|---|---|---|---|---|---|---|"]
    for r in full_fits:
        ok = r["err_sigma"] < 0.02 and r["err_f"] < 0.02
        ok_fits &= ok
        L.append(f"| {r['kmh']:.0f} | {_s(r['s_lin'])} | {_s(r['s_fit'])} | {r['err_sigma']:.1e} | {r['err_f']:.1e} | "
                 f"{'yes' if ok else 'NO'} | {r['wall']:.1f} |")
    L += ["", "## 3. Critical speed from the time domain against the linear critical speed (goal 1 %)\n",
          "Growth rate of the kicked response, bracketed on 8 speeds between 100 and 800 km/h (stopping at the first growing "
          "one) and refined by Brent's method to 0.1 km/h; a run that leaves the flange clearance before a second of free "
          "response counts by the mean growth of its amplitude. Paper physics against the eigen model:\n",
          "| configuration | conicity | time domain [km/h] | eigen [km/h] | difference | frequency td / eigen [Hz] | within 1 % | runs | wall [s] |",
          "|---|---|---|---|---|---|---|---|---|"]
    ok_crit = True
    for r in crit:
        td, lin = r["td"], r["lin"]
        if td.speed is None or lin is None:
            same = td.speed is None and lin is None
            ok_crit &= same
            L.append(f"| {r['config']} | {r['conicity']} | {'-' if td.speed is None else f'{td.speed * 3.6:.1f}'} | "
                     f"{'-' if lin is None else f'{lin * 3.6:.1f}'} | - | - | {'yes (both stable)' if same else 'NO'} | "
                     f"{len(td.evaluations)} | {r['wall']:.1f} |")
            continue
        d = td.speed / lin - 1
        ok_crit &= abs(d) < 0.01
        L.append(f"| {r['config']} | {r['conicity']} | {td.speed * 3.6:.2f} | {lin * 3.6:.2f} | {d:+.2e} | "
                 f"{td.frequency_hz:.3f} / {r['f_lin']:.3f} | {'yes' if abs(d) < 0.01 else 'NO'} | {len(td.evaluations)} | {r['wall']:.1f} |")
    td, v_lin = full_crit["td"], full_crit["lin"]
    d = td.speed / v_lin - 1
    ok_crit &= abs(d) < 0.01
    L += ["", f"Full physics, default vehicle: linear critical speed of the 3-D model {v_lin * 3.6:.2f} km/h; time domain (bracket "
          f"+-12 km/h around it, Brent to 0.2 km/h, {len(td.evaluations)} runs, {full_crit['wall']:.0f} s) {td.speed * 3.6:.2f} km/h; "
          f"difference {d:+.2e} ({'within' if abs(d) < 0.01 else 'NOT within'} 1 %).\n",
          "| speed [km/h] | fitted growth rate [1/s] | frequency [Hz] |", "|---|---|---|"]
    for g in sorted(td.evaluations, key=lambda g: g.speed):
        L.append(f"| {g.speed * 3.6:.2f} | {g.sigma:+.4f} | {g.frequency_hz:.3f} |")
    write_report(__file__, "\n".join(L) + "\n")
    print(f"{seconds:.0f} s; decay fits {'ok' if ok_fits else 'FAIL'}, critical speeds {'ok' if ok_crit else 'FAIL'}")
    return 0 if ok_fits and ok_crit else 1


if __name__ == "__main__":
    run(main)
