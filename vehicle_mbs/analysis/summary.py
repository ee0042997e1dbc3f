"""Post-processing summary of a time-domain trace, for a record of any length and any status.

Figures (skipping the first SETTLE seconds, the start transient):

- Sperling index W (eq 17 form, time domain) of the car body floor lateral acceleration above
  each bogie; needs SPERLING_MIN seconds of record after the settling time;
- EN 14363 bogie frame stability (sliding rms band-passed at f0 +- 2 Hz over 100 m of track,
  analysis.stability_criteria) and the consecutive-peak criterion; needs WINDOW_M metres of
  record after the settling time;
- hunting of the leading wheelset over the last HUNTING_WINDOW seconds (limit-cycle amplitude
  [m], frequency [Hz], growth rate [1/s]); on a record shorter than SETTLE + HUNTING_MIN the
  whole record is used (marked in `notes`);
- maxima over the whole record (wheelset lateral displacement [m], car body acceleration [m/s^2],
  yaw damper force [N]);
- with per-wheel forces (a 3-D run) the acceptance quantities after SETTLE (analysis.acceptance_run):
  Y/Q and SumY on 2 m means (need 2 m), wheel unloading, section values (need 1.5 s), stability
  above each wheelset (needs 100 m), N_MV (needs one 5 s block).

A figure the record cannot support is not computed: it is listed in ``not_assessed`` with the
reason ("needs 100 m, has 62 m"). A run that did not complete (status 'interrupted', 'diverged')
is ``partial``: its figures hold for the part before the stop only, and a criterion it did not
exceed is reported as "not exceeded before the stop", never as "ok".
"""

from __future__ import annotations

import numpy as np

from .acceptance_run import summarise_acceptance
from .hunting import analyse_hunting
from .ride import sperling_time_domain
from .stability_criteria import assess_bogie_stability

#: Seconds at the start of a run left out of the ride and stability figures (start transient) [s].
SETTLE = 2.0
#: Length of the end of a run in which hunting (a limit cycle or a growing oscillation) is sought [s].
HUNTING_WINDOW = 30.0
#: Shortest record after SETTLE for the hunting analysis to skip the start transient [s].
HUNTING_MIN = 2.0
#: Shortest record after SETTLE for a Sperling index [s]: 0.2 Hz resolution of the spectrum,
#: 2.5 periods of the band's lower edge (0.5 Hz).
SPERLING_MIN = 5.0
#: EN 14363 sliding window [m].
WINDOW_M = 100.0
#: Signals the summary reads from the trace.
SIGNALS = ("carbody_acc_front", "carbody_acc_rear", "frame_acc", "wheelset_y_rel", "yaw_damper_force")


def not_assessed(needs: float, has: float, unit: str, what: str = "") -> dict:
    """A structured 'not assessed' entry: what the figure needs and what the record has."""
    reason = f"needs {needs:.3g} {unit}" + (f" {what}" if what else "") + f", has {max(has, 0.0):.3g} {unit}"
    return {"needs": float(needs), "has": float(max(has, 0.0)), "unit": unit, "reason": reason}


def summarise(trace, speed: float, bogie_mass: float, status: str = "complete", hunting_frequency: float | None = None,
              acceptance=None) -> dict:
    """Ride, stability and hunting figures of `trace` (a results.trace.Trace) of a run at `speed`
    [m/s] with bogies of `bogie_mass` [kg] (frame, wheelsets, motors), see the module docstring.
    hunting_frequency [Hz]: f0 of the EN 14363 band-pass (None: the spectrum peak). SI units,
    W dimensionless. With `acceptance` (acceptance_run.AcceptanceInputs) and a trace of per-wheel
    forces, also the acceptance quantities (key 'acceptance', acceptance_run.summarise_acceptance)."""
    t = np.asarray(trace["time"])
    duration = float(t[-1]) if len(t) else 0.0
    out = {"simulated_time_s": duration, "distance_m": duration * speed, "speed_kmh": speed * 3.6,
           "partial": status != "complete", "not_assessed": {}, "notes": []}
    sig = trace.signals
    if len(t) < 4:
        out["not_assessed"]["all"] = not_assessed(4, len(t), "samples", "in the record")
        return out
    fs = 1.0 / (t[1] - t[0])
    use = t >= SETTLE
    after = max(duration - SETTLE, 0.0)
    after_what = f"after the {SETTLE:g} s start transient"

    if "carbody_acc_front" in sig:
        a_f, a_r = sig["carbody_acc_front"], sig["carbody_acc_rear"]
        out["carbody_acc_max_m_per_s2"] = float(max(np.abs(a_f).max(), np.abs(a_r).max()))
        if after >= SPERLING_MIN:
            band = (0.5, min(40.0, 0.45 * fs))
            out["sperling_front"] = sperling_time_domain(a_f[use], fs, band)
            out["sperling_rear"] = sperling_time_domain(a_r[use], fs, band)
        else:
            out["not_assessed"]["sperling"] = not_assessed(SPERLING_MIN, after, "s", after_what)

    if "frame_acc" in sig:
        distance = after * speed
        if distance >= WINDOW_M:
            f0 = hunting_frequency
            if f0 is not None and not 2.5 < f0 < 0.45 * fs - 2:
                f0 = None  # outside the usable band: the assessment takes the spectrum peak
            frames = []
            for k in range(sig["frame_acc"].shape[1]):
                a = assess_bogie_stability(sig["frame_acc"][use, k], fs, speed, bogie_mass, f0=f0, window_m=WINDOW_M)
                frames.append({"bogie": k + 1, "f0_hz": a.f0, "max_rms_m_per_s2": a.max_rms, "rms_limit_m_per_s2": a.rms_limit,
                               "en14363_exceeded": a.exceeded, "max_consecutive_peaks_over_8": a.max_consecutive_peaks,
                               "flagged": a.flagged})
            out["bogie_frame_stability"] = frames
        else:
            out["not_assessed"]["en14363"] = not_assessed(WINDOW_M, distance, "m", after_what)

    if "wheelset_y_rel" in sig:
        y = sig["wheelset_y_rel"][:, 0]
        out["wheelset_y_max_m"] = float(np.abs(sig["wheelset_y_rel"]).max())
        if after >= HUNTING_MIN:
            window = use & (t >= duration - HUNTING_WINDOW)  # a limit cycle shows at the end of the run
        else:
            window = np.ones_like(use)
            out["notes"].append(f"hunting from the whole record ({duration:.2f} s), start transient included")
        try:
            h = analyse_hunting(t[window], y[window])
        except ValueError as exc:  # too few samples, no oscillation
            out["not_assessed"]["hunting"] = {"reason": str(exc)}
        else:
            out["hunting"] = {"frequency_hz": h.frequency, "limit_cycle": h.limit_cycle and not out["partial"],
                              "limit_cycle_amplitude_m": h.limit_cycle_amplitude, "growth_rate_per_s": h.sigma,
                              "amplitude_m": h.amplitude}
    if "yaw_damper_force" in sig:
        out["yaw_damper_force_max_N"] = float(np.abs(sig["yaw_damper_force"]).max())
    if acceptance is not None and "wheel_load" in sig:
        figures, missing = summarise_acceptance(sig, fs, speed, acceptance, use, trace.coords, out["partial"], hunting_frequency, after_what)
        out["acceptance"] = figures
        out["not_assessed"].update(missing)
    return out
