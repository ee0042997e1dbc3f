"""User force and mass terms of the 3-D vehicle: the elements Exudyn has no connector for.

`AxialElements` holds, vectorised, every yaw damper (the paper's three-parameter model with its
virtual mass, or a limiting model), secondary Maxwell damper and bump stop of a vehicle, as ONE
ObjectGenericODE2 over the rigid-body nodes they join and their internal coordinates. Each
element acts along its axis a, fixed in body A, between point P_A on body A and P_B on body B:

    elongation delta(q) = e . (P_B - P_A) - delta_0,  e = R_A a   [m]

with its gradient g = d delta / dq (lever arms of the body points, `kernels._point`), rate and convective second
derivative. Internal coordinates [m]:

- yaw damper, three-parameter / no-inerter: s, the elongation of the series spring k (the virtual
  mass's displacement along the axis from the car body point). The damper part (c, inertance b) has
  elongation delta_c = delta - s. Series spring: potential k s^2 / 2. Damping force F_c(delta_c')
  (linear c, or the bilinear blow-off law) plus end stop F_stop(delta_c). Inerter: kinetic energy
  b delta_c'^2 / 2, i.e. the mass term b g_c g_c^T with g_c = grad delta_c, and its velocity term
  -b g_c (q_dot^T Hess(delta_c) q_dot). Virtual mass m_cx: kinetic energy m (x_vm')^2 / 2 of its
  motion along the reference axis e0 only, x_vm = e0 . P_A + s (as the paper's model: no transverse
  mass), mass term m h h^T, h = grad x_vm, with its velocity term.
- pure-damping: no s (k -> inf): damper and inerter on delta, virtual mass on P_A.
  pure-stiffness: no s (c -> inf): spring k on delta, virtual mass on P_B, b has no effect.
- Maxwell: u, the stroke of its damper: force K (Delta - u) = C u', Delta = -delta (body A minus
  body B along the axis, the sign of docs/model.md). Massless (a tiny regularising mass in time
  integration only, see builder.STROKE_MASS).
- bump stop: F = k_stop (|delta| - clearance) sign(delta) beyond the clearance.

Generalised forces on the Rxyz node coordinates: Q = -F g (F the element force along delta,
tension positive). SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kernels


@dataclass(frozen=True)
class AxialSpec:
    """One element: name, kind ('yaw_damper', 'maxwell', 'bump_stop'), the rigid-node slots of its
    bodies A and B in the object's node list, the points [m] in each body frame (from the centre of
    gravity), axis a in A's frame, reference elongation delta_0 [m], the slot of its internal
    coordinate (None if none) and its parameters (SI)."""

    name: str
    kind: str
    slot_a: int
    slot_b: int
    r_a: tuple
    r_b: tuple
    axis: tuple
    delta0: float
    internal: int | None
    params: dict


class AxialElements:
    """Force and mass user functions of all axial user elements over one set of nodes.

    rigid_refs: (m, 3) reference positions [m] of the m rigid nodes (object coordinates 6 i .. 6 i + 5);
    internal coordinates follow at 6 m + j. `stroke_mass` [kg] on each Maxwell stroke (0 = massless).
    The arithmetic is `kernels.axial_terms` (compiled); the last evaluation is cached, as Exudyn asks
    for the mass matrix and the forces at the same state.
    """

    KINDS = {"three-parameter": 0, "no-inerter": 0, "pure-damping": 1, "pure-stiffness": 2}

    def __init__(self, specs: list[AxialSpec], rigid_refs: np.ndarray, n_internal: int, stroke_mass: float = 0.0):
        self.specs = specs
        self.refs = np.ascontiguousarray(rigid_refs, dtype=float)
        self.m = len(self.refs)
        self.n = 6 * self.m + n_internal
        self.stroke_mass = float(stroke_mass)
        ia = np.array([s.slot_a for s in specs], dtype=np.int64)
        ib = np.array([s.slot_b for s in specs], dtype=np.int64)
        kind = [self.KINDS[s.params["model"]] if s.kind == "yaw_damper" else {"maxwell": 3, "bump_stop": 4}[s.kind] for s in specs]
        p = [s.params for s in specs]
        stiff = lambda q: q["stiffness"] if "stiffness" in q else q.get("k_series", 0.0)  # noqa: E731
        k = [float(stiff(q)) for q in p]
        c = [float(q.get("damping", q.get("c", 0.0))) if s.kind != "bump_stop" else 0.0 for s, q in zip(specs, p)]
        b = [float(q["b"]) if q.get("model") in ("three-parameter", "pure-damping") else 0.0 for q in p]
        m_vm = [float(q.get("virtual_mass", 0.0)) for q in p]
        blow = [float(q.get("blow_off_force", math.inf)) for q in p]
        ratio = [float(q.get("blow_off_ratio", 0.1)) for q in p]
        limit = [float(q["clearance"]) if s.kind == "bump_stop" else float(q.get("stroke_limit", math.inf)) for s, q in zip(specs, p)]
        k_stop = [float(q.get("stop_stiffness", 5e7)) for q in p]
        col_s = np.array([self.n if s.internal is None else 6 * self.m + s.internal for s in specs], dtype=np.int64)
        cols = np.concatenate([6 * ia[:, None] + np.arange(6)[None, :], 6 * ib[:, None] + np.arange(6)[None, :], col_s[:, None]], axis=1)
        # the kernel's two tables, one row per element (kernels.AXIAL_INTS and the 13 columns, AXIAL_FLOATS)
        self._ints = np.ascontiguousarray(np.column_stack([ia, ib, kind, col_s, cols]), dtype=np.int64)
        self._floats = np.ascontiguousarray(np.column_stack([[s.r_a for s in specs], [s.r_b for s in specs], [s.axis for s in specs],
                                                             [s.delta0 for s in specs], k, c, b, m_vm, blow, ratio, limit, k_stop]), dtype=float)
        self._force = np.zeros(self.n)
        self._mass = np.zeros((self.n, self.n))
        self.outputs = np.zeros((len(specs), 2))
        self._key = None

    def evaluate(self, q, qd):
        """Generalised forces (n,) [N, N*m] and mass matrix (n, n) [kg, kg*m, kg*m^2] at (q, qd)."""
        q, qd = list(q), list(qd)  # Exudyn passes lists; the cache compares them in C
        if (q, qd) != self._key:
            kernels.axial_terms(np.asarray(q, dtype=float), np.asarray(qd, dtype=float), self.refs, self._ints, self._floats,
                                self.stroke_mass, self._force, self._mass, self.outputs)
            self._key = (q, qd)
        return self._force, self._mass

    # -- Exudyn user functions (Exudyn copies the returned arrays into its own) -----------------------
    def force(self, mbs, t, itemNumber, q, qd):
        return self.evaluate(q, qd)[0]

    def mass(self, mbs, t, itemNumber, q, qd):
        return self.evaluate(q, qd)[1]

    def element_outputs(self, q, qd):
        """Per element: elongation delta [m] and its rate [m/s] (arrays over elements)."""
        self.evaluate(q, qd)
        return self.outputs[:, 0].copy(), self.outputs[:, 1].copy()
