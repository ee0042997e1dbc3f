"""Wheel-rail forces of all wheelsets of the 3-D vehicle in one vectorised user function.

Contact 'conicity' (the paper's model, per wheel): coned wheels of equivalent conicity lambda on
knife-edge rails at +- l0 from the track centre line, in the track frame (multibody.track) at the
wheelset's distance along the track. For wheel i (sigma = +1 left, -1 right) of a wheelset with
centre p, rotation R and lateral position y_rel (p in the track frame) relative to the track:

- rolling radius r_i = r0 + sigma lambda y_rel; the contact point is the wheel's material point at
  lever rho_i = R (0, sigma l0, -r_i) from the centre;
- the wheelset does not spin in the model: its nominal rotation Omega = V / r0 about the axle
  e = R e_y enters the contact point's material velocity v_i = p_dot + (omega + Omega e) x rho_i;
- creepages (track frame, rails at rest) xi_i = v_i,x / V, eta_i = v_i,y / V; linear Kalker
  forces F_x = -f_xi xi, F_y = -f_eta eta (spin neglected, as in the paper), applied at the contact
  point (so they also pitch and roll the wheelset: the pitch is held by the non-spinning joint);
- normal contact 'elastic': N_i = k_r d_i for a penetration d_i > 0 (d_i = rail height minus the
  contact point's height, in the track frame: the rail plane rolls with cant and cross level), along
  the cone's normal (0, -sigma sin(gamma), cos(gamma)) rotated with the wheelset's roll relative to
  the rail plane, tan(gamma) = lambda; a gauge deviation g moves each rail outward by g/2 (both rolling
  radii change by -lambda g/2); with 'rigid' the builder holds the wheelset's bounce and
  roll by constraints instead and N is their reaction (the paper's assumption);
- gyroscopic moment of the spin: -I_y Omega (omega x e) (omega: the wheelset's angular velocity).

Generalised forces on each Rxyz node: the sum of the contact forces on x, y, z and G^T (sum of the
moments about the centre of gravity) on the angles. SI units.
"""

from __future__ import annotations

import math

import numpy as np

from . import kernels
from .track import TrackTable, ideal


class ConicityContact:
    """Per-wheel conicity contact of k wheelsets (see module docstring).

    refs (k, 3) [m] centre reference positions; r0, l0 [m], f_xi, f_eta [N], spin_inertia [kg*m^2]
    per wheelset (arrays); conicity [-]; speed [m/s]; normal 'elastic' (with k_r [N/m]) or 'rigid';
    gyroscopic: include the spin's gyroscopic moment; roll_creep: the roll rate in the contact
    points' velocity (False: left out, as textbook creepages do). The track is set by `set_track`.
    """

    def __init__(self, refs, r0, l0, f_xi, f_eta, spin_inertia, conicity: float, speed: float, normal: str = "elastic",
                 k_r: float = 5e8, gyroscopic: bool = True, roll_creep: bool = True):
        self.refs = np.asarray(refs, dtype=float)
        self.k = len(self.refs)
        self.r0, self.l0 = np.asarray(r0, dtype=float), np.asarray(l0, dtype=float)
        self.f_xi, self.f_eta = np.asarray(f_xi, dtype=float), np.asarray(f_eta, dtype=float)
        self.I_y = np.asarray(spin_inertia, dtype=float)
        self.conicity, self.speed, self.normal, self.k_r = float(conicity), float(speed), normal, float(k_r)
        self.gyroscopic, self.roll_creep = gyroscopic, roll_creep
        self.preload = np.zeros((self.k, 2))  # static penetration per wheel [m] set by the builder's levelling
        gamma = math.atan(self.conicity)
        self.sin_g, self.cos_g = math.sin(gamma), math.cos(gamma)
        self.motion = None  # a speed law (vehicle_mbs.motion) that sets `speed` at each call's time, or None
        self._Q = np.zeros(6 * self.k)
        self._wheel = np.zeros((self.k, 2, 8))
        # the kernel's parameters (kernels.CONICITY_PARAMETERS; the track's and V set at each call) and
        # per-wheelset table (kernels.CONICITY_WHEELSET, the preloads set by set_static_load)
        self._par = np.array([0.0, 0.0, 0.0, self.conicity, self.speed, float(normal == "elastic"), self.k_r, self.sin_g, self.cos_g,
                              float(gyroscopic), float(roll_creep)])
        self._ws = np.ascontiguousarray(np.column_stack([self.refs, self.r0, self.l0, self.f_xi, self.f_eta, self.I_y, self.preload]))
        self.set_track(ideal())

    def set_track(self, track: TrackTable) -> None:
        """The track the wheelsets run on (multibody.track.TrackTable)."""
        self.track = track
        self._rows = np.ascontiguousarray(track.rows, dtype=float)
        self._par[:3] = track.s0, track.ds, track.s_origin
        self._key = None
        self.s_last = np.full(self.k, np.nan)  # each wheelset's distance along the track at the last call [m]

    def set_static_load(self, k: int, side: int, load: float) -> None:
        """Static penetration of wheel (k, side) [m] that carries `load` [N] at the reference position."""
        self.preload[k, side] = load / self.k_r
        self._ws[k, 8 + side] = self.preload[k, side]
        self._key = None

    def kick_pose(self, k: int, y: float) -> tuple[float, float]:
        """Rise [m] and roll [rad] that keep both wheels of wheelset k shifted by y [m] on their
        cones: 0 and lambda y / l0."""
        return 0.0, self.conicity * y / self.l0[k]

    def _call(self, q, qd):
        # the last call's outputs stand when the state and the speed are the same (the recorder asks at
        # the state of the solver's last force call): q, qd as lists, compared in C
        key = (_as_list(q), _as_list(qd), self.speed)
        if key == self._key:
            return
        self._par[4] = self.speed
        kernels.conicity_contact(np.asarray(q, dtype=float), np.asarray(qd, dtype=float), self._rows, self._par, self._ws, self.s_last,
                                 self._Q, self._wheel)
        self._key = key

    def evaluate(self, t, q, qd):
        """Per wheelset and wheel (k, 2): creepages xi, eta [-], normal force N [N], creep forces F_x,
        F_y [N] (rail frame), the total contact force on the wheel, lateral Y and vertical Qz [N]
        (track frame; with rigid normal contact the constraint's share is not included), the lateral
        position relative to the track y_rel [m] (k,); and the generalised forces Q (k, 6)."""
        if self.motion is not None:
            self.speed = self.motion(t)
        self._call(q, qd)
        w = self._wheel
        return {"xi": w[:, :, 0].copy(), "eta": w[:, :, 1].copy(), "N": w[:, :, 2].copy(), "Fx": w[:, :, 3].copy(),
                "Fy": w[:, :, 4].copy(), "y_rel": w[:, 0, 5].copy(), "Y": w[:, :, 6].copy(), "Qz": w[:, :, 7].copy(),
                "Q": self._Q.reshape(self.k, 6).copy()}

    def force(self, mbs, t, itemNumber, q, qd):
        if self.motion is not None:
            self.speed = self.motion(t)
        self._call(q, qd)
        return self._Q  # Exudyn copies it into its own vector


def _as_list(x) -> list:
    """x (a list from Exudyn, or an array) as a list of floats."""
    return x if isinstance(x, list) else np.asarray(x, dtype=float).tolist()
