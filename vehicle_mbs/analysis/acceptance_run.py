"""The acceptance quantities of a 3-D run (docs/acceptance.md): time signals for its trace and
figures for its summary, from the signals of vehicle_mbs.multibody.signals (SI units).

Sign of Y. The 3-D record's lateral wheel force `wheel_lateral_force` is the force of the rail on
the wheel in the track frame, positive to the left. EN 14363's Y/Q (and :mod:`.acceptance`) takes Y
positive towards the track centre, the direction in which a flange contact pushes the wheel:
``Y = -sigma * wheel_lateral_force`` with sigma = +1 for a left wheel, -1 for a right one
(:func:`towards_centre`). SumY of an axle stays in the track frame (left + right, positive to the
left); its magnitude is assessed.

Trace signals (`trace_spec`, `trace_signals`): wheel_y_over_q, wheel_y_over_q_2m (wheel),
axle_sum_y_2m (axle), wheel_unloading (wheel), each with its limit formula and parameters as
attributes; the stability and ride limits go on the model's signals they are assessed on
(frame_acc_above_wheelset, carbody_acc_longitudinal).

Summary (`summarise_acceptance`): from the record after `settle` seconds, each figure with its
clause, formula, parameters, limit and verdict, or a 'not assessed: needs X, has Y' entry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import acceptance as acc
from .stability_criteria import en14363_rms_limit

#: Low-pass cut-off of the section maxima (0.15 % / 99.85 % values) of Y, Q, SumY [Hz] (from memory).
SECTION_LOWPASS = 20.0
#: Low-pass cut-off of the quasi-static values (50 % value) [Hz] (from memory).
QUASI_STATIC_LOWPASS = 2.0
#: Shortest record after the settling time for the quasi-static value: three periods of its cut-off [s].
QUASI_STATIC_MIN = 3.0 / QUASI_STATIC_LOWPASS
#: EN 14363 stability window [m].
STABILITY_WINDOW = 100.0
#: Vehicle category of the Prud'homme alpha (assumed: a passenger vehicle, acceptance.PRUDHOMME_ALPHA).
CATEGORY = "passenger"

NADAL = "(tan g - mu) / (1 + mu tan g) (Nadal)"
PRUDHOMME = "alpha (10 kN + 2 Q0/3) (Prud'homme)"
FRAME_LIMIT = "(12 - m_b/5) / 2 m/s^2, m_b bogie mass in t"
NMV = "N_MV = 6 sqrt(a_XP95(Wd)^2 + a_YP95(Wd)^2 + a_ZP95(Wb)^2)"
Y_SIGN = "Y = -sigma * wheel_lateral_force, sigma = +1 left, -1 right: positive towards the track centre"


@dataclass(frozen=True)
class AcceptanceInputs:
    """What the limits need: flange angle g [rad] of the wheel profile (and where it came from),
    friction coefficient mu [-], static wheel load Q0 per wheel [N] (wheels in the trace's order
    w1L, w1R, w2L, ...), bogie mass m_b [kg] (frame, wheelsets, motors), Prud'homme alpha [-]."""

    flange_angle: float
    flange_angle_source: str
    friction: float
    static_wheel_load: tuple
    bogie_mass: float
    alpha: float = acc.PRUDHOMME_ALPHA[CATEGORY]

    @property
    def Q0(self) -> np.ndarray:
        return np.asarray(self.static_wheel_load, dtype=float)

    @property
    def Q0_axle(self) -> np.ndarray:
        """Static wheel load of each axle [N]: the mean of its two wheels."""
        return 0.5 * (self.Q0[0::2] + self.Q0[1::2])

    @property
    def nadal(self) -> float:
        return acc.nadal_limit(self.flange_angle, self.friction)


def towards_centre(wheel_lateral_force) -> np.ndarray:
    """Y positive towards the track centre [N] from the track-frame lateral force on each wheel
    (samples, wheels L, R, L, R, ...) positive to the left: the left wheels' sign flips."""
    y = np.array(wheel_lateral_force, dtype=float)
    y[:, 0::2] *= -1.0
    return y


def y_over_q(wheel_lateral_force, wheel_load) -> np.ndarray:
    """Y/Q [-] per sample and wheel, Y towards the track centre; NaN where Q <= 0 (wheel lift)."""
    Y, Q = towards_centre(wheel_lateral_force), np.asarray(wheel_load, dtype=float)
    return np.where(Q > 0, Y / np.where(Q > 0, Q, 1.0), np.nan)


def _on_samples(x, fs: float, speed: float, window: float) -> np.ndarray:
    """The `window` m sliding mean of x (samples, k) at every sample whose window lies within the
    record, NaN at the others."""
    s = acc.travelled_distance(x.shape[0], fs, speed)
    out = np.full(x.shape, np.nan)
    if s[-1] - s[0] < window:
        return out
    m, centres = acc.sliding_mean(x, s, window)
    out[np.searchsorted(s, centres)] = m
    return out


def trace_spec(inputs: AcceptanceInputs) -> tuple[dict, dict]:
    """({signal: (dims, units, long_name, attrs)} of `trace_signals`, {model signal: attrs} to add
    to the model's signals the stability and ride figures are assessed on)."""
    g, mu = inputs.flange_angle, inputs.friction
    nadal = {"limit_formula": NADAL, "flange_angle_deg": float(np.degrees(g)), "flange_angle_source": inputs.flange_angle_source,
             "friction": mu, "limit": inputs.nadal, "window_m": acc.SAFETY_WINDOW, "clause": "EN 14363 running safety, flange climbing (from memory)"}
    new = {
        "wheel_y_over_q": (("wheel",), "1", "ratio of lateral to vertical wheel force Y/Q", {"formula": "Y/Q; " + Y_SIGN + "; Q = wheel_load"}),
        "wheel_y_over_q_2m": (("wheel",), "1", "2 m sliding mean of Y/Q (NaN where the window leaves the record)", nadal),
        "axle_sum_y_2m": (("axle",), "N", "2 m sliding mean of the axle's sum of lateral wheel forces SumY (track frame, positive to the left)",
                          {"limit_formula": PRUDHOMME, "alpha": inputs.alpha, "category": CATEGORY + " (assumed)",
                           "static_wheel_load_N": inputs.Q0_axle, "limit": acc.prudhomme_limit(inputs.Q0_axle, inputs.alpha),
                           "window_m": acc.SAFETY_WINDOW, "clause": "EN 14363 track loading, track shifting (from memory)"}),
        "wheel_unloading": (("wheel",), "1", "wheel unloading dQ/Q = (Q0 - Q)/Q0",
                            {"limit_formula": "dQ/Q <= 0.6 (twist test)", "limit": acc.EN14363_TWIST_UNLOADING_LIMIT,
                             "static_wheel_load_N": inputs.Q0, "clause": "EN 14363 safety against derailment on twisted track (from memory)"}),
    }
    extra = {
        "frame_acc_above_wheelset": {"limit_formula": FRAME_LIMIT, "bogie_mass_kg": inputs.bogie_mass,
                                     "limit": en14363_rms_limit(inputs.bogie_mass), "band": "f0 +- 2 Hz (f0 >= 2.5 Hz)",
                                     "window_m": STABILITY_WINDOW, "step_m": 10.0, "clause": "EN 14363 running stability, simplified method (from memory)"},
        "carbody_acc_longitudinal": {"formula": NMV, "block_s": acc.COMFORT_BLOCK, "percentile": acc.COMFORT_PERCENTILE,
                                     "with": "carbody_acc_front/rear (Y, Wd), carbody_acc_vertical (Z, Wb)",
                                     "clause": "EN 12299 mean comfort, simplified method (from memory)"},
    }
    return new, extra


def trace_signals(sig: dict, fs: float, speed: float, inputs: AcceptanceInputs) -> dict:
    """The signals of `trace_spec` over the whole record from the model signals `sig`
    (wheel_lateral_force, wheel_load, axle_lateral_force), sampled at `fs` [Hz] at `speed` [m/s]."""
    yq = y_over_q(sig["wheel_lateral_force"], sig["wheel_load"])
    return {"wheel_y_over_q": yq, "wheel_y_over_q_2m": _on_samples(yq, fs, speed, acc.SAFETY_WINDOW),
            "axle_sum_y_2m": _on_samples(np.asarray(sig["axle_lateral_force"], float), fs, speed, acc.SAFETY_WINDOW),
            "wheel_unloading": acc.wheel_unloading(sig["wheel_load"], inputs.Q0)}


def _verdict(exceeded: bool, partial: bool) -> str:
    if exceeded:
        return "EXCEEDED"
    return "not exceeded before the stop" if partial else "PASS"


def _labelled(labels, values) -> dict:
    return {str(k): float(v) for k, v in zip(labels, np.asarray(values, dtype=float))}


def summarise_acceptance(sig: dict, fs: float, speed: float, inputs: AcceptanceInputs, use, coords: dict,
                         partial: bool = False, hunting_frequency: float | None = None, after_what: str = "") -> tuple[dict, dict]:
    """(figures, not_assessed) of the acceptance quantities from the model signals `sig` (full
    record, sampled at `fs` [Hz]) on the samples `use` (after the start transient), at `speed`
    [m/s]; coords {dimension: labels} (wheel, axle, wheelset, floor). Each figure: clause,
    formula, parameters, limit, values per wheel / axle / wheelset / floor point, verdict
    (PASS, EXCEEDED, or 'not exceeded before the stop' for a `partial` record). hunting_frequency
    [Hz]: f0 of the stability band-pass (None or outside 2.5 Hz .. 0.45 fs - 2 Hz: the spectrum peak)."""
    from .summary import not_assessed

    out, missing = {}, {}
    n = int(np.count_nonzero(use))
    length = n / fs * speed
    duration = n / fs
    wheels, axles = coords["wheel"], coords["axle"]
    Y, Q = np.asarray(sig["wheel_lateral_force"], float)[use], np.asarray(sig["wheel_load"], float)[use]
    sum_y = np.asarray(sig["axle_lateral_force"], float)[use]

    if length >= acc.SAFETY_WINDOW and n >= 2:
        d = acc.assess_derailment(towards_centre(Y), Q, fs, speed, inputs.flange_angle, inputs.friction)
        out["y_over_q"] = {"clause": "EN 14363 running safety, flange climbing (from memory)", "quantity": "max (Y/Q)_2m per wheel",
                           "limit_formula": NADAL, "parameters": {"flange_angle_deg": float(np.degrees(inputs.flange_angle)),
                                                                  "flange_angle_source": inputs.flange_angle_source, "friction": inputs.friction},
                           "limit": d.limit, "unit": "1", "values": _labelled(wheels, d.max_yq_2m),
                           "lift_samples": {str(w): int(k) for w, k in zip(wheels, d.lift_samples)},
                           "verdict": _verdict(bool(d.exceeded.any()), partial)}
        t = acc.assess_track_shift(sum_y, fs, speed, inputs.Q0_axle, inputs.alpha)
        out["sum_y"] = {"clause": "EN 14363 track loading, track shifting (from memory)", "quantity": "max |SumY_2m| per axle",
                        "limit_formula": PRUDHOMME, "parameters": {"alpha": inputs.alpha, "category": CATEGORY + " (assumed)",
                                                                   "static_wheel_load_N": _labelled(axles, inputs.Q0_axle)},
                        "limit_N": _labelled(axles, t.limit), "unit": "N", "values": _labelled(axles, t.max_abs_sum_y_2m),
                        "verdict": _verdict(bool(t.exceeded.any()), partial)}
    else:
        for name in ("y_over_q", "sum_y"):
            missing[name] = not_assessed(acc.SAFETY_WINDOW, length, "m", after_what)

    if n >= 2:
        u = acc.assess_wheel_unloading(Q, inputs.Q0)
        out["wheel_unloading"] = {"clause": "EN 14363 twist test limit applied to the run (from memory)", "quantity": "max dQ/Q per wheel",
                                  "limit_formula": "dQ/Q = (Q0 - Q)/Q0 <= 0.6", "parameters": {"static_wheel_load_N": _labelled(wheels, inputs.Q0)},
                                  "limit": u.limit, "unit": "1", "values": _labelled(wheels, u.max_unloading),
                                  "verdict": _verdict(bool(u.exceeded.any()), partial)}
    if duration >= QUASI_STATIC_MIN:
        section = {}
        for name, x, labels, unit in (("Y", towards_centre(Y), wheels, "N"), ("Q", Q, wheels, "N"), ("SumY", sum_y, axles, "N")):
            st = acc.section_statistics(x, fs, SECTION_LOWPASS)
            section[name] = {"unit": unit, "quasi_static": _labelled(labels, acc.quasi_static_value(x, fs, QUASI_STATIC_LOWPASS)),
                             "lower": _labelled(labels, st.lower), "upper": _labelled(labels, st.upper)}
        out["section_values"] = {"clause": "EN 14363 statistical evaluation of one section (from memory)",
                                 "percentiles": list(acc.SECTION_PERCENTILES),
                                 "parameters": {"quasi_static": f"50 % value after a {QUASI_STATIC_LOWPASS:g} Hz low-pass",
                                                "lower, upper": f"0.15 % / 99.85 % values after a {SECTION_LOWPASS:g} Hz low-pass",
                                                "Y": Y_SIGN}, **section}
    else:
        missing["section_values"] = not_assessed(QUASI_STATIC_MIN, duration, "s", after_what)

    if length >= STABILITY_WINDOW:
        f0 = hunting_frequency
        if f0 is not None and not 2.5 < f0 < 0.45 * fs - 2:
            f0 = None  # outside the usable band: the spectrum peak
        a = acc.assess_running_stability(np.asarray(sig["frame_acc_above_wheelset"], float)[use], fs, speed, inputs.bogie_mass, f0=f0,
                                         window_m=STABILITY_WINDOW)
        ws = coords["wheelset"]
        out["stability"] = {"clause": "EN 14363 running stability, simplified method (from memory)",
                            "quantity": "max sliding rms of the frame lateral acceleration above each wheelset, band-passed f0 +- 2 Hz",
                            "limit_formula": FRAME_LIMIT, "parameters": {"bogie_mass_kg": inputs.bogie_mass, "window_m": STABILITY_WINDOW,
                                                                         "step_m": 10.0, "f0_hz": _labelled(ws, [r.f0 for r in a])},
                            "limit": a[0].rms_limit, "unit": "m/s^2", "values": _labelled(ws, [r.max_rms for r in a]),
                            "verdict": _verdict(any(r.exceeded for r in a), partial)}
    else:
        missing["stability"] = not_assessed(STABILITY_WINDOW, length, "m", after_what)

    if duration >= acc.COMFORT_BLOCK:
        lat = {"front": sig["carbody_acc_front"], "rear": sig["carbody_acc_rear"]}
        res = {}
        for k, where in enumerate(coords["floor"]):
            c = acc.comfort_nmv(np.asarray(sig["carbody_acc_longitudinal"], float)[use, k], np.asarray(lat[where], float)[use],
                                np.asarray(sig["carbody_acc_vertical"], float)[use, k], fs)
            res[where] = {"n_mv": c.n_mv, "class": acc.comfort_class(c.n_mv), "a_xp95": c.a_xp95, "a_yp95": c.a_yp95, "a_zp95": c.a_zp95,
                          "n_blocks": c.n_blocks}
        out["ride_nmv"] = {"clause": "EN 12299 mean comfort, simplified method (from memory)", "formula": NMV,
                           "parameters": {"block_s": acc.COMFORT_BLOCK, "percentile": acc.COMFORT_PERCENTILE, "blocks_asked": 60,
                                          "weightings": "Wd (x, y), Wb (z)"},
                           "scale": "< 1 very comfortable, 1-2 comfortable, 2-4 medium, 4-5 uncomfortable, >= 5 very uncomfortable",
                           "unit": "1", "values": {w: r["n_mv"] for w, r in res.items()}, "points": res}
    else:
        missing["ride_nmv"] = not_assessed(acc.COMFORT_BLOCK, duration, "s", after_what)
    return out, missing
