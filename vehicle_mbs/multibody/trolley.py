"""Kinematic trolleys: the frames along the track to which bodies are held, moving at the running speed.

Every body with motions held to the track (builder: the reference body's longitudinal motion, a
non-spinning wheelset's pitch, the bounce and roll of rigid normal contact, bodies locked to the
track) has a trolley: a frame that moves along the track centre line (multibody.track) at the
body's nominal distance s_b(t) = x_b - s_origin + D(t) (D = V t at constant speed, else the
distance travelled by the speed law, vehicle_mbs.motion), with origin P_b = O(s_b) + R_t(s_b) (0, y_b,
z_b) (the body's reference centre of gravity carried along the track) and rotation R_t(s_b) =
Rz(heading) Rx(roll). A trolley is an Exudyn ObjectGround whose reference position and rotation
are that pose (`place`: the simulation's pre-step sets them at the end time of each step, the only
time at which Exudyn's implicit solvers evaluate the constraints within it; at rest they hold the
pose at t = 0); the body is held to it by ObjectJointGeneric between a marker at the trolley's
origin and the body's centre of gravity. Each locked rotation is one joint of its own: Exudyn's
equation for one locked axis (e.g. pitch: t_x(trolley) . t_z(body) = 0) is then exact and, on
straight track, the same as the coordinate locks it replaces (theta = 0, phi = 0); the
translations share the first joint. On straight track P_b = (x_b + V t, y_b, z_b) and R_t = I: the
trolley of x = x_0 + V t. SI units.
"""

from __future__ import annotations

import exudyn.itemInterface as eii
import numpy as np

from . import kernels
from .track import ideal

TRANSLATIONS = ("x", "y", "z")
ROTATIONS = ("roll", "pitch", "yaw")


class Trolleys:
    """The trolleys of the held bodies of system `mbs` on the current track (`track`, set by
    builder.set_track). speed [m/s]; motion: a speed law of vehicle_mbs.motion whose distance(t) [m]
    moves the trolleys (None: speed t)."""

    def __init__(self, mbs, speed: float, motion=None):
        self.mbs, self.speed, self.motion = mbs, float(speed), motion
        self.track = ideal()
        self._rows = np.zeros((6, 0))
        self.refs = np.zeros((0, 3))
        self.grounds: list[int] = []
        self._placed: list[int] = []  # the trolleys whose origin matters (they hold translations)
        self._P, self._R = np.zeros((0, 3)), np.zeros((0, 3, 3))

    def set_track(self, track) -> None:
        """Run on `track` (multibody.track.TrackTable); the trolleys are placed at t = 0."""
        self.track = track
        self._rows = np.ascontiguousarray(track.rows, dtype=float)
        self.place(0.0)

    def add(self, cg, translations: bool = True) -> int:
        """A trolley for a body with reference centre of gravity cg [m] that holds some of the body's
        translations (else rotations only: its origin is not needed and `place` leaves it); returns
        the marker (Exudyn MarkerBodyRigid) at its origin."""
        self.refs = np.vstack([self.refs, np.asarray(cg, dtype=float)])
        self._P, self._R = np.zeros((len(self.refs), 3)), np.zeros((len(self.refs), 3, 3))
        ground = self.mbs.AddObject(eii.ObjectGround(referencePosition=[float(c) for c in cg]))
        self.grounds.append(ground)
        if translations:
            self._placed.append(len(self.grounds) - 1)
        return self.mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))

    def poses(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Origins (k, 3) [m] and rotations (k, 3, 3) of the k trolleys at time t [s]."""
        tr = self.track
        D = self.speed * t if self.motion is None else self.motion.distance(t)
        kernels.trolley_poses(self._rows, tr.s0, tr.ds, tr.s_origin, D, self.refs, self._P, self._R)
        return self._P, self._R

    def place(self, t: float) -> None:
        """Move every trolley of the system to its pose at time t [s]."""
        P, R = self.poses(t)
        mbs, grounds = self.mbs, self.grounds
        for k in self._placed:
            mbs.SetObjectParameter(grounds[k], "referencePosition", P[k])
        for k, ground in enumerate(grounds):
            mbs.SetObjectParameter(ground, "referenceRotation", R[k])
