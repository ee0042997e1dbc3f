"""`vehicle-mbs curving`: quasi-static curving of the 3-D vehicle in a constant curve with cant
(vehicle_mbs.analysis.curving: run-in through a clothoid, mean of the steady state), optionally
swept over speeds (--speeds, at --radius) or radii (--radii, at --speed), with a plot of each sweep.
Exit status 1 if a run did not complete (it diverged: its means are not a steady state)."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import ScenarioError
from ..track.design import DIRECTIONS, MAX_CANT
from ..units import parse_quantity


def add_arguments(parser) -> None:
    parser.add_argument("--radius", required=True, help="curve radius with unit, e.g. '3000 m'")
    parser.add_argument("--cant", required=True, help="cant (rail height difference over 1.5 m) with unit, e.g. '150 mm'")
    parser.add_argument("--speed", default="", help="running speed with unit (default: run.speed)")
    parser.add_argument("--direction", choices=tuple(DIRECTIONS), default="left", help="curve direction (default: %(default)s)")
    parser.add_argument("--speeds", default="", help="speed sweep at --radius: comma-separated speeds with units, e.g. '160 km/h,200 km/h'")
    parser.add_argument("--radii", default="", help="radius sweep at --speed: comma-separated radii with units, e.g. '2000 m,4000 m'")
    parser.add_argument("--plot", default="", help="PNG of the sweeps (default: <output.directory>/curving_<speed|radius>.png if output.plots)")


def _list(text: str, unit: str, key: str, low: float, high: float, allowed: str) -> list[float]:
    values = [parse_quantity(v, unit, key, require_unit=True) for v in text.split(",") if v.strip()]
    if len(values) < 2:
        raise ScenarioError(f"{text!r} is not allowed; allowed: two or more comma-separated values with units", key=key)
    for raw, v in zip(text.split(","), values):
        if not low < v <= high:
            raise ScenarioError(f"{raw.strip()!r} is out of range; allowed: {allowed}", key=key)
    return values


def _options(args, scenario) -> dict:
    radius = parse_quantity(args.radius, "m", "--radius", require_unit=True)
    if not 0.0 < radius < math.inf:
        raise ScenarioError(f"{args.radius!r} is out of range; allowed: a finite radius > 0 m", key="--radius")
    cant = parse_quantity(args.cant, "m", "--cant", require_unit=True)
    if not 0.0 <= cant <= MAX_CANT:
        raise ScenarioError(f"{args.cant!r} is out of range; allowed: 0 ... {MAX_CANT * 1e3:g} mm", key="--cant")
    speed = scenario.run.speed
    if args.speed:
        speed = parse_quantity(args.speed, "m/s", "--speed", require_unit=True)
        if not 0.0 < speed <= 300.0:
            raise ScenarioError(f"{args.speed!r} is out of range; allowed: 0 < speed <= 1080 km/h", key="--speed")
    if args.speeds and args.radii:
        raise ScenarioError(f"{args.radii!r} is not allowed with --speeds; allowed: one sweep per call", key="--radii")
    speeds = _list(args.speeds, "m/s", "--speeds", 0.0, 300.0, "0 < speed <= 1080 km/h") if args.speeds else None
    radii = _list(args.radii, "m", "--radii", 0.0, math.inf, "finite radii > 0 m") if args.radii else None
    return {"radius": radius, "cant": cant, "speed": speed, "direction": DIRECTIONS[args.direction], "speeds": speeds, "radii": radii}


def _plot_path(args, scenario, over: str):
    if args.plot:
        return Path(args.plot)
    return Path(scenario.output.directory) / f"curving_{over}.png" if scenario.output.plots else None


def check(args, scenario) -> None:
    """Options and the plot path, before any computation."""
    from ..io import check_plot

    if scenario.wheel_rail.contact == "profiles":
        from ..contact import geometry_from_scenario

        geometry_from_scenario(scenario)
    opts = _options(args, scenario)
    over = "speed" if opts["speeds"] else "radius" if opts["radii"] else None
    if over and _plot_path(args, scenario, over) is not None:
        check_plot(_plot_path(args, scenario, over), "--plot" if args.plot else "output.directory")


def run(args, scenario) -> dict:
    from tqdm import tqdm

    from ..analysis.curving import curving, sweep
    from ..io import save_figure
    from ..plots.curving import plot_curving_sweep

    o = _options(args, scenario)
    out = {"steady": curving(scenario, o["radius"], o["cant"], o["speed"], o["direction"]).summary()}
    for over, values in (("speed", o["speeds"]), ("radius", o["radii"])):
        if not values:
            continue
        bar = tqdm(total=len(values), unit="run", desc=f"{over} sweep", leave=False)
        results = sweep(scenario, o["radius"], o["cant"], speeds=values if over == "speed" else None,
                        radii=values if over == "radius" else None, direction=o["direction"], speed=o["speed"],
                        progress=lambda r: bar.update())
        bar.close()
        out[f"{over}_sweep"] = [r.summary() for r in results]
        path = _plot_path(args, scenario, over)
        if path is not None:
            out[f"{over}_plot"] = save_figure(plot_curving_sweep(results, over), path)
    runs = [out["steady"]] + out.get("speed_sweep", []) + out.get("radius_sweep", [])
    out["_exit_status"] = 0 if all(r["status"] == "complete" for r in runs) else 1
    return out


def render(r: dict) -> str:
    lines = [_render_one(r["steady"])]
    for over in ("speed", "radius"):
        rows = r.get(f"{over}_sweep")
        if not rows:
            continue
        lines.append(f"{over} sweep: {'V [km/h]':>9s} {'R [m]':>7s} {'I [mm]':>7s} {'a_q [m/s2]':>10s} {'closed form':>11s} "
                     f"{'y1 [mm]':>8s} {'att1 [mrad]':>11s} {'SumY1 [kN]':>10s}")
        for s in rows:
            w = s["wheelsets"][0]
            lines.append(f"             {s['speed_kmh']:9.1f} {s['radius_m']:7.0f} {s['cant_deficiency_mm']:7.1f} "
                         f"{s['carbody_lateral_acceleration_m_s2']:10.4f} {s['carbody_lateral_acceleration_closed_form_m_s2']:11.4f} "
                         f"{w['lateral_shift_mm']:8.3f} {w['angle_of_attack_mrad']:11.3f} {w['sum_Y_kN']:10.2f}")
        if r.get(f"{over}_plot"):
            lines.append(f"  plot {r[f'{over}_plot']}")
    return "\n".join(lines)


def _render_one(s: dict) -> str:
    lines = [f"quasi-static curving at {s['speed_kmh']:.1f} km/h, R = {s['radius_m']:g} m ({s['direction']}), cant {s['cant_mm']:g} mm: "
             f"cant deficiency {s['cant_deficiency_mm']:.1f} mm, balance speed {s['balance_speed_kmh']:.1f} km/h ({s['status']})",
             f"  car body lateral acceleration in the track plane {s['carbody_lateral_acceleration_m_s2']:+.4f} m/s^2 "
             f"(closed form {s['carbody_lateral_acceleration_closed_form_m_s2']:+.4f}; positive outwards)",
             f"  {'wheelset':10s} {'y [mm]':>7s} {'att [mrad]':>10s} {'Q_L [kN]':>8s} {'Q_R [kN]':>8s} {'Y_L [kN]':>8s} {'Y_R [kN]':>8s} "
             f"{'Y/Q L':>6s} {'Y/Q R':>6s} {'SumY [kN]':>9s} {'Fx_L [kN]':>9s} {'Fy_L [kN]':>9s}"]
    for w in s["wheelsets"]:
        lines.append(f"  {w['wheelset']:10s} {w['lateral_shift_mm']:7.3f} {w['angle_of_attack_mrad']:10.3f} {w['Q_kN']['L']:8.2f} "
                     f"{w['Q_kN']['R']:8.2f} {w['Y_kN']['L']:8.2f} {w['Y_kN']['R']:8.2f} {w['Y_over_Q']['L']:6.3f} {w['Y_over_Q']['R']:6.3f} "
                     f"{w['sum_Y_kN']:9.2f} {w['creep_force_longitudinal_kN']['L']:9.2f} {w['creep_force_lateral_kN']['L']:9.2f}")
    d = s["drift_between_window_halves"]
    lines.append(f"  steadiness (change between the averaging window's halves): y {d['lateral_shift_mm']:.3f} mm, "
                 f"attack {d['angle_of_attack_mrad']:.3f} mrad, Y {d['Y_kN']:.2f} kN, a_q {d['carbody_lateral_acceleration_m_s2']:.4f} m/s^2")
    lines += [f"  note: {n}" for n in s["notes"]]
    return "\n".join(lines)
