"""Time integration of the lateral Exudyn model on real profiles (wheel_rail.contact = 'profiles';
runs with conicity contact are the 3-D vehicle's, vehicle_mbs.multibody.simulate): track input,
solver settings, recording, stop conditions.

The solver owns the time loop. A pre-step user function records the state every `stride` steps
into a block buffer that is flushed to a sink (the HDF5 trace writer, or memory) a block at a
time, so memory stays flat on long runs; it also stops the run (returning False to Exudyn) on
Ctrl-C, SIGTERM or divergence: a NaN, or a wheelset further than DERAILMENT_FACTOR times
`wheel_rail.flange_clearance` from the track centre line (flange contact itself is modelled).

Units: SI (s, m, rad, N); `run.step` [s], `run.sample_rate` [Hz].
"""

from __future__ import annotations

import math
import signal
import time as _time
from dataclasses import dataclass

import exudyn as exu
import numpy as np

from ..integrators import INTEGRATORS
from ..layout import all_yaw_dampers
from ..track.feed import TrackFeed, track_feed
from .builder import MBSModel, build_model
from .elements import YawDamperLimits

#: Mass [kg] given to each Maxwell stroke in time integration. With a massless stroke Exudyn cannot
#: compute initial accelerations and starts from zero ones (first-order start); 1e-4 kg moves the
#: eigenvalues below 50 Hz by at most 1.02e-8 relative (measured; tests/integration/test_time_domain.py)
#: and restores second-order accuracy.
STROKE_MASS = 1e-4
#: scenario run.integrator -> Exudyn solver type.
SOLVERS = {name: getattr(exu.DynamicSolverType, member) for name, member in INTEGRATORS.items()}
#: Spectral radius at infinity of generalized-alpha: damps the stiff stroke mode, leaves the
#: hunting band practically untouched (see validation/step_convergence.md).
SPECTRAL_RADIUS = 0.9
BLOCK_ROWS = 2000
#: A run has diverged when a wheelset is more than this many flange clearances from the track
#: centre line (flange contact itself is modelled).
DERAILMENT_FACTOR = 2.0


class StopRun(Exception):
    """Raised after the solver was stopped: `status` is 'interrupted' or 'diverged'; `result` the
    RunResult of the part that was computed; `signum` the signal that interrupted it (SIGINT,
    SIGTERM) or None."""

    def __init__(self, status: str, message: str, result=None, signum: int | None = None):
        super().__init__(message)
        self.status = status
        self.result = result
        self.signum = signum


def solver_settings(scenario, duration: float) -> exu.SimulationSettings:
    """Exudyn settings for a fixed-step implicit run of `duration` [s] with the scenario's step."""
    run = scenario.run
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.numberOfSteps = int(round(duration / run.step))
    ti.endTime = ti.numberOfSteps * run.step
    ti.verboseMode = 0
    ti.newton.useModifiedNewton = True  # the model is linear: the Jacobian never changes
    ti.generalizedAlpha.spectralRadius = SPECTRAL_RADIUS
    ti.generalizedAlpha.computeInitialAccelerations = True
    s.solution.file.write = False  # outputs are recorded by the pre-step function
    s.solution.sensors.active = False
    s.show.statistics = False
    s.show.computationTime = False
    return s


class MemorySink:
    """Collects appended blocks in memory (short runs, searches, tests)."""

    def __init__(self):
        self.blocks: list[dict] = []

    def append(self, t, q, qdot, **signals):
        self.blocks.append({"time": t, "q": q, "qdot": qdot, **signals})

    def arrays(self) -> dict:
        if not self.blocks:
            return {}
        return {k: np.concatenate([b[k] for b in self.blocks]) for k in self.blocks[0]}


class Signals:
    """Derived outputs from sampled q, qdot, qddot (rows = samples) in layout order, SI units.

    carbody_acc_front/rear: lateral acceleration of the car body floor (height h_floor) above the
    front/rear bogie centre (x = +-L_c) [m/s^2]; frame_acc: lateral acceleration of each frame's
    centre of gravity [m/s^2]; wheelset_y_rel: wheelset lateral displacement relative to the track
    [m]; creep_force_y [N], creep_moment_z [N*m]: the wheel-rail force and moment on each wheelset
    (creep forces; with profile contact also the normal forces and the flange); yaw_damper_stroke:
    frame point minus car body point, longitudinal [m]; yaw_damper_force: tension-positive force
    [N]; the track input at the leading wheelset [m].
    """

    SPEC = {
        "carbody_acc_front": ((), "m/s^2", "car body floor lateral acceleration above the front bogie centre"),
        "carbody_acc_rear": ((), "m/s^2", "car body floor lateral acceleration above the rear bogie centre"),
        "frame_acc": (("bogie",), "m/s^2", "bogie frame lateral acceleration at its centre of gravity"),
        "wheelset_y_rel": (("wheelset",), "m", "wheelset lateral displacement relative to the track centre line"),
        "creep_force_y": (("wheelset",), "N", "lateral wheel-rail force on the wheelset (creep; with profile contact also the "
                                                 "normal forces' lateral parts and the flange)"),
        "creep_moment_z": (("wheelset",), "N*m", "yaw moment of the wheel-rail forces on the wheelset"),
        "yaw_damper_stroke": (("yawdamper",), "m", "yaw damper stroke, frame point minus car body point (longitudinal)"),
        "yaw_damper_force": (("yawdamper",), "N", "yaw damper force, tension positive"),
        "track_alignment": ((), "m", "lateral alignment of the track at the leading wheelset"),
        "track_cross_level": ((), "m", "cross level of the track at the leading wheelset"),
        "track_gauge": ((), "m", "gauge deviation of the track at the leading wheelset"),
    }

    def __init__(self, model: MBSModel, scenario, track: TrackFeed):
        self.model, self.scenario, self.track = model, scenario, track
        self.p = scenario.vehicle.params
        self.ix = {label: k for k, label in enumerate(model.layout.dofs)}
        self.wheelsets, self.bogies, self.dampers, self.has_carbody = _present(model.layout, self.p)

    @classmethod
    def for_layout(cls, layout, params) -> tuple[dict, dict]:
        """The signals recorded for `layout` ({name: (dims, units, long_name)}) and the labels of
        their extra dimensions ({dim: labels})."""
        wheelsets, bogies, dampers, has_carbody = _present(layout, params)
        dims = {"bogie": bogies, "wheelset": wheelsets, "yawdamper": [d.label for d in dampers]}
        spec = {k: v for k, v in cls.SPEC.items() if all(dims[d] for d in v[0]) and (has_carbody or "carbody" not in k)}
        return spec, {k: v for k, v in dims.items() if v}

    def compute(self, t, q, qd, qdd) -> dict:
        p, ix = self.p, self.ix
        out = {}
        if self.has_carbody:
            for name, x in (("carbody_acc_front", p.L_c), ("carbody_acc_rear", -p.L_c)):
                out[name] = qdd[:, ix["carbody.y"]] + x * qdd[:, ix["carbody.psi"]] - (p.h_floor - p.h_c) * qdd[:, ix["carbody.phi"]]
        if self.bogies:
            out["frame_acc"] = np.stack([qdd[:, ix[f"frame{i}.y"]] for i in self.bogies], axis=1)
        if self.wheelsets:
            alignment, rate = self.track.inputs(t)
            rel, fy, mz = [], [], []
            for j in self.wheelsets:
                y_t, r_t = alignment[j - 1], rate[j - 1]
                law = self.model.contacts[j]
                y, psi = q[:, ix[f"wheelset{j}.y"]], q[:, ix[f"wheelset{j}.psi"]]
                F, M = law.forces_array(y - y_t, psi, qd[:, ix[f"wheelset{j}.y"]] - r_t, qd[:, ix[f"wheelset{j}.psi"]])
                rel.append(y - y_t)
                fy.append(F)
                mz.append(M)
            out["wheelset_y_rel"], out["creep_force_y"], out["creep_moment_z"] = (np.stack(a, axis=1) for a in (rel, fy, mz))
        if self.dampers:
            out["yaw_damper_stroke"], out["yaw_damper_force"] = self._yaw_dampers(q, qd, qdd)
        for which, values in self.track.lead(t).items():
            out[f"track_{which}"] = values
        return out

    def _yaw_dampers(self, q, qd, qdd):
        p, yd = self.p, self.scenario.yaw_damper
        ix = self.ix
        zero = np.zeros(len(q))

        def psi(label, arr):
            return arr[:, ix[label]] if label in ix else zero

        limits = YawDamperLimits.from_scenario(yd)
        strokes, forces = [], []
        for slot in self.dampers:
            s, f = slot.side * p.l_cx, f"frame{slot.bogie}.psi"
            stroke = -s * (psi(f, q) - psi("carbody.psi", q))
            if yd.model in ("three-parameter", "no-inerter"):
                force = yd.k_series * (q[:, ix[slot.label + ".x"]] + s * psi("carbody.psi", q))
            elif yd.model == "pure-stiffness":
                force = yd.k_series * stroke
            else:  # pure damping: damper (with its blow-off and end stop, if set) and inerter on the stroke
                rate = -s * (psi(f, qd) - psi("carbody.psi", qd))
                force = yd.b * (-s * (psi(f, qdd) - psi("carbody.psi", qdd)))
                if limits.active:
                    force = force + np.vectorize(limits.damping_force)(yd.c, rate) + np.vectorize(limits.stop_force)(stroke)
                else:
                    force = force + yd.c * rate
            strokes.append(stroke)
            forces.append(force)
        return np.stack(strokes, axis=1), np.stack(forces, axis=1)


def _present(layout, params):
    """Moving wheelsets, frames, the yaw dampers acting on a moving frame (with or without a
    virtual-mass DOF), and whether the car body moves."""
    wheelsets = [j for j in (1, 2, 3, 4) if f"wheelset{j}.y" in layout.dofs]
    bogies = [i for i in (1, 2) if f"frame{i}.y" in layout.dofs]
    dampers = [d for d in all_yaw_dampers(params) if f"frame{d.bogie}.psi" in layout.dofs]
    return wheelsets, bogies, dampers, "carbody.y" in layout.dofs


@dataclass
class RunResult:
    """Outcome of one run: status ('complete', 'interrupted', 'diverged'), message, simulated time
    [s], steps, wall time [s] and real-time factor [-] (simulated / wall)."""

    status: str
    message: str
    simulated_time: float
    steps: int
    wall_time: float
    build_time: float

    @property
    def real_time_factor(self) -> float:
        return self.simulated_time / self.wall_time if self.wall_time > 0 else math.inf


def simulate(scenario, sink, duration: float | None = None, progress: bool = True, excitation_end: float | None = None) -> RunResult:
    """Integrate `scenario` for `duration` [s] (default run.duration), appending samples to `sink`.

    excitation_end [s]: if given, the track is perfect from then on (a transient excitation).
    Raises StopRun after recording what was computed if the run is interrupted or diverges.
    """
    run = scenario.run
    duration = run.duration if duration is None else duration
    dt = run.step
    stride = max(1, int(round(1.0 / (run.sample_rate * dt))))
    track = track_feed(scenario, duration)
    if excitation_end is not None:
        track.end_at(excitation_end)

    from .nonlinear_contact import nonlinear_contact

    model = build_model(scenario, stroke_mass=STROKE_MASS, contact=lambda sc, j: nonlinear_contact(sc, j, feed=track))
    mbs = model.mbs
    if scenario.track.kick and "wheelset1.y" in model.coordinates:
        node = model.nodes["wheelset1"]
        q0 = list(mbs.GetNodeParameter(node, "initialCoordinates"))
        q0[0] = scenario.track.kick
        mbs.SetNodeParameter(node, "initialCoordinates", q0)
    settings = solver_settings(scenario, duration)
    n_steps = settings.timeIntegration.numberOfSteps
    order = np.array(model.order)
    n = model.layout.n
    wheel_cols = [model.layout.dofs.index(f"wheelset{j}.y") for j in (1, 2, 3, 4) if f"wheelset{j}.y" in model.layout.dofs]
    # flange contact is modelled (flange spring, nonlinear_contact.py): only a wheelset beyond
    # DERAILMENT_FACTOR x the clearance (a derailment-like excursion) counts as diverged
    clearance = DERAILMENT_FACTOR * scenario.wheel_rail.flange_clearance
    signals = Signals(model, scenario, track)
    buf_t = np.empty(BLOCK_ROWS)
    buf = np.empty((3, BLOCK_ROWS, n))
    state = {"rows": 0, "step": 0, "stop": None, "error": None, "signum": None}

    def flush():
        r = state["rows"]
        if r:
            t = buf_t[:r].copy()
            q, qd, qdd = (buf[i, :r].copy() for i in range(3))
            sink.append(t, q, qd, **signals.compute(t, q, qd, qdd))
            state["rows"] = 0

    bar = _progress(n_steps, duration) if progress else None

    def pre_step(mbs, t):
        try:
            return record(mbs, t)
        except Exception as exc:  # noqa: BLE001 -- e.g. a full disk in the sink: stop, raise after the solve
            state["error"] = exc
            return False

    def record(mbs, t):
        # Exudyn passes the end time of the coming step; the coordinates are still those of its start
        t = t - dt
        k = state["step"]
        state["step"] = k + 1
        if state["stop"] is not None:
            return False
        if k % stride:
            return True
        sd = mbs.systemData
        q = np.asarray(sd.GetODE2Coordinates())[order[:n]]
        if not np.all(np.isfinite(q)):
            state["stop"] = ("diverged", f"non-finite state at t = {t:.3f} s")
            return False
        y_t = np.array([track.wheel(j, t)[0] for j in range(len(wheel_cols))])
        rel = np.abs(q[wheel_cols] - y_t)
        if rel.size and rel.max() > clearance:
            state["stop"] = ("diverged", f"wheelset beyond the flange clearance ({clearance * 1e3:.1f} mm) at t = {t:.3f} s: "
                                         f"lateral {rel.max() * 1e3:.1f} mm relative to the track")
        r = state["rows"]
        buf_t[r] = t
        buf[0, r] = q
        buf[1, r] = np.asarray(sd.GetODE2Coordinates_t())[order[:n]]
        buf[2, r] = np.asarray(sd.GetODE2Coordinates_tt())[order[:n]]
        state["rows"] = r + 1
        if state["rows"] == BLOCK_ROWS:
            flush()
        if bar is not None and k % (stride * 50) == 0:
            bar.update(k - bar.n)
        return state["stop"] is None

    mbs.SetPreStepUserFunction(pre_step)
    mbs.Assemble()

    def on_signal(signum, frame):
        state["signum"] = signum
        state["stop"] = ("interrupted", "interrupted by the user (Ctrl-C)" if signum == signal.SIGINT
                         else f"terminated by signal {signal.Signals(signum).name}")

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)} if _main_thread() else {}
    start = _time.perf_counter()
    # Exudyn warns on the console about memory allocated by Python user functions; a failed solve
    # is detected from the return value and reported as 'diverged'
    printing = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        ok = mbs.SolveDynamic(settings, solverType=SOLVERS[run.integrator])
    finally:
        exu.config.printToConsole = printing
        for signum, handler in old.items():
            signal.signal(signum, handler)
        wall = _time.perf_counter() - start
        if bar is not None:
            bar.close()
    if state["error"] is not None:
        raise state["error"]
    flush()
    simulated = min(state["step"], n_steps) * dt
    if state["stop"] is not None:
        status, message = state["stop"]
    elif not ok:
        status, message = "diverged", f"the solver failed at t = {mbs.systemData.GetTime():.3f} s"
    else:
        return RunResult("complete", "", simulated, int(n_steps), wall, model.build_time)
    raise StopRun(status, message, RunResult(status, message, simulated, min(state["step"], int(n_steps)), wall, model.build_time),
                  signum=state["signum"])


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _progress(n_steps: int, duration: float):
    """A progress bar over steps that appears only if the run takes more than 2 s."""
    from tqdm import tqdm

    return tqdm(total=n_steps, unit="step", delay=2.0, leave=False, desc=f"simulating {duration:g} s")
