"""Spectra: band edges, window scaling, Parseval over bands, band integration accuracy."""

import numpy as np
import pytest
from scipy import integrate

from ridelib import spectra


def test_band_edges_are_base10_third_octaves():
    e = spectra.band_edges()
    assert e.shape == (20, 2)
    np.testing.assert_allclose(e[:, 1] / e[:, 0], 10 ** 0.1)
    np.testing.assert_allclose(e[1:, 0], e[:-1, 1])          # contiguous
    np.testing.assert_allclose(e[0], [0.8913, 1.1220], rtol=1e-4)  # the paper's 0.89..1.12


def test_flattop_reads_sinusoid_amplitude_between_bins():
    fs, n = 1000.0, 2000
    t = np.arange(n) / fs
    for f0 in (25.0, 25.25, 49.8):
        f, X, _ = spectra.windowed_fft(3.0 * np.cos(2 * np.pi * f0 * t + 0.3), fs)
        assert np.abs(X).max() == pytest.approx(3.0, rel=2e-3)


def test_band_rms_of_a_sinusoid_and_of_noise_obey_parseval():
    fs, n = 1000.0, 4000
    t = np.arange(n) / fs
    f, X, enbw = spectra.windowed_fft(2.0 * np.sin(2 * np.pi * 20.0 * t), fs)
    rms = spectra.band_rms_from_spectrum(f, X, enbw)
    assert rms[spectra.band_index([20.0])[0]] == pytest.approx(2 / np.sqrt(2), rel=0.01)
    # Broadband noise: the sum over all bands of the mean square is the variance of the
    # signal within 0.89-89 Hz (band-limited white noise, flat PSD).
    rng = np.random.default_rng(1)
    x = rng.normal(size=200_000)
    f, X, enbw = spectra.windowed_fft(x, fs, "hann")
    ms = np.sum(spectra.band_rms_from_spectrum(f, X, enbw) ** 2)
    e = spectra.band_edges()
    expect = (e[-1, 1] - e[0, 0]) * 2 / fs           # one-sided PSD of unit white noise
    assert ms == pytest.approx(expect, rel=0.02)


def test_band_matrix_splits_partial_bins():
    W = spectra.band_matrix(401, 0.5)
    e = spectra.band_edges()
    np.testing.assert_allclose(W.sum(axis=1), e[:, 1] - e[:, 0], rtol=1e-12)


def test_gauss_band_integral_against_adaptive_quadrature():
    def psd(f):
        w = 2 * np.pi * f
        wn = 2 * np.pi * 2.0
        return 1.0 / ((wn**2 - w**2) ** 2 + (2 * 0.05 * wn * w) ** 2)

    rms = spectra.band_rms_from_psd_function(psd)
    for (lo, hi), r in zip(spectra.band_edges(), rms, strict=True):
        ref = np.sqrt(integrate.quad(psd, lo, hi, points=[2.0] if lo < 2 < hi else None,
                                     epsabs=0, epsrel=1e-12, limit=200)[0])
        assert r == pytest.approx(ref, rel=1e-3)


def test_bad_input():
    with pytest.raises(ValueError, match="not a nominal 1/3-octave centre"):
        spectra.band_edges([0.5])
    with pytest.raises(ValueError, match="fs_hz must be > 0"):
        spectra.windowed_fft(np.zeros(16), 0.0)
    with pytest.raises(ValueError, match="not a scipy window"):
        spectra.windowed_fft(np.zeros(16), 10.0, "nosuchwindow")
