"""Time integration of the 3-D vehicle: track input, solver settings, recording, stop conditions.

- Track input: the scenario's irregularity (vehicle_mbs.track) as a sampled track frame
  (multibody.track: s = 0 at the leading wheelset's start position, faded in over the first
  V * FADE_IN metres), read by every wheelset at its own distance (absolute coordinates: no delays
  to compute). Alignment with its slope (the
  rails' heading), vertical level, cross level and gauge deviation; with rigid normal contact the
  vertical components are not felt (the constraints hold the wheelsets on the design track).
- Solver: Exudyn's implicit generalized-alpha (spectral radius `spectral_radius`, 1.0 when decay
  rates are read) or TrapezoidalIndex2, fixed step, modified Newton; a Maxwell stroke gets
  builder.STROKE_MASS so that initial accelerations are consistent.
- Recording: a pre-step function copies all coordinates, rates and accelerations every `stride`
  steps, with the per-wheel outputs of the contact law at that state (wheel load Q, lateral force Y,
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
from . import track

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


def set_scenario_track(model, scenario, duration: float) -> None:
    """Give `model` the track of `scenario`'s [track] section for a run of `duration` [s]: straight,
    with the irregularity from s = -(wheelbase spread) - 10 m to V duration + 10 m (multibody.track)."""
    from ..track import from_scenario

    if scenario.track.irregularity == "none":
        return
    irr = from_scenario(scenario)
    lead = leading_wheelset(model)
    bodies = {b.name: b for b in model.description.bodies}
    spread = bodies[lead].cg[0] - min(bodies[w.body].cg[0] for w in model.description.wheelsets)
    model.contact.set_track(track.straight(irr, model.speed, -spread - 10.0, model.speed * duration + 10.0, bodies[lead].cg[0]))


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
            load[r], lateral[r], xi[r], eta[r], y_rel[r] = out["Qz"], out["Y"], out["xi"], out["eta"], out["y_rel"]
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


def leading_wheelset(model):
    """The wheelset body furthest forward (None without wheelsets)."""
    bodies = {b.name: b for b in model.description.bodies}
    ws = [w.body for w in model.description.wheelsets]
    return max(ws, key=lambda name: bodies[name].cg[0]) if ws else None
