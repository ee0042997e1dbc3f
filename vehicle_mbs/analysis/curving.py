"""Quasi-static curving of the 3-D vehicle: the steady state in a constant curve with cant.

Method: a time-domain run-in. The vehicle starts on a straight (its static equilibrium), runs
through a clothoid with a linear cant ramp into a circular curve of radius R and cant e at constant
speed V, and the steady state is the Hann-weighted mean over the last `average` seconds, when every body has
been on the circular part for at least `settle` seconds. The car body sway (0.4 Hz, damping ratio
about 0.07 for the type 2 vehicle) excited by the transition has not died out by then; the Hann
window keeps what is left of it out of the mean (its side lobes are below 3 % beyond 2 / average
[Hz]: 0.33 Hz for 6 s). Why not a steady-state solve: the model
is in absolute coordinates (bodies really move along the curve, builder docstring), so steady
curving is not a fixed point of its coordinates; a solve in a co-rotating frame would need a second
formulation of the same equations. The run-in uses the model as it is and shows whether the steady
state is reached (the drift between the two halves of the averaging window is reported).

Outputs per wheelset (track frame at the wheelset, multibody.track): lateral shift y [m], angle of
attack (yaw of the axle's normal relative to the track direction, positive to the left) [rad],
per wheel (L, R) the wheel load Q and lateral force Y on the wheelset [N] (contact force in the
track plane and normal to it), Y/Q [-], the creep forces F_x, F_y [N] and creepages; the sum
Y_L + Y_R per axle [N]; the car body's lateral acceleration in the track plane (the specific force
a - g along the track frame's lateral axis, positive towards the outside of the curve: what a
passenger feels) [m/s^2]; the cant deficiency I = RAIL_SPACING V^2 / (g R) - e [m]. Closed forms:
a_q = (V^2 / R) cos(phi) - g sin(phi) with phi = atan(e / RAIL_SPACING), i.e.
a_q = g cos(phi) I / RAIL_SPACING; it vanishes at the balance speed V_b = sqrt(g R e / RAIL_SPACING).
SI units.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..multibody import kernels
from ..multibody.builder import FULL, STROKE_MASS, Physics
from ..multibody.crosscheck import build_scenario
from ..multibody.simulate import set_design_track, simulate
from ..multibody.track import RAIL_SPACING, balancing_cant
from ..track.design import Section, from_sections
from ..vehicle.description import TRACK

#: Integration step [s] (as benchmarks/bench_multibody.py; validation/curving.md compares 2 ms)
STEP = 4e-3
#: Time [s] every body spends on the circular part before the averaging window
SETTLE = 6.0
#: Length [s] of the averaging window
AVERAGE = 6.0
#: Clothoid length as running time [s] (the cant ramp's rate is e V / (V TRANSITION_TIME))
TRANSITION_TIME = 4.0
#: Straight before the transition [m]
RUN_IN = 20.0


@dataclass
class Curving:
    """The steady state of one curving run (module docstring), SI; arrays per wheelset (k) or wheel (k, 2)."""

    speed: float
    radius: float
    cant: float
    direction: float
    wheelsets: list
    y: np.ndarray
    attack: np.ndarray
    Q: np.ndarray
    Y: np.ndarray
    Fx: np.ndarray
    Fy: np.ndarray
    xi: np.ndarray
    eta: np.ndarray
    carbody_lateral_acceleration: float
    drift: dict
    wall_time: float
    simulated_time: float
    status: str = "complete"
    notes: list = field(default_factory=list)
    g: float = 9.81

    @property
    def cant_deficiency(self) -> float:
        """RAIL_SPACING V^2 / (g R) - e [m]."""
        return float(balancing_cant(self.speed, 1.0 / self.radius, self.g)) - self.cant

    @property
    def lateral_acceleration_closed_form(self) -> float:
        """(V^2 / R) cos(phi) - g sin(phi) [m/s^2], phi = atan(e / RAIL_SPACING)."""
        phi = math.atan(self.cant / RAIL_SPACING)
        return self.speed ** 2 / self.radius * math.cos(phi) - self.g * math.sin(phi)

    @property
    def balance_speed(self) -> float:
        """sqrt(g R e / RAIL_SPACING) [m/s]."""
        return math.sqrt(self.g * self.radius * self.cant / RAIL_SPACING)

    def summary(self) -> dict:
        """JSON-ready values in engineering units (key suffixes name them)."""
        rows = []
        for k, name in enumerate(self.wheelsets):
            rows.append({
                "wheelset": name, "lateral_shift_mm": 1e3 * self.y[k], "angle_of_attack_mrad": 1e3 * self.attack[k],
                "Q_kN": {"L": 1e-3 * self.Q[k, 0], "R": 1e-3 * self.Q[k, 1]},
                "Y_kN": {"L": 1e-3 * self.Y[k, 0], "R": 1e-3 * self.Y[k, 1]},
                "Y_over_Q": {"L": self.Y[k, 0] / self.Q[k, 0], "R": self.Y[k, 1] / self.Q[k, 1]},
                "sum_Y_kN": 1e-3 * (self.Y[k, 0] + self.Y[k, 1]),
                "creep_force_longitudinal_kN": {"L": 1e-3 * self.Fx[k, 0], "R": 1e-3 * self.Fx[k, 1]},
                "creep_force_lateral_kN": {"L": 1e-3 * self.Fy[k, 0], "R": 1e-3 * self.Fy[k, 1]},
                "creepage_longitudinal": {"L": self.xi[k, 0], "R": self.xi[k, 1]},
                "creepage_lateral": {"L": self.eta[k, 0], "R": self.eta[k, 1]},
            })
        return {
            "speed_kmh": self.speed * 3.6, "radius_m": self.radius, "cant_mm": 1e3 * self.cant,
            "direction": "left" if self.direction > 0 else "right", "cant_deficiency_mm": 1e3 * self.cant_deficiency,
            "balance_speed_kmh": 3.6 * self.balance_speed,
            "carbody_lateral_acceleration_m_s2": self.carbody_lateral_acceleration,
            "carbody_lateral_acceleration_closed_form_m_s2": self.lateral_acceleration_closed_form,
            "wheelsets": rows, "drift_between_window_halves": self.drift, "status": self.status,
            "simulated_time_s": self.simulated_time, "wall_time_s": self.wall_time, "notes": list(self.notes),
        }


def curve_design(speed: float, radius: float, cant: float, direction: float, spread: float,
                 settle: float = SETTLE, average: float = AVERAGE):
    """Straight RUN_IN, clothoid of V TRANSITION_TIME and a circle long enough for the whole vehicle
    (wheelset spread [m]) to settle and be averaged; returns the design and the run's duration [s]."""
    transition = speed * TRANSITION_TIME
    length = spread + speed * (settle + average) + 10.0
    design = from_sections((Section("straight", RUN_IN), Section("transition", transition),
                            Section("curve", length, radius, direction, cant)))
    duration = (RUN_IN + transition + spread) / speed + settle + average
    return design, duration


def curving(scenario, radius: float, cant: float, speed: float | None = None, direction: float = 1.0, physics: Physics = FULL,
            description=None, step: float = STEP, settle: float = SETTLE, average: float = AVERAGE) -> Curving:
    """The steady state of `scenario`'s vehicle (or `description`) at `speed` [m/s] (default
    run.speed) in a curve of `radius` [m] and `cant` [m] to the left (direction +1) or right (-1)."""
    V = scenario.run.speed if speed is None else float(speed)
    model = build_scenario(scenario, physics, V, description=description, stroke_mass=STROKE_MASS)
    d = model.description
    bodies = {b.name: b for b in d.bodies}
    xs = [bodies[w.body].cg[0] for w in d.wheelsets]
    spread = max(xs) - min(xs)
    design, duration = curve_design(V, radius, cant, direction, spread, settle, average)
    set_design_track(model, design, None, duration)
    rec = simulate(model, duration, step, sample_rate=min(100.0, 1.0 / step), clearance=0.05)
    result = _steady(model, rec, average, direction)
    result.update(speed=V, radius=float(radius), cant=float(cant), direction=float(direction), wall_time=rec.wall_time,
                  simulated_time=float(rec.time[-1]) if rec.time.size else 0.0, status=rec.status, g=model.state["g"])
    notes = [] if rec.status == "complete" else [f"run {rec.status}: {rec.message}"]
    return Curving(**result, notes=notes)


def _steady(model, rec, average: float, direction: float) -> dict:
    """Means over the last `average` seconds of `rec` in a curve to `direction` (+1 left) (module docstring) and the drift between the
    window's halves (largest change of y [m], attack [rad], Y [N], a_q [m/s^2])."""
    d = model.description
    contact, cols = model.contact, model.state["contact_columns"]
    index = model.index
    tr = contact.track
    rows = np.ascontiguousarray(tr.rows)
    use = np.flatnonzero(rec.time >= rec.time[-1] - average + 1e-9)
    k = len(d.wheelsets)
    names = [w.body for w in d.wheelsets]
    O, Rt, R = np.empty(3), np.empty((3, 3)), np.empty((3, 3))
    ref = {b.name: np.array(b.cg) for b in d.bodies}
    g = model.state["g"]
    samples = {key: [] for key in ("y", "attack", "Q", "Y", "Fx", "Fy", "xi", "eta", "a_q")}
    s_last = {}
    for r in use:
        q, qd, qdd = rec.q[r], rec.qd[r], rec.qdd[r]
        out = contact.evaluate(rec.time[r], q[cols], qd[cols])
        attack = np.empty(k)
        for j, name in enumerate(names):
            p = ref[name] + q[[index[f"{name}.x"], index[f"{name}.y"], index[f"{name}.z"]]]
            s_last[name] = kernels.track_frame(rows, tr.s0, tr.ds, tr.s_origin, p[0], p[1], s_last.get(name, math.nan), O, Rt)[0]
            kernels._rotation(q[index[f"{name}.phi"]], q[index[f"{name}.theta"]], q[index[f"{name}.psi"]], R)
            e = Rt.T @ R[:, 0]
            attack[j] = math.atan2(e[1], e[0])
        name = d.reference_body
        p = ref[name] + q[[index[f"{name}.x"], index[f"{name}.y"], index[f"{name}.z"]]]
        s_last[name] = kernels.track_frame(rows, tr.s0, tr.ds, tr.s_origin, p[0], p[1], s_last.get(name, math.nan), O, Rt)[0]
        a = qdd[[index[f"{name}.x"], index[f"{name}.y"], index[f"{name}.z"]]] + np.array([0.0, 0.0, g])
        samples["a_q"].append(direction * float(Rt[:, 1] @ a))
        samples["y"].append(out["y_rel"])
        samples["attack"].append(attack)
        for key in ("Q", "Y", "Fx", "Fy", "xi", "eta"):
            samples[key].append(out["Qz" if key == "Q" else key])
    arr = {key: np.array(v) for key, v in samples.items()}
    half = max(1, len(use) // 2)
    w = np.hanning(len(use) + 2)[1:-1]
    w /= w.sum()

    def mean(x):
        return np.tensordot(w, x, axes=(0, 0))

    drift = {"lateral_shift_mm": 1e3 * _drift(arr["y"], half), "angle_of_attack_mrad": 1e3 * _drift(arr["attack"], half),
             "Y_kN": 1e-3 * _drift(arr["Y"], half), "carbody_lateral_acceleration_m_s2": _drift(arr["a_q"], half)}
    return {"wheelsets": names, **{key: mean(arr[key]) for key in ("y", "attack", "Q", "Y", "Fx", "Fy", "xi", "eta")},
            "carbody_lateral_acceleration": float(mean(arr["a_q"])), "drift": drift}


def _drift(x: np.ndarray, half: int) -> float:
    return float(np.abs(x[:half].mean(axis=0) - x[half:].mean(axis=0)).max()) if len(x) > 1 else 0.0


def free_wheelset(description):
    """The first wheelset of `description` alone, free in lateral, bounce, roll and yaw, held to the
    track in longitudinal (its trolley) and pitch: the rigid wheelset of the closed form
    y = l0 r0 / (lambda R) (validation/curving.md)."""
    w = description.wheelsets[0]
    b = description.body(w.body)
    body = dataclasses.replace(b, free=("y", "z", "roll", "yaw"), joint_to=TRACK)
    return dataclasses.replace(description, name="free wheelset", bodies=(body,), elements=(), wheelsets=(w,), reference_body=b.name,
                               description="one wheelset without suspension").validate()


def sweep(scenario, radius: float, cant: float, speeds=None, radii=None, direction: float = 1.0, progress=None, **kwargs) -> list:
    """Curving at each speed [m/s] (at `radius`) or each radius [m] (at the scenario's speed or kwargs
    speed); progress(result) after each."""
    out = []
    for value in (speeds if speeds is not None else radii):
        r = curving(scenario, radius if speeds is not None else value, cant, value if speeds is not None else kwargs.get("speed"),
                    direction, **{k: v for k, v in kwargs.items() if k != "speed"})
        out.append(r)
        if progress is not None:
            progress(r)
    return out
