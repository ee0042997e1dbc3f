"""Kinematic trolleys: the frames along the track to which bodies are held, moving at the running speed.

Every body with motions held to the track (builder: the reference body's longitudinal motion, a
non-spinning wheelset's pitch, the bounce and roll of rigid normal contact, bodies locked to the
track) has a trolley: a frame that moves along the track centre line (multibody.track) at the
body's nominal distance s_b(t) = x_b - s_origin + D(t) (D = V t at constant speed, else the
distance travelled by the speed law, vehicle_mbs.motion), with origin P_b = O(s_b) + R_t(s_b) (0, y_b,
z_b) (the body's reference centre of gravity carried along the track) and rotation R_t(s_b) =
Rz(heading) Rx(roll). The body is held to it by Exudyn ObjectJointGeneric between a ground marker and
the body's centre of gravity, whose offset user function gives the trolley pose (Exudyn applies the
offset rotation, Tait-Bryan Rxyz angles, to the ground joint frame, and the translation offsets in
that rotated frame: checked with one body). Each locked rotation is one joint of its own: Exudyn's
equation for one locked axis (e.g. pitch: t_x(trolley) . t_z(body) = 0) is then exact and, on
straight track, the same as the coordinate locks it replaces (theta = 0, phi = 0); the
translations share the first joint. On straight track P_b = (x_b + V t, y_b, z_b) and R_t = I: the
trolley of x = x_0 + V t. SI units.
"""

from __future__ import annotations

import math

import numpy as np

from . import kernels
from .track import ideal

TRANSLATIONS = ("x", "y", "z")
ROTATIONS = ("roll", "pitch", "yaw")


class Trolleys:
    """The trolley poses of the held bodies on the current track (`track`, set by builder.set_track).
    speed [m/s]; clock: the builder's dict whose 'static' entry freezes the time at 0; motion: a
    speed law of vehicle_mbs.motion whose distance(t) [m] moves the trolleys (None: speed t)."""

    def __init__(self, speed: float, clock: dict, motion=None):
        self.speed, self.clock, self.motion = float(speed), clock, motion
        self.track = ideal()
        self._rows = np.zeros((6, 0))
        self.refs: list[tuple] = []
        self._cache: dict = {}
        self._O = np.empty(3)

    def set_track(self, track) -> None:
        self.track = track
        self._rows = np.ascontiguousarray(track.rows, dtype=float)
        self._cache.clear()

    def add(self, cg) -> int:
        """A trolley for a body with reference centre of gravity cg [m]; returns its index."""
        self.refs.append(tuple(float(c) for c in cg))
        return len(self.refs) - 1

    def offsets(self, k: int, t: float, translations: tuple) -> list:
        """The joint offsets of trolley k at time t [s]: the trolley origin in the trolley frame for
        the held translations (0 for free ones) [m] and its Rxyz angles [rad]."""
        t = 0.0 if self.clock["static"] else t
        key = (k, t, translations)
        hit = self._cache.get(key)
        if hit is None:
            if len(self._cache) > 256:
                self._cache.clear()
            local, angles = self._pose(k, t)
            hit = self._cache[key] = [local[i] if m in translations else 0.0 for i, m in enumerate(TRANSLATIONS)] + angles
        return hit

    def _pose(self, k: int, t: float):
        x, y, z = self.refs[k]
        tr = self.track
        s = x - tr.s_origin + (self.speed * t if self.motion is None else self.motion.distance(t))
        if self._rows.shape[1] < 2:
            return [s + tr.s_origin, y, z], [0.0, 0.0, 0.0]
        O = self._O
        h, r, _ = kernels._track_sample(self._rows, tr.s0, tr.ds, s, O)
        ch, sh, cr, sr = math.cos(h), math.sin(h), math.cos(r), math.sin(r)
        # R_t^T O + (0, y, z): the trolley origin in its own frame
        local = [ch * O[0] + sh * O[1], -sh * cr * O[0] + ch * cr * O[1] + sr * O[2] + y, sh * sr * O[0] - ch * sr * O[1] + cr * O[2] + z]
        # Rz(h) Rx(r) = Rx(a) Ry(b) Rz(c)
        angles = [math.atan2(ch * sr, cr), math.asin(max(-1.0, min(1.0, sh * sr))), math.atan2(sh * cr, ch)]
        return local, angles
