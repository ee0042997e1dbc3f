"""The 3-D multibody vehicle against the eigen model, and what the paper's assumptions leave out.

`crosscheck_paper(scenario)`: the 3-D model reduced to the paper's assumptions (builder.PAPER: no
gravity, rigid normal contact holding the wheelsets' bounce and roll, no gyroscopic moment,
conicity contact) is linearised by Exudyn; the lateral (antisymmetric) block's eigenvalues are
matched one to one with the antisymmetric eigenvalues of the eigen model's state matrix
(vehicle_mbs.linear), and the hunting mode shapes are compared by MAC in the eigen model's
coordinates. Both come from the same parameter set but share no equations: the eigen model writes
its matrices by hand (docs/model.md), the 3-D model builds rigid bodies and connectors from
attachment points and lets Exudyn linearise the nonlinear equations.

`physics_terms(scenario)`: the hunting eigenvalue and the linear critical speed of the 3-D model
with the paper's assumptions, then with each omitted effect switched on alone, then all together.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import brentq, linear_sum_assignment

from ..contact.geometry import table_from_scenario
from ..linear.assembly import LinearModel
from ..linear.modes import compute_modes, participation, select_hunting
from ..vehicle.paper import from_parameter_set
from .builder import build
from .linearize import equilibrium, lateral_eigen, mac
from .physics import FULL, PAPER, Physics
from .profile_contact import ProfileSetup

#: modes compared: all below this frequency [Hz] (real eigenvalues included)
MAX_FREQUENCY = 20.0
MIN_HUNTING_MAC = 0.999


def description_of(scenario):
    """The scenario's vehicle description: its vehicle file ([vehicle] file, the scenario's given
    [yaw_damper] keys applied when it was read), or the preset's with the scenario's yaw damper values."""
    if scenario.description is not None:
        return scenario.description
    yd = scenario.yaw_damper
    options = {k: getattr(yd, k) for k in ("blow_off_force", "blow_off_ratio", "stroke_limit", "stop_stiffness")}
    return from_parameter_set(scenario.vehicle, {"model": yd.model, "k_series": yd.k_series, "c": yd.c, "b": yd.b, **options})


def check_comparable(scenario) -> None:
    """For a scenario with a vehicle file: ScenarioError (key vehicle.file) unless its modes can be
    compared with the eigen model of the parameter set (vehicle.preset): the file must hold every
    body and yaw damper of the eigen model under the names `vehicle export` writes, and be
    left-right symmetric (the lateral block is its antisymmetric part)."""
    from ..errors import ScenarioError
    from ..layout import build_layout
    from .linearize import _mirror_partners

    d = scenario.description
    if d is None:
        return
    names = {b.name for b in d.bodies} | {e.name for e in d.elements if e.kind == "yaw_damper"}
    owners = dict.fromkeys(label.split(".")[0] for label in build_layout(scenario.vehicle.params, scenario.yaw_damper.model).dofs)
    missing = [o for o in owners if o not in names]
    if missing:
        raise ScenarioError(f"{scenario.vehicle_file!r} lacks {', '.join(missing)}; allowed: a file with the bodies and yaw dampers of "
                            f"the eigen model of preset {scenario.vehicle.name} (the names `vehicle export` writes), whose modes the "
                            "cross-check maps onto that model's coordinates", scenario.source, "vehicle.file")
    try:
        _mirror_partners(d)
    except ValueError as e:
        raise ScenarioError(f"{scenario.vehicle_file!r}: {e}", scenario.source, "vehicle.file") from None


def build_scenario(scenario, physics: Physics, speed: float | None = None, description=None, stroke_mass: float = 0.0, table=None,
                   motion=None):
    """The 3-D model of `scenario` at `speed` [m/s] (default run.speed; with a speed law `motion` of
    vehicle_mbs.motion its V(0)), in static equilibrium; stroke_mass [kg] on each Maxwell stroke
    (builder.STROKE_MASS for time integration); table: a contact table replacing the scenario's
    profiles' (wheel_rail.contact = 'profiles')."""
    if motion is not None:
        speed = motion(0.0)
    d = description if description is not None else description_of(scenario)
    wr = scenario.wheel_rail
    d = scaled_creep(d, wr.creep_scale)
    profiles = None
    if wr.contact == "profiles":
        profiles = ProfileSetup(table_from_scenario(scenario) if table is None else table, wr.creep, wr.friction)
    model = build(d, scenario.run.speed if speed is None else speed, wr.conicity, physics, k_r=scenario.vehicle.params.k_r,
                  g=scenario.vehicle.params.g, stroke_mass=stroke_mass, profiles=profiles, motion=motion)
    model.state["level"] = equilibrium(model)
    return model


def scaled_creep(d, scale: float):
    """A copy of description `d` with every wheelset's creep coefficients times `scale` [-]."""
    if scale == 1.0:
        return d
    ws = tuple(dataclasses.replace(w, f_xi=w.f_xi * scale, f_eta=w.f_eta * scale) for w in d.wheelsets)
    return dataclasses.replace(d, wheelsets=ws)


def eigen_model_lateral(lm: LinearModel, speed: float):
    """Antisymmetric eigenvalues [1/s] of the eigen model's state matrix at `speed` [m/s]."""
    A = lm.state_matrix(speed)
    labels = list(lm.layout.dofs)
    n, nu = len(labels), len(lm.layout.internal)
    P = np.zeros((n, n))
    slots = {s.label: s for s in lm.layout.yaw_dampers}
    for i, label in enumerate(labels):
        owner, coordinate = label.split(".")
        if coordinate == "x":
            s = slots[owner]
            same = [d for d in lm.layout.yaw_dampers if d.bogie == s.bogie and d.side == s.side]
            other = [d for d in lm.layout.yaw_dampers if d.bogie == s.bogie and d.side == -s.side]
            P[labels.index(other[same.index(s)].label + ".x"), i] = 1.0
        else:
            P[i, i] = -1.0
    Ps = np.zeros((2 * n + nu, 2 * n + nu))
    Ps[:n, :n], Ps[n:2 * n, n:2 * n], Ps[2 * n:, 2 * n:] = P, P, -np.eye(nu)
    w, V = np.linalg.eigh(Ps)
    Wa = V[:, w < 0]
    return np.linalg.eigvals(Wa.T @ A @ Wa)


def to_eigen_coordinates(model, lm: LinearModel, shapes: np.ndarray) -> np.ndarray:
    """3-D mode shapes (full coordinates) in the eigen model's coordinates: identical labels are
    taken over; a yaw damper's virtual-mass displacement x_d [m] is the car body point's
    longitudinal displacement plus the series spring elongation s."""
    ix = model.index
    out = np.zeros((lm.layout.n, shapes.shape[1]), dtype=complex)
    elements = {e.name: e for e in model.description.elements}
    bodies = {b.name: b for b in model.description.bodies}
    for k, label in enumerate(lm.layout.dofs):
        owner, coordinate = label.split(".")
        if coordinate == "x" and owner in elements:
            e = elements[owner]
            cg = bodies[e.a].cg
            r = np.subtract(e.point_a, cg)
            a = e.a
            out[k] = (shapes[ix[f"{a}.x"]] + r[2] * shapes[ix[f"{a}.theta"]] - r[1] * shapes[ix[f"{a}.psi"]]
                      + shapes[ix[f"{owner}.s"]])
        else:
            out[k] = shapes[ix[label]]
    return out


def hunting_of(model, lm: LinearModel, s, shapes, max_frequency: float, method: str):
    """Index of the hunting mode among the 3-D lateral modes, by the eigen model's rule."""
    keep = s.imag >= 0
    idx = np.flatnonzero(keep)
    q = to_eigen_coordinates(model, lm, shapes[:, idx])
    q = q / np.maximum(np.linalg.norm(q, axis=0), 1e-300)
    part = participation(lm, q)
    z = s[idx].real / np.abs(s[idx])
    h = select_hunting(s[idx].imag / (2 * np.pi), z, part, max_frequency, method)
    return None if h is None else int(idx[h])


def crosscheck_paper(scenario, tolerance: float = 1e-6, speed: float | None = None) -> dict:
    """Lateral eigenvalues of the 3-D model under the paper's assumptions against the eigen model."""
    V = scenario.run.speed if speed is None else speed
    lm = LinearModel.from_scenario(scenario)
    model = build_scenario(scenario, PAPER, V)
    s3, shapes, coupling = lateral_eigen(model)
    se = eigen_model_lateral(lm, V)
    if len(s3) != len(se):
        raise RuntimeError(f"{len(s3)} lateral eigenvalues of the 3-D model, {len(se)} of the eigen model")
    cost = np.abs(s3[:, None] - se[None, :]) / np.abs(se[None, :])
    rows, cols = linear_sum_assignment(cost)
    below = np.abs(se[cols].imag) / (2 * np.pi) < MAX_FREQUENCY
    diff = cost[rows, cols]
    worst = int(np.argmax(np.where(below, diff, -1)))
    st = scenario.stability
    modes = compute_modes(lm, V, st.max_frequency, st.hunting)
    result = {
        "speed_m_per_s": V, "physics": PAPER.as_dict(), "n_lateral_eigenvalues": int(len(se)),
        "n_compared_below_20_hz": int(below.sum()), "max_relative_difference": float(diff[below].max()),
        "max_relative_difference_all": float(diff.max()), "lateral_vertical_coupling": float(coupling),
        "worst": {"eigen_model": _pair(se[cols[worst]]), "exudyn_3d": _pair(s3[rows[worst]])}, "tolerance": tolerance,
        "min_hunting_mac": MIN_HUNTING_MAC,
    }
    if modes.hunting is None:
        result.update(hunting_mac=None, hunting_relative_difference=None, passed=bool(result["max_relative_difference"] <= tolerance))
        return result
    s_h = modes.eigenvalues[modes.hunting]
    j = int(np.argmin(np.abs(s3 - s_h)))
    q = to_eigen_coordinates(model, lm, shapes[:, [j]])[:, 0]
    hm = mac(q, modes.shapes[:, modes.hunting])
    result.update(hunting_eigenvalue=_pair(s_h), hunting_relative_difference=float(abs(s3[j] - s_h) / abs(s_h)), hunting_mac=hm,
                  passed=bool(result["max_relative_difference"] <= tolerance and hm >= MIN_HUNTING_MAC))
    return result


#: the effects the paper's model leaves out, each as the physics that switches it on alone
TERMS = {
    "paper": PAPER,
    "gravity and suspension preloads (rigid contact)": Physics(True, "rigid", False),
    "wheelset bounce and roll on elastic contact (k_r), with the wheel loads": Physics(True, "elastic", False),
    "  the same without the roll rate in the creepages": Physics(True, "elastic", False, roll_creepage=False),
    "gyroscopic moment of the wheelset spin (rigid contact)": Physics(False, "rigid", True),
    "all (full physics)": FULL,
}


def hunting_3d(scenario, physics: Physics, speed: float, lm: LinearModel | None = None, **build):
    """(hunting eigenvalue [1/s] or None, lateral-vertical coupling [-]) of the 3-D model at speed [m/s]
    (`build`: further arguments of build_scenario)."""
    lm = lm or LinearModel.from_scenario(scenario)
    model = build_scenario(scenario, physics, speed, **build)
    s, shapes, coupling = lateral_eigen(model)
    st = scenario.stability
    h = hunting_of(model, lm, s, shapes, st.max_frequency, st.hunting)
    return (None if h is None else complex(s[h])), coupling


def critical_speed_3d(scenario, physics: Physics, lm=None, points: int = 12, tol_kmh: float = 0.1, **build):
    """Lowest speed [m/s] at which the 3-D model's hunting zeta reaches 0 (None: stable up to
    stability.speed_max): a grid of `points` speeds, then Brent's method (`build`: as hunting_3d)."""
    lm = lm or LinearModel.from_scenario(scenario)
    st = scenario.stability

    def zeta(v):
        s, _ = hunting_3d(scenario, physics, v, lm, **build)
        return -1.0 if s is None else s.real / abs(s)

    grid = np.linspace(st.speed_min, st.speed_max, points)
    previous = None
    for v in grid:
        z = zeta(v)
        if z >= 0:
            if previous is None:
                return float(v)
            return float(brentq(zeta, previous, v, xtol=tol_kmh / 3.6 / 2))
        previous = v
    return None


def physics_terms(scenario, points: int = 12) -> dict:
    """Hunting eigenvalue at run.speed and linear critical speed of the 3-D model for each entry of TERMS."""
    lm = LinearModel.from_scenario(scenario)
    V = scenario.run.speed
    rows = []
    base = None
    for name, physics in TERMS.items():
        s, coupling = hunting_3d(scenario, physics, V, lm)
        vc = critical_speed_3d(scenario, physics, lm, points)
        row = {"term": name, "physics": physics.as_dict(), "hunting_frequency_hz": None if s is None else s.imag / (2 * np.pi),
               "hunting_zeta": None if s is None else s.real / abs(s), "critical_speed_kmh": None if vc is None else vc * 3.6,
               "lateral_vertical_coupling": coupling}
        if base is None:
            base = row
        for key in ("hunting_frequency_hz", "hunting_zeta", "critical_speed_kmh"):
            row[f"delta_{key}"] = None if row[key] is None or base[key] is None else row[key] - base[key]
        rows.append(row)
    return {"speed_m_per_s": V, "terms": rows}


def _pair(s: complex) -> list[float]:
    return [float(s.real), float(s.imag)]
