"""Unit tests of the post-processing: Sperling index (paper eqs 16, 17), EN 14363 / Chinese
stability criteria, hunting frequency and growth rate. Each test states its reference and tolerance."""

import numpy as np
import pytest
from scipy.signal import butter, sosfilt, sosfreqz

from vehicle_mbs.analysis import (
    analyse_hunting,
    assess_bogie_stability,
    en14363_rms_limit,
    ride,
    sperling_discrete,
    sperling_spectral,
    sperling_time_domain,
)
from vehicle_mbs.analysis.stability_criteria import consecutive_peak_cycles, hunting_frequency_from_spectrum, sliding_rms

pytestmark = pytest.mark.unit


# ---------------------------------------------------------------------------------------- Sperling
def B_y(f):
    """Lateral weighting typed again from standard-data.md (independent of the module)."""
    return 0.737 * np.sqrt(
        (1.911 * f**2 + (0.25 * f**2) ** 2) / ((1 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2)
    )


def test_weighting_matches_standard_data():
    f = np.array([0.5, 1.0, 2.0, 5.0, 10.0, 30.0])
    np.testing.assert_allclose(ride.weighting(f), B_y(f), rtol=1e-14)
    np.testing.assert_allclose(ride.weighting(f, "vertical"), B_y(f) / 1.25, rtol=1e-14)


def test_discrete_sine_textbook_value():
    # eq 16 by hand: A = 10 cm/s^2 at 2 Hz, F = f B^3 / 0.896^10, B(2) = 0.764655...
    # W = 0.896 * (10^3 * F(2) / 2)^0.1 = (10 * B(2))^0.3 = 1.84096; tolerance 1e-4.
    assert sperling_discrete(0.10, 2.0) == pytest.approx(1.84096, abs=1e-4)
    assert sperling_discrete(0.10, 2.0) == pytest.approx((10 * B_y(2.0)) ** 0.3, rel=1e-12)
    # with the GB 5599-85 lateral table (F = 0.8 f^2 below 5.4 Hz): 0.896 * (1000 * 3.2 / 2)^0.1
    # = 1.87379; the two factor definitions agree within 2 % here.
    W_gb = sperling_discrete(0.10, 2.0, factor=ride.frequency_factor_gb5599)
    assert W_gb == pytest.approx(0.896 * 1600**0.1, rel=1e-12)
    assert W_gb == pytest.approx(sperling_discrete(0.10, 2.0), rel=0.02)


def test_factor_consistent_with_gb5599_table_within_6_percent_in_W():
    # Reference: GB 5599-85 piecewise F (lateral); ratio of the W values (F ratio ^ 0.1), 0.5-26 Hz.
    f = np.linspace(0.5, 26.0, 500)
    ratio = (ride.frequency_factor(f) / ride.frequency_factor_gb5599(f)) ** 0.1
    assert ratio.min() > 0.94 and ratio.max() < 1.03


@pytest.mark.parametrize("f0", [0.8, 2.0, 5.0, 12.0])
def test_spectral_equals_discrete_for_a_sine(f0):
    # A sine of peak A: one-sided PSD of area A^2/2 concentrated at f0 (here a 2 mHz wide box).
    # eq 17 with C1 = 10^0.6 and exponent 3/20 must equal eq 16; tolerance 1e-4 relative.
    A, w = 0.35, 1e-3
    f = np.linspace(0.3, 40.0, 400001)
    G = np.where(np.abs(f - f0) <= w, 1.0, 0.0)
    G *= A**2 / 2 / np.trapezoid(G, f)  # area exactly A^2/2 under the trapezoid rule
    W17 = sperling_spectral(f, G)
    assert W17 == pytest.approx(sperling_discrete(A, f0), rel=1e-4)
    # the paper's printed exponent 1/6.67 instead of 3/20 changes W by less than 0.1 %
    assert ride.C1_SI * (2 * ride.weighted_mean_square(f, G)) ** (1 / 6.67) == pytest.approx(W17, rel=1e-3)


@pytest.mark.parametrize("f0", [1.0, 2.0, 7.0])
def test_time_domain_sine_matches_discrete(f0):
    # Welch estimate of a sampled sine (60 s, 200 Hz) vs eq 16; tolerance 0.1 %.
    fs, A = 200.0, 0.2
    t = np.arange(0, 60, 1 / fs)
    a = A * np.sin(2 * np.pi * f0 * t + 0.3)
    assert sperling_time_domain(a, fs) == pytest.approx(sperling_discrete(A, f0), rel=1e-3)


def test_time_domain_random_signal_matches_spectral_of_known_psd():
    # White Gaussian noise (std s) through a known digital filter H: one-sided PSD
    # G(f) = |H(f)|^2 * 2 s^2 / fs. 300 s at 200 Hz; the time-domain estimate must equal
    # sperling_spectral(f, G) within 3 % (brief); the statistical scatter here is about 0.5 %.
    fs, s = 200.0, 1.0
    sos = butter(2, [0.7, 12.0], btype="bandpass", fs=fs, output="sos")
    rng = np.random.default_rng(12345)
    a = sosfilt(sos, rng.normal(0, s, int(300 * fs)))[int(5 * fs) :]  # drop the filter start-up
    f, h = sosfreqz(sos, worN=200001, fs=fs)
    G = np.abs(h) ** 2 * 2 * s**2 / fs
    W_ref = sperling_spectral(f, G)
    W_td = sperling_time_domain(a, fs)
    assert W_td == pytest.approx(W_ref, rel=0.03)
    # and the spectral form is monotone in the level: 4x the PSD -> W * 4^0.15
    assert sperling_spectral(f, 4 * G) == pytest.approx(W_ref * 4**0.15, rel=1e-12)


def test_paper_constant_scale():
    # PAPER_C1_SI = 0.83 * 10^0.6 gives W 0.83 times the self-consistent value.
    f = np.linspace(0.1, 50, 1001)
    G = np.full_like(f, 1e-3)
    assert sperling_spectral(f, G, c1=ride.PAPER_C1_SI) == pytest.approx(0.83 * sperling_spectral(f, G), rel=1e-12)


def test_ride_bad_input():
    with pytest.raises(ValueError, match="Nyquist"):
        sperling_time_domain(np.zeros(1000), 50.0)
    with pytest.raises(ValueError, match="exceeds the PSD grid"):
        sperling_spectral(np.linspace(1, 10, 10), np.ones(10))
    with pytest.raises(ValueError, match="direction"):
        ride.weighting(1.0, "longitudinal")


# ------------------------------------------------------------------------------------- stability
def test_en14363_limit():
    # (12 - m_b/5)/2 with m_b in t: 2.5 t -> 5.75 m/s^2, 3.0 t -> 5.7 m/s^2.
    assert en14363_rms_limit(2500.0) == pytest.approx(5.75)
    assert en14363_rms_limit(3000.0) == pytest.approx(5.7)


def test_sliding_rms_of_sine():
    # 100 m windows at 50 m/s = 2 s = 10 whole periods of 5 Hz: rms = A/sqrt(2) exactly (1e-9).
    fs, v = 500.0, 50.0
    x = 3.0 * np.sin(2 * np.pi * 5.0 * np.arange(0, 10, 1 / fs))
    rms, pos = sliding_rms(x, fs, v)
    np.testing.assert_allclose(rms, 3.0 / np.sqrt(2), rtol=1e-9)
    assert pos[1] - pos[0] == pytest.approx(10.0) and pos[-1] <= 400.0
    with pytest.raises(ValueError, match="shorter than"):
        sliding_rms(x[:500], fs, v)


@pytest.mark.parametrize("amp, exceeded, flagged", [(2.0, False, False), (7.0, False, False), (10.0, True, True)])
def test_assessment_of_sinusoidal_frame_acceleration(amp, exceeded, flagged):
    # 6 Hz sine + noise (0.25 m/s^2), 350 km/h, 2.5 t bogie (limit 5.75 m/s^2 rms, peaks 8 m/s^2):
    # amplitude 7 -> rms 4.95 below the limit, peaks below 8; amplitude 10 -> rms 7.07, 58 cycles.
    # The maximum sliding rms lies above A/sqrt(2) by the signal-noise cross term: tolerance 4 %.
    fs, v = 500.0, 350 / 3.6
    t = np.arange(0, 10, 1 / fs)
    a = amp * np.sin(2 * np.pi * 6.0 * t) + np.random.default_rng(0).normal(0, 0.25, t.size)
    r = assess_bogie_stability(a, fs, v, bogie_mass=2500.0)
    assert r.f0 == pytest.approx(6.0, abs=0.05)
    assert r.band == pytest.approx((r.f0 - 2, r.f0 + 2))
    assert r.max_rms == pytest.approx(amp / np.sqrt(2), rel=0.04)
    assert (r.exceeded, r.flagged) == (exceeded, flagged)
    assert r.peaks_flagged == (amp > 8)


def test_consecutive_cycles():
    # Bursts of exactly n cycles of 9 m/s^2 in a 2 m/s^2 background at 5 Hz, unfiltered.
    fs, f = 1000.0, 5.0
    t = np.arange(0, 6, 1 / fs)
    for n in (5, 6, 9):
        env = np.where((t >= 2.0) & (t < 2.0 + n / f), 9.0, 2.0)
        x = env * np.sin(2 * np.pi * f * t)
        assert consecutive_peak_cycles(x, 8.0) == n
    # through the assessment (0.5-10 Hz band-pass): 4 cycles not flagged, 9 cycles flagged
    for n, expect in ((4, False), (9, True)):
        env = np.where((t >= 2.0) & (t < 2.0 + n / f), 9.0, 2.0)
        r = assess_bogie_stability(env * np.sin(2 * np.pi * f * t), fs, 80.0, 2500.0, f0=5.0)
        assert r.peaks_flagged == expect and abs(r.max_consecutive_peaks - n) <= 1


# --------------------------------------------------------------------------------------- hunting
def damped(t, A, sigma, f, phase=0.7):
    return A * np.exp(sigma * t) * np.sin(2 * np.pi * f * t + phase)


@pytest.mark.parametrize(
    "sigma, f, T, noise",
    [(-0.5, 3.0, 8.0, 0.005), (0.3, 5.2, 10.0, 0.05), (-0.2, 6.5, 10.0, 0.01)],
    ids=["decaying", "growing", "lightly-damped"],
)
def test_hunting_sigma_and_frequency_of_noisy_damped_sine(sigma, f, T, noise):
    # Synthetic y = 5 mm exp(sigma t) sin(2 pi f t + 0.7) + white noise (std = noise * 5 mm),
    # 200 Hz. Brief: sigma within 1 %, f within 0.5 %.
    t = np.arange(0, T, 1 / 200.0)
    y = damped(t, 5e-3, sigma, f) + np.random.default_rng(7).normal(0, noise * 5e-3, t.size)
    r = analyse_hunting(t, y)
    assert r.method == "least-squares"
    assert r.sigma == pytest.approx(sigma, rel=0.01)
    assert r.frequency == pytest.approx(f, rel=0.005)
    assert r.damping_ratio == pytest.approx(-sigma / np.hypot(sigma, 2 * np.pi * f), rel=0.01)
    assert not r.limit_cycle


def test_hunting_excludes_initial_transient():
    # A fast-decaying 9 Hz transient (sigma -4 1/s) on top of the hunting mode; window from 1.5 s.
    t = np.arange(0, 10, 1 / 200.0)
    y = damped(t, 3e-3, -0.3, 4.0) + damped(t, 8e-3, -4.0, 9.0, 0.0)
    r = analyse_hunting(t, y, t_start=1.5)
    assert r.sigma == pytest.approx(-0.3, rel=0.01) and r.frequency == pytest.approx(4.0, rel=0.005)


def test_hunting_peak_fit_alone_without_noise():
    # The log-peak fit is exact for a clean damped sine (extrema amplitudes are A exp(sigma t_k)
    # times a constant); tolerance 0.1 %.
    t = np.arange(0, 10, 1 / 200.0)
    r = analyse_hunting(t, damped(t, 5e-3, -0.4, 3.0))
    assert r.sigma_peaks == pytest.approx(-0.4, rel=1e-3)


def test_limit_cycle_detection():
    t = np.arange(0, 20, 1 / 200.0)
    rng = np.random.default_rng(3)
    # saturating growth to a 4 mm limit cycle (time constant 2 s), 1 % noise
    lc = 4e-3 * (1 - np.exp(-t / 2.0)) * np.sin(2 * np.pi * 5.0 * t) + rng.normal(0, 4e-5, t.size)
    r = analyse_hunting(t, lc, t_start=12.0)
    assert r.limit_cycle and r.limit_cycle_amplitude == pytest.approx(4e-3, rel=0.02)
    assert abs(r.sigma) < 0.01 and r.frequency == pytest.approx(5.0, rel=0.005)
    # decaying and growing motions are no limit cycles; nor is a steady oscillation below 0.1 mm
    assert not analyse_hunting(t, damped(t, 4e-3, -0.2, 5.0)).limit_cycle
    assert not analyse_hunting(t, damped(t, 1e-5, 0.2, 5.0)).limit_cycle
    small = analyse_hunting(t, damped(t, 5e-5, 0.0, 5.0))
    assert small.tail_spread < 0.01 and not small.limit_cycle


def test_hunting_non_uniform_time_grid():
    # Variable-step output is resampled linearly; tolerance as above.
    rng = np.random.default_rng(5)
    t = np.sort(np.concatenate(([0.0, 10.0], rng.uniform(0, 10, 4000))))
    r = analyse_hunting(t, damped(t, 5e-3, -0.3, 2.5))
    assert r.sigma == pytest.approx(-0.3, rel=0.01) and r.frequency == pytest.approx(2.5, rel=0.005)


def test_spectrum_peak_stays_in_its_range_when_the_spectrum_falls_through_its_lower_edge():
    """A frame acceleration in a curve: a slow quasi-static rise (0.08 Hz) dwarfs a small 6 Hz line. The
    largest line within 0.5-20 Hz is the range's first bin, not a peak: no interpolation outside the
    range (it gave -2.3 Hz and a band-pass error on a curve run). The 6 Hz line is found once it dominates."""
    fs = 200.0
    t = np.arange(0, 20, 1 / fs)
    a = 0.3 * (1 - np.cos(2 * np.pi * 0.08 * t)) + 1e-3 * np.sin(2 * np.pi * 6.0 * t)
    f = hunting_frequency_from_spectrum(a, fs)
    assert 0.5 <= f <= 20.0
    assert hunting_frequency_from_spectrum(0.05 * np.sin(2 * np.pi * 6.0 * t) + a, fs) == pytest.approx(6.0, abs=0.1)
