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
the ramp lags the fold: by 17 km/h at 6 km/h per s for the lateral model, validation/bifurcation.md). The 3-D fold is then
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
from vehicle_mbs.mbs.nonlinear_contact import profile_table
from vehicle_mbs.motion import Constant
from vehicle_mbs.multibody import bifurcation as three_d
from vehicle_mbs.multibody.builder import FULL, Physics
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import OUTPUTS, head_commit, model_commit, run, write_report  # noqa: E402

CONFIGS = {1: {"k_series": 5e6, "c": 1e6, "b": 0.0}, 3: {"k_series": 5e6, "c": 1e6, "b": 1e4}}
#: the lateral model's fold brackets and 6 km/h/s ramp v_nl [km/h] (validation/bifurcation.md, commit 7232f9d)
LATERAL_FOLD = {1: (287.2, 287.6), 3: (302.3, 302.7)}
LATERAL_RAMP6 = {1: 270.1, 3: 284.0}
#: linear critical speed [km/h] of the 3-D model on the profiles, default vehicle = configuration 3 (validation/contact_3d.md)
LINEAR_3D = {3: 468.4}
RAMP_START, RAMP_END, RATE, HOLD, KICK = 340.0, 230.0, 6.0, 4.0, 3.0  # km/h, km/h, km/h per s, s, mm
THRESHOLD = 0.1  # mm
ABOVE, OFFSETS, DURATION, TOLERANCE = 30.0, (6.0, 12.0, 18.0, 24.0), 10.0, 1.5  # km/h, km/h, s, km/h
LOAD_RUN = 4.0  # s: the run on the limit cycle whose wheel loads are reported
WINDOW, SPAN, DRIFT = 3.0, 1.0, 0.02  # s, s, -: the constant-speed verdict (analysis.bifurcation.cycle_verdict)
STEP = "2 ms"
MODEL_PATHS = ("vehicle_mbs/multibody", "vehicle_mbs/mbs", "vehicle_mbs/analysis/bifurcation.py", "vehicle_mbs/motion.py",
               "vehicle_mbs/contact")
CACHE = OUTPUTS / "bifurcation_3d_runs.json"
#: flange contact shift of the profile set [m] (the lateral model's flange spring starts there)
FLANGE_SHIFT = profile_table(load_scenario("type2", {"wheel_rail": {"contact": "profiles"}})).y_fL

#: the ramps: name -> (configuration, model, physics switches of the 3-D model or options of the
#: lateral contact, start speed [km/h])
RAMPS = {
    "3d": (1, "multibody", {}, RAMP_START),
    "lateral": (1, "lateral", {}, RAMP_START),
    "lateral, spin creep off": (1, "lateral", {"spin": False}, RAMP_START),
    "lateral, spin creep off, from 500 km/h": (1, "lateral", {"spin": False}, 500.0),
    "lateral, gravitational stiffness off": (1, "lateral", {"gravity": False}, RAMP_START),
    "3d, spin creep off": (1, "multibody", {"spin": False}, RAMP_START),
    "3d, spin creep off, from 500 km/h": (1, "multibody", {"spin": False}, 500.0),
    "3d, gyroscopic moment off": (1, "multibody", {"gyroscopic": False}, RAMP_START),
    "3d config 3": (3, "multibody", {}, RAMP_START),
    "lateral config 3": (3, "lateral", {}, RAMP_START),
}
#: the full-physics ramp each row is compared with
BASE = {"multibody": {1: "3d", 3: "3d config 3"}, "lateral": {1: "lateral", 3: "lateral config 3"}}
ORDER = ["3d", "lateral", "lateral, spin creep off", "lateral, gravitational stiffness off", "3d bracket", "3d loads",
         "3d, spin creep off", "lateral, spin creep off, from 500 km/h", "3d, gyroscopic moment off", "3d config 3", "lateral config 3",
         "3d, spin creep off, from 500 km/h"]


def scenario(n: int, model: str):
    return load_scenario("type2", {"wheel_rail": {"contact": "profiles", "creep": "shen-hedrick-elkins"}, "yaw_damper": CONFIGS[n],
                                   "run": {"model": model, "step": STEP}})


def runs_of(model: str, switches: dict):
    """The history function of a model with its switches (module docstring)."""
    if model == "multibody":
        return partial(three_d.history, physics=Physics(**{**FULL.as_dict(), **switches}))
    return partial(lateral.history, **switches)


def ramp(name: str) -> dict:
    n, model, switches, start = RAMPS[name]
    sc = scenario(n, model)
    t0 = time.perf_counter()
    try:
        r = ab.bifurcation(sc, v_start=start / 3.6, v_end=RAMP_END / 3.6, rate=RATE / 3.6, hold=HOLD, kick=KICK * 1e-3,
                           threshold=THRESHOLD * 1e-3, runs=runs_of(model, switches))
    except RuntimeError as e:  # a 3-D run that did not complete (e.g. a wheelset beyond the flange clearance)
        return {"failed": str(e), "wall_s": time.perf_counter() - t0}
    wall = time.perf_counter() - t0
    after = r.cycle_t > HOLD
    return {"v_nl_kmh": None if r.v_nl is None or not np.isfinite(r.v_nl) else r.v_nl * 3.6, "formed": bool(r.v_nl is None or np.isfinite(r.v_nl)),
            "amplitude_at_fold_mm": None if r.amplitude_at_fold is None else r.amplitude_at_fold * 1e3,
            "max_amplitude_hold_mm": float(r.cycle_amplitude[~after].max() * 1e3) if np.any(~after) else None,
            "hunting_frequency_hz": _frequency(r), "wall_s": wall, "simulated_s": float(r.ramp_t[-1]), "notes": r.settings["notes"],
            "linear_centre_kmh": None if r.v_lin_centre is None else r.v_lin_centre * 3.6,
            "cycles_after_hold": int(np.sum(after)), "first_cycle_after_hold_kmh": float(r.cycle_speed[after][0] * 3.6) if np.any(after) else None}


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


def loads(v_nl_kmh: float, v_kmh: float) -> dict:
    """Wheel loads and lateral forces on the 3-D limit cycle at v_kmh (the lowest persisting speed of
    the bracket): the ramp's state ABOVE km/h above v_nl, then LOAD_RUN s at v_kmh; amplitudes over
    the last 2 s per wheelset (left wheel; the right one mirrors it)."""
    sc = scenario(1, "multibody")
    hist = runs_of("multibody", {})
    t0 = time.perf_counter()
    v_top = min(v_nl_kmh + ABOVE, RAMP_START - 1.0)
    state, _ = ab.limit_cycle_state(sc, v_top / 3.6, RAMP_START / 3.6, RATE / 3.6, HOLD, KICK * 1e-3, runs=hist)
    t, y, _, end = hist(sc, Constant(v_kmh / 3.6), LOAD_RUN, initial=state)
    rec = end.record
    last = rec.time >= rec.time[-1] - 2.0
    Q, Y = rec.wheel_load[last], rec.wheel_lateral_force[last]
    rows = []
    for k in range(Q.shape[1]):
        q = Q[:, k, 0]
        rows.append({"wheelset": k + 1, "Q_mean_kN": float(q.mean() / 1e3), "dQ_over_Q": float(0.5 * (q.max() - q.min()) / q.mean()),
                     "Y_amplitude_kN": float(0.5 * (Y[:, k, 0].max() - Y[:, k, 0].min()) / 1e3),
                     "y_amplitude_mm": float(0.5 * np.ptp(rec.wheelset_y_rel[last, k]) * 1e3)})
    return {"speed_kmh": v_kmh, "wheelsets": rows, "amplitude_mm": float(ab.final_amplitude(t, y, 2.0) * 1e3), "wall_s": time.perf_counter() - t0}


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


def _text(doc: str) -> str:
    """A docstring paragraph with the module's settings filled in."""
    for name in ("RAMP_START", "RAMP_END", "THRESHOLD", "TOLERANCE", "DURATION", "ABOVE", "RATE", "HOLD", "KICK"):
        doc = doc.replace(name, f"{globals()[name]:g}")
    return doc.replace("OFFSETS", "(" + ", ".join(f"{o:g}" for o in OFFSETS) + ")").replace("\n", " ")


def resolution(r: dict) -> float | None:
    """Speed step of one cycle on the ramp [km/h]: v_nl is known to about this."""
    return None if not r.get("hunting_frequency_hz") else RATE / r["hunting_frequency_hz"]


def v_text(r: dict, start: float) -> str:
    if "failed" in r:
        return f"did not complete ({r['failed']})"
    if not r["formed"]:
        return "no cycle formed"
    if r["v_nl_kmh"] is None:
        return f"cycle did not vanish down to {RAMP_END:g}"
    if r["v_nl_kmh"] > start - 2 * RATE:  # within 2 s of the ramp
        return f"{r['v_nl_kmh']:.1f} (died right after the hold: no cycle at {start:g} from the kick)"
    return f"{r['v_nl_kmh']:.1f}"


def shift(done: dict, name: str) -> str | None:
    """v_nl of ramp `name` minus that of its model's full-physics ramp [km/h] as text: a bound where
    the cycle did not vanish (< RAMP_END - base) or died right after the hold (> start - base);
    None if either run is missing or it is the base itself."""
    n, model, _, start = RAMPS[name]
    r, base = done.get(name), done.get(BASE[model][n])
    if r is None or base is None or r is base or "failed" in r or base["v_nl_kmh"] is None or not r["formed"]:
        return None
    if r["v_nl_kmh"] is None:
        return f"< {RAMP_END - base['v_nl_kmh']:+.1f}"
    if r["v_nl_kmh"] > start - 2 * RATE:
        return f"> {start - base['v_nl_kmh']:+.1f}"
    return f"{r['v_nl_kmh'] - base['v_nl_kmh']:+.1f}"


def report(done: dict, head: str) -> str:
    paragraphs = __doc__.split("\n\n")
    L = ["# Bifurcation on the 3-D vehicle against the lateral model", "",
         f"Script `validation/bifurcation_3d.py`, {datetime.date.today()}, commit {head}; model files of the runs (commit): "
         + ", ".join(sorted({r["commit"] for r in done.values()})) + ".", "",
         _text(paragraphs[1]), "", _text(paragraphs[2]), "",
         "Tolerances: the two models differ in their physics, so their difference has no pass/fail bound; what the numbers "
         f"resolve: a ramp's v_nl to one cycle (rate / frequency, about {RATE / 6.5:.1f} km/h), a fold bracket to its width "
         f"(bisection to {TOLERANCE:g} km/h; a verdict from {DURATION:g} s runs), a restart from a saved state reproduces the "
         "continuous run to 1e-7 m (tests/integration/test_bifurcation_3d.py). Sources of the lateral-model numbers: "
         "validation/bifurcation.md.", "",
         "## Speed ramp-down, one term at a time", "",
         f"Ramp from the start speed to {RAMP_END:g} km/h at {RATE:g} km/h per s after {HOLD:g} s with a {KICK:g} mm kick; "
         f"v_nl: first cycle below {THRESHOLD:g} mm after the hold; it is resolved to one cycle's speed step, rate / frequency "
         f"(about {RATE / 6.5:.1f} km/h at 6.5 Hz), and lags the fold (next section). Shift: v_nl minus the same model's full-physics "
         "ramp. Wall: one process on the shared 2-core machine (load about 8).", "",
         "| run | config | model | start [km/h] | v_nl [km/h] | shift [km/h] | A at v_nl + 5 km/h [mm] | largest A in the hold [mm] | "
         "frequency before the fold [Hz] | simulated [s] | wall [s] |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (n, model, switches, start) in RAMPS.items():
        r = done.get(name)
        if r is None:
            L.append(f"| {name} | {n} | {model} | {start:g} | not run | | | | | | |")
            continue
        if "failed" in r:
            L.append(f"| {name} | {n} | {model} | {start:g} | did not complete: {r['failed']} | | | | | | {r['wall_s']:.0f} |")
            continue
        d = shift(done, name)
        L.append(f"| {name} | {n} | {model} | {start:g} | {v_text(r, start)} | {d or '-'} | "
                 f"{kmh(r['amplitude_at_fold_mm'], 3)} | {kmh(r['max_amplitude_hold_mm'], 2)} | {kmh(r['hunting_frequency_hz'], 2)} | "
                 f"{r['simulated_s']:.1f} | {r['wall_s']:.0f} |")
    L += ["", f"Lateral model in validation/bifurcation.md (start 1.15 x the linear critical speed, 506 km/h, 6 s hold): v_nl at "
          f"6 km/h per s {LATERAL_RAMP6[1]} (config 1) and {LATERAL_RAMP6[3]} km/h (config 3); fold brackets "
          f"{LATERAL_FOLD[1][0]} - {LATERAL_FOLD[1][1]} and {LATERAL_FOLD[3][0]} - {LATERAL_FOLD[3][1]} km/h.", ""]
    b = done.get("3d bracket")
    L += ["## Fold of the 3-D model, configuration 1: constant-speed runs on the limit cycle", ""]
    if b is None:
        L.append("Not run.")
    else:
        L += [f"Start state: the 3-D ramp stopped at {b['v_top_kmh']:.1f} km/h (amplitude {b['amplitude_top_mm']:.3f} mm, wall "
              f"{b['wall_state_s']:.0f} s). Runs of {DURATION:g} s ({2 * DURATION:g} s if undecided) at v_nl + OFFSETS, then bisection "
              f"to {TOLERANCE:g} km/h; dies: A over the last {SPAN:g} s < {THRESHOLD:g} mm; persists: A at least {1 - DRIFT:g} x A "
              f"{WINDOW:g} s earlier (the lateral model's bracket used 30 s runs and a 5 s window: these runs are shorter for the 3-D "
              f"model's cost). Wall {b['wall_s']:.0f} s.".replace("OFFSETS", "(" + ", ".join(f"{o:g}" for o in OFFSETS) + ") km/h"), "",
              f"**Bracket: dies at {kmh(b['v_dies_kmh'], 2)} km/h, persists at {kmh(b['v_persists_kmh'], 2)} km/h** "
              f"(lateral model: {LATERAL_FOLD[1][0]} - {LATERAL_FOLD[1][1]} km/h).", "",
              "| V [km/h] | run [s] | A, last 1 s [mm] | verdict |", "|---|---|---|---|"]
        L += [f"| {r['speed_kmh']:.2f} | {r['run_s']:.0f} | {r['amplitude_mm']:.3f} | {r['verdict']} |" for r in b["runs"]]
    ld = done.get("3d loads")
    L += ["", "## Wheel loads on the 3-D limit cycle near the fold", ""]
    if ld is None:
        L.append("Not run.")
    else:
        L += [f"{LOAD_RUN:g} s at {ld['speed_kmh']:.2f} km/h (the lowest persisting speed) from the limit-cycle state; amplitudes "
              f"(max - min)/2 over the last 2 s, left wheels; wheelset 1 amplitude {ld['amplitude_mm']:.3f} mm. Wall {ld['wall_s']:.0f} s.", "",
              "| wheelset | Q mean [kN] | dQ/Q amplitude | Y amplitude [kN] | y amplitude [mm] |", "|---|---|---|---|---|"]
        L += [f"| {w['wheelset']} | {w['Q_mean_kN']:.1f} | {w['dQ_over_Q']:.3f} | {w['Y_amplitude_kN']:.2f} | {w['y_amplitude_mm']:.3f} |"
              for w in ld["wheelsets"]]
    L += ["", "## Where the differences come from", ""] + explanation(done)
    return "\n".join(L) + "\n"


def explanation(done: dict) -> list[str]:
    """The comparison in sentences, from the runs (missing runs are said)."""
    out = []
    d3, dl = done.get("3d"), done.get("lateral")
    b = done.get("3d bracket")
    if d3 and dl and d3["v_nl_kmh"] and dl["v_nl_kmh"]:
        res = max(resolution(d3) or 0.0, resolution(dl) or 0.0)
        out.append(f"- Same ramp, configuration 1: the 3-D model loses the cycle at {d3['v_nl_kmh']:.1f} km/h, the lateral model at "
                   f"{dl['v_nl_kmh']:.1f} km/h ({d3['v_nl_kmh'] - dl['v_nl_kmh']:+.1f} km/h; one cycle = {res:.1f} km/h). Hunting "
                   f"frequency before the fold {kmh(d3['hunting_frequency_hz'], 2)} against {kmh(dl['hunting_frequency_hz'], 2)} Hz, "
                   f"amplitude 5 km/h above v_nl {kmh(d3['amplitude_at_fold_mm'], 3)} against {kmh(dl['amplitude_at_fold_mm'], 3)} mm: "
                   f"the same small tread cycle, far from flange contact at {FLANGE_SHIFT * 1e3:.1f} mm, so the flange model (Hertz on the "
                   "table's flange point in 3-D, the 500 kN/mm spring in the lateral model) plays no part at the fold.")
    if b and b["v_dies_kmh"] and b["v_persists_kmh"]:
        mid3, midl = 0.5 * (b["v_dies_kmh"] + b["v_persists_kmh"]), 0.5 * sum(LATERAL_FOLD[1])
        out.append(f"- Fold without ramp lag: 3-D {b['v_dies_kmh']:.2f} - {b['v_persists_kmh']:.2f} km/h against the lateral model's "
                   f"{LATERAL_FOLD[1][0]} - {LATERAL_FOLD[1][1]} km/h: {mid3 - midl:+.1f} km/h at the middles (3-D bracket width "
                   f"{b['v_persists_kmh'] - b['v_dies_kmh']:.1f} km/h, {DURATION:g} s runs).")
    c3, l3 = done.get("3d config 3"), done.get("lateral config 3")
    if c3 and l3 and c3["v_nl_kmh"] and l3["v_nl_kmh"]:
        out.append(f"- Configuration 3, same ramp: 3-D {c3['v_nl_kmh']:.1f}, lateral {l3['v_nl_kmh']:.1f} km/h "
                   f"({c3['v_nl_kmh'] - l3['v_nl_kmh']:+.1f} km/h). Linearly the 3-D model is the more stable one: its linear critical "
                   f"speed on the profiles is {LINEAR_3D[3]} km/h (validation/contact_3d.md) against the lateral model's eigen model "
                   f"at the centre conicity {l3['linear_centre_kmh']:.1f} km/h; so its lower fold comes from the amplitude-dependent part "
                   "of the contact at the cycle's sub-millimetre amplitudes, not from the centred linearisation.")
    terms = [("spin creepage", "lateral, spin creep off", "3d, spin creep off"),
             ("gravitational stiffness", "lateral, gravitational stiffness off", None),
             ("gyroscopic moment", None, "3d, gyroscopic moment off")]
    for term, lat, three in terms:
        parts = []
        for model, name in (("lateral", lat), ("3-D", three)):
            if name is None:
                parts.append(f"the {model} model has no switch for it" if model == "3-D" else "the lateral model has no such term")
                continue
            r = done.get(name)
            if r is None:
                parts.append(f"{model}: not run")
                continue
            start = RAMPS[name][3]
            d = shift(done, name)
            parts.append(f"{model} with it off: v_nl {v_text(r, start)} km/h" + ("" if d is None else f" (shift {d} km/h)"))
        out.append(f"- {term.capitalize()}: " + "; ".join(parts) + ".")
    for model, name in (("lateral", "lateral, spin creep off, from 500 km/h"), ("3-D", "3d, spin creep off, from 500 km/h")):
        if done.get(name):
            d = shift(done, name)
            out.append(f"  The {model} model without spin, from 500 km/h: v_nl {v_text(done[name], 500.0)} km/h"
                       + ("" if d is None else f" (shift {d} km/h)") + ".")
    s_l, s_3 = done.get("lateral, spin creep off, from 500 km/h"), done.get("3d, spin creep off, from 500 km/h")
    if s_l and s_3 and d3 and dl and all(r.get("v_nl_kmh") for r in (s_l, s_3, d3, dl)):
        with_spin, without = d3["v_nl_kmh"] - dl["v_nl_kmh"], s_3["v_nl_kmh"] - s_l["v_nl_kmh"]
        out.append(f"  Without spin the 3-D model lies {without:+.1f} km/h from the lateral one (with spin {with_spin:+.1f} km/h, same "
                   f"rate): the spin creep, whose 3-D form includes the roll and yaw rates, accounts for {with_spin - without:+.1f} km/h "
                   f"of the ramp difference, the rest ({without:+.1f} km/h) lies in terms that cannot be switched (below). The cycles "
                   f"without spin differ from those with it ({kmh(s_3['hunting_frequency_hz'], 1)} Hz against "
                   f"{kmh(d3['hunting_frequency_hz'], 1)} Hz), so this split is indicative.")
    ld = done.get("3d loads")
    load_text = "(not run)"
    if ld:
        w = max(ld["wheelsets"], key=lambda w: w["dQ_over_Q"])
        load_text = (f"at {ld['speed_kmh']:.1f} km/h wheelset {w['wheelset']} has dQ/Q = {w['dQ_over_Q']:.2f} on a "
                     f"{w['y_amplitude_mm']:.2f} mm cycle (Q {w['Q_mean_kN']:.0f} kN +- {w['dQ_over_Q'] * w['Q_mean_kN']:.0f} kN), "
                     f"2/3 of it = {2 / 3 * w['dQ_over_Q']:.2f} in creep stiffness")
    roll_text = ""
    if ld:
        p = scenario(1, "multibody").vehicle.params
        w = max(ld["wheelsets"], key=lambda w: w["dQ_over_Q"])
        transfer = w["Y_amplitude_kN"] * p.r_0 / (2 * p.l_0)
        roll_text = (f"That roll moment moves little load: Y r_0 / (2 l_0) = {transfer:.1f} kN on wheelset {w['wheelset']} against its "
                     f"{w['dQ_over_Q'] * w['Q_mean_kN']:.0f} kN of dQ, so it comes from the wheelset's bounce and roll on the contact "
                     "stiffness as the rigid rise and roll change with y (the rise step above), not from a load transfer.")
    out += ["- Spin and gravitational stiffness act against each other on the tread: the normal forces' lateral components "
            "(gravitational stiffness) centre the wheelset, the spin creep force of the contact angle (f23 phi with phi = -+ sin(delta) "
            "/ r) pushes it outward; in the lateral model switching off the spin raises v_nl above the start speed and switching off "
            "the gravitational stiffness keeps the cycle down to the ramp's end (bounds in the table), both more than the 3-D model "
            "differs from the lateral one. In the 3-D model the gravitational stiffness is not a separate term: it is the lateral component of each wheel's Hertz force "
            "along the rail normal (profile_kernel.py), which has no switch; likewise its spin includes the yaw and roll rates "
            "(omega . n / V) where the lateral model takes psi' cos(delta) / V -+ sin(delta) / r_c.",
            "- Normal-load variation: not switchable on the 3-D profile contact. Holding the wheelsets' bounce and roll is rigid "
            "normal contact, which the profile contact does not have (builder.build refuses it: its normal force is elastic Hertz "
            "only), and fixing Q per wheel would need a change in the kernel. Measured instead on the cycle near the fold: "
            + load_text + "; the creep coefficients scale with N^(2/3) (f11, f22) and N (f23), so a dQ/Q of x changes a wheel's "
            "creep stiffness by about 2x/3, in antiphase left and right; the lateral model keeps Q static. The cycle near the fold "
            "crosses the jump of the tread contact point at y = 0.25 mm (S1002/60E1: the tread's secondary minima for |y| < 0.4 mm "
            "are left to the primary point; docs/vehicle-description.md, 'Profile contact'), where the rigid rise steps and the "
            "elastic contact's load with it; the lateral model sees the same geometry step with static loads.",
            "- Contact position: not switchable either. Both models take the contact points' lateral positions from the same table "
            "(the lateral model's yaw moment uses yc_L, yc_R); the 3-D model applies every force at its point, so the lateral forces "
            "also roll the wheelset and the vertical creep components act. " + roll_text,
            "- Not a single term: the 3-D vehicle has the bodies' vertical, roll and pitch motions and the suspension in 3-D; the "
            "difference left after the switchable terms is theirs together with the load variation and the contact positions."]
    return out


def main() -> int:
    head = head_commit()
    commit = model_commit(MODEL_PATHS)
    data = load_cache()
    done = data["runs"]

    def save():
        CACHE.parent.mkdir(exist_ok=True)
        CACHE.write_text(json.dumps(data, indent=1))
        write_report(__file__, report(done, head))

    for name in ORDER:
        if name in done:
            continue
        b = done.get("3d bracket")
        if name == "3d bracket" and done["3d"]["v_nl_kmh"] is None or name == "3d loads" and (b is None or b["v_persists_kmh"] is None):
            continue
        print(name, flush=True)
        if name == "3d bracket":
            done[name] = bracket(done["3d"]["v_nl_kmh"])
        elif name == "3d loads":
            done[name] = loads(done["3d"]["v_nl_kmh"], b["v_persists_kmh"])
        else:
            done[name] = ramp(name)
        done[name]["commit"] = commit
        print(" ", {k: v for k, v in done[name].items() if k != "runs"}, flush=True)
        save()
    save()
    return 0


if __name__ == "__main__":
    run(main)
