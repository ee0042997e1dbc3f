"""Compiled (numba) kernels of the user elements: the per-step hot path of the 3-D vehicle.

Exudyn calls the Python user functions several times per Newton iteration; numpy on arrays of a few
elements costs far more in call overhead than in arithmetic (about 1.7 ms per evaluation of the
yaw and Maxwell dampers, measured). These kernels do the same arithmetic as scalar loops compiled by
numba (`cache=True`: compiled once per machine). Conventions are those of `rigid` (Rxyz nodes) and
`forces` / `wheel_rail` (the physics, documented there). SI units.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _rotation(t0, t1, t2, R):
    c0, s0, c1, s1, c2, s2 = math.cos(t0), math.sin(t0), math.cos(t1), math.sin(t1), math.cos(t2), math.sin(t2)
    R[0, 0] = c1 * c2
    R[0, 1] = -c1 * s2
    R[0, 2] = s1
    R[1, 0] = c0 * s2 + s0 * s1 * c2
    R[1, 1] = c0 * c2 - s0 * s1 * s2
    R[1, 2] = -s0 * c1
    R[2, 0] = s0 * s2 - c0 * s1 * c2
    R[2, 1] = s0 * c2 + c0 * s1 * s2
    R[2, 2] = c0 * c1


@njit(cache=True)
def _rates(t0, t1, d0, d1, d2, G, w, a):
    """G (omega = G theta_dot), omega and the convective angular acceleration G_dot theta_dot."""
    c0, s0, c1, s1 = math.cos(t0), math.sin(t0), math.cos(t1), math.sin(t1)
    G[0, 0], G[1, 0], G[2, 0] = 1.0, 0.0, 0.0
    G[0, 1], G[1, 1], G[2, 1] = 0.0, c0, s0
    G[0, 2], G[1, 2], G[2, 2] = s1, -s0 * c1, c0 * c1
    for i in range(3):
        w[i] = G[i, 0] * d0 + G[i, 1] * d1 + G[i, 2] * d2
    # d/dt (Rx e_y) = (d0 e_x) x (Rx e_y); d/dt (Rx Ry e_z) = (d0 e_x + d1 Rx e_y) x (Rx Ry e_z)
    ey0, ey1, ey2 = 0.0, c0, s0
    ez0, ez1, ez2 = s1, -s0 * c1, c0 * c1
    # (d0 e_x) x ey = d0 (0, -ey2, ey1)
    a[0] = 0.0
    a[1] = -d0 * ey2 * d1
    a[2] = d0 * ey1 * d1
    u0, u1, u2 = d0 + d1 * ey0, d1 * ey1, d1 * ey2
    a[0] += d2 * (u1 * ez2 - u2 * ez1)
    a[1] += d2 * (u2 * ez0 - u0 * ez2)
    a[2] += d2 * (u0 * ez1 - u1 * ez0)


@njit(cache=True)
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True)
def _body(q, qd, k, ref, p, v, R, G, w, a):
    """State of rigid node k (coordinates 6k .. 6k+5)."""
    o = 6 * k
    for i in range(3):
        p[i] = ref[k, i] + q[o + i]
        v[i] = qd[o + i]
    _rotation(q[o + 3], q[o + 4], q[o + 5], R)
    _rates(q[o + 3], q[o + 4], qd[o + 3], qd[o + 4], qd[o + 5], G, w, a)


@njit(cache=True)
def _point(r_local, p, v, R, G, w, a, lever, pos, vel, J, acc):
    """Lever R r, position, velocity, Jacobian J (3 x 6) and convective acceleration of a body point."""
    for i in range(3):
        lever[i] = R[i, 0] * r_local[0] + R[i, 1] * r_local[1] + R[i, 2] * r_local[2]
    # t = w x lever; acc = w x t + a x lever (scalars: no heap arrays on the hot path)
    t0 = w[1] * lever[2] - w[2] * lever[1]
    t1 = w[2] * lever[0] - w[0] * lever[2]
    t2 = w[0] * lever[1] - w[1] * lever[0]
    pos[0], pos[1], pos[2] = p[0] + lever[0], p[1] + lever[1], p[2] + lever[2]
    vel[0], vel[1], vel[2] = v[0] + t0, v[1] + t1, v[2] + t2
    acc[0] = (w[1] * t2 - w[2] * t1) + (a[1] * lever[2] - a[2] * lever[1])
    acc[1] = (w[2] * t0 - w[0] * t2) + (a[2] * lever[0] - a[0] * lever[2])
    acc[2] = (w[0] * t1 - w[1] * t0) + (a[0] * lever[1] - a[1] * lever[0])
    # J = [I, -[lever]x G]
    for i in range(3):
        for j in range(3):
            J[i, j] = 1.0 if i == j else 0.0
    L0, L1, L2 = lever[0], lever[1], lever[2]
    for j in range(3):
        g0, g1, g2 = G[0, j], G[1, j], G[2, j]
        # -[L]x g = -(L x g) = g x L
        J[0, 3 + j] = g1 * L2 - g2 * L1
        J[1, 3 + j] = g2 * L0 - g0 * L2
        J[2, 3 + j] = g0 * L1 - g1 * L0


@njit(cache=True)
def _damping(c, v, blow, ratio):
    F = c * v
    if abs(F) <= blow:
        return F
    return math.copysign(blow + ratio * c * (abs(v) - blow / c), v)


@njit(cache=True)
def _stop(k, e, limit):
    excess = abs(e) - limit
    if excess > 0.0:
        return math.copysign(k * excess, e)
    return 0.0


#: Columns of the axial elements' integer table (`axial_terms`): node slots of A and B, kind, the
#: internal coordinate, then the 13 object coordinates of A (6), B (6) and the internal one.
AXIAL_INTS = ("slot_a", "slot_b", "kind", "col_s")
#: Columns of their float table: points in A's and B's frames [m], axis in A's frame, reference
#: elongation [m], k [N/m], c [N*s/m], b [kg], virtual mass [kg], blow-off force [N], blow-off ratio,
#: stroke limit or clearance [m], stop stiffness [N/m].
AXIAL_FLOATS = ("ra_x", "ra_y", "ra_z", "rb_x", "rb_y", "rb_z", "axis_x", "axis_y", "axis_z", "delta0", "k", "c", "b", "m_vm",
                "blow", "ratio", "limit", "k_stop")


@njit(cache=True)
def axial_terms(q, qd, refs, ints, floats, stroke_mass, force, mass, outputs):
    """Generalised forces (n) and mass matrix (n x n) of the axial elements (forces module docstring).

    One row per element in ints (AXIAL_INTS, then the 13 object coordinates cols) and floats
    (AXIAL_FLOATS): kind 0 three-parameter / no-inerter yaw damper (b = 0 for no-inerter), 1 pure
    damping, 2 pure stiffness, 3 Maxwell, 4 bump stop; an object coordinate n means none.
    outputs (k_el, 2): elongation [m] and its rate [m/s]. (Few arguments: numba's dispatch costs
    about 0.25 us per argument.)
    """
    n = force.shape[0]
    ia, ib, kind, col_s, cols = ints[:, 0], ints[:, 1], ints[:, 2], ints[:, 3], ints[:, 4:]
    ra, rb, axis, delta0 = floats[:, 0:3], floats[:, 3:6], floats[:, 6:9], floats[:, 9]
    k, c, b, m_vm, blow, ratio, limit, k_stop = (floats[:, 10], floats[:, 11], floats[:, 12], floats[:, 13], floats[:, 14], floats[:, 15],
                                                 floats[:, 16], floats[:, 17])
    force[:] = 0.0
    mass[:, :] = 0.0
    la, Pa, Va, Ja, Aa = np.empty(3), np.empty(3), np.empty(3), np.empty((3, 6)), np.empty(3)
    lb, Pb, Vb, Jb, Ab = np.empty(3), np.empty(3), np.empty(3), np.empty((3, 6)), np.empty(3)
    e, ed, edd, tmp, tmp2 = np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    g = np.empty(13)
    gc = np.empty(13)
    h = np.empty(13)
    dirv = np.empty(13)
    m = refs.shape[0]  # each rigid node's state once, shared by the elements on it
    p, v, R, G, w, a = np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3, 3)), np.empty((m, 3, 3)), np.empty((m, 3)), np.empty((m, 3))
    for node in range(m):
        _body(q, qd, node, refs, p[node], v[node], R[node], G[node], w[node], a[node])
    for el in range(ia.shape[0]):
        A, B = ia[el], ib[el]
        RA, GA, wA, aA = R[A], G[A], w[A], a[A]
        _point(ra[el], p[A], v[A], RA, GA, wA, aA, la, Pa, Va, Ja, Aa)
        _point(rb[el], p[B], v[B], R[B], G[B], w[B], a[B], lb, Pb, Vb, Jb, Ab)
        for i in range(3):
            e[i] = RA[i, 0] * axis[el, 0] + RA[i, 1] * axis[el, 1] + RA[i, 2] * axis[el, 2]
        _cross(wA, e, ed)
        _cross(aA, e, edd)
        _cross(wA, ed, tmp)
        for i in range(3):
            edd[i] += tmp[i]
        delta, ddelta, conv = -delta0[el], 0.0, 0.0
        for i in range(3):
            D, Dd = Pb[i] - Pa[i], Vb[i] - Va[i]
            delta += e[i] * D
            ddelta += e[i] * Dd + ed[i] * D
            conv += e[i] * (Ab[i] - Aa[i]) + 2.0 * ed[i] * Dd + edd[i] * D
        outputs[el, 0], outputs[el, 1] = delta, ddelta
        # gradient of delta: A: -J_A^T e + [0; G_A^T (e x D)], B: J_B^T e
        for i in range(3):
            tmp2[i] = Pb[i] - Pa[i]
        _cross(e, tmp2, tmp)
        for j in range(6):
            ga = 0.0
            gb = 0.0
            for i in range(3):
                ga -= Ja[i, j] * e[i]
                gb += Jb[i, j] * e[i]
            if j >= 3:
                for i in range(3):
                    ga += GA[i, j - 3] * tmp[i]
            g[j] = ga
            g[6 + j] = gb
        g[12] = 0.0
        cv = kind[el]
        jcol = col_s[el]
        s = q[jcol] if jcol < n else 0.0
        sd = qd[jcol] if jcol < n else 0.0
        for j in range(13):
            gc[j] = g[j]
            h[j] = 0.0
            dirv[j] = 0.0
        if cv == 0:
            gc[12] = -1.0
            dc, dcd = delta - s, ddelta - sd
            Fd = _damping(c[el], dcd, blow[el], ratio[el]) + _stop(k_stop[el], dc, limit[el])
            for j in range(13):
                dirv[j] -= Fd * gc[j]
            dirv[12] -= k[el] * s
        elif cv == 1:
            Fd = _damping(c[el], ddelta, blow[el], ratio[el]) + _stop(k_stop[el], delta, limit[el])
            for j in range(13):
                dirv[j] -= Fd * g[j]
        elif cv == 2:
            F = k[el] * delta + _stop(k_stop[el], delta, limit[el])
            for j in range(13):
                dirv[j] -= F * g[j]
        elif cv == 3:
            F = k[el] * (delta + s)
            for j in range(12):
                dirv[j] -= F * g[j]
            dirv[12] -= F + c[el] * sd
        else:
            F = _stop(k[el], delta, limit[el])
            for j in range(13):
                dirv[j] -= F * g[j]
        # virtual mass along the reference axis e0 (= axis): h = grad(e0 . P) of A (or B for pure stiffness)
        acc0 = 0.0
        if cv == 0 or cv == 1:
            for j in range(6):
                hj = 0.0
                for i in range(3):
                    hj += Ja[i, j] * axis[el, i]
                h[j] = hj
            for i in range(3):
                acc0 += axis[el, i] * Aa[i]
            if cv == 0:
                h[12] = 1.0
        elif cv == 2:
            for j in range(6):
                hj = 0.0
                for i in range(3):
                    hj += Jb[i, j] * axis[el, i]
                h[6 + j] = hj
            for i in range(3):
                acc0 += axis[el, i] * Ab[i]
        bb, mm = b[el], m_vm[el]
        for j in range(13):
            dirv[j] -= bb * conv * gc[j] + mm * acc0 * h[j]
        for j in range(13):
            cj = cols[el, j]
            if cj < n:
                force[cj] += dirv[j]
        for r in range(13):
            cr = cols[el, r]
            if cr >= n:
                continue
            for cc in range(13):
                col = cols[el, cc]
                if col < n:
                    mass[cr, col] += bb * gc[r] * gc[cc] + mm * h[r] * h[cc]
        if cv == 3 and stroke_mass > 0.0:
            mass[jcol, jcol] += stroke_mass


@njit(cache=True)
def _track_sample(rows, s0, ds, s, O):
    """Centre line point O (3) [m] at distance s [m] (Hermite in X, Y from the heading, linear in Z;
    straight along the end tangents beyond the table); returns heading, roll [rad], gauge [m]."""
    n = rows.shape[1]
    u = (s - s0) / ds
    if u <= 0.0 or u >= n - 1:
        j = 0 if u <= 0.0 else n - 1
        h = rows[3, j]
        e = s - (s0 + ds * j)
        O[0] = rows[0, j] + e * math.cos(h)
        O[1] = rows[1, j] + e * math.sin(h)
        O[2] = rows[2, j]
        return h, rows[4, j], rows[5, j]
    i = int(u)
    w = u - i
    w2, w3 = w * w, w * w * w
    h00, h10, h01, h11 = 2.0 * w3 - 3.0 * w2 + 1.0, w3 - 2.0 * w2 + w, -2.0 * w3 + 3.0 * w2, w3 - w2
    ha, hb = rows[3, i], rows[3, i + 1]
    O[0] = h00 * rows[0, i] + h01 * rows[0, i + 1] + ds * (h10 * math.cos(ha) + h11 * math.cos(hb))
    O[1] = h00 * rows[1, i] + h01 * rows[1, i + 1] + ds * (h10 * math.sin(ha) + h11 * math.sin(hb))
    O[2] = rows[2, i] + w * (rows[2, i + 1] - rows[2, i])
    return ha + w * (hb - ha), rows[4, i] + w * (rows[4, i + 1] - rows[4, i]), rows[5, i] + w * (rows[5, i + 1] - rows[5, i])


@njit(cache=True)
def track_frame(rows, s0, ds, s_origin, px, py, s_guess, O, Rt):
    """Project the ground point (px, py) [m] onto the track centre line (multibody.track): returns
    its distance s [m] and the gauge deviation [m]; fills the frame origin O (3) [m] and rotation
    Rt = Rz(heading) Rx(roll) (3 x 3). s_guess [m] starts the Newton iteration (NaN: px - s_origin).
    An empty table is the ideal straight track along x."""
    if rows.shape[1] < 2:
        O[0], O[1], O[2] = px, 0.0, 0.0
        for i in range(3):
            for j in range(3):
                Rt[i, j] = 1.0 if i == j else 0.0
        return px - s_origin, 0.0
    s = px - s_origin if math.isnan(s_guess) else s_guess
    h, r, g = 0.0, 0.0, 0.0
    for _ in range(30):
        h, r, g = _track_sample(rows, s0, ds, s, O)
        f = (px - O[0]) * math.cos(h) + (py - O[1]) * math.sin(h)
        s += f
        if abs(f) < 1e-12 * (1.0 + abs(s)):
            break
    h, r, g = _track_sample(rows, s0, ds, s, O)
    _track_rotation(h, r, Rt)
    return s, g


@njit(cache=True)
def _track_rotation(h, r, Rt):
    """Rt = Rz(h) Rx(r) (3 x 3) of heading h and roll r [rad]."""
    ch, sh, cr, sr = math.cos(h), math.sin(h), math.cos(r), math.sin(r)
    Rt[0, 0], Rt[0, 1], Rt[0, 2] = ch, -sh * cr, sh * sr
    Rt[1, 0], Rt[1, 1], Rt[1, 2] = sh, ch * cr, -ch * sr
    Rt[2, 0], Rt[2, 1], Rt[2, 2] = 0.0, sr, cr


@njit(cache=True)
def trolley_poses(rows, s0, ds, s_origin, D, refs, P, R):
    """Pose of each trolley k (module trolley) after the distance D [m] travelled, for a body with
    reference centre of gravity refs[k] [m]: at its distance s = x - s_origin + D, origin P (k, 3) =
    O(s) + R_t(s) (0, y, z) [m] and rotation R (k, 3, 3) = R_t(s). An empty table is the ideal
    straight track along x."""
    O = np.empty(3)
    for k in range(refs.shape[0]):
        s = refs[k, 0] - s_origin + D
        if rows.shape[1] < 2:
            O[0], O[1], O[2] = s + s_origin, 0.0, 0.0
            for i in range(3):
                for j in range(3):
                    R[k, i, j] = 1.0 if i == j else 0.0
        else:
            h, r, _ = _track_sample(rows, s0, ds, s, O)
            _track_rotation(h, r, R[k])
        for i in range(3):
            P[k, i] = O[i] + R[k, i, 1] * refs[k, 1] + R[k, i, 2] * refs[k, 2]


@njit(cache=True)
def _to_track(Rt, x, out):
    """out = Rt^T x."""
    for i in range(3):
        out[i] = Rt[0, i] * x[0] + Rt[1, i] * x[1] + Rt[2, i] * x[2]


@njit(cache=True)
def _wheelset_in_track(rows, s0, ds, s_origin, s_last, k, p, R, O, Rt, d, rel):
    """Wheelset k (centre p, rotation R) in the track frame at its distance (updates s_last[k]):
    fills O, Rt (`track_frame`) and rel (its centre in the track frame [m]); returns the gauge
    deviation [m], the axle's roll relative to the rail plane and its yaw relative to the track [rad]."""
    s, gauge = track_frame(rows, s0, ds, s_origin, p[0], p[1], s_last[k], O, Rt)
    s_last[k] = s
    for i in range(3):
        d[i] = p[i] - O[i]
    _to_track(Rt, d, rel)
    ax = np.empty(3)
    for i in range(3):
        d[i] = R[i, 1]
    _to_track(Rt, d, ax)
    return gauge, math.asin(max(-1.0, min(1.0, ax[2]))), math.atan2(-ax[0], ax[1])


@njit(cache=True)
def _wheelset_forces(Q, k, S0, S1, S2, M, G, R, w, I_y, Omega, gyro):
    """Generalised forces of wheelset k into Q (6 k): the contact forces' sum (S0, S1, S2) [N] and
    G^T of their moment M about the centre [N m], plus the spin's gyroscopic moment
    -I_y Omega (omega x axle) if gyro."""
    if gyro:
        a0, a1, a2 = R[0, 1], R[1, 1], R[2, 1]
        M[0] -= I_y * Omega * (w[1] * a2 - w[2] * a1)
        M[1] -= I_y * Omega * (w[2] * a0 - w[0] * a2)
        M[2] -= I_y * Omega * (w[0] * a1 - w[1] * a0)
    o = 6 * k
    Q[o], Q[o + 1], Q[o + 2] = S0, S1, S2
    for j in range(3):
        Q[o + 3 + j] = G[0, j] * M[0] + G[1, j] * M[1] + G[2, j] * M[2]


#: The conicity kernel's parameters (`conicity_contact`): the track table's start and step [m] and
#: the ground x of s = 0 [m], conicity [-], speed V [m/s], elastic normal contact (1/0), contact
#: stiffness k_r [N/m], sine and cosine of the cone angle, gyroscopic moment (1/0), roll rate in the
#: creepages (1/0).
CONICITY_PARAMETERS = ("s0", "ds", "s_origin", "conicity", "V", "elastic", "k_r", "sin_g", "cos_g", "gyro", "roll_creep")
#: ... and its columns per wheelset: reference centre [m], r0, l0 [m], f_xi, f_eta [N], spin inertia
#: I_y [kg*m^2], static penetration of the left and right wheel [m].
CONICITY_WHEELSET = ("ref_x", "ref_y", "ref_z", "r0", "l0", "f_xi", "f_eta", "I_y", "preload_L", "preload_R")


@njit(cache=True)
def conicity_contact(q, qd, rows, par, ws, s_last, Q, wheel):
    """Generalised forces Q (6 k) of k wheelsets and per wheel (k, 2, 8): xi, eta [-], N, F_x, F_y [N]
    (creep, track frame), the lateral position relative to the track [m], and the total lateral and
    vertical contact force on the wheel [N] (track frame) (wheel_rail module docstring). par: the
    CONICITY_PARAMETERS, ws (k, CONICITY_WHEELSET). Each wheelset reads the track frame at its own
    distance (`track_frame`, s_last (k) [m] the previous distances, updated); roll_creep 0 leaves the
    wheelset's roll rate out of the contact points' velocity."""
    s0, ds, s_origin, conicity, V, k_r, sin_g, cos_g = par[0], par[1], par[2], par[3], par[4], par[6], par[7], par[8]
    elastic, gyro, roll_creep = par[5] != 0.0, par[9] != 0.0, par[10] != 0.0
    refs, r0, l0, f_xi, f_eta, I_y, preload = ws[:, 0:3], ws[:, 3], ws[:, 4], ws[:, 5], ws[:, 6], ws[:, 7], ws[:, 8:10]
    p, v, R, G, w, a = np.empty(3), np.empty(3), np.empty((3, 3)), np.empty((3, 3)), np.empty(3), np.empty(3)
    rho, wt, vc, F, M, t = np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    O, Rt, d, rel, Ft = np.empty(3), np.empty((3, 3)), np.empty(3), np.empty(3), np.empty(3)
    for k in range(refs.shape[0]):
        _body(q, qd, k, refs, p, v, R, G, w, a)
        gauge, roll, _ = _wheelset_in_track(rows, s0, ds, s_origin, s_last, k, p, R, O, Rt, d, rel)
        y_rel, z_rel = rel[1], rel[2]
        c, sn = math.cos(roll), math.sin(roll)
        # the wheelset spins at the pure rolling of its mean radius, which a gauge deviation changes
        # (a free spin settles there; held at V / r0, a wider gauge would brake every wheel)
        Omega = V / (r0[k] - conicity * 0.5 * gauge)
        for i in range(3):
            wt[i] = w[i] + Omega * R[i, 1]
            M[i] = 0.0
        if not roll_creep:  # leave the roll rate out of the contact points' velocity (textbook creepages)
            wt[0] -= w[0]
        Fs0, Fs1, Fs2 = 0.0, 0.0, 0.0
        for side in range(2):
            sigma = 1.0 if side == 0 else -1.0
            # gauge widening moves each rail outward by half of it: both rolling radii shrink
            r = r0[k] + sigma * conicity * y_rel - conicity * 0.5 * gauge
            ly, lz = sigma * l0[k], -r
            for i in range(3):
                rho[i] = R[i, 1] * ly + R[i, 2] * lz
            _cross(wt, rho, t)
            for i in range(3):
                vc[i] = v[i] + t[i]
            _to_track(Rt, vc, t)
            xi, eta = t[0] / V, t[1] / V
            Fx, Fy = -f_xi[k] * xi, -f_eta[k] * eta
            Ft[0], Ft[1], Ft[2] = Fx, Fy, 0.0
            N = 0.0
            if elastic:
                _to_track(Rt, rho, t)
                pen = -(z_rel + t[2]) + preload[k, side]
                if pen > 0.0:
                    N = k_r * pen
                ny, nz = -sigma * sin_g, cos_g
                Ft[1] += N * (c * ny - sn * nz)
                Ft[2] += N * (sn * ny + c * nz)
            for i in range(3):
                F[i] = Rt[i, 0] * Ft[0] + Rt[i, 1] * Ft[1] + Rt[i, 2] * Ft[2]
            _cross(rho, F, t)
            for i in range(3):
                M[i] += t[i]
            Fs0 += F[0]
            Fs1 += F[1]
            Fs2 += F[2]
            wheel[k, side, 0], wheel[k, side, 1], wheel[k, side, 2] = xi, eta, N
            wheel[k, side, 3], wheel[k, side, 4], wheel[k, side, 5] = Fx, Fy, y_rel
            wheel[k, side, 6], wheel[k, side, 7] = Ft[1], Ft[2]
        _wheelset_forces(Q, k, Fs0, Fs1, Fs2, M, G, R, w, I_y[k], Omega, gyro)
