"""A time-domain run of a scenario to an HDF5 trace, and its summary: the orchestration between
the model (mbs.integrate.simulate, which returns data into a sink), the writer (results.trace)
and the analyses (analysis.summary).

    from vehicle_mbs.runner import run_to_file
    summary = run_to_file(scenario, "outputs/run.h5", progress=False)

The summary exists for every run, whatever its length and status; see analysis/summary.py.
"""

from __future__ import annotations

import datetime
import json
import shlex
import sys
from importlib import metadata
from pathlib import Path

from .analysis.summary import SIGNALS, summarise
from .layout import build_layout
from .mbs.integrate import Signals, StopRun, simulate
from .results.trace import TraceWriter, read_trace

PACKAGES = ("vehicle_mbs", "exudyn", "numpy", "scipy", "h5py", "h5netcdf", "pint")


def versions() -> dict:
    out = {}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def history_line(argv: list[str] | None = None) -> str:
    """CF `history` entry: UTC time, the command line and the project version."""
    now = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    argv = sys.argv if argv is None else argv
    command = shlex.join([Path(argv[0]).name, *argv[1:]]) if argv else "(python)"
    return f"{now}: {command} (vehicle_mbs {versions()['vehicle_mbs']})"


def trace_attributes(scenario) -> dict:
    """Root attributes of a run's trace (scenario, parameters SI, versions, history)."""
    return {
        "title": scenario.title,
        "history": history_line(),
        "source": "vehicle_mbs time-domain simulation (Exudyn)",
        "scenario_source": scenario.source,
        "scenario_text": scenario.text,
        "parameters_si": json.dumps(scenario.resolved()),
        "package_versions": json.dumps(versions()),
        "seed": scenario.track.seed,
        "irregularity": scenario.track.irregularity,
        "kick_m": scenario.track.kick,
        "contact": scenario.wheel_rail.contact,
        "creep": scenario.wheel_rail.creep,
        "speed_m_per_s": scenario.run.speed,
        "step_s": scenario.run.step,
        "integrator": scenario.run.integrator,
        "stability_index_convention": "zeta = Re(s)/|s|, negative = stable",
    }


def linear_hunting_frequency(scenario) -> float | None:
    """Hunting frequency [Hz] of the eigen model at the run's operating point (the EN 14363
    band-pass centre), or None if the run is not on the eigen model's vehicle or contact (a vehicle
    file, profile contact: the assessment then takes the spectrum peak)."""
    if scenario.wheel_rail.contact != "conicity" or scenario.description is not None:
        return None
    from .linear.assembly import LinearModel
    from .linear.modes import compute_modes

    st = scenario.stability
    modes = compute_modes(LinearModel.from_scenario(scenario), scenario.run.speed, st.max_frequency, st.hunting)
    return None if modes.hunting is None else float(modes.frequency_hz[modes.hunting])


def summarise_run(trace, scenario, status: str) -> dict:
    """analysis.summary.summarise with the scenario's speed, bogie mass and linear hunting frequency."""
    return summarise(trace, scenario.run.speed, bogie_mass(scenario), status, linear_hunting_frequency(scenario))


def bogie_mass(scenario) -> float:
    """Mass [kg] of one bogie (frame, wheelsets, motors): from the parameter set, or for a vehicle file
    the mass of all bodies but the reference body (the car body) shared by the frames (role 'frame')."""
    d = scenario.description
    if d is None:
        p = scenario.vehicle.params
        return p.m_f + 2 * (p.m_w + p.m_m)
    frames = sum(1 for b in d.bodies if b.role == "frame")
    return sum(b.mass for b in d.bodies if b.name != d.reference_body) / max(1, frames)


#: rows written to the trace per block by a 3-D run
BLOCK = 2000


def _multibody_run(scenario, path, attrs, progress):
    """The 3-D vehicle (full physics, conicity contact) over the scenario's run, written to `path`:
    (writer, status, message, result with wall_time and real_time_factor, signal number or None)."""
    from .multibody import signals as signals_3d
    from .multibody.builder import FULL, STROKE_MASS
    from .multibody.crosscheck import build_scenario
    from .multibody.simulate import set_scenario_track, simulate as simulate_3d

    p, wr, run = scenario.vehicle.params, scenario.wheel_rail, scenario.run
    model = build_scenario(scenario, FULL, stroke_mass=STROKE_MASS)
    set_scenario_track(model, scenario, run.duration)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=int(round(run.duration / run.step)), unit="step", delay=2.0, leave=False, desc=f"3-D model, {run.duration:g} s")
    try:
        rec = simulate_3d(model, run.duration, run.step, run.sample_rate, kick=scenario.track.kick, clearance=wr.flange_clearance,
                          integrator=run.integrator, progress=None if bar is None else (lambda k, n: bar.update(k - bar.n)))
    finally:
        if bar is not None:
            bar.close()
    spec, dims = signals_3d.spec(model)
    writer = TraceWriter(path, model.labels, (), spec, {**attrs, "model": "multibody (3-D, full physics)"}, dims=dims, speed=run.speed)
    try:
        with writer:
            for i in range(0, len(rec.time), BLOCK):
                sl = slice(i, i + BLOCK)
                writer.append(rec.time[sl], rec.q[sl], rec.qd[sl], **signals_3d.compute(model, rec, sl, p.h_floor))
            if rec.status != "complete":
                raise StopRun(rec.status, rec.message, rec)  # the writer records the status
    except StopRun:
        pass
    return writer, rec.status, rec.message, rec, rec.signal


def run_to_file(scenario, path, progress: bool = True, excitation_end: float | None = None) -> dict:
    """Simulate `scenario` into the trace `path`; returns the summary (also for stopped runs).

    excitation_end [s]: the track is ideal from then on (the irregular stretch starts the motion,
    the ideal track shows whether it persists), None: irregular all along.

    Keys besides the figures: file (None if nothing was recorded and an existing file was kept),
    status ('complete', 'interrupted', 'diverged'), message, signal (the signal number that
    interrupted the run, or None), stopped_at_s, removed_stale (temporary files of killed runs
    removed), wall_time_s, real_time_factor. Raises results.trace.TraceWriteError if the trace
    cannot be written (full disk); an existing file is then left as it was.
    """
    attrs = {**trace_attributes(scenario), "excitation_end_s": excitation_end}
    if scenario.run.model == "multibody":
        if excitation_end is not None:
            raise ValueError("excitation_end is not available with run.model = 'multibody'")
        writer, status, message, result, signum = _multibody_run(scenario, path, attrs, progress)
    else:
        layout = build_layout(scenario.vehicle.params, scenario.yaw_damper.model)
        spec, dims = Signals.for_layout(layout, scenario.vehicle.params)
        status, message, result, signum = "complete", "", None, None
        writer = TraceWriter(path, layout.dofs, (), spec, attrs, dims=dims, speed=scenario.run.speed)
        try:
            with writer:
                result = simulate(scenario, writer, progress=progress, excitation_end=excitation_end)
        except StopRun as stop:
            status, message, result, signum = stop.status, str(stop), stop.result, stop.signum
    if writer.written is None:
        summary = {"simulated_time_s": 0.0, "distance_m": 0.0, "speed_kmh": scenario.run.speed * 3.6, "partial": True,
                   "not_assessed": {"all": {"reason": "stopped before the first sample; the existing file was kept"}}, "notes": []}
    else:
        summary = summarise_run(read_trace(path, SIGNALS, states=False), scenario, status)
    summary.update({"file": None if writer.written is None else str(path), "status": status, "message": message,
                    "signal": signum, "removed_stale": writer.removed_stale})
    if status != "complete":
        summary["stopped_at_s"] = summary["simulated_time_s"]
    if result is not None:
        summary.update({"wall_time_s": result.wall_time, "real_time_factor": result.real_time_factor})
    return summary
