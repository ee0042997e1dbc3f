"""The 3-D vehicle on the real profiles (issue 13, item 6): real-time factor of the type 2 vehicle
with the per-wheel profile contact (S1002/60E1, quasi-elastic tread and flange points, elastic Hertz
normal force) and nonlinear creep (Shen-Hedrick-Elkins), after a lateral kick of the leading
wheelset on straight track and on TB/T 3352 irregularity, with the Newton iterations and Jacobians
per step and the largest wheel unloading dQ/Q of the run. Goal: >= 5 x faster than real time at a
step whose accuracy a convergence study shows (validation/contact_3d.md).

The factor is taken on the process's CPU time (the machine is shared: wall time includes waiting
for a core); the wall-time factor is in the detail. `main()` returns rows (name, value, goal,
detail) like benchmarks/run_all.py.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from vehicle_mbs.analysis.growth import kicked_model  # noqa: E402
from vehicle_mbs.multibody.builder import FULL  # noqa: E402
from vehicle_mbs.multibody.signals import static_wheel_loads  # noqa: E402
from vehicle_mbs.multibody.simulate import set_scenario_track, simulate  # noqa: E402
from vehicle_mbs.scenario import load_scenario  # noqa: E402

SCENARIO = str(ROOT / "scenarios" / "paper_350kmh.toml")
PROFILES = ["run.model=multibody", "wheel_rail.contact=profiles", "wheel_rail.creep=shen-hedrick-elkins"]
DURATION = 10.0
STEP = 4e-3
KICK = 3e-3


def profile_run(speed_kmh: float, kick: float = KICK, step: float = STEP, duration: float = DURATION, irregular: bool = False,
                creep: str = "shen-hedrick-elkins", sample_rate: float = 200.0):
    """One kicked run on the profiles: (record, CPU time [s], Newton iterations per step, Jacobians per
    step, static wheel loads (wheelsets x 2) [N])."""
    changes = PROFILES + [f"wheel_rail.creep={creep}", f"run.duration={duration}"]
    if irregular:
        changes.append("track.irregularity=tbt3352")
    sc = load_scenario(SCENARIO, changes)
    model = kicked_model(sc, FULL, speed_kmh / 3.6)
    Q0 = static_wheel_loads(model)  # before the irregularity is set
    if irregular:
        set_scenario_track(model, sc, duration)
    start = time.process_time()
    rec = simulate(model, duration, step, sample_rate, kick=kick)
    cpu = time.process_time() - start
    it = model.mbs.sys["dynamicSolver"].it
    steps = max(1, it.currentStepIndex)
    return rec, cpu, it.newtonStepsCount / steps, it.newtonJacobiCount / steps, Q0


def unloading(rec, Q0) -> float:
    """Largest wheel unloading dQ/Q = (Q0 - Q) / Q0 [-] over the run (Q0 the static wheel loads [N])."""
    return float(np.max((Q0 - rec.wheel_load) / Q0))


def main():
    rows = []
    for speed, irregular in ((200.0, False), (300.0, False), (200.0, True), (300.0, True)):
        rec, cpu, newton, jac, Q0 = profile_run(speed, irregular=irregular)
        rows.append((f"3-D model on profiles: real-time factor on CPU time, {speed:.0f} km/h, {'TB/T 3352' if irregular else 'straight'} [-]",
                     DURATION / cpu, ">= 5",
                     f"type2, S1002/60E1, Shen-Hedrick-Elkins, full physics, {KICK * 1e3:g} mm kick, step {STEP * 1e3:g} ms, "
                     f"{DURATION:g} s simulated, CPU {cpu:.2f} s, wall {rec.wall_time:.2f} s ({rec.real_time_factor:.1f} x), "
                     f"{newton:.2f} Newton iterations and {jac:.3f} Jacobians per step, largest dQ/Q {unloading(rec, Q0):.3f}, "
                     f"status {rec.status}, load {os.getloadavg()[0]:.1f}"))
    for name, value, goal, detail in rows:
        print(f"| {name} | {value:.3g} | {goal} | {detail} |")
    return rows


if __name__ == "__main__":
    main()
