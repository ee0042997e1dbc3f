"""Stability from time histories of the 3-D vehicle (vehicle_mbs.multibody): the growth rate of the
free response to a kick (or to a stretch of irregular track), and the critical speed found from it
by a bracketing root search.

`free_response` runs the 3-D model of a scenario with the chosen physics (builder.PAPER: the
paper's assumptions, whose linearisation is the eigen model's; builder.FULL) and returns the
wheelsets' lateral and yaw histories. Near the centred state that response is a sum of damped
modes; the matrix pencil fit (:mod:`vehicle_mbs.analysis.modal_fit`) gives their eigenvalues. The
growth rate sigma [1/s] is the largest real part among the fitted modes between MIN_FREQUENCY and
max_frequency [Hz] that carry a visible share of the response; sigma = 0 marks the critical speed.
Decay rates are read, so the integrator runs without numerical damping (generalized-alpha with
spectral radius 1).

Units SI (s, m, m/s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..multibody.builder import STROKE_MASS
from ..multibody.physics import PAPER, Physics
from ..multibody.crosscheck import build_scenario
from ..multibody.simulate import set_scenario_track, simulate, wheelbase_spread
from .modal_fit import matrix_pencil

#: Fitted modes carrying less than this share of the response are ignored [-].
MIN_SHARE = 1e-3
#: and modes below this frequency [Hz] (the slow drift of a free wheelset is no hunting)
MIN_FREQUENCY = 0.2
#: Kick [m] on the leading wheelset: small against the flange clearance, so that the response stays
#: in the range where the linearisation holds (the 3-D model is geometrically nonlinear), and large
#: against the solver's residual tolerance (with 0.1 mm the fits lost the hunting mode in the noise
#: of the Newton tolerance, simulate.ABSOLUTE_TOLERANCE)
KICK = 1e-3
#: the 'track' excitation: the scenario's irregularity times TRACK_SCALE over the first
#: TRACK_STRETCH seconds of running, then perfect track
TRACK_SCALE = 0.1
TRACK_STRETCH = 1.0
#: samples per second recorded for the fit [Hz]
SAMPLE_RATE = 100.0


@dataclass
class Growth:
    """Growth rate sigma [1/s] (negative = decaying) and frequency [Hz] of the least stable fitted
    mode at speed [m/s]; the fit (None if the run left the flange clearance before the fit window:
    sigma is then the mean growth of the amplitude) and the run's wall time [s]."""

    speed: float
    sigma: float
    frequency_hz: float
    fit: object
    wall_time: float


def kicked_model(scenario, physics: Physics, speed: float):
    """The 3-D model of `scenario` at `speed` [m/s] for time integration (Maxwell strokes with STROKE_MASS), in equilibrium."""
    return build_scenario(scenario, physics, speed, stroke_mass=STROKE_MASS)


def free_response(scenario, speed: float, physics: Physics = PAPER, duration: float = 4.0, excitation: str = "kick",
                  skip: float = 0.3, step: float | None = None, kick: float = KICK):
    """Simulate the free response at `speed` [m/s] after the excitation, for `duration` [s] after its start.

    excitation 'kick': `kick` [m] on the leading wheelset, no track input; 'track': the scenario's
    irregularity (times TRACK_SCALE) over the first TRACK_STRETCH seconds of running, then perfect
    track; the free response starts `skip` [s] after the last wheelset has left the stretch.
    step [s]: default run.step. A run stops when a wheelset leaves the flange clearance.
    Returns (simulate.Record, columns of the wheelsets' y and psi, start [s] of the free response).
    """
    if excitation not in ("kick", "track"):
        raise ValueError(f"excitation {excitation!r} is not 'kick' or 'track'")
    model = kicked_model(scenario, physics, speed)
    start = skip
    if excitation == "track":
        start = TRACK_STRETCH + wheelbase_spread(model) / speed + skip
        set_scenario_track(model, scenario, start + duration, stretch=speed * TRACK_STRETCH, scale=TRACK_SCALE)
    rec = simulate(model, start + duration, scenario.run.step if step is None else step, SAMPLE_RATE,
                   kick=kick if excitation == "kick" else 0.0, clearance=scenario.wheel_rail.flange_clearance, spectral_radius=1.0)
    if rec.status == "interrupted":
        raise KeyboardInterrupt
    cols = [rec.labels.index(f"{w.body}.{c}") for w in model.description.wheelsets for c in ("y", "psi")]
    return rec, cols, start


def growth_rate(scenario, speed: float, physics: Physics = PAPER, duration: float = 4.0, excitation: str = "kick",
                max_frequency: float = 10.0, skip: float = 0.3, step: float | None = None, kick: float = KICK) -> Growth:
    """Growth rate of the free response at `speed` [m/s] (free_response with these arguments) from
    the fit of the modes below max_frequency [Hz]."""
    rec, cols, start = free_response(scenario, speed, physics, duration, excitation, skip, step, kick)
    t, q = rec.time, rec.q[:, cols]
    if rec.status != "complete" and t[-1] < start + 1.0:
        # left the clearance before a second of free response: growing, fast
        amplitude = np.abs(rec.wheelset_y_rel).max(axis=1)
        first = max(amplitude[0], kick, 1e-6)
        return Growth(speed, float(np.log(amplitude[-1] / first) / t[-1]), float("nan"), None, rec.wall_time)
    fit = fit_free_response(t, q, start, max_frequency)
    i = least_stable(fit, max_frequency, MIN_FREQUENCY)
    return Growth(speed, float(fit.eigenvalues[i].real), float(fit.frequency_hz[i]), fit, rec.wall_time)


def least_stable(fit, max_frequency: float, min_frequency: float = 0.0) -> int:
    """Index of the fitted mode with the largest real part among those between min_frequency and
    max_frequency [Hz] that carry a share >= MIN_SHARE of the response."""
    ok = (fit.frequency_hz < max_frequency) & (fit.share >= MIN_SHARE) & (fit.frequency_hz > min_frequency)
    return int(np.argmax(np.where(ok, fit.eigenvalues.real, -np.inf)))


def fit_free_response(t, q, start: float, max_frequency: float = 10.0):
    """Matrix-pencil fit of the histories q (samples x channels) from time `start` [s] on.

    The samples are decimated to about 5 per period of max_frequency [Hz]: the pencil then spans
    several periods of the slowest modes at the same cost (faster modes alias, but they are
    strongly damped and carry no weight after the start).
    """
    step = max(1, int((1.0 / (5 * max_frequency)) // (t[1] - t[0])))
    use = np.flatnonzero(t >= start)[::step]
    return matrix_pencil(q[use].T, t[use[1]] - t[use[0]])


@dataclass
class TimeDomainCriticalSpeed:
    """Lowest speed [m/s] with zero growth rate (None: decaying up to speed_max), its frequency
    [Hz], and the growth rates evaluated on the way."""

    speed: float | None
    frequency_hz: float | None
    evaluations: list
    speed_max: float

    def as_dict(self) -> dict:
        return {
            "critical_speed_kmh": None if self.speed is None else round(self.speed * 3.6, 2),
            "frequency_hz": self.frequency_hz,
            "searched_up_to_kmh": self.speed_max * 3.6,
            "evaluations": [{"speed_kmh": g.speed * 3.6, "sigma_per_s": g.sigma, "frequency_hz": g.frequency_hz} for g in self.evaluations],
        }


def critical_speed_time_domain(scenario, speed_min: float, speed_max: float, points: int = 8, tol_kmh: float = 0.1,
                               excitation: str = "kick", duration: float = 4.0, physics: Physics = PAPER) -> TimeDomainCriticalSpeed:
    """Bracket the first sign change of the growth rate on `points` speeds, refine by Brent's method."""
    evaluations = []

    def sigma(v):
        g = growth_rate(scenario, v, physics, duration, excitation, scenario.stability.max_frequency)
        evaluations.append(g)
        return g.sigma

    grid = np.linspace(speed_min, speed_max, points)
    values = []
    for v in grid:
        values.append(sigma(v))
        if values[-1] >= 0:
            break
    i = len(values) - 1
    if values[i] < 0:
        return TimeDomainCriticalSpeed(None, None, evaluations, speed_max)
    if i == 0:
        return TimeDomainCriticalSpeed(float(grid[0]), evaluations[0].frequency_hz, evaluations, speed_max)
    v_c = brentq(sigma, grid[i - 1], grid[i], xtol=tol_kmh / 3.6 / 2)
    last = min((g for g in evaluations if g.fit is not None), key=lambda g: abs(g.speed - v_c))
    return TimeDomainCriticalSpeed(float(v_c), last.frequency_hz, evaluations, speed_max)
