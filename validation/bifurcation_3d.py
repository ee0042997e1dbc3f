"""Bifurcation on the 3-D vehicle (issue 13, item 5) against the lateral model's
(validation/bifurcation.md), and the new physics switched one term at a time.

Default vehicle (type2) on S1002 / 60E1 1:40, Shen-Hedrick-Elkins creep (mu 0.35), perfect straight
track, configuration 1 (yaw damper k 5 kN/mm, c 1000 kN*s/m, b 0) and 3 (b 10 t). The 3-D model
(vehicle_mbs.multibody: full physics, per-wheel Hertz contact at the quasi-elastic tread and flange
points of the contact table, spin, normal loads following the wheelsets' bounce and roll, forces at
the moving contact points, gyroscopic moment) and the lateral model (vehicle_mbs.mbs: wheelsets with
lateral displacement and yaw on the rigid table's contact points, static wheel loads, flange spring)
run the same speed ramp-down: START_3D km/h (the 3-D model: above its linear critical speed,
table below, so that the kick grows into a cycle) or RAMP_START km/h (the lateral model, as in the
earlier comparison; once from START_3D km/h too), held HOLD s after a KICK mm kick of the leading
wheelset, then RATE km/h per s down to RAMP_END km/h, step 2 ms; the 3-D ramp without spin creep
from START_NO_SPIN km/h (above its linear critical speed). v_nl is the speed of the
first cycle after the hold with an amplitude below THRESHOLD mm (vehicle_mbs.analysis.bifurcation;
the ramp lags the fold: by 17 km/h at 6 km/h per s for the lateral model, validation/bifurcation.md). The 3-D fold is then
bracketed by constant-speed runs of DURATION s started on the limit cycle (the ramp's state
ABOVE km/h above its v_nl), at v_nl + OFFSETS, then bisection to TOLERANCE km/h.

Terms (builder.Physics; multibody.profile_contact, "Switches"): the 3-D ramp with the creep law
seeing each wheel's static load (Physics(normal_load='static'), the lateral model's N = Q / cos delta),
without the tread normal forces' lateral components (gravitational_stiffness=False), with the forces
and creepage velocities at the centred tread point (contact_position='nominal'), with its spin creep
forces off (Kalker f23 = 0, spin=False) and with the gyroscopic moment off (gyroscopic=False); the
lateral ramp with its spin creep off and with the normal forces' lateral components off. Each row
changes one switch of one model from its full physics, but one: the 3-D ramp with the three terms the
lateral model simplifies (static load, nominal position, no gyroscopic moment) switched together.

Runs are kept in outputs/bifurcation_3d_runs.json with the commit of the model files they ran on (a
rerun with the same settings skips the runs already done) and the report is rewritten after every run.
Writes validation/bifurcation_3d.md.
"""

from __future__ import annotations

import datetime
import json
import os
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np

from vehicle_mbs.analysis import bifurcation as ab
from vehicle_mbs.mbs import bifurcation as lateral
from vehicle_mbs.contact.conicity import equivalent_conicity
from vehicle_mbs.contact.geometry import FIELDS, ContactTable, table_from_scenario
from vehicle_mbs.contact.quasi_elastic import points
from vehicle_mbs.mbs.bifurcation import linear_critical_speed
from vehicle_mbs.mbs.nonlinear_contact import ProfileTable, profile_table
from vehicle_mbs.motion import Constant
from vehicle_mbs.multibody import bifurcation as three_d
from vehicle_mbs.multibody import profile_kernel as pk
from vehicle_mbs.multibody.builder import FULL, Physics
from vehicle_mbs.multibody.crosscheck import critical_speed_3d
from vehicle_mbs.multibody.profile_contact import kernel_table
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import OUTPUTS, head_commit, model_commit, run, write_report  # noqa: E402
from contact_3d import _quasi_elastic_slopes  # noqa: E402

CONFIGS = {1: {"k_series": 5e6, "c": 1e6, "b": 0.0}, 3: {"k_series": 5e6, "c": 1e6, "b": 1e4}}
#: the lateral model's fold brackets and 6 km/h/s ramp v_nl [km/h] (validation/bifurcation.md, commit 7232f9d)
LATERAL_FOLD = {1: (287.2, 287.6), 3: (302.3, 302.7)}
LATERAL_RAMP6 = {1: 270.1, 3: 284.0}
#: amplitudes [mm] at which the equivalent conicities of the two contact geometries are compared
AMPLITUDES = (0.2, 0.4, 0.6, 1.0, 2.0, 3.0, 5.0)
RAMP_START, RAMP_END, RATE, HOLD, KICK = 340.0, 230.0, 6.0, 4.0, 3.0  # km/h, km/h, km/h per s, s, mm
START_3D, START_NO_SPIN = 460.0, 540.0  # km/h
THRESHOLD = 0.1  # mm
ABOVE, OFFSETS, DURATION, TOLERANCE = 45.0, (9.0, 15.0, 21.0, 27.0, 33.0), 10.0, 1.5  # km/h, km/h, s, km/h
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
    "3d": (1, "multibody", {}, START_3D),
    "lateral": (1, "lateral", {}, RAMP_START),
    "lateral, from 460 km/h": (1, "lateral", {}, START_3D),
    "lateral on the quasi-elastic points, from 460 km/h": (1, "lateral", {"table": "quasi-elastic"}, START_3D),
    "3d, static normal load": (1, "multibody", {"normal_load": "static"}, START_3D),
    "3d, nominal contact position": (1, "multibody", {"contact_position": "nominal"}, START_3D),
    "3d, gyroscopic moment off": (1, "multibody", {"gyroscopic": False}, START_3D),
    "3d, gyroscopic moment off, from 430 km/h": (1, "multibody", {"gyroscopic": False}, 430.0),
    "3d, spin creep off": (1, "multibody", {"spin": False}, START_NO_SPIN),
    "lateral, spin creep off": (1, "lateral", {"spin": False}, RAMP_START),
    "lateral, spin creep off, from 500 km/h": (1, "lateral", {"spin": False}, 500.0),
    "3d, gravitational stiffness off": (1, "multibody", {"gravitational_stiffness": False}, START_3D),
    "3d, gravitational stiffness off, from 380 km/h": (1, "multibody", {"gravitational_stiffness": False}, 380.0),
    "3d, gravitational stiffness off, from 345 km/h": (1, "multibody", {"gravitational_stiffness": False}, 345.0),
    "lateral, gravitational stiffness off": (1, "lateral", {"gravity": False}, RAMP_START),
    "3d, the lateral model's simplifications": (1, "multibody", {"normal_load": "static", "contact_position": "nominal", "gyroscopic": False},
                                                START_3D),
    "3d config 3": (3, "multibody", {}, START_3D),
    "lateral config 3": (3, "lateral", {}, RAMP_START),
}
#: the full-physics ramp each row is compared with (BASE_OF: rows compared with another one)
BASE = {"multibody": {1: "3d", 3: "3d config 3"}, "lateral": {1: "lateral", 3: "lateral config 3"}}
BASE_OF = {"lateral on the quasi-elastic points, from 460 km/h": "lateral, from 460 km/h"}
ORDER = ["linear", "3d", "lateral", "lateral, from 460 km/h", "lateral, spin creep off", "lateral, gravitational stiffness off",
         "lateral, spin creep off, from 500 km/h", "lateral config 3", "3d, static normal load", "3d, gravitational stiffness off",
         "3d, nominal contact position", "3d, the lateral model's simplifications", "3d, gyroscopic moment off", "3d, spin creep off",
         "3d bracket", "3d loads", "3d config 3", "3d, gyroscopic moment off, from 430 km/h",
         "3d, gravitational stiffness off, from 380 km/h", "lateral on the quasi-elastic points, from 460 km/h",
         "3d, gravitational stiffness off, from 345 km/h"]
#: the switched 3-D ramps whose fold is bracketed as well (the full physics': "3d bracket")
BRACKETS = ("3d, static normal load", "3d, nominal contact position", "3d, the lateral model's simplifications",
            "3d, gyroscopic moment off, from 430 km/h", "3d, spin creep off", "3d, gravitational stiffness off, from 345 km/h",
            "lateral, from 460 km/h", "lateral on the quasi-elastic points, from 460 km/h")
ORDER += [f"bracket: {row}" for row in BRACKETS]


def scenario(n: int, model: str):
    return load_scenario("type2", {"wheel_rail": {"contact": "profiles", "creep": "shen-hedrick-elkins"}, "yaw_damper": CONFIGS[n],
                                   "run": {"model": model, "step": STEP}})


def runs_of(model: str, switches: dict):
    """The history function of a model with its switches (module docstring)."""
    if model == "multibody":
        return partial(three_d.history, physics=physics_of(switches))
    if switches.get("table") == "quasi-elastic":
        return partial(lateral.history, **{**switches, "table": ProfileTable(quasi_elastic_table(table_from_scenario(scenario(1, model))))})
    return partial(lateral.history, **switches)


def quasi_elastic_table(table) -> ContactTable:
    """`table` with each wheel's tread contact (rolling radius, contact angle, lateral position,
    semi-axes, Kalker coefficients, and delta_r) replaced by its quasi-elastic tread point
    (contact.quasi_elastic, the 3-D model's) wherever that wheel has no flange contact; the flange
    rows stay the rigid table's (the lateral model's flange point): the lateral model on the 3-D
    model's contact geometry."""
    qe = points(table)
    columns = {name: np.array(table[name], dtype=float) for name in FIELDS}
    for side in "LR":
        tread = columns[f"flange_{side}"] < 0.5
        for name in ("r", "delta", "yc", "a", "b", "C11", "C22", "C23"):
            columns[f"{name}_{side}"][tread] = qe[(side, "tread")][name][tread]
    columns["delta_r"] = columns["r_L"] - columns["r_R"]
    return ContactTable(table.y, columns, table.meta)


def physics_of(switches: dict) -> Physics:
    """The 3-D model's full physics with `switches` changed."""
    return Physics(**{**FULL.as_dict(), **switches})


def ramp(name: str) -> dict:
    n, model, switches, start = RAMPS[name]
    sc = scenario(n, model)
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        r = ab.bifurcation(sc, v_start=start / 3.6, v_end=RAMP_END / 3.6, rate=RATE / 3.6, hold=HOLD, kick=KICK * 1e-3,
                           threshold=THRESHOLD * 1e-3, runs=runs_of(model, switches))
    except RuntimeError as e:  # a 3-D run that did not complete (e.g. a wheelset beyond the flange clearance)
        return {"failed": str(e), "wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0}
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    v_lin = critical_speed_3d(sc, physics_of(switches)) if model == "multibody" else r.v_lin_centre
    if switches.get("table") == "quasi-elastic":  # the eigen model at the quasi-elastic centred conicity
        v_lin = linear_critical_speed(sc, _quasi_elastic_slopes(table_from_scenario(sc))["conicity"])
    after = r.cycle_t > HOLD
    return {"v_nl_kmh": None if r.v_nl is None or not np.isfinite(r.v_nl) else r.v_nl * 3.6, "formed": bool(r.v_nl is None or np.isfinite(r.v_nl)),
            "amplitude_at_fold_mm": None if r.amplitude_at_fold is None else r.amplitude_at_fold * 1e3,
            "max_amplitude_hold_mm": float(r.cycle_amplitude[~after].max() * 1e3) if np.any(~after) else None,
            "hunting_frequency_hz": _frequency(r), "wall_s": wall, "cpu_s": cpu, "simulated_s": float(r.ramp_t[-1]), "notes": r.settings["notes"],
            "linear_centre_kmh": None if r.v_lin_centre is None else r.v_lin_centre * 3.6,
            "linear_kmh": None if v_lin is None else v_lin * 3.6,
            "cycles_after_hold": int(np.sum(after)), "first_cycle_after_hold_kmh": float(r.cycle_speed[after][0] * 3.6) if np.any(after) else None}


def _frequency(r) -> float | None:
    """Mean cycle frequency [Hz] over the last 10 cycles before the fold (None without cycles)."""
    ct = r.cycle_t[(r.cycle_t > HOLD) & (r.cycle_amplitude >= THRESHOLD * 1e-3)]
    if ct.size < 3:
        return None
    k = min(ct.size, 10)
    return float((k - 1) / (ct[-1] - ct[-k]))


def linear() -> dict:
    """The two models' contact geometries, configuration 1: the centred conicity of the rigid table's
    contact points (the lateral model's) and of the quasi-elastic tread points (the 3-D model's),
    their equivalent conicities (EN 15302 integration, contact.conicity) at AMPLITUDES, the lateral
    model's eigen model (mbs.bifurcation.linear_critical_speed: the rigid table's creep coefficients
    and l_0) at both centred conicities, and the 3-D model's linear critical speed on the profiles."""
    sc = scenario(1, "multibody")
    t0, c0 = time.perf_counter(), time.process_time()
    table = table_from_scenario(sc)
    r = kernel_table(table)[:, :, 1 + pk.POINT.index("r")]
    amps = np.array(AMPLITUDES) * 1e-3
    lam_rigid, lam_quasi = profile_table(sc).linear_equivalent()["conicity"], _quasi_elastic_slopes(table)["conicity"]

    def kmh_of(v):
        return None if v is None else float(v) * 3.6

    return {"conicity_rigid": float(lam_rigid), "conicity_quasi_elastic": float(lam_quasi),
            "equivalent_rigid": [float(x) for x in table.conicity(amps)],
            "equivalent_quasi_elastic": [float(x) for x in equivalent_conicity(table.y, r[0] - r[1], amps)],
            "eigen_rigid_kmh": kmh_of(linear_critical_speed(sc, lam_rigid)), "eigen_quasi_elastic_kmh": kmh_of(linear_critical_speed(sc, lam_quasi)),
            "critical_3d_kmh": kmh_of(critical_speed_3d(sc, FULL)), "wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0}


def bracket(row: str, v_nl_kmh: float) -> dict:
    """The fold of the 3-D ramp `row` (a name of RAMPS) by constant-speed runs (module docstring)."""
    n, model, switches, start = RAMPS[row]
    sc = scenario(n, model)
    hist = runs_of(model, switches)
    t0 = time.perf_counter()
    v_top = min(v_nl_kmh + ABOVE, start - 1.0)
    state, a_top = ab.limit_cycle_state(sc, v_top / 3.6, start / 3.6, RATE / 3.6, HOLD, KICK * 1e-3, runs=hist)
    wall_state = time.perf_counter() - t0
    speeds = [(v_nl_kmh + o) / 3.6 for o in OFFSETS if v_nl_kmh + o < v_top]
    t0, c0 = time.perf_counter(), time.process_time()
    fb = ab.fold_bracket(sc, state, speeds, duration=DURATION, threshold=THRESHOLD * 1e-3, window=WINDOW, drift=DRIFT, span=SPAN,
                         tolerance=TOLERANCE / 3.6, runs=hist, progress=lambda v, d: print(f"  {v * 3.6:.1f} km/h: {d}", flush=True))
    return {"v_top_kmh": v_top, "amplitude_top_mm": a_top * 1e3, "wall_state_s": wall_state, "wall_s": time.perf_counter() - t0,
            "cpu_s": time.process_time() - c0,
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
    v_top = min(v_nl_kmh + ABOVE, START_3D - 1.0)
    state, _ = ab.limit_cycle_state(sc, v_top / 3.6, START_3D / 3.6, RATE / 3.6, HOLD, KICK * 1e-3, runs=hist)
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
    return {"ramp": [RAMP_START, START_3D, START_NO_SPIN, RAMP_END, RATE, HOLD, KICK, THRESHOLD, STEP],
            "bracket": [ABOVE, list(OFFSETS), DURATION, TOLERANCE, WINDOW, SPAN, DRIFT]}


def load_cache() -> dict:
    """The runs done with today's settings: the ramps if the ramp settings are the same, the
    brackets (and the run on the limit cycle) if the bracket settings are too."""
    data = {"settings": settings(), "runs": {}}
    if CACHE.exists():
        old = json.loads(CACHE.read_text())
        if old.get("settings", {}).get("ramp") == data["settings"]["ramp"]:
            same = old["settings"].get("bracket") == data["settings"]["bracket"]
            data["runs"] = {k: r for k, r in old["runs"].items() if same or not (k in ("3d bracket", "3d loads") or k.startswith("bracket: "))}
    return data


def kmh(v, digits: int = 1) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def _text(doc: str) -> str:
    """A docstring paragraph with the module's settings filled in."""
    for name in ("START_NO_SPIN", "START_3D", "RAMP_START", "RAMP_END", "THRESHOLD", "TOLERANCE", "DURATION", "ABOVE", "RATE", "HOLD", "KICK"):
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
    r, base = done.get(name), done.get(BASE_OF.get(name, BASE[model][n]))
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
         f"resolve: a ramp's v_nl to one cycle (rate / frequency, the frequency column), a fold bracket to its width "
         f"(bisection to {TOLERANCE:g} km/h; a verdict from {DURATION:g} s runs), a restart from a saved state reproduces the "
         "continuous run to 1e-7 m (tests/integration/test_bifurcation_3d.py). Sources of the lateral-model numbers: "
         "validation/bifurcation.md.", "",
         "## Speed ramp-down, one term at a time", "",
         f"Ramp from the start speed to {RAMP_END:g} km/h at {RATE:g} km/h per s after {HOLD:g} s with a {KICK:g} mm kick; "
         f"v_nl: first cycle below {THRESHOLD:g} mm after the hold; it is resolved to one cycle's speed step, rate / frequency "
         f"({RATE / 5:.1f} km/h at 5 Hz), and lags the fold (next sections). Shift: v_nl minus the same model's full-physics "
         "ramp. Wall and CPU time (time.process_time) of one process under nice on the shared 2-core machine; load: the load "
         "average when the run started.", "",
         "| run | config | model | start [km/h] | v_nl [km/h] | shift [km/h] | A at v_nl + 5 km/h [mm] | largest A in the hold [mm] | "
         "frequency before the fold [Hz] | linear critical speed [km/h] | simulated [s] | wall [s] | CPU [s] | load |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (n, model, switches, start) in RAMPS.items():
        r = done.get(name)
        if r is None:
            L.append(f"| {name} | {n} | {model} | {start:g} | not run | | | | | | | | | |")
            continue
        if "failed" in r:
            L.append(f"| {name} | {n} | {model} | {start:g} | did not complete: {r['failed']} | | | | | | | {r['wall_s']:.0f} | "
                     f"{r['cpu_s']:.0f} | {r['load']:.1f} |")
            continue
        d = shift(done, name)
        L.append(f"| {name} | {n} | {model} | {start:g} | {v_text(r, start)} | {d or '-'} | "
                 f"{kmh(r['amplitude_at_fold_mm'], 3)} | {kmh(r['max_amplitude_hold_mm'], 2)} | {kmh(r['hunting_frequency_hz'], 2)} | "
                 f"{kmh(r['linear_kmh'])} | "
                 f"{r['simulated_s']:.1f} | {r['wall_s']:.0f} | {r['cpu_s']:.0f} | {r['load']:.1f} |")
    L += ["", f"Lateral model in validation/bifurcation.md (start 1.15 x the linear critical speed, 506 km/h, 6 s hold): v_nl at "
          f"6 km/h per s {LATERAL_RAMP6[1]} (config 1) and {LATERAL_RAMP6[3]} km/h (config 3); fold brackets "
          f"{LATERAL_FOLD[1][0]} - {LATERAL_FOLD[1][1]} and {LATERAL_FOLD[3][0]} - {LATERAL_FOLD[3][1]} km/h.", ""]
    lin = done.get("linear")
    L += ["## The two contact geometries, configuration 1", ""]
    if lin is None:
        L += ["Not run.", ""]
    else:
        L += ["The lateral model takes the rigid contact table's points (mbs.nonlinear_contact), the 3-D model the quasi-elastic tread "
              "points (contact.quasi_elastic: continuous where the rigid point jumps at 0.25 mm). Equivalent conicity by EN 15302 "
              "integration of each geometry's r_L - r_R; the eigen model: the lateral model's linearisation "
              "(mbs.bifurcation.linear_critical_speed, the rigid table's creep coefficients and l_0) at the centred conicity of each; "
              f"the 3-D model's linear critical speed on the profiles (multibody.crosscheck.critical_speed_3d). Wall {lin['wall_s']:.0f} s, "
              f"CPU {lin['cpu_s']:.0f} s.", "",
              "| geometry | centred conicity | " + " | ".join(f"equivalent at {a:g} mm" for a in AMPLITUDES)
              + " | eigen model at the centred conicity [km/h] |", "|---|---|" + "---|" * len(AMPLITUDES) + "---|"]
        for label, key in (("rigid table (lateral model)", "rigid"), ("quasi-elastic (3-D model)", "quasi_elastic")):
            L.append(f"| {label} | {lin['conicity_' + key]:.4f} | " + " | ".join(f"{x:.4f}" for x in lin["equivalent_" + key])
                     + f" | {kmh(lin['eigen_' + key + '_kmh'])} |")
        L += ["", f"3-D model, linear critical speed on the profiles: {kmh(lin['critical_3d_kmh'])} km/h.", ""]
    b = done.get("3d bracket")
    L += ["## Fold of the 3-D model, configuration 1: constant-speed runs on the limit cycle", ""]
    if b is None:
        L.append("Not run.")
    else:
        L += [f"Start state: the 3-D ramp stopped at {b['v_top_kmh']:.1f} km/h (amplitude {b['amplitude_top_mm']:.3f} mm, wall "
              f"{b['wall_state_s']:.0f} s). Runs of {DURATION:g} s ({2 * DURATION:g} s if undecided) at v_nl + OFFSETS, then bisection "
              f"to {TOLERANCE:g} km/h; dies: A over the last {SPAN:g} s < {THRESHOLD:g} mm; persists: A at least {1 - DRIFT:g} x A "
              f"{WINDOW:g} s earlier (the lateral model's bracket used 30 s runs and a 5 s window: these runs are shorter for the 3-D "
              f"model's cost). Wall {b['wall_s']:.0f} s, CPU {b.get('cpu_s', float('nan')):.0f} s.".replace("OFFSETS", "(" + ", ".join(f"{o:g}" for o in OFFSETS) + ") km/h"), "",
              f"**Bracket: dies at {kmh(b['v_dies_kmh'], 2)} km/h, persists at {kmh(b['v_persists_kmh'], 2)} km/h** "
              f"(lateral model: {LATERAL_FOLD[1][0]} - {LATERAL_FOLD[1][1]} km/h).", "",
              "| V [km/h] | run [s] | A, last 1 s [mm] | verdict |", "|---|---|---|---|"]
        L += [f"| {r['speed_kmh']:.2f} | {r['run_s']:.0f} | {r['amplitude_mm']:.3f} | {r['verdict']} |" for r in b["runs"]]
    L += ["", "## Folds of the switched models, configuration 1", "",
          f"The same bracket on each switched ramp (its state {ABOVE:g} km/h above its v_nl, then the runs above), and on the lateral "
          f"model's ramp from {START_3D:g} km/h, on its rigid table's and on the quasi-elastic points. Shift: middle of the bracket minus "
          "the same model's full-physics middle (the lateral model's: its rigid-table bracket here); ramp lag: middle minus the "
          "ramp's v_nl; wall: the limit-cycle state's ramp and the runs.", "",
          "| model | dies at [km/h] | persists at [km/h] | middle [km/h] | shift [km/h] | ramp lag [km/h] | runs | wall [s] |",
          "|---|---|---|---|---|---|---|---|"]
    for row in ("3d",) + BRACKETS:
        fb = done.get("3d bracket" if row == "3d" else f"bracket: {row}")
        if fb is None:
            L.append(f"| {row} | not run | | | | | | |")
            continue
        mid, full = fold_middle(done, row), fold_middle(done, "3d" if RAMPS[row][1] == "multibody" else "lateral, from 460 km/h")
        shifted = "-" if mid is None or full is None or row in ("3d", "lateral, from 460 km/h") else f"{mid - full:+.1f}"
        ramp_nl = v_nl(done, row)
        lag = "-" if mid is None or ramp_nl is None else f"{mid - ramp_nl:.1f}"
        L.append(f"| {row} | {kmh(fb['v_dies_kmh'], 2)} | {kmh(fb['v_persists_kmh'], 2)} | {kmh(mid)} | {shifted} | {lag} | "
                 f"{len(fb['runs'])} | {fb['wall_s'] + fb['wall_state_s']:.0f} |")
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


def v_nl(done: dict, name: str) -> float | None:
    """v_nl [km/h] of a ramp that ended with a resolved fold (not a bound), else None."""
    r = done.get(name)
    if r is None or "failed" in r or not r["formed"] or r["v_nl_kmh"] is None or r["v_nl_kmh"] > RAMPS[name][3] - 2 * RATE:
        return None
    return r["v_nl_kmh"]


def _rear_text(ld: dict | None) -> str:
    """The wheelsets' amplitudes on the 3-D limit cycle at the fold (the loads run) as a sentence."""
    if ld is None:
        return ""
    w = max(ld["wheelsets"], key=lambda w: w["y_amplitude_mm"])
    return (f" On the 3-D limit cycle at the fold (wheel loads section) wheelset 1 runs at {ld['wheelsets'][0]['y_amplitude_mm']:.2f} mm "
            f"but wheelset {w['wheelset']} at {w['y_amplitude_mm']:.2f} mm with Y up to {w['Y_amplitude_kN']:.1f} kN: the 3-D fold is a "
            "cycle of the whole vehicle reaching towards the flange, so the flange model (Hertz on the quasi-elastic flange point in 3-D, "
            "the 500 kN/mm spring in the lateral model) can take part in it.")


def fold_middle(done: dict, row: str) -> float | None:
    """Middle [km/h] of the fold bracket of the 3-D ramp `row`, None without a two-sided bracket."""
    fb = done.get("3d bracket" if row == "3d" else f"bracket: {row}")
    if fb is None or fb["v_dies_kmh"] is None or fb["v_persists_kmh"] is None:
        return None
    return 0.5 * (fb["v_dies_kmh"] + fb["v_persists_kmh"])


def _term(done: dict, name: str) -> str:
    """'v_nl X km/h (shift S km/h)' of a switch row, or why it has none."""
    r = done.get(name)
    if r is None:
        return "not run"
    if "failed" in r:
        return f"did not complete ({r['failed']})"
    d = shift(done, name)
    return f"v_nl {v_text(r, RAMPS[name][3])} km/h" + ("" if d is None else f" (shift {d} km/h)")


#: the switchable terms: (term, the lateral model's row or its own form of the term, the 3-D row or
#: rows from several starts, the last the one compared)
TERMS = (("normal-load variation", "static loads (N = Q / cos delta)", "3d, static normal load"),
         ("contact position", "no roll or bounce for the forces' other moments to act on, and the moving points' lateral positions in "
          "its yaw moment and yaw-rate creepage", "3d, nominal contact position"),
         ("gyroscopic moment", "none", ("3d, gyroscopic moment off", "3d, gyroscopic moment off, from 430 km/h")),
         ("spin creepage", "lateral, spin creep off, from 500 km/h", "3d, spin creep off"),
         ("gravitational stiffness", "lateral, gravitational stiffness off",
          ("3d, gravitational stiffness off", "3d, gravitational stiffness off, from 380 km/h", "3d, gravitational stiffness off, from 345 km/h")))


def _attribution(switched, v3, vl, vc, vq, what: str) -> list[str]:
    """3-D minus lateral split into the contact geometry (the lateral model on the quasi-elastic
    points, vq), the three terms the lateral model simplifies (the 3-D model switched one at a time,
    `switched`, and together, vc) and the rest, from speeds [km/h] of one kind (`what`)."""
    if not (v3 and vl and vc) or any(x is None for x in switched):
        return []
    single = [x - v3 for x in switched]
    text = f"- Attribution by {what}: 3-D minus lateral {v3 - vl:+.1f} km/h."
    if vq:
        text += (f" Contact geometry: the lateral model on the quasi-elastic points moves {vq - vl:+.1f} km/h, leaving {v3 - vq:+.1f} km/h "
                 "for the 3-D model's other physics.")
    text += (f" Switching the 3-D model towards the lateral model's form of the three terms it simplifies moves it by {single[0]:+.1f} "
             f"(static normal load), {single[1]:+.1f} (nominal contact position) and {single[2]:+.1f} km/h (no gyroscopic moment), "
             f"{sum(single):+.1f} km/h one at a time and {vc - v3:+.1f} km/h all three at once (interaction {vc - v3 - sum(single):+.1f} "
             f"km/h). With them the 3-D model lies {vc - (vq or vl):+.1f} km/h from the lateral model "
             + ("on the same geometry" if vq else "(geometry included)") + ": the spin creepage's 3-D form (omega . n / V with the roll "
             "and yaw rates, against psi' cos(delta) / V -+ sin(delta) / r_c), the bodies' vertical, roll and pitch motions, the 3-D "
             "suspension and the flange contact (Hertz against the spring), which have no switch in both models. Spin and gravitational "
             "stiffness are in both models: their shifts above say how strongly each model depends on them, not how the models differ.")
    return [text]


def explanation(done: dict) -> list[str]:
    """The comparison in sentences, from the runs (missing runs are said)."""
    out = []
    same = "lateral, from 460 km/h"  # the lateral ramp from the 3-D model's start
    d3, dl, b, lin = done.get("3d"), done.get(same), done.get("3d bracket"), done.get("linear")
    v3, vl, v340 = v_nl(done, "3d"), v_nl(done, same), v_nl(done, "lateral")
    if v3 and vl:
        res = max(resolution(d3) or 0.0, resolution(dl) or 0.0)
        out.append(f"- Same ramp, configuration 1: the 3-D model loses the cycle at {v3:.1f} km/h, the lateral model at {vl:.1f} km/h "
                   f"({v3 - vl:+.1f} km/h; one cycle = {res:.1f} km/h; the lateral model from {RAMP_START:g} km/h: "
                   f"{kmh(v340)} km/h). Hunting frequency before the fold "
                   f"{kmh(d3['hunting_frequency_hz'], 2)} against {kmh(dl['hunting_frequency_hz'], 2)} Hz, amplitude 5 km/h above v_nl "
                   f"{kmh(d3['amplitude_at_fold_mm'], 3)} against {kmh(dl['amplitude_at_fold_mm'], 3)} mm (wheelset 1; flange contact "
                   f"of the rigid table at {FLANGE_SHIFT * 1e3:.1f} mm)." + _rear_text(done.get("3d loads")))
    if b and b["v_dies_kmh"] and b["v_persists_kmh"]:
        mid3, midl = 0.5 * (b["v_dies_kmh"] + b["v_persists_kmh"]), 0.5 * sum(LATERAL_FOLD[1])
        out.append(f"- Fold without ramp lag: 3-D {b['v_dies_kmh']:.2f} - {b['v_persists_kmh']:.2f} km/h against the lateral model's "
                   f"{LATERAL_FOLD[1][0]} - {LATERAL_FOLD[1][1]} km/h: {mid3 - midl:+.1f} km/h at the middles (3-D bracket width "
                   f"{b['v_persists_kmh'] - b['v_dies_kmh']:.1f} km/h, {DURATION:g} s runs; the lateral model's 30 s runs)"
                   + ("" if not fold_middle(done, same) else f", against its bracket by these {DURATION:g} s runs from {START_3D:g} km/h "
                      f"{done['bracket: ' + same]['v_dies_kmh']:.2f} - {done['bracket: ' + same]['v_persists_kmh']:.2f} km/h: "
                      f"{mid3 - fold_middle(done, same):+.1f} km/h (other start state and run length than validation/bifurcation.md; the "
                      "attribution below uses these same-method brackets)")
                   + (f"; the ramp lags the 3-D fold by {mid3 - v3:.1f} km/h (the lateral model's: "
                      f"{midl - LATERAL_RAMP6[1]:.1f} km/h at its own settings)." if v3 else "."))
    if lin:
        eq_r, eq_q = lin["equivalent_rigid"], lin["equivalent_quasi_elastic"]
        at = {a: (x, y) for a, x, y in zip(AMPLITUDES, eq_r, eq_q)}
        ld = done.get("3d loads")
        a3 = ld["wheelsets"][0]["y_amplitude_mm"] if ld else None
        al = dl["amplitude_at_fold_mm"] if dl else None
        n3 = min(AMPLITUDES, key=lambda a: abs(a - a3)) if a3 else None
        nl = min(AMPLITUDES, key=lambda a: abs(a - al)) if al else None
        e_r, e_q = lin["eigen_rigid_kmh"], lin["eigen_quasi_elastic_kmh"]
        eig = ("" if e_r is None or e_q is None else
               f" The lateral model's eigen model at the two centred conicities: {e_r:.1f} (rigid) and {e_q:.1f} km/h (quasi-elastic), "
               f"{e_q - e_r:+.1f} km/h from the geometry alone at the centre.")
        out.append(f"- Contact geometry (not a switch: the lateral model keeps the rigid table's contact points, the 3-D model has the "
                   f"quasi-elastic ones): centred conicity {lin['conicity_quasi_elastic']:.4f} (3-D) against {lin['conicity_rigid']:.4f} "
                   "(lateral)" + ("" if n3 is None else f"; at the 3-D cycle's amplitude at its fold (wheelset 1, {a3:.1f} mm on the "
                                   f"limit cycle at the lowest persisting speed) the equivalent conicity is {at[n3][1]:.4f} (at {n3:g} mm; rigid "
                                   f"{at[n3][0]:.4f})")
                   + ("" if nl is None else f", at the lateral cycle's ({al:.2f} mm, 5 km/h above its v_nl) {at[nl][0]:.4f} (at {nl:g} mm; "
                                            f"quasi-elastic {at[nl][1]:.4f}): the rigid point's jump at 0.25 mm gives the lateral model's "
                                            f"small cycles {at[nl][0] / at[nl][1]:.1f} times the conicity")
                   + " (table above)." + eig
                   + f" The 3-D model's linear critical speed on the profiles is {kmh(lin['critical_3d_kmh'])} km/h"
                   + (f", the lateral model's eigen model at its centred conicity {kmh(dl['linear_centre_kmh'])} km/h." if dl else "."))
    qe, fq, fr, f3 = "lateral on the quasi-elastic points, from 460 km/h", *(fold_middle(done, row) for row in (
        "lateral on the quasi-elastic points, from 460 km/h", "lateral, from 460 km/h", "3d"))
    if done.get(qe):
        text = (f"- Contact geometry, measured: the lateral model on the quasi-elastic tread points (its table's tread columns replaced, "
                f"quasi_elastic_table; flange rows kept): ramp {_term(done, qe)} against {kmh(vl)} km/h on the rigid points")
        if fq and fr:
            text += (f"; fold {fq:.1f} against {fr:.1f} km/h (same brackets, {fq - fr:+.1f} km/h)" + (
                f", so the geometry alone moves the lateral model's fold {fq - fr:+.1f} of the {f3 - fr:+.1f} km/h between the 3-D and "
                f"the lateral fold; the 3-D model's other physics, {f3 - fq:+.1f} km/h, is the rest" if f3 else ""))
        out.append(text + ".")
    for term, lateral_form, three in TERMS:
        lat = f"lateral with it off: {_term(done, lateral_form)}" if lateral_form in RAMPS else f"the lateral model has {lateral_form}"
        rows = three if isinstance(three, tuple) else (three,)
        text = "; ".join(f"from {RAMPS[row][3]:g} km/h {_term(done, row)}" for row in rows)
        fold = fold_middle(done, rows[-1])
        if fold and fold_middle(done, "3d"):
            text += f", fold {fold:.1f} km/h (shift {fold - fold_middle(done, '3d'):+.1f} km/h)"
        out.append(f"- {term.capitalize()}: 3-D with it switched (builder.Physics): {text}; {lat}.")
    grav = [done.get(row) for row in TERMS[4][2]]
    if grav and all(r is not None and "failed" in r for r in grav):
        out.append(f"  Without gravitational stiffness the 3-D wheelsets ran beyond the {scenario(1, 'multibody').wheel_rail.flange_clearance * 1e3:g} "
                   f"mm clearance from every start ({', '.join(f'{RAMPS[row][3]:g}' for row in TERMS[4][2])} km/h; the lowest is near "
                   "its linear critical speed, table): the cycle grows into the flange and the flange contact alone does not hold it, "
                   "while the lateral model's flange spring holds its cycle down to the ramp's end: its wheelsets have no vertical "
                   "motion and cannot climb the flange, the 3-D ones can. In both models the gravitational stiffness (of the tread "
                   "point, up to contact.flange_angle, in both) keeps the cycle on the tread and sets the fold.")
    s_l, s_3 = v_nl(done, "lateral, spin creep off, from 500 km/h"), v_nl(done, "3d, spin creep off")
    if s_l and s_3 and v3 and vl:
        out.append(f"  Without spin the 3-D model lies {s_3 - s_l:+.1f} km/h from the lateral one (with spin {v3 - vl:+.1f} km/h, same "
                   f"rate, other starts); the cycles without spin differ from those with it ({kmh(done['3d, spin creep off']['hunting_frequency_hz'], 1)} "
                   f"Hz against {kmh(d3['hunting_frequency_hz'], 1)} Hz), so this comparison is indicative.")
    ld = done.get("3d loads")
    if ld:
        w = max(ld["wheelsets"], key=lambda w: w["dQ_over_Q"])
        out.append(f"  Load variation on the cycle near the fold ({ld['speed_kmh']:.1f} km/h, section above): wheelset {w['wheelset']} has "
                   f"dQ/Q = {w['dQ_over_Q']:.2f} on a {w['y_amplitude_mm']:.2f} mm cycle (Q {w['Q_mean_kN']:.0f} kN +- "
                   f"{w['dQ_over_Q'] * w['Q_mean_kN']:.0f} kN); f11, f22 scale with N^(2/3) and f23 with N, so the dynamic loads change "
                   f"that wheel's creep stiffness by about {2 / 3 * w['dQ_over_Q']:.2f}, in antiphase left and right.")
    names = [three[-1] if isinstance(three, tuple) else three for _, _, three in TERMS[:3]]
    out += _attribution([v_nl(done, n) for n in names], v3, vl, v_nl(done, "3d, the lateral model's simplifications"), v_nl(done, qe),
                        "configuration 1 ramps (v_nl)")
    fr = fold_middle(done, "lateral, from 460 km/h") or 0.5 * sum(LATERAL_FOLD[1])
    out += _attribution([fold_middle(done, n) for n in names], f3, fr, fold_middle(done, "3d, the lateral model's simplifications"), fq,
                        f"the fold brackets (no ramp lag, {TOLERANCE:g} km/h each)")
    pairs = [(row, v_nl(done, row), fold_middle(done, row)) for row in ("3d",) + BRACKETS]
    pairs = [(row, v, f) for row, v, f in pairs if v is not None and f is not None]
    if len(pairs) > 2:
        base = {m: next(((v, f) for row, v, f in pairs if row == b), None) for m, b in (("multibody", "3d"), ("lateral", same))}
        diffs = [abs((v - base[RAMPS[row][1]][0]) - (f - base[RAMPS[row][1]][1])) for row, v, f in pairs if base[RAMPS[row][1]]]
        lags = [f - v for _, v, f in pairs]
        out.append(f"- Ramp against fold: a term's ramp shift and fold shift differ by up to {max(diffs):.1f} km/h (the ramp lags its fold "
                   f"by {min(lags):.1f} to {max(lags):.1f} km/h between the rows), so shifts of that size are not resolved by the ramps; "
                   "the fold brackets are the measure.")
    c3, l3 = v_nl(done, "3d config 3"), v_nl(done, "lateral config 3")
    if c3 and l3:
        out.append(f"- Configuration 3, same ramp: 3-D {c3:.1f}, lateral {l3:.1f} km/h ({c3 - l3:+.1f} km/h; configuration 1: "
                   + (f"{v3 - vl:+.1f} km/h)." if v3 and vl else "-)."))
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
        row = "3d" if name == "3d bracket" else name.removeprefix("bracket: ")
        if name.endswith("bracket") or name.startswith("bracket: "):
            if v_nl(done, row) is None:
                continue
        elif name == "3d loads" and (b is None or b["v_persists_kmh"] is None):
            continue
        print(name, flush=True)
        load = os.getloadavg()[0]
        if name == "linear":
            done[name] = linear()
        elif name == "3d bracket" or name.startswith("bracket: "):
            done[name] = bracket(row, done[row]["v_nl_kmh"])
        elif name == "3d loads":
            done[name] = loads(done["3d"]["v_nl_kmh"], b["v_persists_kmh"])
        else:
            done[name] = ramp(name)
        done[name]["commit"] = commit
        done[name]["load"] = load
        print(" ", {k: v for k, v in done[name].items() if k != "runs"}, flush=True)
        save()
    save()
    return 0


if __name__ == "__main__":
    run(main)
