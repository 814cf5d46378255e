// The one-sided spectrum of a record and the complex envelopes of its bands, shared by the
// kurtogram, prewhitening and the squared envelope spectrum so that one forward FFT serves all.
//
// A band [lo, hi) of bins of X (the r2c transform of the mean-removed record of n samples)
// becomes a complex envelope z by an inverse FFT of those bins alone, shifted to 0 Hz and
// zero-padded to m ≥ hi − lo points: z_j = (2/n) Σ_k X_{lo+k} e^{2πi k j/m}. |z| is then the
// Hilbert envelope of the band-passed record sampled at m/T (T = n / f_s): the shift changes
// only the phase, and zero-padding only interpolates. An ideal (FFT-domain) band-pass and no
// decimation filter: nothing leaks between bands.
#pragma once

#include <complex>
#include <span>
#include <vector>

namespace srblab::engine::internal {

struct HalfSpectrum {
  int n = 0;                               // samples of the record
  double sample_rate = 0;                  // f_s, in Hz
  std::vector<std::complex<double>> bins;  // X_k, k = 0 .. n/2 (X_0 = 0: mean removed)
};

// r2c transform of the mean-removed signal, its first and last end_taper · n samples tapered
// by half cosines (a Tukey window) so that the record's ends meet: otherwise the jump from its
// last sample to its first is an impulse to every band's envelope. The caller validates.
HalfSpectrum ForwardHalfSpectrum(std::span<const double> signal, double sample_rate,
                                 double end_taper = 0);

// Smallest m ≥ n whose only prime factors are 2, 3 and 5 (FFTW's fastest sizes).
int SmoothFftSize(int n);

// Complex envelope of bins [lo, hi) on m points (m ≥ hi − lo), scaled as in the header comment.
std::vector<std::complex<double>> BandEnvelope(const HalfSpectrum& x, int lo, int hi, int m);
// |z|² of the same: the band's squared envelope on m points.
std::vector<double> SquaredBandEnvelope(const HalfSpectrum& x, int lo, int hi, int m);

// Kurtosis of a complex envelope, E|z|⁴ / (E|z|²)² − 2: 0 for circular complex Gaussian noise,
// −1 for a constant-modulus tone, large for impulses (Antoni 2006, eq. 9). 0 for a zero signal.
double ComplexKurtosis(std::span<const std::complex<double>> z);

}  // namespace srblab::engine::internal
