"""Running-stability criteria on the bogie frame lateral acceleration [m/s^2].

EN 14363 / UIC 518 practice (standard-data.md, "Stability assessment"):
  the acceleration is band-pass filtered at the hunting frequency f0 +/- 2 Hz (lower edge not below
  0.5 Hz), its rms is taken over a sliding window of 100 m of track in steps of 10 m, and the
  maximum rms is compared with the limit

      (y_s'')_rms,lim = (12 - m_b / 5) / 2   [m/s^2],   m_b the bogie mass [t]

  i.e. half the peak limit 12 - m_b/5 of UIC 515 / UIC 518 (EN 14363:2016, limit of the rms of the
  bogie frame lateral acceleration; the formula is quoted from the standards' well-known form, not
  from a copy of the text: verify against the edition in force). The filter here is a Butterworth
  band-pass of order 4 (2 poles per edge), applied forward and backward (zero phase), and f0 is
  given or taken from the peak of the Welch spectrum within `f0_range`.

Chinese practice (TB/T and GB/T 5599 usage): the acceleration is band-pass filtered 0.5-10 Hz and
  instability is flagged when the peaks reach `peak_limit` (8 m/s^2, or 10 m/s^2) on 6 or more
  consecutive cycles. A cycle runs from one upward zero crossing to the next; its peak is max |a|
  within it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class StabilityAssessment:
    """Result of :func:`assess_bogie_stability`. Accelerations in m/s^2, frequencies in Hz."""

    f0: float  #: hunting frequency used for the band-pass [Hz]
    band: tuple[float, float]  #: EN 14363 band-pass edges [Hz]
    rms: np.ndarray  #: sliding rms of the band-passed acceleration, one per window [m/s^2]
    rms_position: np.ndarray  #: distance of each window's start from the record start [m]
    max_rms: float  #: maximum sliding rms [m/s^2]
    rms_limit: float  #: (12 - m_b/5)/2 [m/s^2]
    exceeded: bool  #: max_rms > rms_limit (EN 14363 criterion)
    peak_limit: float  #: peak threshold of the Chinese practice [m/s^2]
    max_consecutive_peaks: int  #: longest run of consecutive cycles with peak >= peak_limit
    consecutive_required: int  #: cycles needed to flag (6)
    peaks_flagged: bool  #: max_consecutive_peaks >= consecutive_required (Chinese criterion)
    flagged: bool  #: exceeded or peaks_flagged


def en14363_rms_limit(bogie_mass: float) -> float:
    """EN 14363 / UIC 518 limit of the sliding rms of the bogie frame lateral acceleration [m/s^2]:
    (12 - m_b/5)/2 with m_b in t; `bogie_mass` in kg (SI)."""
    if bogie_mass <= 0:
        raise ValueError(f"bogie mass must be positive, got {bogie_mass} kg")
    return (12.0 - bogie_mass / 1000.0 / 5.0) / 2.0


def bandpass(a, fs: float, lo: float, hi: float, order_per_edge: int = 2):
    """Zero-phase Butterworth band-pass of a (unit kept) sampled at `fs` [Hz] between `lo` and
    `hi` [Hz], `order_per_edge` poles per edge, applied forward and backward (gain squared)."""
    from scipy.signal import butter, sosfiltfilt

    if not (0 < lo < hi < fs / 2):
        raise ValueError(f"band {lo:g}-{hi:g} Hz must lie within 0 and the Nyquist frequency {fs / 2:g} Hz")
    sos = butter(order_per_edge, [lo, hi], btype="bandpass", fs=fs, output="sos")
    return sosfiltfilt(sos, a)


def hunting_frequency_from_spectrum(a, fs: float, f_range=(0.5, 20.0)) -> float:
    """Frequency [Hz] of the largest line of the Welch spectrum of `a` within `f_range` (parabolic
    interpolation between bins where that line is a local peak; the result stays within the range)."""
    from scipy.signal import welch

    a = np.asarray(a, dtype=float)
    fs = float(fs)
    nperseg = min(a.size, max(256, round(4.0 * fs)))
    f, p = welch(a, fs=fs, nperseg=nperseg, detrend="constant")
    lo, hi = f_range[0], min(f_range[1], fs / 2)
    idx = np.flatnonzero((f >= lo) & (f <= hi))
    if idx.size == 0:
        raise ValueError(f"no spectral line within {f_range} Hz")
    k = idx[np.argmax(p[idx])]
    if 0 < k < f.size - 1 and p[k - 1] > 0 and p[k + 1] > 0 and p[k] >= max(p[k - 1], p[k + 1]):
        y0, y1, y2 = np.log(p[k - 1 : k + 2])
        den = y0 - 2 * y1 + y2
        if den < 0:  # a local peak: its vertex lies within half a bin of f[k]
            return float(np.clip(f[k] + 0.5 * (y0 - y2) / den * (f[1] - f[0]), lo, hi))
    return float(f[k])


def sliding_rms(x, fs: float, speed: float, window_m: float = 100.0, step_m: float = 10.0):
    """rms of x over windows of `window_m` metres of track, advanced by `step_m` metres, at
    `speed` [m/s]. Returns (rms values, window start positions [m])."""
    x = np.asarray(x, dtype=float)
    fs, speed = float(fs), float(speed)
    if speed <= 0:
        raise ValueError(f"speed must be positive, got {speed} m/s")
    n_w = round(window_m / speed * fs)
    n_s = max(1, round(step_m / speed * fs))
    if n_w < 2 or n_w > x.size:
        raise ValueError(
            f"record of {x.size / fs * speed:.1f} m is shorter than the {window_m} m window "
            f"({n_w} samples at {speed} m/s, {fs} Hz)"
        )
    c = np.concatenate(([0.0], np.cumsum(x * x)))
    starts = np.arange(0, x.size - n_w + 1, n_s)
    ms = (c[starts + n_w] - c[starts]) / n_w
    return np.sqrt(np.maximum(ms, 0.0)), starts / fs * speed


def consecutive_peak_cycles(x, limit: float) -> int:
    """Longest run of consecutive cycles (upward zero crossing to upward zero crossing) whose peak
    max |x| reaches `limit`."""
    x = np.asarray(x, dtype=float)
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0)) + 1
    if up.size < 2:
        return 0
    peaks = np.maximum.reduceat(np.abs(x), up)[:-1]  # cycle k: up[k] .. up[k+1]-1; drop the tail
    best = run = 0
    for hit in peaks >= limit:
        run = run + 1 if hit else 0
        best = max(best, run)
    return int(best)


def assess_bogie_stability(
    a,
    fs: float,
    speed: float,
    bogie_mass: float,
    f0: float | None = None,
    f0_range=(0.5, 20.0),
    half_band: float = 2.0,
    window_m: float = 100.0,
    step_m: float = 10.0,
    peak_limit: float = 8.0,
    consecutive_required: int = 6,
    peak_band=(0.5, 10.0),
) -> StabilityAssessment:
    """Both criteria on the bogie frame lateral acceleration `a` [m/s^2] sampled at `fs` [Hz], vehicle
    `speed` [m/s], `bogie_mass` [kg]; `f0` [Hz] the hunting frequency or None (spectrum peak)."""
    a = np.asarray(a, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"a must be 1-D, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError("a contains non-finite values")
    if f0 is None:
        f0 = hunting_frequency_from_spectrum(a, fs, f0_range)
    lo, hi = max(f0 - half_band, 0.5), f0 + half_band
    rms, pos = sliding_rms(bandpass(a, fs, lo, hi), fs, speed, window_m, step_m)
    limit = en14363_rms_limit(bogie_mass)
    n_peaks = consecutive_peak_cycles(bandpass(a, fs, *peak_band), peak_limit)
    max_rms = float(rms.max())
    exceeded = max_rms > limit
    peaks_flagged = n_peaks >= consecutive_required
    return StabilityAssessment(
        f0=float(f0),
        band=(float(lo), float(hi)),
        rms=rms,
        rms_position=pos,
        max_rms=max_rms,
        rms_limit=limit,
        exceeded=bool(exceeded),
        peak_limit=float(peak_limit),
        max_consecutive_peaks=n_peaks,
        consecutive_required=int(consecutive_required),
        peaks_flagged=bool(peaks_flagged),
        flagged=bool(exceeded or peaks_flagged),
    )
