r"""Frequency response of the linear model to lateral track alignment and car body floor acceleration
PSDs by the pseudo-excitation method (paper section 3.3).

Track input
-----------
The alignment y_t enters the rolling-radius difference only (docs/model.md, "Track input: the
creepages"): F_y = -2 f_eta (ydot/V - psi) (the rails are fixed in space: the lateral creepage holds
no alignment rate), M_z = -2 f_xi l_0 (l_0 psidot/V + lambda (y - y_t)/r_0). Wheelset j runs
tau_j = (x_1 - x_j)/V behind wheelset 1 and sees the same alignment later: y_t,j(t) = y_t(t - tau_j).
With y_t(t) = Y e^{j w t} the generalised force is the y_j column of the conicity term,

    F(w) = sum_j e^{-j w tau_j} s lambda Kl[:, y_j] Y

(s: creep scale), and the DOFs solve Z(w) q = F(w) with the dynamic stiffness

    Z(w) = -w^2 M + j w C + K + G^T diag(K_m j w / (j w + r)) G

whose last term is the secondary lateral Maxwell dampers (du/dt = r (G q - u) eliminated:
u = r/(j w + r) G q). One complex solve per frequency, stacked over frequencies and parameter sets.

Car body floor acceleration at x = +-L_c, z = h_floor: a = ydd_c + x psidd_c - (h_floor - h_c) phidd_c,
i.e. a = -w^2 D q with D the two rows of that combination.

Spectra: from the track's S(Omega) to the acceleration PSD
---------------------------------------------------------
S(Omega) [m^2/(rad/m)] is one-sided over the spatial circular frequency Omega [rad/m]. At speed V
the time signal y_t(t) = y(V t) has w = V Omega. The variance in a band is the same whatever the
variable, S(Omega) dOmega = S_f(f) df, and dOmega = 2 pi df / V, so the one-sided PSD per Hz is

    S_f(f) = (2 pi / V) S(Omega = 2 pi f / V)      [m^2/Hz]

(:func:`alignment_psd`). The input is one random process seen by four wheelsets with delays, i.e.
fully coherent: its cross-spectra are S_jk = S_f e^{-j w (tau_j - tau_k)}. The pseudo-excitation
method applies the pseudo input y_t = sqrt(S_f) e^{j w t} with its delays at all wheelsets at once;
the pseudo response a~ = H_a sqrt(S_f) gives the exact one-sided response PSD G(f) = |a~|^2 =
sum_jk H_j S_jk H_k^* [(m/s^2)^2/Hz] (tests/unit/test_response.py checks the identity).

Band: the paper excites 0.3-30 Hz (scenario track.f_min, track.f_max). The track module realises
a spectrum only inside its validity range (TB/T 3352: 0.005-0.5 1/m, i.e. from 0.49 Hz at 350 km/h
and 0.42 Hz at 300 km/h), so :func:`excitation_band` clips the band in the same way: frequency and
time domain see the same input. G is zero outside the band, so eq 17 is integrated over it.

The ride index (Sperling, eq 17) of these PSDs is an analysis: vehicle_mbs.analysis.ride
(:func:`~vehicle_mbs.analysis.ride.ride_response`) composes :func:`floor_response` with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ScenarioError
from ..layout import wheelset_positions
from ..track.spectra import SPECTRA, spectrum
from .assembly import LinearModel

#: Log-spaced frequencies over the excitation band (module docstring).
FREQUENCY_POINTS = 400
#: Complex n x n systems per stacked solve (bounds memory: 4096 * 25^2 * 16 B = 41 MB per array).
CHUNK_SOLVES = 4096


def alignment_psd(spectrum_name: str, speed, f) -> np.ndarray:
    """One-sided PSD S_f(f) [m^2/Hz] of the alignment at speed [m/s], f [Hz] (module docstring)."""
    spec = spectrum(spectrum_name, "alignment")
    speed = np.asarray(speed, dtype=float)
    return 2.0 * math.pi / speed * spec(2.0 * math.pi * np.asarray(f, dtype=float) / speed)


def excitation_band(spectrum_name: str, speed: float, f_min: float, f_max: float) -> tuple[float, float]:
    """Band [Hz] of the excitation: (f_min, f_max) clipped to the spectrum's validity at speed [m/s]
    (as :meth:`vehicle_mbs.track.TrackIrregularity.realise` clips it)."""
    lo_valid, hi_valid = (speed * om / (2.0 * math.pi) for om in spectrum(spectrum_name, "alignment").valid)
    lo, hi = max(f_min, lo_valid), min(f_max, hi_valid)
    if not lo < hi:
        raise ScenarioError(f"band {f_min:g}-{f_max:g} Hz lies outside the validity of {spectrum_name} at "
                            f"{speed * 3.6:g} km/h ({lo_valid:g}-{hi_valid:g} Hz)", key="track.f_min")
    return lo, hi


def frequency_grid(band: tuple[float, float], points: int = FREQUENCY_POINTS) -> np.ndarray:
    """`points` log-spaced frequencies [Hz] from band[0] to band[1]."""
    return np.geomspace(band[0], band[1], points)


def wheelset_delays(lm: LinearModel, speed) -> tuple[list[str], np.ndarray]:
    """Lateral DOF labels of the moving wheelsets and their delays tau_j = (x_1 - x_j)/V [s],
    shape speed.shape + (n_wheelsets,)."""
    x = wheelset_positions(lm.params)
    js = [j for j in (1, 2, 3, 4) if f"wheelset{j}.y" in lm.layout.index]
    behind = np.array([x[0] - x[j - 1] for j in js])
    return [f"wheelset{j}.y" for j in js], behind / np.asarray(speed, dtype=float)[..., None]


def track_forcing(lm: LinearModel, speed, conicity=None) -> np.ndarray:
    """Generalised force on the DOFs per unit alignment [N/m] under each moving wheelset (columns in
    the order of :func:`wheelset_delays`): the y_t term of the creepages (module docstring; no term in
    the alignment rate). Shape broadcast(speed [m/s], conicity [-]).shape + (n, n_wheelsets)."""
    lam = lm.conicity if conicity is None else conicity
    lam, _ = np.broadcast_arrays(np.asarray(lam, dtype=float), np.asarray(speed, dtype=float))
    cols = [lm.layout.index[label] for label in wheelset_delays(lm, 1.0)[0]]
    return lm.creep_scale * lam[..., None, None] * lm.parts["Kl"][:, cols]


def receptance(lm: LinearModel, speed, f, k=None, c=None, b=None, conicity=None, separate: bool = False) -> np.ndarray:
    """DOF response q [m/m, rad/m] to unit alignment at wheelset 1 (the others delayed), complex.

    speed [m/s], k [N/m], c [N*s/m], b [kg], conicity [-] broadcast to a batch shape S (defaults: the
    model's values); f [Hz] 1-D. Returns shape S + (len(f), n); with `separate` the response to the
    input at each wheelset alone, without its delay, S + (len(f), n, n_wheelsets).
    """
    f = np.asarray(f, dtype=float)
    if f.ndim != 1:
        raise ValueError(f"f must be 1-D, got shape {f.shape}")
    k = lm.damper.k if k is None else k
    c = lm.damper.c if c is None else c
    b = lm.damper.b if b is None else b
    lam = lm.conicity if conicity is None else conicity
    k, c, b, lam, v = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (k, c, b, lam, speed)))
    shape, n = k.shape, lm.layout.n
    M, C, K = (a.reshape(-1, n, n) for a in lm.matrices(v, k=k, c=c, b=b, conicity=lam))
    labels, tau = wheelset_delays(lm, v.reshape(-1))
    Fk = track_forcing(lm, v.reshape(-1), lam.reshape(-1))  # (B, n, nw): times y_t
    w = 2.0 * math.pi * f
    jw = 1j * w
    maxwell = np.einsum("un,fu,um->fnm", lm.G, (lm.Km * jw[:, None] / (jw[:, None] + lm.rate)), lm.G)  # (nf, n, n)
    # Z differs between parameter sets only where the parts scaled by b, c, V, k, lambda act: the
    # buffer holds the first set's Z and each chunk rewrites those entries.
    rows, cols_p = np.nonzero(sum(np.abs(lm.parts[name]) for name in ("Mb", "Cc", "Cv", "Kk", "Kl")))
    nw = len(labels)
    out = np.empty((len(M), len(f), n) + ((nw,) if separate else ()), dtype=complex)
    per = min(len(M), max(1, CHUNK_SOLVES // len(f)))
    Z = np.empty((per, len(f), n, n), dtype=complex)
    Z[:] = K[0] - w[:, None, None] ** 2 * M[0] + jw[:, None, None] * C[0] + maxwell
    for start in range(0, len(M), per):
        sl = slice(start, min(start + per, len(M)))
        m = sl.stop - sl.start
        k_at, m_at, c_at = (A[sl][:, None, rows, cols_p] for A in (K, M, C))
        Z[:m, :, rows, cols_p] = k_at - w[:, None] ** 2 * m_at + jw[:, None] * c_at + maxwell[:, rows, cols_p]
        F = np.broadcast_to(Fk[sl, None], (m, len(f), n, nw))  # (m, nf, n, nw)
        if not separate:
            F = np.einsum("bfnj,bfj->bfn", F, np.exp(-1j * w[None, :, None] * tau[sl, None, :]))[..., None]
        q = np.linalg.solve(Z[:m], F)
        out[sl] = q if separate else q[..., 0]
    return out.reshape(shape + out.shape[1:])


def floor_rows(lm: LinearModel) -> np.ndarray:
    """D (2, n): car body floor lateral displacement [m] at x = +L_c (row 0, front) and -L_c (row 1,
    rear), z = h_floor, as D q."""
    p, ix = lm.params, lm.layout.index
    if "carbody.y" not in ix:
        raise ScenarioError("the ride index needs the car body: use the vehicle topology", key="vehicle.preset")
    D = np.zeros((2, lm.layout.n))
    for row, x in enumerate((p.L_c, -p.L_c)):
        D[row, ix["carbody.y"]] = 1.0
        D[row, ix["carbody.psi"]] = x
        D[row, ix["carbody.phi"]] = -(p.h_floor - p.h_c)
    return D


def floor_acceleration(lm: LinearModel, speed, f, **values) -> np.ndarray:
    """Floor lateral acceleration per unit alignment [(m/s^2)/m], complex, S + (len(f), 2) with
    [..., 0] front and [..., 1] rear; arguments as for :func:`receptance`."""
    q = receptance(lm, speed, f, **values)
    w2 = (2.0 * math.pi * np.asarray(f, dtype=float)) ** 2
    return -w2[:, None] * (q @ floor_rows(lm).T)


@dataclass
class FloorResponse:
    """Floor lateral acceleration PSDs at the front and rear of the car body.

    f [Hz] (nf,), log-spaced over the band; input_psd: alignment S_f [m^2/Hz] (S + (nf,) if the
    speed is batched, else (nf,)); psd_front, psd_rear [(m/s^2)^2/Hz] S + (nf,); band [Hz];
    spectrum: the track spectrum's name.
    """

    f: np.ndarray
    input_psd: np.ndarray
    psd_front: np.ndarray
    psd_rear: np.ndarray
    band: tuple[float, float]
    spectrum: str


def floor_response(lm: LinearModel, speed, spectrum_name: str, band: tuple[float, float], k=None, c=None, b=None,
                   conicity=None, points: int = FREQUENCY_POINTS) -> FloorResponse:
    """Pseudo-excitation floor acceleration PSDs for the alignment spectrum `spectrum_name` over
    `band` [Hz] (use :func:`excitation_band`); batched over broadcast speed [m/s], k, c, b, conicity.

    Meaningful only where the linear model is asymptotically stable (:func:`least_stable` < 0):
    otherwise it is the response of a system that has no steady state.
    """
    if spectrum_name not in SPECTRA:
        raise ScenarioError(f"the ride index needs a spectrum; allowed: {', '.join(SPECTRA)}", key="track.irregularity")
    f = frequency_grid(band, points)
    speed_arr = np.asarray(speed, dtype=float)
    S = alignment_psd(spectrum_name, speed_arr[..., None], f)
    Ha = floor_acceleration(lm, speed, f, k=k, c=c, b=b, conicity=conicity)
    G = np.abs(Ha) ** 2 * S[..., None]
    return FloorResponse(f, S, G[..., 0], G[..., 1], tuple(band), spectrum_name)


def least_stable(lm: LinearModel, speed, k=None, c=None, b=None, conicity=None, chunk: int = 256) -> np.ndarray:
    """Largest Re(s)/|s| [-] over all eigenvalues s of the state matrix (negative: asymptotically
    stable, the condition for a steady-state response), batched over broadcast inputs like
    :func:`receptance`."""
    values = [lm.damper.k if k is None else k, lm.damper.c if c is None else c, lm.damper.b if b is None else b,
              lm.conicity if conicity is None else conicity, speed]
    arrays = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in values))
    flat = [a.reshape(-1) for a in arrays]
    out = np.empty(flat[0].size)
    for start in range(0, len(out), chunk):
        sl = slice(start, start + chunk)
        kk, cc, bb, lam, v = (a[sl] for a in flat)
        w = np.linalg.eigvals(lm.state_matrix(v, k=kk, c=cc, b=bb, conicity=lam))
        out[sl] = np.max(w.real / np.abs(w), axis=-1)
    return out.reshape(arrays[0].shape)


def scenario_floor_response(scenario, points: int = FREQUENCY_POINTS, **values) -> FloorResponse:
    """The floor response of a scenario at its speed, with its damper, conicity, track spectrum and
    band; `values` (k, c, b, conicity) override them and may be arrays (a batch)."""
    tr = scenario.track
    if tr.irregularity not in SPECTRA:
        raise ScenarioError(f"{tr.irregularity!r} is not a spectrum; the ride index needs one of {', '.join(SPECTRA)}",
                            scenario.source, "track.irregularity")
    speed = scenario.run.speed
    band = excitation_band(tr.irregularity, speed, tr.f_min, tr.f_max)
    return floor_response(LinearModel.from_scenario(scenario), speed, tr.irregularity, band, points=points, **values)
