"""Cross-check of the frequency-domain ride index (issue 7, item 2): pseudo-excitation Sperling index
(vehicle_mbs.linear.response) against the index of long time-domain runs of the 3-D vehicle over
realisations of the same track spectrum (vehicle_mbs.multibody under the paper's assumptions,
run.physics = 'paper': conicity contact, linear Kalker creep).

The two computations share only the vehicle parameters and the spectrum: the frequency response
is solved from the eigen model's matrices, the time histories come from the 3-D rigid-body model
built from the vehicle description, driven by a realised profile (random phases, per seed) through
its contact user function. Time-domain W: Welch PSD (10 s Hann segments) of the floor accelerations after a
settling time, integrated with B^2 over the same band (eq 17, C1 = 10^0.6, both sides). Criterion:
every seed's W within 5 % of the frequency-domain W (issue 7, item 2).

Operating points below the critical speed (the default scenario at 350 km/h is linearly unstable,
critical speed 324 km/h): the default vehicle (configuration 3 of section 4.3, conicity 0.3) at
300 km/h, with a lightly damped bogie hunting mode (-zeta = 0.029); configuration 2 (k 12 kN/mm,
b 0) at 350 km/h and conicity 0.3; configuration 3 at 350 km/h and conicity 0.05. Monte-Carlo runs
go through the sweep runner (vehicle_mbs.sweep, local pool).

    python validation/ride_time_vs_frequency.py [--duration 120] [--seeds 2]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from vehicle_mbs.analysis.ride import acceleration_psd, scenario_ride, sperling_time_domain
from vehicle_mbs.io import save_figure
from vehicle_mbs.linear.assembly import LinearModel
from vehicle_mbs.linear.response import least_stable
from vehicle_mbs.plots.ride import plot_psd_check
from vehicle_mbs.scenario import load_scenario
from vehicle_mbs.sweep import run_tasks, simulate_task

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import RIDE_PATHS, OUTPUTS, REPO, SCENARIO, header, run, write_report  # noqa: E402

PATHS = RIDE_PATHS + ("vehicle_mbs/multibody", "vehicle_mbs/vehicle")
#: the time-domain runs: the 3-D vehicle reduced to the paper's assumptions, on the alignment of the
#: track (the eigen model's only input; with rigid normal contact the 3-D vehicle would also feel the
#: cross level, as imposed wheelset roll)
RUN = ["run.model=multibody", "run.physics=paper"]
COMPONENTS = ("alignment",)
#: Settling time discarded at the start of each run [s] (the track is faded in over 1 s).
SKIP = 5.0
TOLERANCE = 0.05
CASES = {
    "default vehicle (config. 3), 300 km/h, conicity 0.3": ["run.speed=300 km/h"],
    "config. 2 (k 12 kN/mm, b 0), 350 km/h, conicity 0.3": ["yaw_damper.k_series=12 kN/mm", "yaw_damper.b=0 kg"],
    "config. 3, 350 km/h, conicity 0.05": ["wheel_rail.conicity=0.05"],
}


#: The frequency-domain W of the eigen model before the correction of its track forcing (the alignment
#: rate in the lateral creepage, docs/model.md "Track input: the creepages"), from this report at
#: commit 7232f9d (front, rear): the time-domain runs of the 3-D model differed from them by +4 .. +10 %
BEFORE = {"default vehicle (config. 3), 300 km/h, conicity 0.3": (2.230, 2.067),
          "config. 2 (k 12 kN/mm, b 0), 350 km/h, conicity 0.3": (1.877, 1.721),
          "config. 3, 350 km/h, conicity 0.05": (1.618, 1.593)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=120.0, help="simulated time per run [s] (default: %(default)s)")
    ap.add_argument("--seeds", type=int, default=2, help="track realisations per case (default: %(default)s)")
    args = ap.parse_args(argv)
    start = time.perf_counter()
    scenarios, freq, tasks = {}, {}, []
    for label, sets in CASES.items():
        sc = load_scenario(SCENARIO, sets)
        margin = float(least_stable(LinearModel.from_scenario(sc), sc.run.speed))
        if margin >= 0:
            raise SystemExit(f"{label}: linearly unstable (zeta {margin:+.4f}); no steady-state ride index")
        scenarios[label] = (sc, margin)
        freq[label] = scenario_ride(sc)
        for seed in range(1, args.seeds + 1):
            tasks.append((label, seed, sc, [*sets, f"track.seed={seed}"]))
    t_sim = time.perf_counter()
    runs = run_tasks(simulate_task, [(SCENARIO, [*RUN, *sets], args.duration, COMPONENTS) for *_, sets in tasks], progress=False)
    t_sim = time.perf_counter() - t_sim
    rows, ok_all, psd, against_before = [], True, {}, []
    for (label, seed, sc, _), trace in zip(tasks, runs):
        fs = sc.run.sample_rate
        keep = trace["time"] >= SKIP
        r = freq[label]
        W = {}
        for side in ("front", "rear"):
            a = trace[f"carbody_acc_{side}"][keep]
            W[side] = sperling_time_domain(a, fs, band=r.band)
            psd.setdefault((label, side), []).append(acceleration_psd(a, fs))
        err = {side: W[side] / float(getattr(r, f"W_{side}")) - 1 for side in W}
        against_before += [W[side] / BEFORE[label][k] - 1 for k, side in enumerate(("front", "rear"))]
        ok = trace["status"] == "complete" and all(abs(e) < TOLERANCE for e in err.values())
        ok_all &= ok
        rows.append(f"| {label} | {seed} | {scenarios[label][1]:+.4f} | {r.band[0]:.2f}-{r.band[1]:.1f} | "
                    f"{float(r.W_front):.3f} | {W['front']:.3f} | {100 * err['front']:+.2f} | "
                    f"{float(r.W_rear):.3f} | {W['rear']:.3f} | {100 * err['rear']:+.2f} | {'yes' if ok else '**no**'} |")
    before = ["| case | W_front before | W_front now | change [%] | W_rear before | W_rear now | change [%] |", "|---|---|---|---|---|---|---|"]
    for label, (f0, r0) in BEFORE.items():
        f1, r1 = float(freq[label].W_front), float(freq[label].W_rear)
        before.append(f"| {label} | {f0:.3f} | {f1:.3f} | {100 * (f1 / f0 - 1):+.1f} | {r0:.3f} | {r1:.3f} | {100 * (r1 / r0 - 1):+.1f} |")
    OUTPUTS.mkdir(exist_ok=True)
    plot = save_figure(plot_psd_check(freq, psd), OUTPUTS / "ride_time_vs_frequency.png")
    lines = header("Validation: frequency-domain ride index against time-domain runs (issue 7, item 2)",
                   "ride_time_vs_frequency.py", time.perf_counter() - start, scenarios[next(iter(CASES))][0].vehicle.params,
                   paths=PATHS)
    table = ["| case | seed | least stable zeta | band [Hz] | W_front freq | W_front time | diff [%] | W_rear freq | W_rear time | "
             "diff [%] | within 5 % |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [
        "Frequency domain: pseudo-excitation of the eigen model's dynamic stiffness (400 log-spaced frequencies), "
        "alignment spectrum TB/T 3352 over the scenario's band 0.3-30 Hz clipped to the spectrum's validity "
        "(0.005-0.5 1/m, as the realisation clips it). Time domain: the 3-D vehicle under the paper's assumptions "
        "(`run.physics = 'paper'`) on the realisation's alignment alone (the eigen model's input; the cross level, "
        "which the 3-D vehicle's rigid normal contact would impose as wheelset roll, left out), generalized-alpha, 1 ms step, "
        f"{args.duration:g} s per run, first {SKIP:g} s discarded, Welch PSD with 10 s Hann segments; "
        f"{args.seeds} realisations (track seeds 1-{args.seeds}) per case, run by `vehicle_mbs.sweep.run_tasks` on the local "
        f"pool ({t_sim:.0f} s wall for {len(tasks)} runs, {sum(r['wall_time'] for r in runs) / (len(tasks) * args.duration):.2f} s of "
        f"solver time per simulated second). Both W by eq 17 with C1 = 10^0.6 over the same band. "
        f"Criterion (issue 7, item 2): |W_time / W_freq - 1| < {100 * TOLERANCE:g} % for every run; the scatter of a finite "
        "record (a realisation has deterministic line amplitudes and random phases, so the scatter comes from the window "
        "and the finite length) and the time integration stay below it (the lateral model's 300 s runs of the same cases "
        "agreed within 1.2 %); the frequency grid contributes < 0.1 % (tests/unit/test_response.py).\n",
        f"Result: **{'all runs agree within 5 %' if ok_all else 'NOT all runs agree within 5 %'}**. Plot: `{Path(plot).relative_to(REPO)}` "
        "(Welch PSDs of every run against the pseudo-excitation PSD).\n",
        *table, *rows, "",
        "## The track forcing of the lateral creepage\n",
        "Both models take the alignment y_t through the rolling-radius difference lambda (y - y_t)/r_0 only. The lateral "
        "creepage is the wheel's material velocity at the contact relative to the motionless rail, over V: with absolute "
        "wheelset coordinates eta = ydot/V - psi, the rail's heading y_t' entering at second order (docs/model.md, \"Track "
        "input: the creepages\"). The 3-D contact computes exactly that; the eigen model carried (ydot - ydot_t)/V - psi "
        f"before (y_w replaced by y_w - y_t in both creepages): against those W the runs above differ by "
        f"{100 * min(against_before):+.1f} .. {100 * max(against_before):+.1f} % (this report at 7232f9d compared them with the "
        "lateral Exudyn model, which carried the same term, and agreed within 1.2 %). The frequency-domain W before and after "
        "that correction:\n",
        *before, "",
    ]
    write_report(__file__, "\n".join(lines) + "\n")
    print("ok" if ok_all else "FAILED: not all runs agree within 5 %")
    return 0 if ok_all else 1


if __name__ == "__main__":
    run(main)
