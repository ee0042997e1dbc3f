"""Rigid wheelset-track contact geometry, tabulated over the lateral shift y, for the nonlinear
wheel-rail forces.

Method
------
For each lateral shift y of a rigid wheelset (no yaw) on straight track the wheelset is rolled by
phi_w and lowered until both wheels touch their rails without penetration (the classic
minimum-distance method): for a roll phi the vertical gap between each rolled wheel and its rail is
minimised over the wheel profile (discretised every `ContactSettings.grid`, refined by a parabola
through the three lowest samples), and phi_w is the root of gap_L(phi) = gap_R(phi) (Brent).
With zero yaw the wheel section in the track cross-section is its profile, so lowering the wheel
vertically finds the exact first contact point. Next to the contact point (global minimum) each
wheel's second-lowest local minimum of the gap at least `min_separation` away on the profile is
kept as the secondary point (flange or tread) with its remaining gap `gap2`; `two_point` flags
gap2 < `two_point_gap`. Rigid contact jumps from tread to flange at the shift where gap2 closes.

At each point: rolling radius r = r_0 + z_wheel(s), contact angle delta (angle of the common
tangent to the track plane, positive when the normal on the wheel points towards the track
centre: both wheels at about +1/40 centred, about +1.2 rad on a touching flange), the Hertz
ellipse from the principal relative curvatures A = cos(delta - phi')/(2 r) (rolling direction,
rail straight) and B = (k_wheel + k_rail)/2 (lateral, convex positive), with B clipped at
`min_curvature_ratio` * A for conformal contact (flag `clipped`), and Kalker's C11, C22, C23 at
a/b (kalker.py). Materials: wheel and rail steel with G = 8e10 Pa and Poisson's ratio 0.25 (the
Kalker table is for 0.25), E = 2 G (1 + nu) = 2.0e11 Pa. Semi-axes are given at the reference
normal load N = Q / cos(delta), Q the nominal vertical wheel load; at another load N scale
a and b by (N / N_ref)^(1/3). `kh` is the Hertz constant in N = kh * penetration^1.5.

Interface for the nonlinear forces (the only calls a user force needs)
---------------------------------------------------------------------
    table = contact_table(wheel, rail, track, wheelset, settings)     # cached per profile set
    table = table_from_scenario(scenario)                             # same, from wheel_rail keys
    state = table.at(y)            # y [m]: float or array; linear interpolation on the uniform grid
    state.delta_r, state.r_L, state.delta_L, state.a_L, state.C11_L, state.flange_L, ...

`ContactTable.at(y: float | np.ndarray, clip: bool = True) -> ContactState`, a NamedTuple of
floats (or arrays shaped like y) with the fields of `ContactTable.FIELDS`, all SI:

    delta_r [m]       r_L - r_R
    r_L, r_R [m]      rolling radii (distance axle -> contact point)
    delta_L, delta_R [rad]  contact angles to the track plane (see above)
    phi_w [rad]       wheelset roll, positive = left side up (x forward, y left, z up)
    z_w [m]           rise of the wheelset centre relative to y = 0
    yc_L, yc_R [m]    lateral position of the contact point relative to the wheelset centre,
                      track axes, y positive left (yc_L ~ +0.75, yc_R ~ -0.75)
    zc_L, zc_R [m]    vertical position of the contact point relative to the axle (~ -r)
    sw_L, sw_R [m]    contact point on the wheel profile (profile coordinate, outward positive)
    sr_L, sr_R [m]    contact point on the rail profile (from the rail axis, field side positive)
    N_L, N_R [N]      reference normal load Q / cos(delta) used for a, b
    a_L, b_L, a_R, b_R [m]   Hertz semi-axes (a along the rolling direction, b lateral)
    kh_L, kh_R [N/m^1.5]     Hertz normal constant
    C11_L, C22_L, C23_L, C11_R, C22_R, C23_R [-]   Kalker coefficients at a/b
    gap2_L, gap2_R [m]       gap still open at the secondary point (1.0 if there is none)
    delta2_*, r2_*, yc2_*, zc2_*, a2_*, b2_*, kh2_*   the same at the secondary point (equal to
                      the primary point's values where there is none)
    flange_L, flange_R       1.0 if the primary point is on the flange (delta > flange_angle)
    two_point_L, two_point_R 1.0 if gap2 < two_point_gap
    clipped_L, clipped_R     1.0 if the Hertz curvature was clipped (conformal contact)

Flags are taken from the nearest table point, not interpolated. Outside the table (|y| > y_max)
the end values are returned with clip=True (check `table.in_range(y)`), ValueError with
clip=False. Linear interpolation smears the tread-to-flange jump over one table step (0.05 mm
by default). `ContactTable.solve(y)` does the direct (slow, ~4 ms) solve for checks,
`ContactTable.derivatives(y)` the local slopes (conicity, contact angle, roll) for
linearisations, and `table._solver.gap_functions(y)` the whole gap over each wheel profile.
Shifts y are of the wheelset centre, positive towards the left rail; on S1002 / 60E1 the rigid
solution has fast jumps (tread two-point near y = 0.2 mm, flange root near 5 mm, flange near
6.25 mm; see validation/conicity_s1002_60e1.md).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from ..errors import ScenarioError
from .kalker import kalker_coefficients
from .profiles import Profile, TrackGeometry, WheelsetGeometry, rail_profile, wheel_profile

NO_GAP = 1.0  # [m] gap2 where there is no secondary point
RAIL_INTERPOLATOR = PchipInterpolator  # rail height over the track's lateral coordinate (no overshoot at steep flanks)


@dataclass(frozen=True)
class ContactSettings:
    """Numerical and material settings of the contact tables (SI).

    y_max, step [m]: table over -y_max..y_max every step; wheel_load [N]: nominal vertical wheel
    load Q; shear_modulus [Pa], poisson [-]: wheel and rail steel; grid [m]: wheel profile
    discretisation of the gap search; two_point_gap [m]; flange_angle [rad]; min_separation [m]
    between primary and secondary point on the wheel profile; min_curvature_ratio [-]: lower
    bound of B/A in the Hertz solution; roll: the wheelset rolls as a rigid body (True) or each
    wheel is lowered onto its rail separately with the axle kept level (False: the simplification
    behind the EN 15302 reference delta_r functions, see validation/conicity_s1002_60e1.md).
    """

    y_max: float = 0.015
    step: float = 5e-5
    wheel_load: float = 65e3
    shear_modulus: float = 8e10
    poisson: float = 0.25
    grid: float = 2e-5
    two_point_gap: float = 1e-4
    flange_angle: float = 0.5
    min_separation: float = 4e-3
    min_curvature_ratio: float = 0.02
    roll: bool = True

    def __post_init__(self):
        if not isinstance(self.roll, bool):
            raise ScenarioError(f"{self.roll!r} is not allowed; allowed: true or false", key="contact.roll")
        checks = {
            "y_max": (1e-4, 0.05), "step": (1e-6, 1e-3), "wheel_load": (1.0, 1e6), "shear_modulus": (1e9, 1e12),
            "poisson": (0.0, 0.5), "grid": (1e-6, 2e-4), "two_point_gap": (0.0, 0.01), "flange_angle": (0.05, 1.5),
            "min_separation": (1e-4, 0.05), "min_curvature_ratio": (1e-4, 1.0),
        }
        for name, (lo, hi) in checks.items():
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not lo <= v <= hi:
                key = "wheel_rail.wheel_load" if name == "wheel_load" else f"contact.{name}"
                raise ScenarioError(f"{v!r} is out of range; allowed: {lo:g} .. {hi:g}", key=key)
        if self.step > self.y_max:
            raise ScenarioError(f"step {self.step:g} m is larger than y_max {self.y_max:g} m", key="contact.step")

    @property
    def youngs_modulus(self) -> float:
        """E = 2 G (1 + nu) [Pa]."""
        return 2.0 * self.shear_modulus * (1.0 + self.poisson)

    @property
    def contact_modulus(self) -> float:
        """E* of two equal bodies, 1/E* = 2 (1 - nu^2)/E [Pa]."""
        return self.youngs_modulus / (2.0 * (1.0 - self.poisson**2))


# --------------------------------------------------------------------------------------------
# Hertz
# --------------------------------------------------------------------------------------------


def hertz(A: float, B: float, N: float, E_star: float) -> tuple[float, float, float]:
    """Hertz ellipse for relative curvatures A (rolling direction x) and B (lateral y) [1/m],
    normal load N [N], contact modulus E* [Pa] -> (a [m] along x, b [m] along y, kh [N/m^1.5]).

    Exact solution with complete elliptic integrals (Johnson, Contact Mechanics, sec. 4.2):
    with a_1 >= b_1 the semi-axes along the directions of the smaller and the larger curvature,
    e^2 = 1 - (b_1/a_1)^2 from B_1/A_1 = ((a_1/b_1)^2 E(e) - K(e)) / (K(e) - E(e)),
    a_1^3 = 3 N (K - E) / (2 pi E* e^2 A_1), approach d = 3 N K / (2 pi a_1 E*), kh = N / d^1.5.
    """
    if not (A > 0.0 and B > 0.0 and N > 0.0):
        raise ValueError(f"Hertz needs A, B, N > 0, got {A}, {B}, {N}")
    swap = A > B
    A1, B1 = (B, A) if swap else (A, B)  # A1 <= B1: a_1 lies along the direction of A1
    ratio = B1 / A1
    if ratio - 1.0 < 1e-7:
        m = (ratio - 1.0) / 0.75  # series: B1/A1 = 1 + 3 m / 4 + O(m^2)
    else:
        def f(m):
            K, E = ellipk(m), ellipe(m)
            return ((E / (1.0 - m)) - K) / (K - E) - ratio

        lo = min(0.5 * (ratio - 1.0) / 0.75, 0.5)
        while f(lo) > 0.0:
            lo *= 0.1
        m = brentq(f, lo, 1.0 - 1e-15, xtol=1e-15, rtol=1e-13)
    K, E = ellipk(m), ellipe(m)
    k_minus_e_over_m = (K - E) / m if m > 1e-10 else math.pi / 4.0 * (1.0 + 0.375 * m)
    a1 = (3.0 * N * k_minus_e_over_m / (2.0 * math.pi * E_star * A1)) ** (1.0 / 3.0)
    b1 = a1 * math.sqrt(1.0 - m)
    approach = 3.0 * N * K / (2.0 * math.pi * a1 * E_star)
    kh = N / approach**1.5
    a, b = (b1, a1) if swap else (a1, b1)
    return a, b, kh


# --------------------------------------------------------------------------------------------
# Geometry of one side (left, or right mirrored into the same outward frame)
# --------------------------------------------------------------------------------------------


def _upper_envelope(u: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The part of a rail outline (points in profile order) seen from above: from the highest
    point outwards on each side, keep the points that go on outwards. Drops flank points that a
    vertically lowered wheel cannot reach (a 1:20 head flank on a 1:20 inclined rail is vertical)."""
    top = int(np.argmax(z))
    keep = np.zeros(u.size, dtype=bool)
    keep[top] = True
    lo = u[top]
    for i in range(top - 1, -1, -1):
        if u[i] < lo - 1e-12:
            keep[i], lo = True, u[i]
    hi = u[top]
    for i in range(top + 1, u.size):
        if u[i] > hi + 1e-12:
            keep[i], hi = True, u[i]
    return u[keep], z[keep]


class _Side:
    """One wheel on its rail in the 'outward' frame u (lateral, positive away from the track
    centre), z up, origin on the track centre line at the top-of-rail plane."""

    def __init__(self, wheel: Profile, rail: Profile, track: TrackGeometry, ws: WheelsetGeometry, grid: float):
        self.wheel, self.rail, self.r0 = wheel, rail, ws.wheel_radius
        self.Yw = ws.datum_half_spacing
        n = max(int(math.ceil((wheel.y_max - wheel.y_min) / grid)), 3)
        self.s = np.linspace(wheel.y_min, wheel.y_max, n + 1)
        self.ds = self.s[1] - self.s[0]
        F = wheel.height(self.s)
        self.u0 = self.Yw + self.s
        self.z0 = -(self.r0 + F)
        # rail rotated by the inclination (top towards the track centre), then placed at the gauge
        self.theta = math.atan(track.rail_inclination)
        c, sn = math.cos(self.theta), math.sin(self.theta)
        yr, zr = rail.sample(min(grid, 5e-5))
        ur, zr2 = yr * c - zr * sn, yr * sn + zr * c
        ur, zr2 = _upper_envelope(ur, zr2)
        self.top = float(np.max(zr2))
        zr2 = zr2 - self.top
        u_top = float(ur[np.argmax(zr2)])
        level = -track.gauge_depth
        inner = np.nonzero((zr2[:-1] < level) & (zr2[1:] >= level) & (ur[1:] <= u_top))[0]
        if inner.size == 0:
            raise ScenarioError(f"rail profile {rail.name!r} does not reach {track.gauge_depth * 1e3:g} mm below its top on the gauge side",
                                key="wheel_rail.rail_profile")
        i = int(inner[0])
        spline_local = RAIL_INTERPOLATOR(ur, zr2)
        u_g = brentq(lambda u: float(spline_local(u)) - level, ur[i], ur[i + 1], xtol=1e-14)
        self.Yr = 0.5 * track.gauge - u_g  # rail local u -> track u = Yr + u
        self.U_rail = self.Yr + ur
        self.rail_spline = RAIL_INTERPOLATOR(self.U_rail, zr2)
        self.U_lo, self.U_hi = float(self.U_rail[0]), float(self.U_rail[-1])

    def gaps(self, y_shift: float, phi: float) -> np.ndarray:
        """Vertical gap [m] wheel - rail at every wheel grid point, axle centre at height 0."""
        c, s = math.cos(phi), math.sin(phi)
        U = y_shift + self.u0 * c - self.z0 * s
        Z = self.u0 * s + self.z0 * c
        g = np.full(U.shape, np.inf)
        on = (U >= self.U_lo) & (U <= self.U_hi)
        g[on] = Z[on] - self.rail_spline(U[on])
        return g

    def minimum(self, g: np.ndarray, k: int | None = None) -> tuple[float, float]:
        """(gap, s) at the grid minimum k (default: global), refined by a parabola."""
        if k is None:
            k = int(np.argmin(g))
        if not math.isfinite(g[k]):
            raise ScenarioError("wheel and rail do not overlap laterally: check gauge, flange-back spacing and profiles",
                                key="wheel_rail.gauge")
        if 0 < k < g.size - 1 and math.isfinite(g[k - 1]) and math.isfinite(g[k + 1]):
            gm, g0, gp = g[k - 1], g[k], g[k + 1]
            den = gm - 2.0 * g0 + gp
            if den > 0.0:
                t = 0.5 * (gm - gp) / den
                t = min(max(t, -1.0), 1.0)
                return g0 - 0.25 * (gm - gp) * t, self.s[k] + t * self.ds
        return float(g[k]), float(self.s[k])

    def gap_min(self, y_shift: float, phi: float) -> float:
        return self.minimum(self.gaps(y_shift, phi))[0]

    def secondary(self, g: np.ndarray, s_primary: float, g_primary: float, min_sep: float):
        """(gap above the primary point, s) of the lowest other local minimum, or None."""
        inner = g[1:-1]
        loc = np.nonzero(np.isfinite(inner) & (inner <= g[:-2]) & (inner <= g[2:]))[0] + 1
        loc = loc[np.abs(self.s[loc] - s_primary) >= min_sep]
        if loc.size == 0:
            return None
        k = int(loc[np.argmin(g[loc])])
        gap, s = self.minimum(g, k)
        return max(gap - g_primary, 0.0), s

    def point(self, s: float, y_shift: float, phi: float, cfg: ContactSettings) -> dict:
        """Properties of the contact at wheel profile coordinate s [m] (outward frame)."""
        F = float(self.wheel.height(s))
        F1 = float(self.wheel.slope(s))
        r = self.r0 + F
        alpha = math.atan(-F1)  # surface angle in the wheelset frame
        delta = alpha + phi
        u_w, z_w = self.Yw + s, -(self.r0 + F)
        c, sn = math.cos(phi), math.sin(phi)
        U = y_shift + u_w * c - z_w * sn
        Z = u_w * sn + z_w * c
        # the same point on the rail, in rail profile coordinates
        ur, zr = U - self.Yr, float(self.rail_spline(U)) + self.top
        ct, st = math.cos(self.theta), math.sin(self.theta)
        sr = ur * ct + zr * st
        k_wheel = -float(self.wheel.curvature(s))  # convex towards the rail positive
        k_rail = -float(self.rail.curvature(sr))
        A = 0.5 * math.cos(alpha) / r
        B = 0.5 * (k_wheel + k_rail)
        clipped = B < cfg.min_curvature_ratio * A
        if clipped:
            B = cfg.min_curvature_ratio * A
        N = cfg.wheel_load / max(math.cos(delta), 0.05)
        a, b, kh = hertz(A, B, N, cfg.contact_modulus)
        C11, C22, C23 = kalker_coefficients(a / b)
        return {"r": r, "delta": delta, "u": U - y_shift, "zc": Z, "sw": s, "sr": sr, "N": N, "a": a, "b": b, "kh": kh,
                "C11": float(C11), "C22": float(C22), "C23": float(C23), "clipped": float(clipped)}


class ContactState(NamedTuple):
    """Contact geometry at one lateral shift (or arrays of them); fields and units in the
    module docstring of vehicle_mbs.contact.geometry."""

    delta_r: object
    r_L: object
    r_R: object
    delta_L: object
    delta_R: object
    phi_w: object
    z_w: object
    yc_L: object
    yc_R: object
    zc_L: object
    zc_R: object
    sw_L: object
    sw_R: object
    sr_L: object
    sr_R: object
    N_L: object
    N_R: object
    a_L: object
    b_L: object
    a_R: object
    b_R: object
    kh_L: object
    kh_R: object
    C11_L: object
    C22_L: object
    C23_L: object
    C11_R: object
    C22_R: object
    C23_R: object
    gap2_L: object
    gap2_R: object
    delta2_L: object
    delta2_R: object
    r2_L: object
    r2_R: object
    yc2_L: object
    yc2_R: object
    zc2_L: object
    zc2_R: object
    a2_L: object
    b2_L: object
    a2_R: object
    b2_R: object
    kh2_L: object
    kh2_R: object
    flange_L: object
    flange_R: object
    two_point_L: object
    two_point_R: object
    clipped_L: object
    clipped_R: object


FIELDS = ContactState._fields
FLAGS = ("flange_L", "flange_R", "two_point_L", "two_point_R", "clipped_L", "clipped_R")


class RigidContact:
    """The direct solver for one profile set: `solve(y)` -> dict of the ContactState fields plus
    `h_axle` (axle centre height above the top-of-rail plane [m])."""

    def __init__(self, wheel_left: Profile, rail_left: Profile, track: TrackGeometry, wheelset: WheelsetGeometry,
                 settings: ContactSettings, wheel_right: Profile | None = None, rail_right: Profile | None = None):
        self.settings, self.track, self.wheelset = settings, track, wheelset
        self.left = _Side(wheel_left, rail_left, track, wheelset, settings.grid)
        self.right = _Side(wheel_right or wheel_left, rail_right or rail_left, track, wheelset, settings.grid)
        self._check_clearance()

    def _check_clearance(self):
        """The centred wheelset must stand on its treads (flange clearance > 0)."""
        centred = self.solve(0.0)
        for tag in ("L", "R"):
            on_flange = centred[f"r_{tag}"] - self.wheelset.wheel_radius > 5e-3  # contact 5 mm above the datum: on the flange
            if centred[f"flange_{tag}"] > 0.5 or on_flange:
                raise ScenarioError(
                    f"the centred wheelset already touches on the flange (flange-back {self.wheelset.flange_back * 1e3:g} mm, "
                    f"gauge {self.track.gauge * 1e3:g} mm): no flange clearance or the flange stands on the rail", key="wheel_rail.flange_back")

    def roll(self, y: float) -> float:
        f = lambda phi: self.left.gap_min(y, phi) - self.right.gap_min(-y, -phi)
        lo, hi = -0.02, 0.02
        flo, fhi = f(lo), f(hi)
        while flo * fhi > 0.0:
            lo, hi = 2 * lo, 2 * hi
            if hi > 0.5:
                raise ScenarioError(f"no rigid contact found at y = {y * 1e3:g} mm (wheelset roll beyond 0.5 rad)", key="contact.y_max")
            flo, fhi = f(lo), f(hi)
        return brentq(f, lo, hi, xtol=1e-13, rtol=1e-12)

    def gap_functions(self, y: float) -> dict:
        """{'L': (s, gap), 'R': (s, gap)}: vertical gap [m] over the wheel profile coordinate s [m]
        at the rigid solution for shift y [m] (zero at the contact point, inf where no rail lies
        below); for elastic multi-point contact models and diagnostics."""
        phi = self.roll(y) if self.settings.roll else 0.0
        out = {}
        for tag, side, shift, ph in (("L", self.left, y, phi), ("R", self.right, -y, -phi)):
            g = side.gaps(shift, ph)
            out[tag] = (side.s.copy(), g - side.minimum(g)[0])
        return out

    def solve(self, y: float) -> dict:
        cfg = self.settings
        phi = self.roll(y) if cfg.roll else 0.0
        out = {"phi_w": phi, "h_axle": 0.0}
        for tag, side, shift, ph, sign in (("L", self.left, y, phi, 1.0), ("R", self.right, -y, -phi, -1.0)):
            g = side.gaps(shift, ph)
            gmin, s = side.minimum(g)
            p = side.point(s, shift, ph, cfg)
            out["h_axle"] -= 0.5 * gmin  # equal on both sides when rolling
            out[f"r_{tag}"], out[f"delta_{tag}"] = p["r"], p["delta"]
            out[f"yc_{tag}"], out[f"zc_{tag}"] = sign * p["u"], p["zc"]
            for k in ("sw", "sr", "N", "a", "b", "kh", "C11", "C22", "C23", "clipped"):
                out[f"{k}_{tag}"] = p[k]
            out[f"flange_{tag}"] = float(p["delta"] > cfg.flange_angle)
            sec = side.secondary(g, s, gmin, cfg.min_separation)
            if sec is None:
                q, gap2 = p, NO_GAP
            else:
                gap2, s2 = sec
                q = side.point(s2, shift, ph, cfg)
            out[f"gap2_{tag}"] = gap2
            out[f"delta2_{tag}"], out[f"r2_{tag}"] = q["delta"], q["r"]
            out[f"yc2_{tag}"], out[f"zc2_{tag}"] = sign * q["u"], q["zc"]
            out[f"a2_{tag}"], out[f"b2_{tag}"], out[f"kh2_{tag}"] = q["a"], q["b"], q["kh"]
            out[f"two_point_{tag}"] = float(gap2 < cfg.two_point_gap)
        out["delta_r"] = out["r_L"] - out["r_R"]
        return out


# --------------------------------------------------------------------------------------------
# Table
# --------------------------------------------------------------------------------------------


class ContactTable:
    """Contact geometry over a uniform grid of lateral shifts y [m]; see the module docstring for
    the interface (`at`), the fields and their units."""

    FIELDS = FIELDS
    FLAGS = FLAGS

    def __init__(self, y: np.ndarray, columns: dict, meta: dict, solver: RigidContact | None = None):
        self.y = np.asarray(y, dtype=float)
        self.y.setflags(write=False)
        self.data = np.vstack([np.asarray(columns[f], dtype=float) for f in FIELDS])
        self.data.setflags(write=False)
        self.meta = dict(meta)
        self._solver = solver
        self._y0, self._dy, self._n = float(self.y[0]), float(self.y[1] - self.y[0]), self.y.size
        self._rows = np.ascontiguousarray(self.data.T)  # one row per table point, for the scalar path
        self._flag_rows = np.array([FIELDS.index(f) for f in FLAGS])
        self._value_rows = np.array([i for i, f in enumerate(FIELDS) if f not in FLAGS])

    @property
    def y_max(self) -> float:
        return float(self.y[-1])

    def in_range(self, y) -> bool | np.ndarray:
        return (np.asarray(y) >= self.y[0]) & (np.asarray(y) <= self.y[-1])

    def __getitem__(self, name: str) -> np.ndarray:
        """The tabulated column `name` (a FIELDS entry) over `self.y`."""
        return self.data[FIELDS.index(name)]

    def at(self, y, clip: bool = True) -> ContactState:
        """ContactState at lateral shift(s) y [m]: linear interpolation, flags from the nearest point."""
        if np.ndim(y) == 0:
            t = (float(y) - self._y0) / self._dy
            if not 0.0 <= t <= self._n - 1.0:
                if not clip and not -1e-9 <= t <= self._n - 1 + 1e-9:
                    raise ValueError(f"y = {float(y):g} m outside the contact table (|y| <= {self.y_max:g} m)")
                t = min(max(t, 0.0), self._n - 1.0)
            i0 = min(int(t), self._n - 2)
            w = t - i0
            c0, c1 = self._rows[i0], self._rows[i0 + 1]
            vals = c0 + (c1 - c0) * w
            vals[self._flag_rows] = (c0 if w < 0.5 else c1)[self._flag_rows]
            return ContactState._make(vals.tolist())
        ya = np.asarray(y, dtype=float)
        t = (ya - self._y0) / self._dy
        if not clip and (np.any(t < -1e-9) or np.any(t > self._n - 1 + 1e-9)):
            raise ValueError(f"y outside the contact table (|y| <= {self.y_max:g} m)")
        t = np.clip(t, 0.0, self._n - 1.0)
        i0 = np.minimum(np.floor(t).astype(int), self._n - 2)
        w = t - i0
        d = self.data
        vals = d[:, i0] * (1.0 - w) + d[:, i0 + 1] * w
        nearest = np.where(w < 0.5, i0, i0 + 1)
        vals[self._flag_rows] = d[self._flag_rows][:, nearest]
        return ContactState(*vals)

    def solve(self, y: float) -> dict:
        """Direct solve at y [m] (no interpolation), same fields (for checks)."""
        if self._solver is None:
            raise RuntimeError("this table has no solver attached")
        out = self._solver.solve(float(y))
        out["z_w"] = out["h_axle"] - self.meta["h_axle_0"]
        return out

    def flange_contact_shift(self) -> tuple[float, float]:
        """Smallest shift [m] with flange contact on the left (y > 0) and on the right (y < 0, as a positive number); nan if none."""
        fl, fr = self["flange_L"], self["flange_R"]
        left = self.y[(self.y >= 0) & (fl > 0.5)]
        right = -self.y[(self.y <= 0) & (fr > 0.5)]
        return (float(left.min()) if left.size else math.nan, float(right.min()) if right.size else math.nan)

    def derivatives(self, y: float = 0.0, h: float | None = None) -> dict:
        """Local slopes at y [m] by central differences over +-h (default: one table step):
        conicity = d(delta_r)/dy / 2 [-], contact_angle = d(delta_L - delta_R)/dy / 2 [rad/m],
        roll = d(phi_w)/dy [rad/m]. For the linearisation of the nonlinear model; where delta_r
        jumps close to y (S1002 on 60E1 1:40 near 0.3 mm) this local conicity differs from the
        equivalent conicity at any finite amplitude."""
        h = self._dy if h is None else float(h)
        p, m = self.at(y + h), self.at(y - h)
        return {"conicity": (p.delta_r - m.delta_r) / (4 * h),
                "contact_angle": ((p.delta_L - p.delta_R) - (m.delta_L - m.delta_R)) / (4 * h),
                "roll": (p.phi_w - m.phi_w) / (2 * h)}

    def conicity(self, amplitudes, method: str = "integration") -> np.ndarray:
        """Equivalent conicity [-] at amplitudes [m] from this table's delta_r (see conicity.py)."""
        from .conicity import equivalent_conicity

        return equivalent_conicity(self.y, self["delta_r"], amplitudes, method=method)


def build_table(solver: RigidContact, meta: dict | None = None) -> ContactTable:
    """Solve on the uniform grid -y_max..y_max (settings of `solver`)."""
    cfg = solver.settings
    n = int(round(cfg.y_max / cfg.step))
    y = np.arange(-n, n + 1) * cfg.step
    rows = [solver.solve(float(v)) for v in y]
    h0 = rows[n]["h_axle"]
    columns = {f: np.array([r[f] for r in rows]) if f != "z_w" else np.array([r["h_axle"] - h0 for r in rows]) for f in FIELDS}
    meta = dict(meta or {})
    meta["h_axle_0"] = h0
    return ContactTable(y, columns, meta, solver)


@lru_cache(maxsize=16)
def contact_table(wheel: Profile, rail: Profile, track: TrackGeometry = TrackGeometry(),
                  wheelset: WheelsetGeometry = WheelsetGeometry(), settings: ContactSettings = ContactSettings(),
                  wheel_right: Profile | None = None, rail_right: Profile | None = None) -> ContactTable:
    """The ContactTable of a profile set, computed once per distinct set of arguments (in-memory
    cache; profiles compare by content). About 2-4 s for the default 601 points."""
    solver = RigidContact(wheel, rail, track, wheelset, settings, wheel_right, rail_right)
    meta = {"wheel": wheel.name, "rail": rail.name, "wheel_right": (wheel_right or wheel).name, "rail_right": (rail_right or rail).name,
            "track": asdict(track), "wheelset": asdict(wheelset), "settings": asdict(settings)}
    return build_table(solver, meta)


def static_wheel_load(params) -> float:
    """Nominal vertical wheel load [N] of a vehicle parameter set: its weight over 8 wheels
    (car body, 2 frames, 4 motors, 4 wheelsets; the paper's 19-body vehicle)."""
    p = params
    return p.g * (p.m_c + 2 * p.m_f + 4 * p.m_m + 4 * p.m_w) / 8.0


def geometry_from_scenario(scenario) -> dict:
    """Profiles, TrackGeometry, WheelsetGeometry and wheel load from a scenario's [wheel_rail]
    section (and vehicle.r_0, or with a vehicle file its wheelsets' r0 and its weight over its
    wheels); raises ScenarioError naming the key for a bad value."""
    wr = scenario.wheel_rail
    p = scenario.vehicle.params
    radius, nominal = p.r_0, static_wheel_load(p)
    d = scenario.description
    if d is not None:
        radii = sorted({w.r0 for w in d.wheelsets})
        if len(radii) != 1:
            raise ScenarioError(f"{scenario.vehicle_file!r} has wheelsets with rolling radii {radii} m; allowed with wheel_rail.contact = "
                                "'profiles': wheelsets of one nominal radius (one contact table)", scenario.source, "vehicle.file")
        radius, nominal = radii[0], p.g * sum(b.mass for b in d.bodies) / (2 * len(d.wheelsets))
    wheel = wheel_profile(wr.wheel_profile)
    rail = rail_profile(wr.rail_profile)
    track = TrackGeometry(gauge=wr.gauge, rail_inclination=wr.rail_inclination)
    wheelset = WheelsetGeometry(flange_back=wr.flange_back, wheel_radius=radius)
    if wheelset.flange_back >= track.gauge:
        raise ScenarioError(f"flange-back spacing {wr.flange_back * 1e3:g} mm must be smaller than the gauge {wr.gauge * 1e3:g} mm",
                            scenario.source, "wheel_rail.flange_back")
    load = wr.wheel_load if wr.wheel_load > 0.0 else nominal
    return {"wheel": wheel, "rail": rail, "track": track, "wheelset": wheelset, "wheel_load": load}


def table_from_scenario(scenario, **settings) -> ContactTable:
    """The (cached) ContactTable of a scenario's wheel-rail geometry; `settings` override
    ContactSettings fields (y_max, step, ...)."""
    g = geometry_from_scenario(scenario)
    cfg = ContactSettings(wheel_load=g["wheel_load"], **settings)
    return contact_table(g["wheel"], g["rail"], g["track"], g["wheelset"], cfg)
