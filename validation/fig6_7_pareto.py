"""Validation of the paper's Figures 6 and 7 (section 4.2; issue 7, item 8): NSGA-II Pareto fronts and
Pareto sets of the four yaw damper cases on eq 18, compared with the paper's statements.

minimise (Wy_low, Wy_high, zeta_low) over k 5-20 kN/mm, c 100-4000 kN*s/m, b 0-10,000 kg at 350 km/h,
conicity 0.05 and 0.3 (vehicle_mbs.optimise), subject to linear stability at both conicities (the
pseudo-excitation ride index needs a steady state). Reproduce, never tune: default reading of Table 1,
the optimiser's defaults, one seed. The results file is reused (resumed) if it exists with the same
settings, so a rerun only redraws and rewrites the report.

    python validation/fig6_7_pareto.py [--population 100] [--generations 100] [--workers N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from vehicle_mbs.analysis.ride import C1_SI, PAPER_C1_SI
from vehicle_mbs.io import save_figure
from vehicle_mbs.optimise import BOUNDS, CASES, optimise, read_pareto
from vehicle_mbs.plots.pareto import plot_pareto_fronts, plot_pareto_sets
from vehicle_mbs.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import RIDE_PATHS, OUTPUTS, REPO, SCENARIO, header, run, write_report  # noqa: E402

PATHS = RIDE_PATHS + ("vehicle_mbs/optimise.py",)
SEED = 1
#: 'about 1.8': within 10 %; 'worse'/'better' in W: by at least 0.05; Figure 6 (b) statement.
ABOUT, DELTA, ZETA_B, W_B = 0.10, 0.05, -0.1, 2.6
SCALE = PAPER_C1_SI / C1_SI


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--population", type=int, default=100)
    ap.add_argument("--generations", type=int, default=100)
    ap.add_argument("--workers", type=int, default=None, help="local workers (default: all cores)")
    args = ap.parse_args(argv)
    start = time.perf_counter()
    sc = load_scenario(SCENARIO)
    out = OUTPUTS / f"fig6_7_pareto_p{args.population}_g{args.generations}.h5"
    resume = out.exists()
    optimise(sc, list(CASES), args.population, args.generations, seed=SEED, output=out, resume=resume,
             workers=args.workers, progress=sys.stderr.isatty())
    took = time.perf_counter() - start
    res = read_pareto(out)
    p6 = save_figure(plot_pareto_fronts(res, f"Pareto fronts, 350 km/h (population {args.population}, "
                                             f"{args.generations} generations)"), OUTPUTS / "fig6_pareto_fronts.png")
    p7 = save_figure(plot_pareto_sets(res, "Pareto sets (paper Figure 7)"), OUTPUTS / "fig7_pareto_sets.png")
    lines = header("Validation: paper Figures 6 and 7, Pareto fronts and sets of the four damper cases (section 4.2)",
                   "fig6_7_pareto.py", took, sc.vehicle.params, paths=PATHS)
    lines += [
        f"NSGA-II (pymoo defaults: SBX crossover, polynomial mutation, tournament selection), population "
        f"{args.population}, {args.generations} generations (the paper does not state its sizes; 100 x 100 is the size of "
        f"issue 7), seed {SEED}; {'the optimisation was resumed from / read from' if resume else 'results in'} "
        f"`{out.relative_to(REPO)}`. Objectives (eq 18): Wy_low, Wy_high = max(front, rear) Sperling index (eq 17, "
        "pseudo-excitation, TB/T 3352 alignment over 0.49-30 Hz) at conicity 0.05 and 0.3, zeta_low = hunting index "
        "at 0.05; 350 km/h. Constraint (ours): linearly stable at both conicities. **Scale:** W with C1 = 10^0.6 (eq 17 = "
        f"eq 16 for a sine); the paper's C1 = 0.83 read for G in (cm/s^2)^2/Hz gives W x {SCALE:.2f}, shown as 'paper "
        "scale' where a claim quotes a number. The paper's W values (1.8, 2.6) are comparable with ours only up to that "
        "scale and its unpublished weighting B_1.\n",
        f"Figures: `{Path(p6).relative_to(REPO)}` (Figure 6), `{Path(p7).relative_to(REPO)}` (Figure 7). "
        f"Optimisation wall time (from the file, {args.workers or 'all'} local workers on a shared 2-core machine): "
        + ", ".join(f"{case} {r['wall_time']:.0f} s" for case, r in res.items()) + ".\n",
        "## Pareto fronts\n",
        "| case | variables | evaluated | feasible evaluated | Pareto points (stable) | min Wy_low | min Wy_high | "
        "best compromise min max(Wy_low, Wy_high) [at k, c, b] | min zeta_low |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    best = {}
    for case, r in res.items():
        ok = r["feasible"]
        F, X = r["F"][ok], r["X"][ok]
        feas_eval = int(np.all(r["evaluated_G"] <= 0, axis=1).sum())
        if len(F):
            i = int(np.argmin(np.max(F[:, :2], axis=1)))
            best[case] = (float(np.max(F[i, :2])), F[i], _values(r, X[i]))
            lines.append(f"| {case} | {', '.join(r['variables'])} | {len(r['evaluated_F'])} | {feas_eval} | {len(F)} | "
                         f"{F[:, 0].min():.3f} | {F[:, 1].min():.3f} | {best[case][0]:.3f} (Wy_low {F[i, 0]:.3f}, Wy_high "
                         f"{F[i, 1]:.3f}) [{_fmt_values(best[case][2])}] | {F[:, 2].min():+.3f} |")
        else:
            best[case] = None
            lines.append(f"| {case} | {', '.join(r['variables'])} | {len(r['evaluated_F'])} | {feas_eval} | 0 | - | - | "
                         "no design stable at both conicities | - |")
    lines += ["", *claims(res, best), "", *why(res, best)]
    write_report(__file__, "\n".join(lines) + "\n")
    return 0


def _values(r, x) -> dict:
    return dict(zip(r["variables"], x))


def _fmt_values(v: dict) -> str:
    units = {"k": (1e-6, "kN/mm"), "c": (1e-3, "kN*s/m"), "b": (1.0, "kg")}
    return ", ".join(f"{name} {value * units[name][0]:.4g} {units[name][1]}" for name, value in v.items())


def why(res, best) -> list[str]:
    """The reasons behind the verdicts, with the numbers they rest on."""
    from vehicle_mbs.linear.assembly import LinearModel, YawDamperSetting
    from vehicle_mbs.linear.response import least_stable

    front = {case: res[case]["F"][res[case]["feasible"]] for case in ("three-parameter", "no-inerter")}
    r3 = res["three-parameter"]
    ok = r3["feasible"]
    b = r3["X"][ok, r3["variables"].index("b")]
    c3 = r3["X"][ok, r3["variables"].index("c")] / 1e3
    G = res["pure-damping"]["evaluated_G"]
    worst = np.max(G, axis=1)
    i = int(np.argmin(worst))
    sc = load_scenario(SCENARIO)
    lm = LinearModel(sc.vehicle.params, YawDamperSetting("pure-damping", 0.0, 1e6, 0.0), 0.05, sc.wheel_rail.creep_scale)
    c_grid = np.array([1e5, 5e5, 1e6, 2e6, 4e6])
    margin = least_stable(lm, sc.run.speed, c=c_grid, b=np.array([[0.0], [1e4]]), conicity=np.array([0.05, 0.3])[:, None, None])
    Fn = front["no-inerter"]
    high = Fn[Fn[:, 2] < ZETA_B, 1]
    cells = lambda m: ", ".join(f"{x:+.3f}" for x in m)  # noqa: E731
    lines = ["## Why we differ\n",
             "**The inerter does not improve the fronts.** With and without it: best compromise "
             f"{best['three-parameter'][0]:.3f} / {best['no-inerter'][0]:.3f}, least Wy_low {front['three-parameter'][:, 0].min():.3f} / "
             f"{Fn[:, 0].min():.3f}, least Wy_high {front['three-parameter'][:, 1].min():.3f} / {Fn[:, 1].min():.3f}, least "
             f"zeta_low {front['three-parameter'][:, 2].min():+.3f} / {Fn[:, 2].min():+.3f}. The three-parameter Pareto set "
             f"does not seek a large b: median {np.median(b):.0f} kg, {np.mean(b > 5e3):.0%} above 5,000 kg; its c lies at "
             f"{np.percentile(c3, 10):.0f}-{np.percentile(c3, 90):.0f} kN*s/m (10-90 %), where b omega is small against c at "
             "the hunting frequencies (eq 5): the damper is then nearly the spring k whatever b, as in "
             "`validation/fig8_9_ride.md` and the stability validations. The paper's central contrast needs a far larger "
             "effect of b than eq 5 gives with this vehicle.\n",
             f"**Pure damping is never stable at both conicities.** Over all {len(G)} evaluated designs the least violation "
             f"is zeta {worst[i]:+.4f} (conicity 0.05: {G[i, 0]:+.4f}, 0.3: {G[i, 1]:+.4f}). Least stable zeta for c = "
             f"{', '.join(f'{c / 1e3:.0f}' for c in c_grid)} kN*s/m: conicity 0.05, b = 0: {cells(margin[0, 0])}; b = 10,000 kg: "
             f"{cells(margin[0, 1])}; conicity 0.3, b = 0: {cells(margin[1, 0])}; b = 10,000 kg: {cells(margin[1, 1])}. "
             "Without the series stiffness no c stabilises both conicities and b makes it worse. So the paper's 'pure "
             "damping rides worse' holds in the stronger form 'has no steady-state ride at all', and its 'optimal c and "
             "b at 0' has no counterpart.\n",
             "**Ride values.** Our Wy are on the eq 16 scale (C1 = 10^0.6); the best compromise of the three-parameter "
             f"case, {best['three-parameter'][0]:.3f}, is {100 * (best['three-parameter'][0] / 1.8 - 1):+.0f} % from the paper's 1.8, "
             f"and {SCALE * best['three-parameter'][0]:.3f} ({100 * (SCALE * best['three-parameter'][0] / 1.8 - 1):+.0f} %) at the "
             "paper-C1 reading (every W x 0.83). The trade-off of "
             "Figure 6 (b) is there (more low-conicity damping costs high-conicity ride): the no-inerter Pareto points "
             f"with zeta_low < -0.1 have Wy_high {high.min():.2f}-{high.max():.2f} (median {np.median(high):.2f}, "
             f"{np.sum(high > W_B)} of {len(high)} above 2.6), but the front also reaches zeta_low < -0.1 with Wy_high "
             f"down to {high.min():.2f}, so 'Wy_high > 2.6 whenever zeta_low < -0.1' does not hold.\n"]
    return lines


def verdict(ok, partly=False):
    return "**reproduced**" if ok else ("**partly**" if partly else "**not reproduced**")


def claims(res, best) -> list[str]:
    rows = []
    three, noin, stiff, damp = (best[c] for c in CASES)
    # 6.1 about 1.8 at both conicities with the inerter
    if three:
        w = three[0]
        rows.append(("6.1", "Fig. 6 (a): with the three parameters, Wy reaches about 1.8 at both conicities",
                     f"best compromise max(Wy_low, Wy_high) = {w:.3f} (paper scale {SCALE * w:.3f}); 'about' = within "
                     f"{100 * ABOUT:g} %", verdict(abs(w / 1.8 - 1) <= ABOUT, abs(SCALE * w / 1.8 - 1) <= ABOUT)))
    # 6.2 worse without the inerter
    if three and noin:
        d = noin[0] - three[0]
        rows.append(("6.2", "Fig. 6 (b): without the inerter the ride becomes worse",
                     f"best compromise {noin[0]:.3f} vs {three[0]:.3f} with the inerter (difference {d:+.3f}); "
                     f"'worse' = by at least {DELTA}", verdict(d >= DELTA, d > 0)))
    # 6.3 zeta_low < -0.1 -> Wy_high > 2.6 without the inerter
    r = res["no-inerter"]
    F = r["F"][r["feasible"]]
    sel = F[F[:, 2] < ZETA_B]
    if len(sel):
        wmin, wall = float(sel[:, 1].min()), float(F[:, 1].min())
        rows.append(("6.3", "Fig. 6 (b): when zeta_low < -0.1, Wy_high > 2.6 (the contradiction between low and high "
                     "conicity)", f"{len(sel)} stable Pareto points with zeta_low < -0.1; their least Wy_high {wmin:.3f} "
                     f"(paper scale {SCALE * wmin:.3f}) against {wall:.3f} over the whole front; all points: zeta_low "
                     f"{F[:, 2].min():+.3f} ... {F[:, 2].max():+.3f}; *partly* = the trade-off is there (Wy_high higher by "
                     f"at least {DELTA}) but not the value", verdict(wmin > W_B, wmin - wall >= DELTA)))
    else:
        rows.append(("6.3", "Fig. 6 (b): when zeta_low < -0.1, Wy_high > 2.6",
                     f"no stable Pareto point has zeta_low < -0.1 (least {F[:, 2].min():+.3f})" if len(F) else "no stable point",
                     verdict(False)))
    # 6.4 pure stiffness better than pure damping
    if stiff and damp:
        d = damp[0] - stiff[0]
        rows.append(("6.4", "Fig. 6 (c), (d): pure stiffness rides significantly better than pure damping",
                     f"best compromise {stiff[0]:.3f} (pure stiffness) vs {damp[0]:.3f} (pure damping)", verdict(d >= DELTA, d > 0)))
    elif stiff:
        Gd = res["pure-damping"]["evaluated_G"]
        rows.append(("6.4", "Fig. 6 (c), (d): pure stiffness rides significantly better than pure damping",
                     f"pure stiffness: best compromise {stiff[0]:.3f}; pure damping: none of {len(Gd)} evaluated designs is "
                     f"stable at both conicities (least violation: zeta {np.max(Gd, axis=1).min():+.4f})",
                     verdict(True)))
    # 6.5 (ours) b has no effect in the pure-stiffness case
    rs = res["pure-stiffness"]
    b = rs["X"][rs["feasible"], rs["variables"].index("b")]
    if len(b):
        rows.append(("6.5", "(ours, eq 5) pure stiffness, c -> inf: b has no effect",
                     f"b of the Pareto set spreads over {b.min():.0f}-{b.max():.0f} kg at no cost (the objectives do not depend "
                     "on b; tests/integration/test_optimise.py); its Figure 7 panel in b is arbitrary", "(note)"))
    # 7.1 small k, large b for the best Wy_low (three-parameter)
    for case, name in (("three-parameter", "three parameters"), ("pure-stiffness", "pure stiffness")):
        r = res[case]
        ok = r["feasible"]
        if ok.any():
            i = int(np.argmin(r["F"][ok, 0]))
            v = _values(r, r["X"][ok][i])
            k_small = v["k"] <= BOUNDS["k"][0] + 0.2 * (BOUNDS["k"][1] - BOUNDS["k"][0])
            b_large = v["b"] >= 0.5 * BOUNDS["b"][1]
            extra = " (b has no effect here, see 6.5)" if case == "pure-stiffness" else ""
            rows.append(("7.1", f"Fig. 7: {name}: the best Wy_low needs a small k and a large b",
                         f"least Wy_low {r['F'][ok, 0][i]:.3f} at {_fmt_values(v)}; small k = lowest 20 % of the range, "
                         f"large b = upper half{extra}",
                         verdict(k_small, False) + " (k; b has no effect)" if case == "pure-stiffness"
                         else verdict(k_small and b_large, k_small or b_large)))
    # 7.2 no inerter: c 1000-2000
    r = res["no-inerter"]
    ok = r["feasible"]
    if ok.any():
        c = r["X"][ok, r["variables"].index("c")] / 1e3
        med = float(np.median(c))
        rows.append(("7.2", "Fig. 7: without the inerter the optimal c is 1000-2000 kN*s/m",
                     f"c of the stable Pareto set: median {med:.0f}, 10-90 % {np.percentile(c, 10):.0f}-"
                     f"{np.percentile(c, 90):.0f} kN*s/m", verdict(1000 <= med <= 2000, 1000 <= np.percentile(c, 90) and
                                                                    np.percentile(c, 10) <= 2000)))
    # 7.3 k decreases as Wy_low improves
    r = res["three-parameter"]
    ok = r["feasible"]
    if ok.sum() > 2:
        rho = spearmanr(r["F"][ok, 0], r["X"][ok, 0]).statistic
        rows.append(("7.3", "Fig. 7 (a): as Wy_low improves, k must be reduced",
                     f"Spearman rank correlation of Wy_low and k over the stable Pareto set: {rho:+.2f} (positive: lower "
                     "Wy_low with lower k)", verdict(rho >= 0.5, rho > 0)))
    # 7.4 pure damping: c and b at their lower bounds
    r = res["pure-damping"]
    ok = r["feasible"]
    X = r["X"][ok] if ok.any() else r["X"]
    what = "stable Pareto set" if ok.any() else "least-infeasible set (no stable design)"
    c, b = X[:, r["variables"].index("c")] / 1e3, X[:, r["variables"].index("b")]
    rows.append(("7.4", "Fig. 7 (d): pure damping: the optimal c and b are both at their lower bounds ('set to 0')",
                 f"{what}: c {c.min():.0f}-{c.max():.0f} kN*s/m, b {b.min():.0f}-{b.max():.0f} kg (bounds 100 kN*s/m, 0 kg)",
                 verdict(ok.any() and c.max() <= 200 and b.max() <= 1000, c.max() <= 200 and b.max() <= 1000)))
    head = ["## Claims of section 4.2, point by point\n",
            f"Thresholds: 'about' a value = within {100 * ABOUT:g} %; 'worse'/'better' = best compromise max(Wy_low, "
            f"Wy_high) differs by at least {DELTA}. Verdicts on our W scale (C1 = 10^0.6); *partly* where only the paper "
            "scale (W x 0.83) or only the direction agrees.\n",
            "| # | paper | ours | verdict |", "|---|---|---|---|"]
    return head + [f"| {n} | {claim} | {ours} | {v} |" for n, claim, ours, v in rows]


if __name__ == "__main__":
    run(main)
