"""`vehicle-mbs run SCENARIO -o FILE.h5`: time-domain run to an HDF5 trace, with a summary."""

import math
import os
import sys
from pathlib import Path

from ..errors import ScenarioError
from ..io import check_output, check_plot, save_figure

#: Trace suffixes the writer accepts.
TRACE_SUFFIXES = (".h5", ".nc")
#: Signals recorded besides q and qdot of every DOF (accelerations, creep forces, damper strokes and
#: forces, track inputs): an upper bound for the presets' vehicles, for the memory estimate.
DERIVED_SIGNALS = 32


def add_arguments(parser):
    parser.add_argument("-o", "--output", metavar="FILE.h5", help="trace file (default: OUTPUT_DIR/<scenario name>.h5)")
    parser.add_argument("--plot", metavar="PATH", help="plot of the main signals (default: next to the trace, .png; 'none' to skip)")


def memory_limit() -> float:
    """Largest recorded trace a run may ask for [bytes]: half of this machine's memory."""
    try:
        return 0.5 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 8e9


def check_time_domain(scenario) -> None:
    """What a time-domain run needs, checked before any computation: the run length against memory
    (the trace of duration x sample_rate samples of 8-byte signals is read back whole for the
    summary and plot), the track (a file parsed and its coverage; a spectrum realised) and, with
    contact = 'profiles', the profiles."""
    from ..layout import build_layout
    from ..track import from_scenario

    run = scenario.run
    layout = build_layout(scenario.vehicle.params, scenario.yaw_damper.model)
    signals = 2 * layout.n + DERIVED_SIGNALS
    size = 8.0 * signals * (run.duration * run.sample_rate + 1)
    if not math.isfinite(size) or size > memory_limit():
        raise ScenarioError(f"{run.duration:g} s at {run.sample_rate:g} Hz records about {size:.2g} bytes ({signals} signals), "
                            f"more than {memory_limit():.2g} bytes (half this machine's memory); allowed: a shorter run or a "
                            f"lower run.sample_rate", scenario.source, "run.duration")
    steps = run.duration / run.step
    if steps > 1e9:
        raise ScenarioError(f"{run.duration:g} s in steps of {run.step:g} s is {steps:.2g} steps; allowed: at most 1e9 steps",
                            scenario.source, "run.duration")
    from_scenario(scenario)
    if scenario.wheel_rail.contact == "profiles":
        from ..contact import geometry_from_scenario

        geometry_from_scenario(scenario)
    from .info import excitation

    if excitation(scenario) == "none":
        print("vehicle-mbs: note: no excitation (track.irregularity = 'none', track.kick = 0): the vehicle stays at rest",
              file=sys.stderr)


def check(args, scenario):
    name = Path(scenario.source).stem if scenario.source.endswith(".toml") else scenario.vehicle.name
    key = "--output" if args.output else "output.directory"
    args.output = Path(args.output) if args.output else Path(scenario.output.directory) / f"{name}.h5"
    check_output(args.output, key, TRACE_SUFFIXES)
    if args.plot is None and scenario.output.plots:
        args.plot = str(args.output.with_suffix(".png"))
    elif args.plot == "none":
        args.plot = None
    if args.plot:
        check_plot(args.plot)
    check_time_domain(scenario)


def run(args, scenario) -> dict:
    from ..plots.trace import plot_run
    from ..results.trace import TraceWriteError, read_trace
    from ..runner import run_to_file
    from ..signals import exit_status

    try:
        summary = run_to_file(scenario, args.output, progress=not args.no_progress)
    except TraceWriteError as exc:
        return {"status": "failed", "message": str(exc), "file": None, "_exit_status": 1}
    if summary["status"] != "complete":
        summary["_exit_status"] = exit_status(summary["signal"]) if summary["signal"] else 1
    if args.plot and summary["file"]:
        try:
            summary["plot"] = save_figure(plot_run(read_trace(args.output)), args.plot)
        except OSError as exc:  # a full disk after the trace: the trace stays, the plot is said missing
            summary["plot"] = f"not written: {exc.strerror or exc}"
            summary.setdefault("_exit_status", 1)
    return summary


def _figure(s: dict, name: str, text: str) -> str:
    """`text`, or why the figure was not assessed; marked partial on a stopped run."""
    if name in s.get("not_assessed", {}):
        return "not assessed: " + s["not_assessed"][name]["reason"]
    return text + (" (partial: before the stop)" if s.get("partial") else "")


def render(s: dict) -> str:
    lines = [f"run {s['status']}{': ' + s['message'] if s['message'] else ''}"]
    if s["status"] == "failed":
        return lines[0]
    if s["file"] is None:
        return "\n".join(lines + ["  trace           none written: " + s["not_assessed"]["all"]["reason"]])
    lines.append(f"  trace           {s['file']}  ({s['simulated_time_s']:.2f} s, {s['distance_m']:.0f} m simulated at "
                 f"{s['speed_kmh']:.0f} km/h)")
    for name in s.get("removed_stale", []):
        lines.append(f"  note            removed {name}, the temporary trace of a killed run")
    if "real_time_factor" in s:
        lines.append(f"  wall time       {s['wall_time_s']:.2f} s ({s['real_time_factor']:.1f} x faster than real time)")
    if "carbody_acc_max_m_per_s2" in s:
        lines.append("  Sperling W      " + _figure(s, "sperling", f"front {s.get('sperling_front', 0):.2f}, rear {s.get('sperling_rear', 0):.2f} "
                                                             "(lateral, time domain)"))
    if "en14363" in s.get("not_assessed", {}):
        lines.append("  EN 14363 frame  " + _figure(s, "en14363", ""))
    for f in s.get("bogie_frame_stability", []):
        verdict = "FLAGGED" if f["flagged"] else ("not exceeded before the stop (partial record)" if s["partial"] else "ok")
        lines.append(f"  bogie {f['bogie']} frame   rms {f['max_rms_m_per_s2']:.2f} m/s^2 at {f['f0_hz']:.1f} +- 2 Hz "
                     f"(EN 14363 limit {f['rms_limit_m_per_s2']:.2f}); {verdict}")
    if "hunting" in s or "hunting" in s.get("not_assessed", {}):
        h = s.get("hunting")
        if h is None:
            state = "not assessed: " + s["not_assessed"]["hunting"]["reason"]
        elif h["limit_cycle"]:
            state = f"limit cycle {h['limit_cycle_amplitude_m'] * 1e3:.2f} mm at {h['frequency_hz']:.2f} Hz"
        elif h["growth_rate_per_s"] > 0 and s["status"] == "diverged":
            state = f"growing oscillation at {h['frequency_hz']:.2f} Hz (sigma {h['growth_rate_per_s']:+.2f} 1/s)"
        else:
            state = "no limit cycle" + (" (partial record)" if s["partial"] else "")
        lines.append(f"  hunting         {state}; max wheelset lateral {s['wheelset_y_max_m'] * 1e3:.2f} mm")
    lines += render_acceptance(s)
    for note in s.get("notes", []):
        lines.append(f"  note            {note}")
    if "plot" in s:
        lines.append(f"  plot            {s['plot']}")
    return "\n".join(lines)


#: Acceptance figures of a 3-D run in the order printed, with their row titles.
ACCEPTANCE_ROWS = (("y_over_q", "Y/Q (2 m)"), ("sum_y", "SumY (2 m)"), ("wheel_unloading", "dQ/Q"), ("section_values", "section values"),
                   ("stability", "stability"), ("ride_nmv", "N_MV"))


def _largest(values: dict) -> tuple[str, float]:
    label = max(values, key=lambda k: abs(values[k]) if values[k] == values[k] else -1.0)
    return label, values[label]


def render_acceptance(s: dict) -> list[str]:
    """Lines of the acceptance figures (analysis.acceptance_run) with their limits and PASS /
    EXCEEDED, or why a figure was not assessed; nothing for a run without them."""
    acc, missing = s.get("acceptance"), s.get("not_assessed", {})
    if acc is None:
        return []
    lines = []
    for name, title in ACCEPTANCE_ROWS:
        head = f"  {title:<16}"
        if name in missing:
            lines.append(head + "not assessed: " + missing[name]["reason"])
            continue
        f = acc.get(name)
        if f is None:
            continue
        if name == "y_over_q":
            w, v = _largest(f["values"])
            par = f["parameters"]
            text = (f"max {v:.3f} ({w}) vs Nadal {f['limit']:.3f} = (tan g - mu)/(1 + mu tan g), g {par['flange_angle_deg']:.1f} deg, "
                    f"mu {par['friction']:.2f}; {f['verdict']}")
        elif name == "sum_y":
            a, v = _largest(f["values"])
            text = (f"max {v / 1e3:.2f} kN (axle {a}) vs {f['limit_N'][a] / 1e3:.2f} kN = {f['parameters']['alpha']:g} (10 kN + 2 Q0/3); "
                    f"{f['verdict']}")
        elif name == "wheel_unloading":
            w, v = _largest(f["values"])
            text = f"max {v:.3f} ({w}) vs {f['limit']:g} (twist-test limit); {f['verdict']}"
        elif name == "section_values":
            parts = []
            for q in ("Y", "Q", "SumY"):
                k, qs = _largest(f[q]["quasi_static"])
                lo, hi = f[q]["lower"][k], f[q]["upper"][k]
                parts.append(f"{q} {qs / 1e3:.1f} kN ({k}; 0.15/99.85 %: {lo / 1e3:.1f}/{hi / 1e3:.1f})")
            text = "quasi-static " + ", ".join(parts)
        elif name == "stability":
            w, v = _largest(f["values"])
            text = (f"max rms {v:.2f} m/s^2 ({w}) at {f['parameters']['f0_hz'][w]:.1f} +- 2 Hz vs {f['limit']:.2f} = (12 - m_b/5)/2; "
                    f"{f['verdict']}")
        else:
            pts = f["points"]
            text = ", ".join(f"{k} {r['n_mv']:.2f} ({r['class']})" for k, r in pts.items())
            blocks = next(iter(pts.values()))["n_blocks"]
            text += f" from {blocks} block{'s' if blocks != 1 else ''} of 5 s (EN 12299 asks 60); Sperling above"
        lines.append(head + text)
    return lines
