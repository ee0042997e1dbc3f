"""Nonlinear wheel-rail forces from real profiles (issue 6, item 4): a contact law with the
`forces(y, psi, ydot, psidot, t) -> (F_y, M_z)` interface of `wheel_rail.ContactLaw`.

Model (per wheelset, straight track, SI units)
---------------------------------------------
u = y - y_t [m] is the wheelset's lateral displacement relative to the track alignment y_t(t)
(`feed.wheel(index, t)` of vehicle_mbs.track.feed.TrackFeed), u' = ydot - ydot_t [m/s]. The rigid contact
geometry of `vehicle_mbs.contact.geometry.ContactTable` is interpolated at u (geometry clamped at
the flange contact shift, see below): rolling radii r_L, r_R, contact angles delta_L, delta_R (to
the track plane, positive when the normal on the wheel points towards the track centre), lateral
contact positions yc_L > 0 > yc_R, Hertz semi-axes a, b and Kalker C11, C22, C23 of each wheel.

- Normal loads: N_i = Q / cos(delta_i), Q the nominal vertical wheel load (the table's
  `wheel_load`): each wheel carries Q vertically. No lateral load transfer is modelled (the model
  has no wheelset roll / vertical DOFs; the roll moment of the lateral forces, ~h F_y / 2 l_0,
  would change N_L - N_R by a few % at flange contact and not at all at small amplitude). With
  N = N_ref of the table the semi-axes a, b are the tabulated ones.
- Creepages, the wheel rolling at Omega = V / r_c (r_c = (r_L + r_R)/2 at u = 0: pure rolling
  when centred):
  xi_i = 1 - r_i / r_c - yc_i psidot / V (longitudinal),
  eta_i = (u'/V - psi) / cos(delta_i) (lateral, in the contact plane),
  phi_i = psidot cos(delta_i) / V -+ sin(delta_i) / r_c (spin [1/m]; - left, + right).
  The lateral velocity of the contact point from the wheelset roll rate is neglected.
- Creep forces (F_x, F_eta) per wheel by the scalar kernel of `creep` (vehicle_mbs.elements.creep:
  'kalker-linear', 'shen-hedrick-elkins', 'polach', the one implementation of the laws) with
  G a b C_ij from the table and the friction mu.
- Into the track frame: F_y = sum_i F_eta,i cos(delta_i) - N_L sin(delta_L) + N_R sin(delta_R)
  + F_flange, M_z = -yc_L F_x,L - yc_R F_x,R. The normal forces' lateral components are the
  gravitational stiffness force -Q (tan delta_L - tan delta_R); the vertical components of the
  creep forces are neglected (no vertical DOF).
- Flange contact: a flange spring k_r (paper Table 1: 500 kN/mm, `FLANGE_STIFFNESS`) acts beyond
  the flange contact shift y_f (`table.flange_contact_shift()`, where the rigid contact climbs
  into the flange root): its force P = k_r (u - y_fL) for u > y_fL (k_r (-u - y_fR) for u < -y_fR)
  is the lateral component of the flange normal force N_f = P / sin(delta_f). The flange contact
  point is the rigid table's point at u (radius r_f, angle delta_f ~ 1.1-1.2 rad, position yc_f,
  ellipse and Kalker coefficients, scaled to N_f: a b ~ N^(2/3)); it carries the creepages of the
  tread formulas with its own r_f, delta_f, yc_f (the large rolling radius gives a large, saturated
  longitudinal creep force: the flange's yaw moment) and the same creep law, limited at mu N_f.
  Two-point contact: the tread of that wheel keeps its geometry frozen at the last tread point
  before y_f and carries the rest of the vertical wheel load, Q minus the vertical component of
  the flange's forces, N_f cos(delta_f) + F_eta,f sin(delta_f) (left wheel; at least 0: the tread
  lifts off when the flange carries Q, the onset of flange climbing, where the lateral to vertical
  force ratio of the wheel is Nadal's; no vertical DOF).
  Why a spring, not the table's rigid contact on the flange: quasi-statically that turns the
  flange into a force step (Q tan delta jumps from ~0.4 Q to ~2.6 Q within one table step) with
  an unbounded stiffness, which the fixed-step implicit integrator with a modified Newton cannot
  follow; the spring is continuous, uses the paper's parameter, and its penetration stays below
  ~0.1 mm at the lateral forces of a hunting limit cycle. `flange_creep=False` drops the flange's
  creep forces and the tread unloading (the spring alone).

Options (constructor): `gravity` (normal forces' lateral components), `spin` (spin creep),
`flange_creep` (creep at the flange point and tread unloading) — all on by default; `speed_of(t)`
gives the speed [m/s] as a function of time (ramps for the bifurcation runs), else the `speed`
attribute is used.

Cost: one Python call per wheelset and Newton iteration, scalar math on a precomputed table of
the 20 values needed (one row lookup, `math` functions): about 4 us per `forces` call on the tread
(Shen-Hedrick-Elkins, this machine), a little more on the flange.
"""

from __future__ import annotations

import math

import numpy as np

from ..elements.creep import kernel

#: Flange contact stiffness k_r [N/m] (paper Table 1: 500 kN/mm).
FLANGE_STIFFNESS = 5e8

_COLS = ("r_L", "r_R", "delta_L", "delta_R", "yc_L", "yc_R", "a_L", "b_L", "a_R", "b_R",
         "C11_L", "C22_L", "C23_L", "C11_R", "C22_R", "C23_R")
#: The values the tread forces need, in the order `ProfileTable.row` returns them.
TREAD = ("r_L", "r_R", "sin_L", "cos_L", "sin_R", "cos_R", "yc_L", "yc_R", "f11_L", "f22_L", "f23_L", "f11_R", "f22_R", "f23_R",
         "N_L", "N_R", "ratio_L", "ratio_R")


class ProfileTable:
    """The per-point values of a ContactTable the force law needs, precomputed (SI):
    r_L, r_R, sin/cos delta, yc_L, yc_R, f11 = G a b C11, f22 = G a b C22, f23 = G (a b)^1.5 C23
    per wheel [N, N, N*m], N = Q / cos delta [N], a, b [m]; plus the flange shifts y_f [m]."""

    def __init__(self, table, flange_stiffness: float = FLANGE_STIFFNESS):
        self.table = table
        meta = table.meta["settings"]
        self.G, self.Q = float(meta["shear_modulus"]), float(meta["wheel_load"])
        y = table.y
        self.y0, self.dy, self.n = float(y[0]), float(y[1] - y[0]), y.size
        yfL, yfR = table.flange_contact_shift()
        # geometry frozen at the last tread point before the flange jump (or the table end)
        self.y_fL = float(yfL) if math.isfinite(yfL) else float(y[-1])
        self.y_fR = float(yfR) if math.isfinite(yfR) else float(-y[0])
        self.u_max = self.y_fL - self.dy * (1.0 if math.isfinite(yfL) else 0.0)
        self.u_min = -self.y_fR + self.dy * (1.0 if math.isfinite(yfR) else 0.0)
        self.k_r = float(flange_stiffness)
        c = {k: np.asarray(table[k], dtype=float) for k in _COLS}
        G, Q = self.G, self.Q
        cols = {"r_L": c["r_L"], "r_R": c["r_R"]}
        for s in ("L", "R"):
            d = c[f"delta_{s}"]
            ab = c[f"a_{s}"] * c[f"b_{s}"]
            cols[f"sin_{s}"], cols[f"cos_{s}"] = np.sin(d), np.cos(d)
            cols[f"yc_{s}"] = c[f"yc_{s}"]
            cols[f"f11_{s}"] = G * ab * c[f"C11_{s}"]
            cols[f"f22_{s}"] = G * ab * c[f"C22_{s}"]
            cols[f"f23_{s}"] = G * ab**1.5 * c[f"C23_{s}"]
            cols[f"N_{s}"] = Q / np.cos(d)
            cols[f"a_{s}"], cols[f"b_{s}"] = c[f"a_{s}"], c[f"b_{s}"]
            cols[f"ratio_{s}"] = np.divide(c[f"a_{s}"], c[f"b_{s}"], out=np.ones_like(ab), where=c[f"b_{s}"] > 0)
        self.names = tuple(cols)
        self.data = np.vstack([cols[k] for k in self.names]).T.copy()  # (n, m)
        self.rows = self.data.tolist()
        i0 = (self.n - 1) // 2
        self.centre = dict(zip(self.names, self.rows[i0]))
        k = [self.names.index(c) for c in TREAD]
        self._tread = [[r[j] for j in k] for r in self.rows]
        self._tread_step = [[b - a for a, b in zip(r0, r1)] for r0, r1 in zip(self._tread[:-1], self._tread[1:])]
        self.r_c = 0.5 * (self.centre["r_L"] + self.centre["r_R"])

    def row(self, u: float) -> list:
        """The `TREAD` values interpolated at u [m] (clamped to the tread range), in that order (the
        hot path: only these columns, steps to the next row precomputed)."""
        if u > self.u_max:
            u = self.u_max
        elif u < self.u_min:
            u = self.u_min
        t = (u - self.y0) / self.dy
        i = min(int(t), self.n - 2)
        w = t - i
        return [a + d * w for a, d in zip(self._tread[i], self._tread_step[i])]

    def point(self, u: float) -> list:
        """Interpolated values at u [m] (clamped to the table), beyond y_f those of the flange point."""
        t = min(max((u - self.y0) / self.dy, 0.0), self.n - 1.0)
        i = min(int(t), self.n - 2)
        w = t - i
        c0, c1 = self.rows[i], self.rows[i + 1]
        return [a + (b - a) * w for a, b in zip(c0, c1)]

    def linear_equivalent(self, h: float = 1e-7) -> dict:
        """The linear Kalker model this table implies at u = 0: f_xi, f_eta [N] per wheel,
        l_0 = (yc_L - yc_R)/2 [m], r_c [m], conicity lambda = (d delta_r/du)/2 [-] (central
        difference over +-h, within the table's centre cells as Exudyn's linearisation sees it)."""
        up, um = dict(zip(self.names, self.point(h))), dict(zip(self.names, self.point(-h)))
        slope = ((up["r_L"] - up["r_R"]) - (um["r_L"] - um["r_R"])) / (2 * h)
        c = self.centre
        return {"f_xi": 0.5 * (c["f11_L"] + c["f11_R"]), "f_eta": 0.5 * (c["f22_L"] + c["f22_R"]),
                "l_0": 0.5 * (c["yc_L"] - c["yc_R"]), "r_c": self.r_c, "conicity": 0.5 * slope,
                "gravitational_stiffness": self.Q * ((up["sin_L"] / up["cos_L"] - up["sin_R"] / up["cos_R"])
                                                     - (um["sin_L"] / um["cos_L"] - um["sin_R"] / um["cos_R"])) / (2 * h)}


class NonlinearContact:
    """Nonlinear wheel-rail forces of one wheelset on real profiles (module docstring).

    table: ProfileTable; creep: one of CREEP_LAWS; friction mu [-]; speed V [m/s]; feed/index: track
    alignment feed (None: perfect track); gravity, spin: include the normal forces' lateral
    components / spin creep; speed_of: optional V(t) [m/s]; flange_creep: creep forces at the
    flange point and the tread unloading by the flange (else the flange is the spring alone).
    """

    def __init__(self, table: ProfileTable, creep: str, friction: float, speed: float, feed=None, index: int = 0,
                 gravity: bool = True, spin: bool = True, speed_of=None, flange_creep: bool = True):
        self._law = kernel(creep)
        self.tab, self.creep, self.mu, self.speed = table, creep, float(friction), float(speed)
        self.feed, self.index = feed, index
        self.gravity, self.spin, self.flange_creep = bool(gravity), bool(spin), bool(flange_creep)
        self.speed_of = speed_of
        i = {k: n for n, k in enumerate(table.names)}
        self._fx = {side: tuple(i[f"{k}_{side}"] for k in ("r", "sin", "cos", "yc", "f11", "f22", "f23", "N", "ratio")) for side in "LR"}

    def wheel_forces(self, u, psi, udot, psidot, V, load_L=1.0, load_R=1.0):
        """Per-wheel tread (F_x, F_eta) [N] on (L, R) and the row used (scalar inputs); load_L,
        load_R: share of the vertical wheel load Q the treads carry (below 1 when a flange takes
        part of it; the ellipse scales as N^(1/3))."""
        tab = self.tab
        r_L, r_R, sL, cL, sR, cR, yL, yR, f11L, f22L, f23L, f11R, f22R, f23R, NL, NR, abL, abR = tab.row(u)
        if load_L != 1.0:
            k2 = load_L ** (2.0 / 3.0)
            f11L, f22L, f23L, NL = f11L * k2, f22L * k2, f23L * load_L, NL * load_L
        if load_R != 1.0:
            k2 = load_R ** (2.0 / 3.0)
            f11R, f22R, f23R, NR = f11R * k2, f22R * k2, f23R * load_R, NR * load_R
        rc = tab.r_c
        xiL = 1.0 - r_L / rc - yL * psidot / V
        xiR = 1.0 - r_R / rc - yR * psidot / V
        lat = udot / V - psi
        etaL, etaR = lat / cL, lat / cR
        if self.spin:
            phL = psidot * cL / V - sL / rc
            phR = psidot * cR / V + sR / rc
        else:
            phL = phR = 0.0
        law, mu = self._law, self.mu
        FxL, FyL = law(xiL, etaL, phL, f11L, f22L, f23L, mu * NL, abL)
        FxR, FyR = law(xiR, etaR, phR, f11R, f22R, f23R, mu * NR, abR)
        return (FxL, FyL, FxR, FyR), (sL, cL, sR, cR, yL, yR, NL, NR)

    def flange_forces(self, u, psi, udot, psidot, V):
        """The flange contact of the wheel beyond its flange shift (None if neither is): side 'L'
        or 'R', P [N] (spring force, lateral component of the flange normal force), N_f [N],
        (F_x, F_eta) [N] at the flange point, its sin/cos delta_f and yc_f [m], and the share of Q
        left on that wheel's tread."""
        tab = self.tab
        if u > tab.y_fL:
            side, P = "L", tab.k_r * (u - tab.y_fL)
        elif u < -tab.y_fR:
            side, P = "R", tab.k_r * (-u - tab.y_fR)
        else:
            return None
        if not self.flange_creep:
            return side, P, 0.0, (0.0, 0.0), (1.0, 0.0, 0.0), 1.0
        v = tab.point(u)
        r, sd, cd, yc, f11, f22, f23, N_ref, ratio = (v[k] for k in self._fx[side])
        N = P / sd
        k = (N / N_ref) ** (1.0 / 3.0)
        rc = tab.r_c
        xi = 1.0 - r / rc - yc * psidot / V
        eta = (udot / V - psi) / cd
        phi = (psidot * cd / V + (-sd if side == "L" else sd) / rc) if self.spin else 0.0
        F = self._law(xi, eta, phi, f11 * k * k, f22 * k * k, f23 * k * k * k, self.mu * N, ratio)
        vertical = N * cd + (F[1] if side == "L" else -F[1]) * sd  # flange forces' vertical part on the wheel
        load = max(1.0 - vertical / tab.Q, 0.0)
        return side, P, N, F, (sd, cd, yc), load

    def forces(self, y, psi, ydot, psidot, t):
        if self.feed is not None:
            y_t, ydot_t = self.feed.wheel(self.index, t)
            u, udot = y - y_t, ydot - ydot_t
        else:
            u, udot = y, ydot
        V = self.speed if self.speed_of is None else self.speed_of(t)
        tab = self.tab
        if u > tab.y_fL or u < -tab.y_fR:
            return self._two_point(u, psi, udot, psidot, V)
        (FxL, FyL, FxR, FyR), (sL, cL, sR, cR, yL, yR, NL, NR) = self.wheel_forces(u, psi, udot, psidot, V)
        F_y = FyL * cL + FyR * cR
        if self.gravity:
            F_y += -NL * sL + NR * sR
        return F_y, -yL * FxL - yR * FxR

    def _two_point(self, u, psi, udot, psidot, V):
        """F_y [N], M_z [N*m] with one wheel on its flange: flange point plus the unloaded treads."""
        side, P, _, (Fx_f, Fy_f), (_, cf, yf), load = self.flange_forces(u, psi, udot, psidot, V)
        loads = (load, 1.0) if side == "L" else (1.0, load)
        (FxL, FyL, FxR, FyR), (sL, cL, sR, cR, yL, yR, NL, NR) = self.wheel_forces(u, psi, udot, psidot, V, *loads)
        F_y = FyL * cL + FyR * cR + (-P if side == "L" else P) + Fy_f * cf
        if self.gravity:
            F_y += -NL * sL + NR * sR
        return F_y, -yL * FxL - yR * FxR - yf * Fx_f

    def forces_array(self, u, psi, udot, psidot, V=None):
        """F_y [N], M_z [N*m] for arrays of relative motion (recording; loops over the scalar law)."""
        V = self.speed if V is None else V
        V = np.broadcast_to(np.asarray(V, dtype=float), np.shape(u))
        out = np.array([self._rel(*args) for args in zip(np.ravel(u), np.ravel(psi), np.ravel(udot), np.ravel(psidot), np.ravel(V))])
        if out.size == 0:
            return np.zeros(np.shape(u)), np.zeros(np.shape(u))
        return out[:, 0].reshape(np.shape(u)), out[:, 1].reshape(np.shape(u))

    def _rel(self, u, psi, udot, psidot, V):
        feed, speed_of, speed = self.feed, self.speed_of, self.speed
        try:
            self.feed, self.speed_of, self.speed = None, None, V
            return self.forces(u, psi, udot, psidot, 0.0)
        finally:
            self.feed, self.speed_of, self.speed = feed, speed_of, speed


def profile_table(scenario) -> ProfileTable:
    """The ProfileTable of a scenario's wheel-rail geometry (one per cached ContactTable)."""
    from ..contact.geometry import table_from_scenario

    table = table_from_scenario(scenario)
    pt = _CACHE.get(id(table))
    if pt is None or pt.table is not table:
        pt = _CACHE[id(table)] = ProfileTable(table)
    return pt


_CACHE: dict = {}


def nonlinear_contact(scenario, j: int, feed=None, table: ProfileTable | None = None, **options) -> NonlinearContact:
    """The nonlinear contact law of wheelset j (1-based) of `scenario` (wheel_rail.creep, friction,
    run.speed); feed: track alignment feed (index j - 1); table: a ProfileTable in place of the
    scenario's (e.g. of other contact points); options: gravity, spin, speed_of."""
    wr = scenario.wheel_rail
    return NonlinearContact(table or profile_table(scenario), wr.creep, wr.friction, scenario.run.speed, feed, j - 1, **options)


def linearisation_check(scenario, speed: float | None = None, gravity: bool = False, spin: bool = False) -> dict:
    """The 'must show' of issue 6: the profile-contact Exudyn model linearised at the centred
    position (Exudyn's numerical Jacobian) against the eigen model of the paper with the linear
    Kalker coefficients and equivalent conicity the contact table implies at u = 0.

    The eigen model gets f_xi = G a b C11, f_eta = G a b C22 (per wheel, at u = 0), l_0 =
    (yc_L - yc_R)/2, creep_scale 1 and conicity lambda r_0 / r_c (lambda = half the delta_r slope
    at 0; r_0 / r_c because the linear model divides by the vehicle's r_0, the nonlinear law by the
    centred rolling radius r_c). gravity and spin default to off in the nonlinear law: the linear
    model has neither (like with like). Returns both hunting eigenvalues [1/s], their relative
    difference, and the implied values.
    """
    from ..linear.assembly import LinearModel
    from ..linear.modes import compute_modes
    from ..scenario import load_scenario
    from .builder import build_model
    from ..multibody.linearize import eigen
    from .linearize import linearize

    V = scenario.run.speed if speed is None else float(speed)
    eq = profile_table(scenario).linear_equivalent()
    model = build_model(scenario, contact=lambda sc, j: nonlinear_contact(sc, j, gravity=gravity, spin=spin))
    s_nl, _ = eigen(*linearize(model, V))
    vehicle = {"preset": scenario.vehicle.name, **scenario.vehicle_overrides, "f_xi": eq["f_xi"], "f_eta": eq["f_eta"], "l_0": eq["l_0"]}
    conicity = eq["conicity"] * scenario.vehicle.params.r_0 / eq["r_c"]
    yd = scenario.yaw_damper
    lin = load_scenario(scenario.vehicle.name, {"vehicle": vehicle, "wheel_rail": {"conicity": conicity, "creep_scale": 1.0},
                                                "yaw_damper": {"model": yd.model, "k_series": yd.k_series, "c": yd.c, "b": yd.b}})
    modes = compute_modes(LinearModel.from_scenario(lin), V, scenario.stability.max_frequency, scenario.stability.hunting)
    if modes.hunting is None:
        raise RuntimeError(f"the linear model has no hunting mode at {V * 3.6:.1f} km/h")
    s_lin = complex(modes.eigenvalues[modes.hunting])
    s_mbs = complex(s_nl[np.argmin(np.abs(s_nl - s_lin))])
    return {"speed": V, "s_linear": s_lin, "s_nonlinear": s_mbs, "relative_difference": abs(s_mbs - s_lin) / abs(s_lin),
            "zeta_linear": s_lin.real / abs(s_lin), "zeta_nonlinear": s_mbs.real / abs(s_mbs),
            "implied": {**eq, "conicity_linear_model": conicity}, "gravity": gravity, "spin": spin}
