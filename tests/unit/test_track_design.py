"""Track design geometry (vehicle_mbs/track/design.py) against closed forms, its inputs and their
errors, and the track table laid from it (vehicle_mbs/multibody/track.py)."""

import math

import numpy as np
import pytest
from scipy.special import fresnel

from vehicle_mbs.errors import ScenarioError
from vehicle_mbs.multibody import track
from vehicle_mbs.track.design import Section, curve, from_sections, parse_sections, read_design


def test_clothoid_matches_the_fresnel_integrals_and_the_circle_its_radius():
    R, L, run_in = 1000.0, 100.0, 50.0
    d = curve(R, 0.1, 1.0, run_in, L, 300.0)
    s = np.arange(-20.0, 600.0, 0.05)
    X, Y, h = d.centre_line(s)
    a = math.sqrt(math.pi * R * L)  # clothoid: heading l^2 / (2 R L), X = a C(l / a), Y = a S(l / a)
    k = (s > run_in) & (s < run_in + L)
    S, C = fresnel((s[k] - run_in) / a)
    assert np.abs(X[k] - run_in - a * C).max() < 1e-9 and np.abs(Y[k] - a * S).max() < 1e-9
    assert np.abs(h[k] - (s[k] - run_in) ** 2 / (2 * R * L)).max() < 1e-12
    m = (s > run_in + L) & (s < run_in + L + 300.0)  # the circle: one centre, radius R
    cx, cy = X[m] - R * np.sin(h[m]), Y[m] + R * np.cos(h[m])
    assert np.ptp(cx) < 1e-9 and np.ptp(cy) < 1e-9
    assert np.allclose(X[s < 0], s[s < 0]) and np.all(Y[s < 0] == 0.0)  # straight before the start


def test_cant_and_curvature_ramp_linearly_over_the_transition_with_the_curve_sign():
    d = from_sections(parse_sections([{"kind": "straight", "length": "50 m"}, {"kind": "transition", "length": "100 m"},
                                      {"kind": "curve", "length": "200 m", "radius": "2000 m", "direction": "right", "cant": "120 mm"},
                                      {"kind": "transition", "length": "100 m"}]))
    assert np.allclose(d.cant_at([0, 50, 100, 150, 300, 400, 500]), [0, 0, -0.06, -0.12, -0.12, -0.06, 0])
    assert np.allclose(d.curvature_at([25, 100, 200, 450, 600]), [0, -0.00025, -0.0005, 0, 0])
    assert d.length == 450.0
    # the exact heading of the whole curve: half the transitions plus the circle, each at its mean curvature
    assert math.isclose(d.heading_at(450.0), -(2 * 0.5 * 100.0 + 200.0) / 2000.0, rel_tol=1e-12)


def test_laid_track_is_the_straight_track_without_a_design_and_rolls_with_the_cant():
    straight = track.straight(None, 50.0, -30.0, 100.0, 17.5)
    laid = track.laid(None, None, 50.0, -30.0, 100.0, 17.5)
    assert np.array_equal(straight.rows, laid.rows)
    d = curve(1500.0, 0.15, 1.0, 20.0, 100.0, 200.0)
    t = track.laid(d, None, 50.0, -30.0, 400.0, 17.5)
    s = t.s
    on = (s > 130.0) & (s < 300.0)
    assert np.allclose(t.rows[4][on], -math.atan(0.15 / track.RAIL_SPACING))  # the right (outer) rail up
    assert np.allclose(np.diff(t.rows[3][on]) / track.STEP, 1 / 1500.0)
    assert np.allclose(t.rows[0][s < 0], s[s < 0] + 17.5)


BAD_SECTIONS = [
    ([{"kind": "spiral", "length": "10 m"}], "track.sections[0].kind", "spiral"),
    ([{"kind": "straight"}], "track.sections[0].length", "missing"),
    ([{"kind": "straight", "length": "-5 m"}], "track.sections[0].length", "-5 m"),
    ([{"kind": "straight", "length": 100}], "track.sections[0].length", "has no unit"),
    ([{"kind": "straight", "length": "100 m", "radius": "3 m"}], "track.sections[0].radius", "unknown key"),
    ([{"kind": "straight", "length": "1 m"}, {"kind": "curve", "length": "100 m", "radius": "0 m", "direction": "left", "cant": "0 mm"}],
     "track.sections[1].radius", "0 m"),
    ([{"kind": "curve", "length": "100 m", "radius": "900 m", "direction": "up", "cant": "0 mm"}], "track.sections[0].direction", "up"),
    ([{"kind": "curve", "length": "100 m", "radius": "900 m", "direction": "left", "cant": "400 mm"}], "track.sections[0].cant", "400 mm"),
    ("curve", "track.sections", "a list of tables"),
]


@pytest.mark.parametrize("items, key, fragment", BAD_SECTIONS)
def test_bad_sections_name_key_and_value(items, key, fragment):
    with pytest.raises(ScenarioError) as e:
        parse_sections(items, "s.toml")
    assert e.value.key == key and fragment in str(e.value)


def test_design_files_csv_and_toml_give_the_design_of_the_same_points(tmp_path):
    csv = tmp_path / "d.csv"
    csv.write_text("distance [m], curvature [1/m], cant [mm]\n0, 0, 0\n100, 0.0005, 150\n300, 0.0005, 150\n")
    toml = tmp_path / "d.toml"
    toml.write_text("".join(f'[[point]]\ndistance = "{s} m"\ncurvature = "{k} 1/m"\ncant = "{c} mm"\n'
                            for s, k, c in ((0, 0, 0), (100, 0.0005, 150), (300, 0.0005, 150))))
    a, b = read_design(csv), read_design(toml)
    ref = from_sections((Section("transition", 100.0), Section("curve", 200.0, 2000.0, 1.0, 0.15)))
    s = np.linspace(-10, 320, 67)
    for d in (a, b):
        assert np.allclose(d.curvature_at(s), ref.curvature_at(s)) and np.allclose(d.cant_at(s), ref.cant_at(s))
        assert np.allclose(d.centre_line(s)[1], ref.centre_line(s)[1], atol=1e-9)


@pytest.mark.parametrize("name, text, fragment", [
    ("h.csv", "s, k, e\n0, 0, 0\n1, 0, 0\n", "header"),
    ("o.csv", "distance [m], curvature [1/m], cant [m]\n0, 0, 0\n10, 0, 0\n5, 0, 0\n", "non-decreasing"),
    ("v.csv", "distance [m], curvature [1/m], cant [m]\n0, 0, 0\n10, x, 0\n", "line 3.curvature"),
    ("c.csv", "distance [m], curvature [1/m], cant [m]\n0, 0, 0\n10, 0, 0.5\n", "cant"),
    ("k.toml", '[[point]]\ndistance = "0 m"\ncurvature = "0 1/m"\n[[point]]\ndistance = "1 m"\ncurvature = "0 1/m"\ncant = "0 m"\n', "point[0].cant"),
    ("d.txt", "", ".csv or .toml"),
])
def test_bad_design_files(tmp_path, name, text, fragment):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ScenarioError, match=None) as e:
        read_design(path)
    assert fragment in str(e.value)


def test_scenario_sections_and_the_lateral_model(tmp_path):
    from vehicle_mbs.scenario import load_scenario
    from vehicle_mbs.track.design import from_scenario

    body = ('format = 1\n[run]\nmodel = "multibody"\n[[track.sections]]\nkind = "straight"\nlength = "100 m"\n'
            '[[track.sections]]\nkind = "curve"\nlength = "400 m"\nradius = "3000 m"\ndirection = "left"\ncant = "150 mm"\n')
    (tmp_path / "c.toml").write_text(body)
    sc = load_scenario(str(tmp_path / "c.toml"))
    assert sc.track.sections[1] == Section("curve", 400.0, 3000.0, 1.0, 0.15)
    assert math.isclose(from_scenario(sc.track).curvature_at(300.0)[()], 1 / 3000.0)
    (tmp_path / "l.toml").write_text(body.replace('model = "multibody"', 'model = "lateral"'))
    with pytest.raises(ScenarioError, match="run.model"):
        load_scenario(str(tmp_path / "l.toml"))
