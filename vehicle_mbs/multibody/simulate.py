"""Time integration of the 3-D vehicle: track input, solver settings, recording, stop conditions.

- Track input: the scenario's irregularity (vehicle_mbs.track) sampled every TRACK_STEP along the
  track distance s [m] (s = 0 at the leading wheelset's start position), faded in over the first
  V * FADE_IN metres by a raised-cosine ramp (as in the lateral model), read by every wheelset at
  its own distance (absolute coordinates: no delays to compute). Alignment with its slope (the
  rails' heading), vertical level, cross level and gauge deviation; with rigid normal contact the
  vertical components are not felt (the constraints hold the wheelsets on the design track).
- Solver: Exudyn's implicit generalized-alpha (spectral radius `spectral_radius`, 1.0 when decay
  rates are read) or TrapezoidalIndex2, fixed step (Exudyn reduces it only after a failed Newton),
  modified Newton; a Maxwell stroke gets builder.STROKE_MASS so that initial accelerations are consistent.
- Recording: a pre-step function copies all coordinates, rates and accelerations at every sample
  time (every `stride` steps; by time, so that a step the solver repeats with a reduced size is
  recorded once), with the per-wheel outputs of the contact law at that state (wheel load Q, lateral force Y,
  creepages, position relative to the track), which the divergence check reads too.
- Stop: a non-finite state or a wheelset further than `clearance` [m] from the track centre line
  ('diverged'); Ctrl-C or SIGTERM ('interrupted', the signal number kept).
SI units (s, m, rad, N).
"""

from __future__ import annotations

import math
import signal
import threading
import time as _time
from dataclasses import dataclass

import exudyn as exu
import numpy as np

from ..integrators import INTEGRATORS

#: Track sampling step along the distance [m]
TRACK_STEP = 0.05
#: The irregularity fades in along the first FADE_IN seconds of running [s]
FADE_IN = 1.0
SOLVERS = {name: getattr(exu.DynamicSolverType, member) for name, member in INTEGRATORS.items()}


@dataclass
class Record:
    """A 3-D run: time [s] (samples), q, qd, qdd (samples x coordinates, labels `labels`), per wheel
    (samples x wheelsets x 2, L then R) wheel load Q [N], lateral force Y [N] (on the wheelset, track
    frame), creepages xi, eta [-]; wheelset lateral position relative to the track [m]
    (samples x wheelsets); status ('complete', 'diverged', 'interrupted'), message, wall time [s]."""

    time: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    labels: list
    wheel_load: np.ndarray
    wheel_lateral_force: np.ndarray
    creepage_longitudinal: np.ndarray
    creepage_lateral: np.ndarray
    wheelset_y_rel: np.ndarray
    status: str
    message: str
    wall_time: float
    signal: int | None = None

    def series(self, label: str) -> np.ndarray:
        return self.q[:, self.labels.index(label)]

    @property
    def real_time_factor(self) -> float:
        return (self.time[-1] - self.time[0]) / self.wall_time if self.wall_time > 0 and len(self.time) > 1 else math.inf


def track_table(irregularity, speed: float, start: float, end: float):
    """(table (5, n), s0, ds): the irregularity sampled every TRACK_STEP over [start, end] [m] (clipped to
    where a non-periodic irregularity is defined; the kernel reads zero outside), rows alignment,
    alignment slope [m/m], vertical level, cross level, gauge [m], faded in over s = 0 .. speed * FADE_IN."""
    if irregularity is not None and not irregularity.periodic:
        start, end = max(start, float(irregularity.x[0])), min(end, float(irregularity.x[-1]))
    s = start + TRACK_STEP * np.arange(int(math.floor((end - start) / TRACK_STEP)) + 1)
    table = np.zeros((5, s.size))
    if irregularity is None:
        return table, float(s[0]), TRACK_STEP
    names = ("alignment", "vertical", "cross_level", "gauge")
    values = irregularity.at(s, names)
    slope = irregularity.rate(s, 1.0, ("alignment",))["alignment"]
    L = speed * FADE_IN
    u = np.clip(s / L, 0.0, 1.0)
    w = 0.5 - 0.5 * np.cos(np.pi * u)
    dw = np.where((s > 0) & (s < L), 0.5 * np.pi / L * np.sin(np.pi * u), 0.0)
    table[0] = values["alignment"] * w
    table[1] = slope * w + values["alignment"] * dw
    table[2] = values["vertical"] * w
    table[3] = values["cross_level"] * w
    table[4] = values["gauge"] * w
    return table, float(s[0]), TRACK_STEP


def set_scenario_track(model, scenario, duration: float) -> None:
    """Give `model` the track input of `scenario`'s [track] section for a run of `duration` [s]."""
    from ..track import from_scenario

    if scenario.track.irregularity == "none":
        return
    irr = from_scenario(scenario)
    lead = leading_wheelset(model)
    bodies = {b.name: b for b in model.description.bodies}
    spread = bodies[lead].cg[0] - min(bodies[w.body].cg[0] for w in model.description.wheelsets)
    table, s0, ds = track_table(irr, model.speed, -spread - 10.0, model.speed * duration + 10.0)
    model.contact.set_track(table, s0, ds, bodies[lead].cg[0])


def settings(duration: float, step: float, spectral_radius: float = 0.9, relative_tolerance: float = 1e-6) -> exu.SimulationSettings:
    """Fixed-step implicit settings; Newton relative tolerance 1e-6 (1e-8 gives the same kicked-run
    eigenvalue to the digits of validation/multibody_time_domain.md, at 10 % more cost)."""
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.numberOfSteps = max(1, int(round(duration / step)))
    ti.endTime = ti.numberOfSteps * step
    ti.verboseMode = 0
    ti.newton.useModifiedNewton = True
    ti.newton.relativeTolerance = relative_tolerance
    ti.generalizedAlpha.spectralRadius = spectral_radius
    ti.generalizedAlpha.computeInitialAccelerations = True
    s.solution.file.write = False
    s.solution.sensors.active = False
    s.show.statistics = False
    s.show.computationTime = False
    return s


def simulate(model, duration: float, step: float = 1e-3, sample_rate: float = 200.0, kick: float = 0.0, clearance: float = 0.016,
             integrator: str = "generalized-alpha", spectral_radius: float = 0.9, progress=None,
             relative_tolerance: float = 1e-6) -> Record:
    """Integrate `model` (a builder.Vehicle3D in equilibrium) over `duration` [s] at `step` [s].

    kick [m]: initial lateral displacement of the leading wheelset (with the roll that keeps both
    wheels' contact, lambda kick / l0, so that the wheel loads start unchanged); clearance [m]: a wheelset further
    than this from the track centre line stops the run as diverged; progress(k, n): called every
    few hundred steps; relative_tolerance [-]: Newton's (`settings`).
    """
    mbs = model.mbs
    q0 = np.asarray(mbs.systemData.GetODE2Coordinates(exu.ConfigurationType.Initial))
    lead = leading_wheelset(model)
    if kick and lead is not None:
        q0 = q0.copy()
        q0[model.index[f"{lead}.y"]] += kick
        w = next(w for w in model.description.wheelsets if w.body == lead)
        if model.contact is not None and model.physics.normal == "elastic":
            q0[model.index[f"{lead}.phi"]] += model.contact.conicity * kick / w.l0
        mbs.systemData.SetODE2Coordinates(q0.tolist(), exu.ConfigurationType.Initial)
    s = settings(duration, step, spectral_radius, relative_tolerance)
    n_steps = int(s.timeIntegration.numberOfSteps)
    stride = max(1, int(round(1.0 / (sample_rate * step))))
    n = len(model.labels)
    rows = int(n_steps) // stride + 2
    T, Q, QD, QDD = np.empty(rows), np.empty((rows, n)), np.empty((rows, n)), np.empty((rows, n))
    n_ws = len(model.description.wheelsets)
    load, lateral, xi, eta = (np.zeros((rows, n_ws, 2)) for _ in range(4))
    y_rel = np.zeros((rows, n_ws))
    contact = model.contact
    cols = model.state.get("contact_columns")
    period = stride * step
    state = {"row": 0, "stop": None}

    def pre_step(mbs_, t):
        # Called with the step's end time t while the state is still the one at its start, t - h: that
        # state is recorded when it reaches the next sample time (row r at r * period). A step the solver
        # repeats with a reduced h (adaptive step after a failed Newton) is not recorded twice.
        if state["stop"] is not None:
            return False
        t = t - mbs_.sys["dynamicSolver"].it.currentStepSize
        r = state["row"]
        if t < (r - 1e-6) * period:
            return True
        sd = mbs_.systemData
        q = np.asarray(sd.GetODE2Coordinates())
        if not np.all(np.isfinite(q)):
            state["stop"] = ("diverged", f"non-finite state at t = {t:.3f} s")
            return False
        T[r], Q[r], QD[r], QDD[r] = t, q, sd.GetODE2Coordinates_t(), sd.GetODE2Coordinates_tt()
        state["row"] = r + 1
        if contact is not None and n_ws:
            out = contact.evaluate(t, q[cols], QD[r][cols])
            load[r], lateral[r], xi[r], eta[r], y_rel[r] = out["Qz"], out["Y"], out["xi"], out["eta"], out["y_rel"]
            if np.abs(y_rel[r]).max() > clearance:
                state["stop"] = ("diverged", f"wheelset beyond {clearance * 1e3:.1f} mm from the track centre line at t = {t:.3f} s")
        if progress is not None and r % max(1, 500 // stride) == 0:
            progress(int(round(t / step)), n_steps)
        return state["stop"] is None

    mbs.SetPreStepUserFunction(pre_step)

    def on_signal(signum, frame):
        state["stop"] = ("interrupted", f"interrupted by {signal.Signals(signum).name}")
        state["signal"] = signum

    main = threading.current_thread() is threading.main_thread()
    old = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)} if main else {}
    printing = exu.config.printToConsole
    exu.config.printToConsole = False
    start = _time.perf_counter()
    try:
        try:
            ok = mbs.SolveDynamic(s, solverType=SOLVERS[integrator])
        except exu.SolverError:
            ok = False
    finally:
        wall = _time.perf_counter() - start
        exu.config.printToConsole = printing
        for sig, handler in old.items():
            signal.signal(sig, handler)
        mbs.SetPreStepUserFunction(0)
    status, message = ("complete", "") if state["stop"] is None else state["stop"]
    if ok is False and state["stop"] is None:
        status, message = "diverged", f"the solver failed at t = {mbs.systemData.GetTime():.3f} s"
    r = state["row"]
    return Record(T[:r], Q[:r], QD[:r], QDD[:r], list(model.labels), load[:r], lateral[:r], xi[:r], eta[:r], y_rel[:r], status,
                  message, wall, state.get("signal"))


def leading_wheelset(model):
    """The wheelset body furthest forward (None without wheelsets)."""
    bodies = {b.name: b for b in model.description.bodies}
    ws = [w.body for w in model.description.wheelsets]
    return max(ws, key=lambda name: bodies[name].cg[0]) if ws else None
