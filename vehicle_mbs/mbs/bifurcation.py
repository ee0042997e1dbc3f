"""The lateral model's runs for the bifurcation analysis (vehicle_mbs.analysis.bifurcation, issue 6,
item 6), on the profile contact (nonlinear_contact.py).

- `history`: the Exudyn model with nonlinear profile contact at a speed V(t) that is a function of
  time in the contact laws only (the rest of the model does not depend on V; the track is
  perfect), from wheelset 1 kicked or from a saved system state.
- `linear_critical_speed`: the eigen model with the creep coefficients and l_0 the contact table
  implies at y = 0 (as in linearisation_check) at a given conicity; `start_speed` the default
  start of a ramp-down above it.
- `on_profiles`: the scenario on its profiles with a saturating creep law.

Units SI (m, s, m/s).
"""

from __future__ import annotations

import exudyn as exu
import numpy as np

from .builder import build_model
from .integrate import SOLVERS, STROKE_MASS, solver_settings
from .nonlinear_contact import nonlinear_contact, profile_table


#: Creep laws that saturate at the friction limit. A hunting limit cycle on the profiles needs one:
#: with linear creep the amplitude grows into the flange and beyond (the default scenario's
#: 'kalker-linear' gave cycles beyond the contact table's 15 mm and a ValueError, issue 11).
SATURATING = ("shen-hedrick-elkins", "polach")
DEFAULT_CREEP = "shen-hedrick-elkins"


def on_profiles(scenario):
    """The scenario on its real profiles (wheel_rail.contact = 'profiles') with a saturating creep
    law: its own if it saturates, else DEFAULT_CREEP. Returns (scenario, note or '')."""
    creep = scenario.wheel_rail.creep
    note = "" if creep in SATURATING else f"the scenario's creep law {creep!r} does not saturate: {DEFAULT_CREEP} used"
    return scenario.with_changes(wheel_rail={"contact": "profiles", "creep": creep if creep in SATURATING else DEFAULT_CREEP}), note


def history(scenario, speed_of, duration: float, kick: float = 0.0, stride: int = 5, initial=None, **options):
    """Run the profile-contact model with V = speed_of(t) [m/s] for `duration` [s], from wheelset 1
    kicked by `kick` [m] or, if `initial` is given, from that Exudyn system state (the `state`
    returned by an earlier run of the same scenario; the kick must then be 0). Time starts at 0.
    options: of the contact law (nonlinear_contact: gravity, spin, flange_creep; default all on).
    Returns t [s], y_1 [m] (every `stride` steps), V(t) [m/s] and the final system state."""
    if initial is not None and kick:
        raise ValueError("history: give either a kick or an initial state, not both")
    model = build_model(scenario, stroke_mass=STROKE_MASS,
                        contact=lambda sc, j: nonlinear_contact(sc, j, speed_of=speed_of, **options))
    mbs = model.mbs
    node = model.nodes["wheelset1"]
    q0 = list(mbs.GetNodeParameter(node, "initialCoordinates"))
    q0[0] = kick
    mbs.SetNodeParameter(node, "initialCoordinates", q0)
    sensor = mbs.AddSensor(exu.itemInterface.SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False,
                                                        outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    if initial is not None:
        mbs.systemData.SetSystemState(initial, configuration=exu.ConfigurationType.Initial)
    settings = solver_settings(scenario, duration)
    settings.solution.sensors.writePeriod = stride * scenario.run.step
    settings.solution.sensors.active = True
    printing = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        ok = mbs.SolveDynamic(settings, solverType=SOLVERS[scenario.run.integrator])
    finally:
        exu.config.printToConsole = printing
    data = np.asarray(mbs.GetSensorStoredData(sensor))
    t, y = data[:, 0], data[:, 1]
    if not ok or not np.all(np.isfinite(y)):
        keep = np.isfinite(y)
        t, y = t[keep], y[keep]
    state = [np.array(v) for v in mbs.systemData.GetSystemState()]
    return t, y, np.array([speed_of(v) for v in t]), state


def linear_critical_speed(scenario, conicity: float) -> float | None:
    """Critical speed [m/s] of the eigen model with the creep coefficients and l_0 implied by the
    scenario's contact table at y = 0 and the given conicity (eq. r_0/r_c as in linearisation_check)."""
    from ..linear.assembly import LinearModel
    from ..linear.stability import critical_speed
    from ..scenario import load_scenario

    eq = profile_table(scenario).linear_equivalent()
    yd = scenario.yaw_damper
    lin = load_scenario(scenario.vehicle.name, {
        "vehicle": {**scenario.vehicle_overrides, "f_xi": eq["f_xi"], "f_eta": eq["f_eta"], "l_0": eq["l_0"]},
        "wheel_rail": {"conicity": conicity * scenario.vehicle.params.r_0 / eq["r_c"], "creep_scale": 1.0},
        "yaw_damper": {"model": yd.model, "k_series": yd.k_series, "c": yd.c, "b": yd.b}})
    st = scenario.stability
    return critical_speed(LinearModel.from_scenario(lin), st.speed_min, st.speed_max, st.max_frequency).speed


def start_speed(scenario, v_end: float = 100 / 3.6) -> float:
    """Default ramp start speed [m/s]: 1.15 x the linear critical speed at the centred conicity (the
    scenario's stability.speed_max if there is none), at least v_end + 50 km/h."""
    v_lin0 = linear_critical_speed(scenario, profile_table(scenario).linear_equivalent()["conicity"])
    return max(1.15 * (v_lin0 or scenario.stability.speed_max), v_end + 50 / 3.6)


