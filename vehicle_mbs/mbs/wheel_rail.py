"""Wheel-rail forces as a user force on each wheelset node (generalized forces on y and psi).

A contact law is any object with a `speed` [m/s] attribute and a method
`forces(y, psi, ydot, psidot, t) -> (F_y [N], M_z [N*m])`; nonlinear contact and track input
(later issues) are other classes with the same method.
"""

from __future__ import annotations

from typing import Protocol

import exudyn.itemInterface as eii

from .elements import Assembly


class ContactLaw(Protocol):
    speed: float

    def forces(self, y: float, psi: float, ydot: float, psidot: float, t: float) -> tuple[float, float]:
        """Lateral force F_y [N] and yaw moment M_z [N*m] on the wheelset from y [m], psi [rad], their rates, t [s]."""


class LinearKalker:
    """Linear Kalker creep with equivalent conicity, spin neglected (docs/model.md).

    f_xi, f_eta: creep coefficients per wheel [N] (creep scale included); l_0: half contact spot
    distance [m]; r_0: rolling radius [m]; conicity [-]; speed V [m/s].
    """

    def __init__(self, f_xi: float, f_eta: float, l_0: float, r_0: float, conicity: float, speed: float):
        self.f_xi, self.f_eta, self.l_0, self.r_0 = f_xi, f_eta, l_0, r_0
        self.conicity, self.speed = conicity, speed

    def forces(self, y, psi, ydot, psidot, t):
        V = self.speed
        F_y = -2.0 * self.f_eta * (ydot / V - psi)
        M_z = -2.0 * self.f_xi * self.l_0 * (self.l_0 * psidot / V + self.conicity * y / self.r_0)
        return F_y, M_z


def add_wheel_rail(asm: Assembly, j: int, contact: ContactLaw) -> int | None:
    """Add the contact forces of `contact` on wheelset j as a Python forceUserFunction; None if it is fixed."""
    name = f"wheelset{j}"
    if not asm.bodies[name].moves:
        return None
    if asm.bodies[name].coordinates != ("y", "psi"):
        raise ValueError(f"{name} must move in y and psi for wheel-rail forces, has {asm.bodies[name].coordinates}")

    def force(mbs, t, itemNumber, q, q_t):
        return list(contact.forces(q[0], q[1], q_t[0], q_t[1], t))

    number = asm.mbs.AddObject(eii.ObjectGenericODE2(name=f"wheel_rail{j}", nodeNumbers=[asm.nodes[name]], forceUserFunction=force))
    asm.objects["wheel_rail"].append(number)
    return number
