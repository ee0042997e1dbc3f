"""Nonlinear yaw damper options (issue 6 item 5): blow-off of the damping part and end stops.

docs/model.md, "Nonlinear yaw damper options". With the options at their defaults the model is the
linear one, object for object; with them set, the damping part is a Python user force whose
(numerical) Jacobian at the centred state equals c.
"""

import subprocess
import sys

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
import pytest

from damper_rig import driven_damper
from vehicle_mbs.mbs import builder, elements
from vehicle_mbs.mbs.integrate import MemorySink, simulate
from vehicle_mbs.mbs.linearize import linearize
from vehicle_mbs.scenario import load_scenario

pytestmark = pytest.mark.integration

MODELS = ["three-parameter", "no-inerter", "pure-damping", "pure-stiffness"]


def scenario(*sets):
    return load_scenario("scenarios/paper_350kmh.toml", list(sets))


def _objects(model):
    """(name, type, nodes, matrices, has a user force) of every object of a built model."""
    out = []
    for n in range(model.mbs.systemData.NumberOfObjects()):
        d = model.mbs.GetObject(n)
        matrices = {k: np.array(d[k].GetPythonObject()).tolist() for k in ("massMatrix", "stiffnessMatrix", "dampingMatrix") if k in d}
        out.append((d["name"], d["objectType"], [int(k) for k in d["nodeNumbers"]], matrices, d.get("forceUserFunction", 0) != 0))
    return out


@pytest.mark.parametrize("model", MODELS)
def test_defaults_build_the_linear_model(model):
    # the defaults (blow_off_force = stroke_limit = inf) are the linear element: same objects, same
    # matrices, same linearisation (bound 1e-12 relative; measured 0)
    base = scenario(f'yaw_damper.model="{model}"')
    explicit = scenario(f'yaw_damper.model="{model}"', "yaw_damper.blow_off_force=inf", "yaw_damper.stroke_limit=inf",
                        "yaw_damper.blow_off_ratio=0.1", "yaw_damper.stop_stiffness=5e7")
    a, b = builder.build_model(base), builder.build_model(explicit)
    assert _objects(a) == _objects(b)
    for x, y in zip(linearize(a, 97.0), linearize(b, 97.0)):
        assert np.abs(x - y).max() <= 1e-12 * np.abs(x).max()


@pytest.mark.parametrize("model", MODELS)
def test_options_above_small_motions_keep_the_linearisation(model):
    # blow-off at 20 kN and a 20 mm stroke limit do not act at the centred state: the numerical
    # Jacobian of the user force equals c (bound 1e-9 relative per matrix; measured 1.3e-16)
    linear = builder.build_model(scenario(f'yaw_damper.model="{model}"'))
    limited = builder.build_model(scenario(f'yaw_damper.model="{model}"', "yaw_damper.blow_off_force=20 kN",
                                           "yaw_damper.stroke_limit=20 mm"))
    assert sum(len(v) for v in limited.objects.values()) >= sum(len(v) for v in linear.objects.values())
    for x, y in zip(linearize(linear, 97.0), linearize(limited, 97.0)):
        assert np.abs(x - y).max() <= 1e-9 * np.abs(x).max()


def test_kicked_run_below_blow_off_equals_the_linear_run():
    # implicit time integration with the user force (the lateral model runs on profiles): a 1 mm kick
    # stays far below a 1 MN blow-off and a 1 m stroke limit, so the trace equals the one without the
    # options (bound 1e-6 of the peak)
    def run(*sets):
        sink = MemorySink()
        simulate(scenario("run.speed=300 km/h", "track.kick=1e-3", "wheel_rail.contact=profiles", *sets), sink, duration=1.0,
                 progress=False)
        return sink.arrays()

    a = run()
    b = run("yaw_damper.blow_off_force=1 MN", "yaw_damper.stroke_limit=1 m")
    assert np.abs(a["q"] - b["q"]).max() <= 1e-6 * np.abs(a["q"]).max()


# --- one damper, car body fixed, frame yaw prescribed ---------------------------------------------
K_SERIES, C = 5.0e6, 1.0e5  # N/m, N*s/m
M_VIRTUAL = 1e-6  # kg: the virtual mass carries no force (m a < 1e-3 N here)


def _drive(model: str, limits: elements.YawDamperLimits, amplitude: float, frequency: float, end: float, step: float):
    """Drive the frame point of one yaw damper with u_x,f = amplitude sin(omega t), car body fixed.

    Returns t, x_d, dx_d, u_x,f, du_x,f (arrays over the steps) from sensors.
    """
    mbs, nodes, psi_per_stroke = driven_damper(model, K_SERIES, C, 0.0, amplitude, frequency, M_VIRTUAL, limits)
    sensors = [mbs.AddSensor(eii.SensorNode(nodeNumber=nodes[name], outputVariableType=kind, storeInternal=True))
               for name in ("yawdamper1", "frame1")
               for kind in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t)]
    mbs.Assemble()
    s = exu.SimulationSettings()
    s.timeIntegration.endTime = end
    s.timeIntegration.numberOfSteps = round(end / step)
    s.timeIntegration.generalizedAlpha.spectralRadius = 0.9
    s.timeIntegration.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = step
    mbs.SolveDynamic(s)
    data = [mbs.GetSensorStoredData(k) for k in sensors]
    t = data[0][:, 0]
    x, dx, psi, dpsi = (d[:, 1] for d in data)
    return t, x, dx, psi / psi_per_stroke, dpsi / psi_per_stroke


def test_blow_off_caps_the_damper_force_on_the_bilinear_curve():
    # no-inerter damper, frame point driven at 1 Hz, +-20 mm (c v would reach 12 kN): the force of
    # the series spring, k x_d, equals the bilinear curve of the damper part's velocity within 0.5 %
    # of the blow-off force (measured 5e-9), and the peak sits on the blow-off branch (measured 3e-12)
    limits = elements.YawDamperLimits(blow_off_force=2000.0, blow_off_ratio=0.1)
    t, x, dx, uf, duf = _drive("no-inerter", limits, 0.02, 1.0, 2.0, 2e-4)
    force = -K_SERIES * x  # force of the damper part, along its elongation x_d - u_x,f
    v = dx - duf
    expected = np.array([limits.damping_force(C, vi) for vi in v])
    late = t > 0.5
    assert np.abs(force[late] - expected[late]).max() <= 5e-3 * limits.blow_off_force
    v_b = limits.blow_off_force / C
    assert np.abs(v).max() > 2 * v_b  # well into the blow-off branch
    peak = np.abs(force).max()
    assert peak == pytest.approx(limits.blow_off_force + 0.1 * C * (np.abs(v).max() - v_b), rel=5e-3)
    assert peak < 0.5 * C * np.abs(v).max()  # far below the linear force


def test_end_stop_force_beyond_the_stroke_limit():
    # no-inerter damper driven slowly (0.05 Hz, 30 mm) against a 20 mm stroke limit. The damper part
    # carries c v + k_stop (|e| - L) sign e, e = x_d - u_x,f, so -k x_d - c v is the stop force:
    # zero inside the limit, k_stop * excess beyond (within 1 N + 1e-4 of the peak; measured 3e-4 N at
    # a 45 kN peak). At the extreme (v = 0) the stop is in series with k: F = k k_stop / (k + k_stop) (A - L)
    # within 0.5 % (measured 1e-7)
    limits = elements.YawDamperLimits(stroke_limit=0.02, stop_stiffness=5e7)
    A, f = 0.03, 0.05
    t, x, dx, uf, duf = _drive("no-inerter", limits, A, f, 0.25 / f, 1e-3)
    e, v = x - uf, dx - duf
    stop = -K_SERIES * x - C * v
    expected = np.array([limits.stop_force(ei) for ei in e])
    assert np.abs(stop - expected).max() <= 1.0 + 1e-4 * np.abs(expected).max()
    assert np.all(stop[np.abs(e) < 0.02] == pytest.approx(0.0, abs=1.0))
    series = K_SERIES * limits.stop_stiffness / (K_SERIES + limits.stop_stiffness)
    assert abs(K_SERIES * x[-1]) == pytest.approx(series * (A - 0.02), rel=5e-3)


@pytest.mark.parametrize("override, fragment", [
    ("yaw_damper.blow_off_force=0", "yaw_damper.blow_off_force: 0 is out of range; allowed: a quantity N > 0"),
    ("yaw_damper.blow_off_force=-5 kN", "yaw_damper.blow_off_force"),
    ("yaw_damper.blow_off_ratio=1.5", "yaw_damper.blow_off_ratio: 1.5 is out of range; allowed: a quantity >= 0 and <= 1"),
    ("yaw_damper.stroke_limit=0 mm", "yaw_damper.stroke_limit"),
    ("yaw_damper.stroke_limit=5 kg", "expected a quantity convertible to m"),
    ("yaw_damper.stop_stiffness=0", "yaw_damper.stop_stiffness"),
    ("yaw_damper.blow_off_damping=5", "unknown key"),
])
def test_bad_values_exit_2(default_scenario_path, override, fragment):
    r = subprocess.run([sys.executable, "-m", "vehicle_mbs.cli", "critical-speed", default_scenario_path, "--set", override, "--json"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stdout == ""
    assert fragment in r.stderr
