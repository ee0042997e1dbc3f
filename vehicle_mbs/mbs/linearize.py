"""Linearisation of the Exudyn model, its eigenvalues, and the cross-check against the eigen model."""

from __future__ import annotations

import exudyn as exu
import numpy as np
from scipy.optimize import linear_sum_assignment

from ..multibody.linearize import eigen, mac
from .builder import MBSModel, build_model

#: relative step of Exudyn's numerical Jacobian (step = epsilon * max(|q|, 0.01)); see docs/performance.md
RELATIVE_EPSILON = 1e-5
#: smallest MAC of the hunting mode shapes for the cross-check to pass
MIN_HUNTING_MAC = 0.999


def linearize(model: MBSModel, speed: float, relative_epsilon: float = RELATIVE_EPSILON):
    """(M, K, D) of `model` at the centred state and speed V [m/s], via mbs.ComputeLinearizedSystem.

    Rows and columns follow the layout: dofs, then the Maxwell strokes. SI units.
    """
    model.set_speed(speed)
    settings = exu.SimulationSettings()
    settings.staticSolver.newton.numericalDifferentiation.relativeEpsilon = relative_epsilon
    M, K, D = model.mbs.ComputeLinearizedSystem(settings, autoAssemble=False)
    ix = np.ix_(model.order, model.order)
    return np.asarray(M)[ix], np.asarray(K)[ix], np.asarray(D)[ix]


def crosscheck(scenario, tolerance: float = 1e-6) -> dict:
    """Compare the Exudyn model's eigenvalues at scenario.run.speed with the eigen model's.

    All 2n + n_u eigenvalues are matched one-to-one with those of the eigen model's state matrix by
    an assignment on |s_mbs - s_eig| / |s_eig|. `passed` needs every matched difference <= tolerance
    and a hunting MAC >= MIN_HUNTING_MAC; when the eigen model finds no hunting mode (below
    stability.max_frequency) the hunting entries are None and only the eigenvalues count.
    """
    from ..linear.assembly import LinearModel
    from ..linear.modes import compute_modes

    speed = scenario.run.speed
    lm = LinearModel.from_scenario(scenario)
    model = build_model(scenario)
    if (lm.layout.dofs, lm.layout.internal) != (model.layout.dofs, model.layout.internal):
        raise RuntimeError("the eigen model and the Exudyn model have different layouts")
    s_mbs, shapes = eigen(*linearize(model, speed))
    s_lin = np.linalg.eigvals(lm.state_matrix(speed))
    if len(s_mbs) != len(s_lin):
        raise RuntimeError(f"{len(s_mbs)} finite Exudyn eigenvalues, {len(s_lin)} of the eigen model")
    cost = np.abs(s_mbs[:, None] - s_lin[None, :]) / np.abs(s_lin[None, :])
    rows, cols = linear_sum_assignment(cost)
    worst = int(np.argmax(cost[rows, cols]))

    worst_pair = {"exudyn": _pair(s_mbs[rows[worst]]), "eigen_model": _pair(s_lin[cols[worst]])}
    max_rel = float(cost[rows, cols].max())
    result = {
        "speed_m_per_s": speed,
        "n_eigenvalues": len(s_lin),
        "max_relative_difference": max_rel,
        "worst_eigenvalue": worst_pair,
        "tolerance": tolerance,
        "min_hunting_mac": MIN_HUNTING_MAC,
    }
    st = scenario.stability
    modes = compute_modes(lm, speed, max_frequency=st.max_frequency, method=st.hunting)
    if modes.hunting is None:
        result.update(hunting_eigenvalue=None, hunting_relative_difference=None, hunting_mac=None, passed=max_rel <= tolerance)
        return result
    s_hunt = modes.eigenvalues[modes.hunting]
    j = int(np.argmin(np.abs(s_lin - s_hunt)))
    i = int(rows[np.flatnonzero(cols == j)[0]])
    hunting_mac = mac(shapes[: model.layout.n, i], modes.shapes[:, modes.hunting])
    result.update(
        hunting_eigenvalue=_pair(s_hunt),
        hunting_relative_difference=float(abs(s_mbs[i] - s_hunt) / abs(s_hunt)),
        hunting_mac=hunting_mac,
        passed=bool(max_rel <= tolerance and hunting_mac >= MIN_HUNTING_MAC),
    )
    return result


def _pair(s: complex) -> list[float]:
    """[real, imaginary] of an eigenvalue [1/s], for JSON."""
    return [float(s.real), float(s.imag)]
