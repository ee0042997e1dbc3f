"""Bifurcation diagrams of the default vehicle on real profiles, with and without the inerter
(paper section 4.3, configurations 1: k 5 kN/mm, b 0 and 3: k 5 kN/mm, b 10 t; c = 1000 kN*s/m).

S1002 / 60E1 1:40, gauge 1435 mm, flange-back 1360 mm, Shen-Hedrick-Elkins creep (mu 0.35), spin
and gravitational stiffness included, flange spring k_r = 500 kN/mm. Speed ramp-down at 3 km/h
per s from 1.15 x the linear critical speed (centred conicity) after 6 s at that speed with a
3 mm kick; constant-speed runs (10 s, kicks 0.5 mm and 5.6 mm) at a few speeds. The same ramp at
0.75, 1.5 and 6 km/h per s (down to 200 km/h) for the rate dependence of v_nl, and constant-speed
runs started on the limit cycle (the 3 km/h per s ramp's state 15 km/h above the rate -> 0
estimate) that bracket the fold without a ramp.

Writes validation/bifurcation.md, outputs/bifurcation_config{1,3}.png and .h5,
outputs/bifurcation_rate.png.
"""

from __future__ import annotations

import datetime
import sys
import time
from pathlib import Path

import numpy as np

from vehicle_mbs.io import save_figure
from vehicle_mbs.analysis.bifurcation import (bifurcation, cycle_verdict, final_amplitude, fold_bracket, fold_speed, history,
                                             limit_cycle_state)
from vehicle_mbs.mbs.bifurcation import linear_critical_speed, start_speed
from vehicle_mbs.motion import Constant
from vehicle_mbs.mbs.nonlinear_contact import profile_table
from vehicle_mbs.plots.bifurcation import plot_bifurcation
from vehicle_mbs.results.bifurcation import write_hdf5
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import OUTPUTS, head_commit, run, write_report  # noqa: E402

CONFIGS = {1: {"k_series": 5e6, "c": 1e6, "b": 0.0}, 3: {"k_series": 5e6, "c": 1e6, "b": 1e4}}
SPEEDS_KMH = (250.0, 300.0, 350.0, 400.0)
HOLD, KICK = 6.0, 3e-3  # s, m
MAIN_RATE = 3.0  # km/h per s: the ramp of the diagrams
RATES = (0.75, 1.5, 3.0, 6.0)  # km/h per s
STUDY_END = 200.0  # km/h: end of the extra ramps (every v_nl lies above 265 km/h)
THRESHOLDS = (0.05, 0.1, 0.2)  # mm
THRESHOLD = 0.1  # mm: the threshold of v_nl and of the constant-speed verdict
OFFSETS = (-10.0, -6.0, -3.0, 3.0, 6.0, 10.0)  # km/h about the rate -> 0 estimate
ABOVE = 15.0  # km/h: the constant-speed runs start from the ramp's state this far above the estimate
DURATION, EXTENSIONS = 30.0, 1  # s per run; an undecided run goes on once more from its final state
LONG = (30.0, 60.0, 90.0, 120.0)  # s: the lowest persisting run is repeated to LONG[-1], amplitude at these times
WINDOW, SPAN, DRIFT, TOLERANCE = 5.0, 1.0, 0.02, 0.5  # s, s, -, km/h: verdict criterion and bracket width


def extrapolate(rates, v):
    """rate -> 0 limits [km/h] of v_nl(rate) [km/h] (rates [km/h per s], finite values only): linear
    through the two slowest rates, and the least-squares fit v0 - c rate^(2/3) over all (v0, c, rms
    residual [km/h]); None where there are fewer than two points."""
    r, v = np.asarray(rates, dtype=float), np.asarray(v, dtype=float)
    r, v = r[np.isfinite(v)], v[np.isfinite(v)]
    if r.size < 2:
        return None
    i, j = np.argsort(r)[:2]
    lin = v[i] - r[i] * (v[j] - v[i]) / (r[j] - r[i])
    A = np.c_[np.ones_like(r), -r ** (2 / 3)]
    coef = np.linalg.lstsq(A, v, rcond=None)[0]
    return {"linear": float(lin), "v0": float(coef[0]), "c": float(coef[1]), "rms": float(np.sqrt(np.mean((v - A @ coef) ** 2)))}


def kmh(v, digits: int = 1) -> str:
    """A speed [m/s] in km/h, '-' for None/nan."""
    return "-" if v is None or not np.isfinite(v) else f"{v * 3.6:.{digits}f}"


def study(n: int, yd: dict) -> dict:
    """All runs of configuration n: main ramp and constant-speed runs, the rate study, the fold bracket."""
    sc = load_scenario("type2", {"wheel_rail": {"contact": "profiles", "creep": "shen-hedrick-elkins"}, "yaw_damper": yd})
    v0 = start_speed(sc)
    t0 = time.perf_counter()
    main = bifurcation(sc, v_start=v0, rate=MAIN_RATE / 3.6, hold=HOLD, kick=KICK, speeds=[v / 3.6 for v in SPEEDS_KMH],
                       threshold=THRESHOLD * 1e-3)
    wall_main = time.perf_counter() - t0
    write_hdf5(main, OUTPUTS / f"bifurcation_config{n}.h5")
    save_figure(plot_bifurcation(main, title=f"configuration {n} (b = {yd['b'] / 1e3:g} t), SHE creep, ramp {MAIN_RATE:g} km/h per s"),
                OUTPUTS / f"bifurcation_config{n}.png")
    print(n, main.summary(), f"{wall_main:.0f} s", flush=True)
    ramps, walls = {}, {}
    for rate in RATES:
        if rate == MAIN_RATE:
            res, walls[rate] = main, None  # the same ramp (it continues to 100 km/h)
        else:
            t0 = time.perf_counter()
            res = bifurcation(sc, v_start=v0, v_end=STUDY_END / 3.6, rate=rate / 3.6, hold=HOLD, kick=KICK, threshold=THRESHOLD * 1e-3)
            walls[rate] = time.perf_counter() - t0
        ramps[rate] = {th: fold_speed(res.cycle_t, res.cycle_amplitude, res.cycle_speed, HOLD, th * 1e-3)[0] for th in THRESHOLDS}
        print(n, rate, {th: kmh(v) for th, v in ramps[rate].items()}, walls[rate], flush=True)
    ext = extrapolate(RATES, [np.nan if ramps[r][THRESHOLD] is None else ramps[r][THRESHOLD] * 3.6 for r in RATES])
    centre = round(ext["linear"], 1) if ext else round(main.v_nl * 3.6, 1)
    # state on the limit cycle: the main ramp stopped ABOVE km/h above the estimate
    t0 = time.perf_counter()
    v_top = (centre + ABOVE) / 3.6
    state, a_top = limit_cycle_state(sc, v_top, v0, MAIN_RATE / 3.6, HOLD, KICK)
    wall_state = time.perf_counter() - t0
    t0 = time.perf_counter()
    fb = fold_bracket(sc, state, [(centre + o) / 3.6 for o in OFFSETS], duration=DURATION, threshold=THRESHOLD * 1e-3,
                      window=WINDOW, drift=DRIFT, span=SPAN, tolerance=TOLERANCE / 3.6, extensions=EXTENSIONS)
    wall_bracket = time.perf_counter() - t0
    print(n, "bracket", kmh(fb.v_dies, 2), kmh(fb.v_persists, 2), f"{wall_state:.0f} + {wall_bracket:.0f} s", flush=True)
    long, fold = None, None
    if fb.v_persists is not None:
        # is the lowest persisting run a cycle or a slow decay? the same run over LONG[-1] s
        t0 = time.perf_counter()
        tt, yy, _, _ = history(sc, Constant(fb.v_persists), LONG[-1], initial=state)
        long = {"amplitude": [final_amplitude(tt[tt <= x + 1e-9], yy[tt <= x + 1e-9], SPAN) for x in LONG],
                "verdict": cycle_verdict(tt, yy, THRESHOLD * 1e-3, WINDOW, DRIFT, SPAN), "wall": time.perf_counter() - t0}
        # equivalent conicity at the amplitude of that cycle, and the linear critical speed there
        a_f = float(fb.amplitude[list(fb.speed).index(fb.v_persists)])
        lam = float(profile_table(sc).table.conicity([a_f])[0])
        fold = {"amplitude": a_f, "conicity": lam, "v_lin": linear_critical_speed(sc, lam)}
        print(n, "long", long, fold, flush=True)
    return {"yd": yd, "main": main, "wall_main": wall_main, "ramps": ramps, "walls": walls, "ext": ext, "centre": centre,
            "v_top": v_top, "a_top": a_top, "wall_state": wall_state, "bracket": fb, "wall_bracket": wall_bracket, "long": long,
            "fold": fold}


def fold_mid(s) -> float | None:
    """Middle of the constant-speed bracket [m/s], None if it is not a bracket."""
    fb = s["bracket"]
    ok = fb.v_dies is not None and fb.v_persists is not None and fb.v_dies < fb.v_persists
    return 0.5 * (fb.v_dies + fb.v_persists) if ok else None


def rate_figure(res: dict, path) -> str:
    """v_nl [km/h] at the 0.1 mm threshold against the ramp rate [km/h per s], the two rate -> 0
    extrapolations and the constant-speed bracket of each configuration."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    rr = np.linspace(0.0, max(RATES) * 1.05, 200)
    for (n, s), colour in zip(res.items(), ("C0", "C1")):
        v = [np.nan if s["ramps"][r][THRESHOLD] is None else s["ramps"][r][THRESHOLD] * 3.6 for r in RATES]
        ax.plot(RATES, v, "o", color=colour, label=f"config {n}: ramp-down, v_nl at {THRESHOLD:g} mm")
        e = s["ext"]
        if e:
            ax.plot(rr, e["v0"] - e["c"] * rr ** (2 / 3), "-", color=colour, lw=0.8, label=f"config {n}: fit v0 - c rate^(2/3)")
            slow = sorted(RATES)[:2]
            ax.plot([0.0, slow[1]], [e["linear"], v[RATES.index(slow[1])]], "--", color=colour, lw=0.8,
                    label=f"config {n}: linear through {slow[0]:g}, {slow[1]:g}")
        fb = s["bracket"]
        if fold_mid(s) is not None:
            ax.axhspan(fb.v_dies * 3.6, fb.v_persists * 3.6, color=colour, alpha=0.3, label=f"config {n}: constant-speed bracket")
    ax.set_xlabel("ramp-down rate [km/h per s]")
    ax.set_ylabel("nonlinear critical speed [km/h]")
    ax.set_xlim(0.0, max(RATES) * 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    out = save_figure(fig, path)
    plt.close(fig)
    return out


def relation(v_kmh: float, fb) -> str:
    """Where a speed [km/h] lies against a constant-speed bracket."""
    if fb.v_dies is None or fb.v_persists is None or not fb.v_dies < fb.v_persists:
        return "no bracket"
    if v_kmh < fb.v_dies * 3.6:
        return f"{fb.v_dies * 3.6 - v_kmh:.1f} km/h below the bracket"
    if v_kmh > fb.v_persists * 3.6:
        return f"{v_kmh - fb.v_persists * 3.6:.1f} km/h above the bracket"
    return "inside the bracket"


def interpretation(res: dict) -> list[str]:
    """The report's interpretation bullets, from the results."""
    r1, r3 = res[1]["main"], res[3]["main"]
    d = lambda a, b: "n/a" if a is None or b is None or not np.isfinite(a) or not np.isfinite(b) else f"{(b - a) * 3.6:+.1f} km/h"  # noqa: E731
    mids = {n: fold_mid(s) for n, s in res.items()}
    v3 = {n: s["ramps"][MAIN_RATE][THRESHOLD] for n, s in res.items()}
    lag3 = {n: None if mids[n] is None or v3[n] is None or not np.isfinite(v3[n]) else (mids[n] - v3[n]) * 3.6 for n in res}
    if any(v is None for v in lag3.values()):
        verdict = "the lag is unknown where there is no bracket."
    elif all(abs(v) <= 2.0 for v in lag3.values()):
        verdict = "converged to within 2 km/h."
    else:
        verdict = "not converged to within 2 km/h; the ramp value is a lower bound of the fold, not the fold."
    out = ["## Interpretation", "",
           "- Ramp-rate dependence: v_nl at " + ", ".join(f"{r:g}" for r in RATES) + " km/h/s: "
           + "; ".join(f"config {n} " + ", ".join(kmh(s["ramps"][r][THRESHOLD]) for r in RATES) + " km/h" for n, s in res.items())
           + f". At {MAIN_RATE:g} km/h/s the ramp value lies "
           + " and ".join(f"{'-' if lag3[n] is None else format(lag3[n], '.1f')} km/h (config {n})" for n in res)
           + " below the middle of the constant-speed bracket: " + verdict]
    ext = []
    for n, s in res.items():
        e, fb = s["ext"], s["bracket"]
        if e is not None:
            ext.append(f"config {n}: linear {e['linear']:.1f} km/h ({relation(e['linear'], fb)}), rate^(2/3) fit {e['v0']:.1f} km/h "
                       f"({relation(e['v0'], fb)})")
    out.append("- Why: near the fold the amplitude dynamics slow down (a saddle-node of limit cycles); a ramp passes the fold "
               "while the cycle lingers, and once lost it takes several cycles to collapse below the threshold. For a slow "
               "passage through a saddle-node the delay scales as rate^(2/3) (Haberman, SIAM J. Appl. Math. 37, 1979), the "
               "collapse adds a part linear in the rate; a linear extrapolation through two slow rates then removes only part "
               "of the lag, a rate^(2/3) fit should come closer. Rate -> 0 estimates against the bracket: " + "; ".join(ext) + ".")
    spread = [((max(f) - min(f)) * 3.6, n, r) for n, s in res.items() for r in RATES
              if (f := [v for v in s["ramps"][r].values() if v is not None and np.isfinite(v)])]
    top = max(spread) if spread else None
    dies = [a for s in res.values() for a, w in zip(s["bracket"].amplitude, s["bracket"].verdict) if w == "dies"]
    lives = [a for s in res.values() for a, w in zip(s["bracket"].amplitude, s["bracket"].verdict) if w == "persists"]
    out.append(f"- Threshold: between {min(THRESHOLDS):g} and {max(THRESHOLDS):g} mm, v_nl moves by at most "
               + ("-" if top is None else f"{top[0]:.1f} km/h (config {top[1]}, {top[2]:g} km/h/s)")
               + ": once the cycle is lost the amplitude collapses within a few cycles, so the threshold matters much less "
               "than the rate. The constant-speed verdict hardly depends on it either: the dying runs end at "
               + ("-" if not dies else f"<= {max(dies) * 1e3:.3f} mm") + ", the persisting ones at "
               + ("-" if not lives else f">= {min(lives) * 1e3:.3f} mm") + ".")
    amp = ", ".join(f"config {n} {s['fold']['amplitude'] * 1e3:.2f} mm" for n, s in res.items() if s["fold"] is not None)
    eq = "; ".join(f"config {n}: A = {s['fold']['amplitude'] * 1e3:.3f} mm, lambda_e = {s['fold']['conicity']:.3f}, linear "
                   f"{kmh(s['fold']['v_lin'])} km/h against the fold {kmh(fold_mid(s))} km/h" for n, s in res.items() if s["fold"] is not None)
    out += ["- The nonlinear critical speed (fold of the limit-cycle branch) lies well below the linear critical speed of the "
            "centred conicity in both configurations: the bifurcation is subcritical. S1002/60E1 1:40 has a small delta_r slope "
            f"at the centre (conicity {r1.conicity_centre:.3f}) but an equivalent conicity that rises steeply at small amplitude "
            "(near two-point contact when centred), so a disturbance of ~1 mm sees a much larger effective conicity than the "
            "linearisation: between the fold and the linear critical speed the centred running is stable to small disturbances "
            "but a large enough one ends in hunting." + (f" The cycle at the fold is not small: {amp} at the lowest speed where "
                                                          "it persisted." if amp else ""),
            "- The linear critical speed at the EN 15302 equivalent conicity of the limit-cycle amplitude near the fold is much "
            "closer to the fold than the one at the centre conicity: the quasi-linear (equivalent conicity) description "
            "captures most of the nonlinearity; the rest is creep saturation, gravitational stiffness and spin. The amplitude "
            f"in the first table is taken from the {MAIN_RATE:g} km/h/s ramp 5 km/h above its v_nl, i.e. below the fold, on the "
            "lagging transient; at the amplitude of the lowest persisting constant-speed cycle instead: " + (eq or "-") + ".",
            f"- Inerter (configuration 3 against 1): linear critical speed {d(r1.v_lin_centre, r3.v_lin_centre)}; nonlinear critical "
            f"speed {d(r1.v_nl, r3.v_nl)} from the {MAIN_RATE:g} km/h/s ramps and {d(mids[1], mids[3])} from the middles of the "
            "constant-speed brackets"
            + ("" if None in lag3.values() else f" (ramp lags {lag3[1]:.1f} and {lag3[3]:.1f} km/h)")
            + ". The inerter lowers the limit-cycle amplitude at a given speed and so moves the fold up."]
    kicks = []
    for n, s in res.items():
        cells = []
        for v, a in zip(SPEEDS_KMH, s["main"].const_large):
            note = ""
            if a < THRESHOLD * 1e-3 and mids[n] is not None:
                note = " (below the fold: no cycle there)" if v / 3.6 < mids[n] else " (above the fold: the kick missed the cycle's basin)"
            cells.append(f"{v:.0f} km/h {a * 1e3:.2f} mm{note}")
        kicks.append(f"config {n}: " + ", ".join(cells))
    out.append("- Large-kick runs (10 s from 5.6 mm): " + "; ".join(kicks) + ".")
    return out


def main() -> int:
    start = time.perf_counter()
    head = head_commit()
    res = {n: study(n, yd) for n, yd in CONFIGS.items()}
    rate_figure(res, OUTPUTS / "bifurcation_rate.png")
    a_max = max(max(np.max(s["main"].cycle_amplitude[s["main"].cycle_t > HOLD]), np.max(s["main"].const_large, initial=0.0),
                    np.max(s["bracket"].amplitude, initial=0.0)) for s in res.values())
    y_f = profile_table(load_scenario("type2", {"wheel_rail": {"contact": "profiles"}})).y_fL
    L = ["# Bifurcation diagrams on real profiles, with and without the inerter", "",
         f"Script `validation/bifurcation.py`, {datetime.date.today()}, commit {head}.", "",
         __doc__.split("\n\n")[1].replace("\n", " "), "",
         f"| configuration | v_nl, ramp {MAIN_RATE:g} km/h/s [km/h] | fold, constant-speed bracket [km/h] | "
         "linear, centre conicity [km/h] | conicity centre | A at v_nl + 5 km/h [mm] | lambda_e(A) | linear at lambda_e(A) [km/h] | "
         "wall [s] |", "|---|---|---|---|---|---|---|---|---|"]
    for n, s in res.items():
        m, fb = s["main"], s["bracket"]
        sm = m.summary()
        L.append(f"| {n} (b = {s['yd']['b'] / 1e3:g} t) | {sm['nonlinear_critical_speed_kmh']} | {kmh(fb.v_dies)} - {kmh(fb.v_persists)} | "
                 f"{sm['linear_critical_speed_centre_kmh']} | {sm['conicity_centre']:.3f} | {sm['amplitude_at_fold_mm']} | "
                 f"{'-' if sm['conicity_equivalent'] is None else format(sm['conicity_equivalent'], '.3f')} | "
                 f"{sm['linear_critical_speed_equivalent_kmh']} | {s['wall_main']:.0f} |")
    L += ["", "Wall: the 3 km/h/s ramp and the eight constant-speed runs below, one process, 2-core machine.", "",
          "Constant-speed runs: final amplitude (last 2 s of 10 s) of wheelset 1 [mm], small kick (0.5 mm) / large kick (5.6 mm):", "",
          "| V [km/h] | " + " | ".join(f"config {n}" for n in res) + " |", "|---|" + "---|" * len(res)]
    for i, v in enumerate(SPEEDS_KMH):
        L.append(f"| {v:.0f} | " + " | ".join(f"{s['main'].const_small[i] * 1e3:.3f} / {s['main'].const_large[i] * 1e3:.3f}"
                                                for s in res.values()) + " |")
    L += ["", "Plots: `outputs/bifurcation_config1.png`, `outputs/bifurcation_config3.png` (3 km/h/s ramp); data in the matching "
          "`.h5`; rate dependence `outputs/bifurcation_rate.png`.", "",
          f"## Ramp-rate convergence (threshold {THRESHOLD:g} mm)", "",
          "The same ramp-down (start speed, 6 s hold, 3 mm kick) at four rates; v_nl is the speed of the first cycle below the "
          "threshold. Lag = middle of the constant-speed bracket (next sections) minus v_nl.", "",
          "| rate [km/h per s] | " + " | ".join(f"config {n}: v_nl [km/h] | config {n}: lag [km/h] | config {n}: wall [s]" for n in res)
          + " |", "|---|" + "---|---|---|" * len(res)]
    for rate in RATES:
        cells = []
        for s in res.values():
            v, mid = s["ramps"][rate][THRESHOLD], fold_mid(s)
            lag = "-" if v is None or mid is None or not np.isfinite(v) else f"{(mid - v) * 3.6:.1f}"
            w = "(main run)" if s["walls"][rate] is None else f"{s['walls'][rate]:.0f}"
            cells.append(f"{kmh(v)} | {lag} | {w}")
        L.append(f"| {rate:g} | " + " | ".join(cells) + " |")
    slow = sorted(RATES)[:2]
    for label, key in ((f"rate -> 0, linear through {slow[0]:g} and {slow[1]:g}", "linear"),
                       ("rate -> 0, least-squares v0 - c rate^(2/3), all four rates", "v0")):
        cells = []
        for s in res.values():
            e, mid = s["ext"], fold_mid(s)
            cells.append("- | - | -" if e is None else
                         f"{e[key]:.1f} | {'-' if mid is None else format(mid * 3.6 - e[key], '.1f')} | "
                         + (f"rms residual {e['rms']:.2f} km/h, c = {e['c']:.2f}" if key == "v0" else ""))
        L.append(f"| {label} | " + " | ".join(cells) + " |")
    L.append("| constant-speed bracket (no ramp) | " + " | ".join(
        f"{kmh(s['bracket'].v_dies)} - {kmh(s['bracket'].v_persists)} | 0 | {s['wall_state'] + s['wall_bracket']:.0f}" for s in res.values()) + " |")
    L += ["", "## Threshold sensitivity", "",
          "v_nl [km/h] from the same runs (per-cycle amplitudes of wheelset 1) for three thresholds:", "",
          "| configuration | rate [km/h per s] | " + " | ".join(f"{th:g} mm" for th in THRESHOLDS) + " | spread [km/h] |",
          "|---|---|" + "---|" * len(THRESHOLDS) + "---|"]
    spreads = []
    for n, s in res.items():
        for rate in RATES:
            vals = [s["ramps"][rate][th] for th in THRESHOLDS]
            fin = [v for v in vals if v is not None and np.isfinite(v)]
            spread = (max(fin) - min(fin)) * 3.6 if fin else float("nan")
            spreads.append(spread)
            L.append(f"| {n} | {rate:g} | " + " | ".join(kmh(v) for v in vals) + f" | {spread:.1f} |")
    L += ["", "## Constant-speed runs started on the limit cycle", "",
          f"Start state: the {MAIN_RATE:g} km/h/s ramp-down stopped at V_top = (rate -> 0 linear estimate) + {ABOVE:g} km/h, on the "
          "limit cycle there (amplitude in the table). From that state (all coordinates and velocities) each run goes on at a "
          f"constant speed below V_top for {DURATION:g} s ({DURATION * (1 + EXTENSIONS):g} s if still undecided). The amplitude of the limit cycle grows with the speed, so the start lies "
          "above the stable branch at every lower speed, inside its basin where the branch exists. Grid: estimate "
          + ", ".join(f"{o:+g}" for o in OFFSETS) + f" km/h, then bisection between the highest speed where the cycle died and "
          f"the lowest where it persisted down to {TOLERANCE:g} km/h. Criterion on y_1 of wheelset 1, amplitude A = (max - min)/2: "
          f"dies if A over the last {SPAN:g} s < {THRESHOLD:g} mm; persists if A over the last {SPAN:g} s is at least "
          f"{1 - DRIFT:.2f} x A over the {SPAN:g} s ending {WINDOW:g} s earlier (no decay trend); else undecided (not used for "
          "the bracket).", ""]
    for n, s in res.items():
        fb = s["bracket"]
        order = np.argsort(fb.speed)
        L += [f"Configuration {n}: V_top = {kmh(s['v_top'])} km/h, amplitude there {s['a_top'] * 1e3:.3f} mm; "
              f"{len(fb.speed)} runs, wall {s['wall_bracket']:.0f} s (+ {s['wall_state']:.0f} s for the start state). "
              f"Bracket: dies at {kmh(fb.v_dies, 2)} km/h, persists at {kmh(fb.v_persists, 2)} km/h.", "",
              f"| V [km/h] | run [s] | A, last {SPAN:g} s [mm] | first cycle below {THRESHOLD:g} mm at [s] | verdict |",
              "|---|---|---|---|---|"]
        L += [f"| {fb.speed[i] * 3.6:.2f} | {fb.run_time[i]:.0f} | {fb.amplitude[i] * 1e3:.3f} | "
              f"{'-' if not np.isfinite(fb.lost_at[i]) else format(fb.lost_at[i], '.1f')} | {fb.verdict[i]} |" for i in order]
        if s["long"] is not None:
            L += ["", f"Long check: the run at {kmh(fb.v_persists, 2)} km/h over {LONG[-1]:g} s, A over the last {SPAN:g} s before "
                  + ", ".join(f"{x:g}" for x in LONG) + " s: " + ", ".join(f"{a * 1e3:.3f}" for a in s["long"]["amplitude"])
                  + f" mm; verdict at {LONG[-1]:g} s: {s['long']['verdict']} (wall {s['long']['wall']:.0f} s)."]
        L.append("")
    L += interpretation(res)
    L += [
          "", "## Remaining doubts", "",
          f"- The bracket rests on runs of {DURATION:g} s ({DURATION * (1 + EXTENSIONS):g} s when extended): just below the fold the cycle lingers for a time that grows as the "
          "distance to the fold shrinks (column 'first cycle below' of the tables above), so a run very close below the fold "
          "can end undecided or, with a slow enough decay, count as persisting; the drift criterion guards against that down "
          f"to {DRIFT * 100:g} % per {WINDOW:g} s, and the long check of the lowest persisting run tests it over "
          f"{LONG[-1]:g} s. The bisection stops at a bracket width of {TOLERANCE:g} km/h.",
          "- One start state per configuration (the ramp's cycle at V_top); the bracket is the fold of the stable branch "
          "reached from it. Other cycle families (e.g. asymmetric or bogie-only hunting) were not searched for.",
          f"- Time step {res[1]['main'].settings['step_s']:g} s (fixed, generalised-alpha) not varied here. A run restarted from a "
          "state recomputes the initial accelerations; tests/integration/test_bifurcation.py checks it against an "
          "uninterrupted run to 1e-8 m.",
          f"- Model: the limit cycles here stay at or below {a_max * 1e3:.2f} mm (largest per-cycle amplitude of the "
          f"{MAIN_RATE:g} km/h/s ramps after the hold, final amplitudes of the constant-speed runs), short of the flange contact at {y_f * 1e3:.2f} mm, so the flange model (spring with creep at the "
          "flange point, nonlinear_contact.py) does not enter these results; no lateral load transfer; perfect track (a real "
          "track's irregularities would keep kicking the vehicle and favour the upper branch).",
          "", f"Total wall time of the script: {time.perf_counter() - start:.0f} s.", ""]
    write_report(__file__, "\n".join(L))
    return 0


if __name__ == "__main__":
    run(main)
