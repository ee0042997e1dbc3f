"""Bifurcation on the 3-D vehicle (issue 13, item 5) against the lateral model's
(validation/bifurcation.md), and the new physics switched one term at a time.

Default vehicle (type2) on S1002 / 60E1 1:40, Shen-Hedrick-Elkins creep (mu 0.35), perfect straight
track, configuration 1 (yaw damper k 5 kN/mm, c 1000 kN*s/m, b 0) and 3 (b 10 t). The 3-D model
(vehicle_mbs.multibody: full physics, per-wheel Hertz contact from the contact table, spin, normal
loads following the wheelsets' bounce and roll, forces at the contact points, gyroscopic moment) and
the lateral model (vehicle_mbs.mbs: wheelsets with lateral displacement and yaw, static wheel loads,
flange spring) run the same speed ramp-down: RAMP_START km/h held HOLD s after a KICK mm kick of the
leading wheelset, then RATE km/h per s down to RAMP_END km/h, step 2 ms. v_nl is the speed of the
first cycle after the hold with an amplitude below THRESHOLD mm (vehicle_mbs.analysis.bifurcation;
the ramp lags the fold, by 17 km/h at 6 km/h per s for the lateral model). The 3-D fold is then
bracketed by constant-speed runs of DURATION s started on the limit cycle (the ramp's state
ABOVE km/h above its v_nl), at v_nl + OFFSETS, then bisection to TOLERANCE km/h.

Terms: the 3-D ramp with its spin creep forces off (Kalker f23 = 0, Physics(spin=False)) and with the
gyroscopic moment off (Physics(gyroscopic=False)); the lateral ramp with its spin creep off and with
the normal forces' lateral components (gravitational stiffness) off. Each row changes one switch of
one model from its full physics.

Runs are kept in outputs/bifurcation_3d_runs.json with the commit of the model files they ran on (a
rerun with the same settings skips the runs already done) and the report is rewritten after every run.
Writes validation/bifurcation_3d.md.
"""

from __future__ import annotations

import datetime
import json
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np

from vehicle_mbs.analysis import bifurcation as ab
from vehicle_mbs.mbs import bifurcation as lateral
from vehicle_mbs.multibody import bifurcation as three_d
from vehicle_mbs.multibody.builder import FULL, Physics
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import OUTPUTS, head_commit, model_commit, run, write_report  # noqa: E402

CONFIGS = {1: {"k_series": 5e6, "c": 1e6, "b": 0.0}, 3: {"k_series": 5e6, "c": 1e6, "b": 1e4}}
#: the lateral model's fold brackets and 6 km/h/s ramp v_nl [km/h] (validation/bifurcation.md, commit 7232f9d)
LATERAL_FOLD = {1: (287.2, 287.6), 3: (302.3, 302.7)}
LATERAL_RAMP6 = {1: 270.1, 3: 284.0}
RAMP_START, RAMP_END, RATE, HOLD, KICK = 340.0, 230.0, 6.0, 4.0, 3.0  # km/h, km/h, km/h per s, s, mm
THRESHOLD = 0.1  # mm
ABOVE, OFFSETS, DURATION, TOLERANCE = 30.0, (6.0, 12.0, 18.0, 24.0), 10.0, 1.5  # km/h, km/h, s, km/h
WINDOW, SPAN, DRIFT = 3.0, 1.0, 0.02  # s, s, -: the constant-speed verdict (analysis.bifurcation.cycle_verdict)
STEP = "2 ms"
MODEL_PATHS = ("vehicle_mbs/multibody", "vehicle_mbs/mbs", "vehicle_mbs/analysis/bifurcation.py", "vehicle_mbs/motion.py",
               "vehicle_mbs/contact")
CACHE = OUTPUTS / "bifurcation_3d_runs.json"

#: the ramps: name -> (configuration, model, physics switches of the 3-D model or options of the lateral contact)
RAMPS = {
    "3d": (1, "multibody", {}),
    "lateral": (1, "lateral", {}),
    "lateral, spin creep off": (1, "lateral", {"spin": False}),
    "lateral, gravitational stiffness off": (1, "lateral", {"gravity": False}),
    "3d, spin creep off": (1, "multibody", {"spin": False}),
    "3d, gyroscopic moment off": (1, "multibody", {"gyroscopic": False}),
    "3d config 3": (3, "multibody", {}),
    "lateral config 3": (3, "lateral", {}),
}


def scenario(n: int, model: str):
    return load_scenario("type2", {"wheel_rail": {"contact": "profiles", "creep": "shen-hedrick-elkins"}, "yaw_damper": CONFIGS[n],
                                   "run": {"model": model, "step": STEP}})


def runs_of(model: str, switches: dict):
    """The history function of a model with its switches (module docstring)."""
    if model == "multibody":
        return partial(three_d.history, physics=Physics(**{**FULL.as_dict(), **switches}))
    return partial(lateral.history, **switches)


def ramp(name: str) -> dict:
    n, model, switches = RAMPS[name]
    sc = scenario(n, model)
    t0 = time.perf_counter()
    r = ab.bifurcation(sc, v_start=RAMP_START / 3.6, v_end=RAMP_END / 3.6, rate=RATE / 3.6, hold=HOLD, kick=KICK * 1e-3,
                       threshold=THRESHOLD * 1e-3, runs=runs_of(model, switches))
    wall = time.perf_counter() - t0
    after = r.cycle_t > HOLD
    return {"v_nl_kmh": None if r.v_nl is None or not np.isfinite(r.v_nl) else r.v_nl * 3.6, "formed": bool(r.v_nl is None or np.isfinite(r.v_nl)),
            "amplitude_at_fold_mm": None if r.amplitude_at_fold is None else r.amplitude_at_fold * 1e3,
            "max_amplitude_hold_mm": float(r.cycle_amplitude[~after].max() * 1e3) if np.any(~after) else None,
            "hunting_frequency_hz": _frequency(r), "wall_s": wall, "simulated_s": float(r.ramp_t[-1]), "notes": r.settings["notes"],
            "linear_centre_kmh": None if r.v_lin_centre is None else r.v_lin_centre * 3.6}


def _frequency(r) -> float | None:
    """Mean cycle frequency [Hz] over the last 10 cycles before the fold (None without cycles)."""
    ct = r.cycle_t[(r.cycle_t > HOLD) & (r.cycle_amplitude >= THRESHOLD * 1e-3)]
    if ct.size < 3:
        return None
    k = min(ct.size, 10)
    return float((k - 1) / (ct[-1] - ct[-k]))


def bracket(v_nl_kmh: float) -> dict:
    sc = scenario(1, "multibody")
    hist = runs_of("multibody", {})
    t0 = time.perf_counter()
    v_top = min(v_nl_kmh + ABOVE, RAMP_START - 1.0)
    state, a_top = ab.limit_cycle_state(sc, v_top / 3.6, RAMP_START / 3.6, RATE / 3.6, HOLD, KICK * 1e-3, runs=hist)
    wall_state = time.perf_counter() - t0
    speeds = [(v_nl_kmh + o) / 3.6 for o in OFFSETS if v_nl_kmh + o < v_top]
    t0 = time.perf_counter()
    fb = ab.fold_bracket(sc, state, speeds, duration=DURATION, threshold=THRESHOLD * 1e-3, window=WINDOW, drift=DRIFT, span=SPAN,
                         tolerance=TOLERANCE / 3.6, runs=hist, progress=lambda v, d: print(f"  {v * 3.6:.1f} km/h: {d}", flush=True))
    return {"v_top_kmh": v_top, "amplitude_top_mm": a_top * 1e3, "wall_state_s": wall_state, "wall_s": time.perf_counter() - t0,
            "v_dies_kmh": None if fb.v_dies is None else fb.v_dies * 3.6, "v_persists_kmh": None if fb.v_persists is None else fb.v_persists * 3.6,
            "runs": [{"speed_kmh": float(v) * 3.6, "amplitude_mm": float(a) * 1e3, "verdict": d, "run_s": float(rt)}
                     for v, a, d, rt in zip(fb.speed, fb.amplitude, fb.verdict, fb.run_time)]}


def settings() -> dict:
    return {"ramp": [RAMP_START, RAMP_END, RATE, HOLD, KICK, THRESHOLD, STEP],
            "bracket": [ABOVE, list(OFFSETS), DURATION, TOLERANCE, WINDOW, SPAN, DRIFT]}


def load_cache() -> dict:
    if CACHE.exists():
        data = json.loads(CACHE.read_text())
        if data.get("settings") == settings():
            return data
    return {"settings": settings(), "runs": {}}


def kmh(v, digits: int = 1) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def report(done: dict, head: str) -> str:
    L = ["# Bifurcation on the 3-D vehicle against the lateral model", "",
         f"Script `validation/bifurcation_3d.py`, {datetime.date.today()}, commit {head}.", "",
         __doc__.split("\n\n")[1].replace("\n", " "), "", __doc__.split("\n\n")[2].replace("\n", " "), "",
         "Model files of the runs (commit): " + ", ".join(sorted({r["commit"] for r in done.values()})) + ".", "",
         "## Speed ramp-down, one term at a time", "",
         f"Ramp {RAMP_START:g} -> {RAMP_END:g} km/h at {RATE:g} km/h per s after {HOLD:g} s with a {KICK:g} mm kick; "
         f"v_nl: first cycle below {THRESHOLD:g} mm. Wall: one process on the shared 2-core machine.", "",
         "| run | configuration | model | switched off | v_nl [km/h] | v_nl - full model [km/h] | A at v_nl + 5 km/h [mm] | "
         "largest A in the hold [mm] | frequency before the fold [Hz] | simulated [s] | wall [s] |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (n, model, switches) in RAMPS.items():
        r = done.get(name)
        base = done.get("3d" if model == "multibody" and n == 1 else "lateral" if n == 1 else None)
        off = ", ".join(k for k, v in switches.items() if v is False) or "-"
        if r is None:
            L.append(f"| {name} | {n} | {model} | {off} | not run | | | | | | |")
            continue
        delta = "-" if base is None or r["v_nl_kmh"] is None or base["v_nl_kmh"] is None or base is r else f"{r['v_nl_kmh'] - base['v_nl_kmh']:+.1f}"
        v = r["v_nl_kmh"] if r["formed"] else None
        vtext = kmh(v) if r["formed"] else "no cycle formed"
        if r["formed"] and v is None:
            vtext = f"cycle did not vanish down to {RAMP_END:g}"
        L.append(f"| {name} | {n} | {model} | {off} | {vtext} | {delta} | {kmh(r['amplitude_at_fold_mm'], 3)} | "
                 f"{kmh(r['max_amplitude_hold_mm'], 2)} | {kmh(r['hunting_frequency_hz'], 2)} | {r['simulated_s']:.1f} | {r['wall_s']:.0f} |")
    L += ["", f"Lateral model, validation/bifurcation.md: v_nl at 6 km/h per s {LATERAL_RAMP6[1]} (config 1), {LATERAL_RAMP6[3]} km/h "
          "(config 3) from 1.15 x the linear critical speed after 6 s; fold brackets "
          f"{LATERAL_FOLD[1][0]}-{LATERAL_FOLD[1][1]} and {LATERAL_FOLD[3][0]}-{LATERAL_FOLD[3][1]} km/h.", ""]
    b = done.get("3d bracket")
    L += ["## Fold of the 3-D model, configuration 1, constant-speed runs on the limit cycle", ""]
    if b is None:
        L.append("Not run.")
    else:
        L += [f"Start state: the 3-D ramp stopped at {b['v_top_kmh']:.1f} km/h (amplitude {b['amplitude_top_mm']:.3f} mm, wall "
              f"{b['wall_state_s']:.0f} s). Runs of {DURATION:g} s ({2 * DURATION:g} s if undecided); dies: A over the last {SPAN:g} s "
              f"< {THRESHOLD:g} mm; persists: A at least {1 - DRIFT:g} x A {WINDOW:g} s earlier. Wall {b['wall_s']:.0f} s.", "",
              f"Bracket: dies at {kmh(b['v_dies_kmh'], 2)} km/h, persists at {kmh(b['v_persists_kmh'], 2)} km/h "
              f"(lateral model: {LATERAL_FOLD[1][0]} - {LATERAL_FOLD[1][1]} km/h).", "",
              "| V [km/h] | run [s] | A, last 1 s [mm] | verdict |", "|---|---|---|---|"]
        L += [f"| {r['speed_kmh']:.2f} | {r['run_s']:.0f} | {r['amplitude_mm']:.3f} | {r['verdict']} |" for r in b["runs"]]
    return "\n".join(L) + "\n"


def main() -> int:
    head = head_commit()
    commit = model_commit(MODEL_PATHS)
    data = load_cache()
    done = data["runs"]

    def save():
        CACHE.parent.mkdir(exist_ok=True)
        CACHE.write_text(json.dumps(data, indent=1))
        write_report(__file__, report(done, head))

    order = ["3d", "lateral", "lateral, spin creep off", "lateral, gravitational stiffness off", "3d bracket",
             "3d, spin creep off", "3d, gyroscopic moment off", "3d config 3", "lateral config 3"]
    for name in order:
        if name in done:
            continue
        print(name, flush=True)
        if name == "3d bracket":
            if done["3d"]["v_nl_kmh"] is None:
                continue
            done[name] = bracket(done["3d"]["v_nl_kmh"])
        else:
            done[name] = ramp(name)
        done[name]["commit"] = commit
        print(" ", {k: v for k, v in done[name].items() if k != "runs"}, flush=True)
        save()
    save()
    return 0


if __name__ == "__main__":
    run(main)
