"""Real-time factor of the fast linear path (issue 12 item 5, vehicle_mbs/linear/discrete.py): a 600 s
run of the default vehicle and damper on TB/T 3352 track (seed 1) at 300 km/h (the default 350 km/h
lies above the linear critical speed, 324 km/h, where a linear run only grows), step 1 ms (the input
samples of the Exudyn run), 200 Hz output. Goal: at least 100 x faster than real time. The baseline
is the run the fast path is checked against (tests/integration/test_discrete_vs_exudyn.py): the 3-D
vehicle under the paper's assumptions (run.physics = 'paper') on the same scenario, measured in the
same run (60 s simulated). Both timings are end to end: track realisation, model build, equilibrium
or discretisation, and the run.

The loop's matrix products are small (52 x 52 state matrix, 128 stretches side by side): on a
loaded machine OpenBLAS threads contend for the cores and the wall time varies by 4 x. A third row
times the same run in a child process with OPENBLAS_NUM_THREADS=1, the setting of a Monte Carlo
study that runs one process per core.

`main()` returns rows (name, value, goal, detail) like benchmarks/run_all.py.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import best_of  # noqa: E402
from vehicle_mbs.linear.discrete import simulate_linear  # noqa: E402
from vehicle_mbs.multibody.simulate import simulate_scenario  # noqa: E402
from vehicle_mbs.scenario import load_scenario  # noqa: E402

SCENARIO = str(ROOT / "scenarios" / "paper_350kmh.toml")
SETS = ["run.speed=300 km/h", "track.irregularity=tbt3352"]
DURATION = 600.0  # s, the fast path
BASELINE_DURATION = 60.0  # s, the Exudyn run


def _single_threaded(repeat: int) -> float:
    """Best wall time [s] of `repeat` fast-path runs in a child process with one BLAS thread."""
    code = (
        "import json, sys\n"
        f"sys.path.insert(0, {str(Path(__file__).resolve().parent)!r})\n"
        "from _timing import best_of\n"
        "from vehicle_mbs.linear.discrete import simulate_linear\n"
        "from vehicle_mbs.scenario import load_scenario\n"
        f"sc = load_scenario({SCENARIO!r}, {SETS!r})\n"
        f"print(json.dumps(best_of(lambda: simulate_linear(sc, duration={DURATION}), {repeat})))\n"
    )
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def bench_linear_discrete(repeat: int = 3):
    sc = load_scenario(SCENARIO, SETS)
    load = os.getloadavg()[0]
    fast = best_of(lambda: simulate_linear(sc, duration=DURATION), repeat)
    start = time.perf_counter()
    simulate_scenario(sc.with_changes(run={"physics": "paper"}), BASELINE_DURATION)
    exudyn = time.perf_counter() - start
    single = _single_threaded(repeat)
    rtf, rtf_exudyn = DURATION / fast, BASELINE_DURATION / exudyn
    return [
        ("real-time factor, fast linear path (exact discretisation), 600 s run", rtf, ">= 100",
         f"type2, configuration 3, 300 km/h, TB/T 3352, step 1 ms, 200 Hz output; wall {fast:.2f} s (best of {repeat}), "
         f"1-min load average {load:.1f} ({os.cpu_count()} cores, shared)"),
        ("fast linear path / 3-D run (paper physics), real-time factors in the same run", rtf / rtf_exudyn, ">= 10",
         f"3-D vehicle, generalized-alpha 1 ms, {BASELINE_DURATION:g} s simulated in {exudyn:.2f} s (real-time factor "
         f"{rtf_exudyn:.1f}), end to end like the fast path"),
        ("real-time factor, fast linear path, one BLAS thread (Monte Carlo setting), 600 s run", DURATION / single,
         ">= 100", f"as above in a child process with OPENBLAS_NUM_THREADS=1; wall {single:.2f} s (best of {repeat})"),
    ]


def main():
    rows = bench_linear_discrete()
    for name, value, goal, detail in rows:
        print(f"| {name} | {value:.3g} | {goal} | {detail} |")
    return rows


if __name__ == "__main__":
    main()
