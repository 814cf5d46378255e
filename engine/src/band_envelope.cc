#include "internal/band_envelope.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "internal/fftw_plans.h"

namespace srblab::engine::internal {

HalfSpectrum ForwardHalfSpectrum(std::span<const double> signal, double sample_rate,
                                 double end_taper) {
  HalfSpectrum out;
  out.n = static_cast<int>(signal.size());
  out.sample_rate = sample_rate;
  double mean = 0;
  for (double v : signal) mean += v;
  mean /= out.n;
  auto in = FftwBuffer<double>(out.n);
  auto spectrum = FftwBuffer<fftw_complex>(out.n / 2 + 1);
  for (int i = 0; i < out.n; ++i) in[i] = signal[i] - mean;
  const int taper = static_cast<int>(end_taper * out.n);
  for (int i = 0; i < taper; ++i) {
    const double w = 0.5 - 0.5 * std::cos(std::numbers::pi * (i + 0.5) / taper);
    in[i] *= w;
    in[out.n - 1 - i] *= w;
  }
  fftw_execute_dft_r2c(RealForwardPlan(out.n), in.get(), spectrum.get());
  out.bins.resize(out.n / 2 + 1);
  for (int k = 0; k <= out.n / 2; ++k) out.bins[k] = {spectrum[k][0], spectrum[k][1]};
  out.bins[0] = 0;
  return out;
}

int SmoothFftSize(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int p : {2, 3, 5}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

std::vector<std::complex<double>> BandEnvelope(const HalfSpectrum& x, int lo, int hi, int m) {
  auto in = FftwBuffer<fftw_complex>(m);
  auto out = FftwBuffer<fftw_complex>(m);
  std::memset(in.get(), 0, sizeof(fftw_complex) * m);
  const double scale = 2.0 / x.n;
  for (int k = lo; k < hi; ++k) {
    in[k - lo][0] = scale * x.bins[k].real();
    in[k - lo][1] = scale * x.bins[k].imag();
  }
  fftw_execute_dft(ComplexBackwardPlan(m), in.get(), out.get());
  std::vector<std::complex<double>> z(m);
  for (int j = 0; j < m; ++j) z[j] = {out[j][0], out[j][1]};
  return z;
}

std::vector<double> SquaredBandEnvelope(const HalfSpectrum& x, int lo, int hi, int m) {
  const std::vector<std::complex<double>> z = BandEnvelope(x, lo, hi, m);
  std::vector<double> e(m);
  for (int j = 0; j < m; ++j) e[j] = std::norm(z[j]);
  return e;
}

double ComplexKurtosis(std::span<const std::complex<double>> z) {
  double m2 = 0, m4 = 0;
  for (const std::complex<double>& v : z) {
    const double p = std::norm(v);
    m2 += p;
    m4 += p * p;
  }
  if (!(m2 > 0)) return 0;
  const double n = static_cast<double>(z.size());
  m2 /= n;
  m4 /= n;
  return m4 / (m2 * m2) - 2;
}

}  // namespace srblab::engine::internal
