"""Time integration of the 3-D vehicle: track input, solver settings, recording, stop conditions.

- Track input: the scenario's irregularity (vehicle_mbs.track) sampled every TRACK_STEP along the
  track distance s [m] (s = 0 at the leading wheelset's start position), faded in over the first
  V * FADE_IN metres by a raised-cosine ramp (as in the lateral model), read by every wheelset at
  its own distance (absolute coordinates: no delays to compute). Alignment with its slope (the
  rails' heading), vertical level, cross level and gauge deviation. Elastic normal contact feels all
  four (tests/integration/test_multibody_track_input.py). Rigid normal contact holds every wheelset's
  bounce and roll at the design track's: vertical level, cross level and the wheelset drop of a
  gauge deviation are then not felt (no vertical or roll motion, and Q keeps its static value);
  alignment acts, and a gauge deviation only through the rolling radii in the longitudinal
  creepages (with the spin held at V/r0 a wider gauge brakes every wheel: a defect, see
  docs/vehicle-description.md).
- Solver: Exudyn's implicit generalized-alpha (spectral radius `spectral_radius`, 1.0 when decay
  rates are read) or TrapezoidalIndex2, fixed step, modified Newton; a Maxwell stroke gets
  builder.STROKE_MASS so that initial accelerations are consistent.
- Recording: a pre-step function copies all coordinates, rates and accelerations every `stride`
  steps, with the per-wheel outputs of the contact law at that state (wheel load Q, lateral force Y,
  creepages, position relative to the track), which the divergence check reads too. With rigid
  normal contact Q adds the share the constraints carry (`constraint_wheel_loads`).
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
             integrator: str = "generalized-alpha", spectral_radius: float = 0.9, progress=None) -> Record:
    """Integrate `model` (a builder.Vehicle3D in equilibrium) over `duration` [s] at `step` [s].

    kick [m]: initial lateral displacement of the leading wheelset (with the roll that keeps both
    wheels' contact, lambda kick / l0, so that the wheel loads start unchanged); clearance [m]: a wheelset further
    than this from the track centre line stops the run as diverged; progress(k, n): called every
    few hundred steps.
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
    s = settings(duration, step, spectral_radius)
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
    state = {"row": 0, "step": 0, "stop": None}

    def pre_step(mbs_, t):
        t = t - step
        k = state["step"]
        state["step"] = k + 1
        if state["stop"] is not None:
            return False
        if k % stride:
            return True
        q = np.asarray(mbs_.systemData.GetODE2Coordinates())
        if not np.all(np.isfinite(q)):
            state["stop"] = ("diverged", f"non-finite state at t = {t:.3f} s")
            return False
        r = state["row"]
        T[r], Q[r], QD[r], QDD[r] = t, q, mbs_.systemData.GetODE2Coordinates_t(), mbs_.systemData.GetODE2Coordinates_tt()
        state["row"] = r + 1
        if contact is not None and n_ws:
            out = contact.evaluate(t, q[cols], QD[r][cols])
            load[r], lateral[r], xi[r], eta[r], y_rel[r] = out["Qz"] + constraint_wheel_loads(model, DYNAMIC_REACTION_SIGN), out["Y"], out["xi"], out["eta"], out["y_rel"]
            if np.abs(y_rel[r]).max() > clearance:
                state["stop"] = ("diverged", f"wheelset beyond {clearance * 1e3:.1f} mm from the track centre line at t = {t:.3f} s")
        if progress is not None and k % 500 == 0:
            progress(k, n_steps)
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


#: Sign of Exudyn's constraint reactions during time integration relative to SolveStatic's: its
#: dynamic solvers store the Lagrange multipliers with the opposite sign (measured at rest on a
#: wheelset's bounce lock: -130345 N in SolveDynamic, +130345 N after SolveStatic)
DYNAMIC_REACTION_SIGN = -1.0


def constraint_wheel_loads(model, sign: float = 1.0) -> np.ndarray:
    """(wheelsets, 2) [N], L then R: the vertical wheel-rail force that the rigid normal contact's
    constraints carry at the current state (zeros with elastic contact, whose law gives it all). The
    bounce lock's force F [N] and the roll lock's moment M [N*m] on the wheelset are vertical forces at
    its contact points y = +-l0: Q_L = F / 2 + M / (2 l0), Q_R = F / 2 - M / (2 l0). `sign`: 1 after
    SolveStatic, DYNAMIC_REACTION_SIGN inside a time integration. With TrapezoidalIndex2 the
    multipliers are those of the velocity-level constraints and drift (6 % after 0.05 s at rest):
    generalized-alpha gives Q to 1e-9."""
    out = np.zeros((len(model.description.wheelsets), 2))
    locks = model.state.get("normal_locks", {})
    for k, w in enumerate(model.description.wheelsets):
        lock = locks.get(w.body, {})
        F = model.mbs.GetObjectOutput(lock["z"], exu.OutputVariableType.Force) if "z" in lock else 0.0
        M = model.mbs.GetObjectOutput(lock["roll"], exu.OutputVariableType.Force) if "roll" in lock else 0.0
        out[k] = sign * (0.5 * F + 0.5 * M / w.l0), sign * (0.5 * F - 0.5 * M / w.l0)
    return out


def leading_wheelset(model):
    """The wheelset body furthest forward (None without wheelsets)."""
    bodies = {b.name: b for b in model.description.bodies}
    ws = [w.body for w in model.description.wheelsets]
    return max(ws, key=lambda name: bodies[name].cg[0]) if ws else None
