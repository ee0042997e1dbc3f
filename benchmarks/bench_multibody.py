"""The 3-D multibody vehicle (issue 12, item 7): real-time factor of the type 2 vehicle with linear
creep (conicity contact, full physics: gravity, elastic contact, gyroscopic moment) at 350 km/h on a
TB/T 3352 track, and the time to build, find the equilibrium, linearise and solve the eigenvalues;
a 2 km run with a curve at 200 km/h (issue 15), against the same run on straight track.

The step is 4 ms. Its accuracy (validation/time_domain.md, docs/performance.md): the
kicked-run hunting eigenvalue within 2.1e-3 of the linearisation (5.2e-4 at 2 ms, 8.2e-3 at 8 ms);
in the forced response of this run, the rms of the wheelset, frame and car body lateral motions
within 1e-3 of a 0.5 ms reference, the frame lateral acceleration 1.2 % low, but the wheel loads
7 % and the lateral wheel forces 4 % high: enough for hunting, stability and lateral ride, not for
wheel forces (1 ms: 0.3 %). Goals: >= 10 x faster than real time (>= 5 x for the curve run); build +
equilibrium + linearisation + eigenvalues < 0.5 s. Run times are medians of `repeat` runs; the detail gives the
factor on the process's CPU time too (the machine is shared: wall time includes waiting for a core)
and Newton iterations per step. `main()` returns rows (name, value, goal, detail) like
benchmarks/run_all.py.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from vehicle_mbs.multibody.linearize import eigen  # noqa: E402
from vehicle_mbs.multibody.builder import FULL, build  # noqa: E402
from vehicle_mbs.multibody.crosscheck import description_of  # noqa: E402
from vehicle_mbs.multibody.linearize import equilibrium, linearize, split  # noqa: E402
from vehicle_mbs.multibody.simulate import set_design_track, set_scenario_track, simulate  # noqa: E402
from vehicle_mbs.track import from_scenario  # noqa: E402
from vehicle_mbs.track.design import Section, from_sections  # noqa: E402
from vehicle_mbs.analysis.growth import kicked_model  # noqa: E402
from vehicle_mbs.scenario import load_scenario  # noqa: E402

SCENARIO = str(ROOT / "scenarios" / "paper_350kmh.toml")
DURATION = 20.0
STEP = 4e-3


def bench_linearisation(repeat: int = 5):
    sc = load_scenario(SCENARIO)
    d = description_of(sc)
    build(d, sc.run.speed, 0.3, FULL)  # compiled kernels loaded
    best = None
    for _ in range(repeat):
        t = time.perf_counter()
        model = build(d, sc.run.speed, sc.wheel_rail.conicity, FULL)
        equilibrium(model)
        M, K, D, N = linearize(model)
        (Ma, Ka, Da, _), _, _ = split(model, M, K, D, N)
        eigen(Ma, Ka, Da)
        dt = time.perf_counter() - t
        best = dt if best is None else min(best, dt)
    return [("3-D model: build + equilibrium + linearisation + eigenvalues [s]", best, "< 0.5",
             f"type2 full physics, {len(model.labels)} coordinates, best of {repeat}")]


def bench_run(repeat: int = 3):
    sc = load_scenario(SCENARIO, ["track.irregularity=tbt3352", f"run.duration={DURATION}"])
    wall, cpu = [], []
    for _ in range(repeat):
        model = kicked_model(sc, FULL, sc.run.speed)
        set_scenario_track(model, sc, DURATION)
        start = time.process_time()
        rec = simulate(model, DURATION, STEP, 200.0)
        cpu.append(time.process_time() - start)
        wall.append(rec.wall_time)
        it = model.mbs.sys["dynamicSolver"].it
    w, c = statistics.median(wall), statistics.median(cpu)
    return [("3-D model: real-time factor, linear creep [-]", DURATION / w, ">= 10",
             f"type2, configuration 3, 350 km/h, TB/T 3352, full physics, step {STEP * 1e3:g} ms, {DURATION:g} s simulated, "
             f"wall {w:.2f} s (median of {repeat}; on CPU time {DURATION / c:.1f} x), "
             f"{it.newtonStepsCount / max(1, it.currentStepIndex):.2f} Newton iterations per step, status {rec.status}, "
             f"load {os.getloadavg()[0]:.1f}")]


#: the curve case of issue 15: 2 km at 200 km/h with a 3000 m curve, 150 mm cant, on TB/T 3352 irregularity
CURVE_SPEED = 200 / 3.6
CURVE_SECTIONS = (Section("straight", 200.0), Section("transition", 200.0), Section("curve", 1000.0, 3000.0, 1.0, 0.15),
                  Section("transition", 200.0), Section("straight", 400.0))


def bench_curve(repeat: int = 2):
    """Real-time factor of the 2 km curve run, with a straight run of the same length in the same
    call as the baseline (ratio curve / straight), wall and CPU time (the machine is shared)."""
    sc = load_scenario(SCENARIO, ["track.irregularity=tbt3352"])
    design = from_sections(CURVE_SECTIONS)
    duration = design.length / CURVE_SPEED
    out = {}
    for name, d in (("curve", design), ("straight", None)):
        best = None
        for _ in range(repeat):
            model = kicked_model(sc, FULL, CURVE_SPEED)
            set_design_track(model, d, from_scenario(sc), duration)
            cpu = time.process_time()
            rec = simulate(model, duration, STEP, 200.0)
            cpu = time.process_time() - cpu
            if best is None or rec.wall_time < best[0].wall_time:
                best = (rec, cpu)
        out[name] = best
    rec, cpu = out["curve"]
    base, base_cpu = out["straight"]
    return [("3-D model: real-time factor, 2 km with a 3000 m curve at 200 km/h [-]", rec.real_time_factor, ">= 5",
             f"type2, TB/T 3352, full physics, step {STEP * 1e3:g} ms, {duration:.1f} s simulated, wall {rec.wall_time:.2f} s, "
             f"CPU {cpu:.2f} s (real-time factor on CPU time {duration / cpu:.2f}), best of {repeat}, status {rec.status}; "
             f"the same run on straight track: wall {base.wall_time:.2f} s, CPU {base_cpu:.2f} s; ratio curve / straight "
             f"{rec.wall_time / base.wall_time:.2f} (wall), {cpu / base_cpu:.2f} (CPU); load {os.getloadavg()[0]:.1f}")]


def main():
    rows = bench_linearisation() + bench_run() + bench_curve()
    for name, value, goal, detail in rows:
        print(f"| {name} | {value:.3g} | {goal} | {detail} |")
    return rows


if __name__ == "__main__":
    main()
