#include "srblab/engine/prewhitening.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "internal/fftw_plans.h"
#include "internal/prewhitening_detail.h"
#include "internal/signal_checks.h"

namespace srblab::engine {

namespace {

constexpr size_t kMinSamples = 4;  // as spectrum.h
// CPW leaves a bin empty when its magnitude is under this fraction of the RMS bin magnitude
// (−160 dB): no signal is there (a 24-bit converter's noise floor is −146 dB; an upsampled or
// synthetic record's empty band holds FFT rounding, ~−300 dB), and raising it to 1 would turn
// rounding noise into a band as strong as the signal's.
constexpr double kEmptyBin = 1e-8;

double Mean(std::span<const double> x) {
  double sum = 0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

// Biased autocorrelation r_0 .. r_p of the mean-removed signal.
std::vector<double> Autocorrelation(std::span<const double> x, int p) {
  const double mean = Mean(x);
  const size_t n = x.size();
  std::vector<double> c(n);
  for (size_t i = 0; i < n; ++i) c[i] = x[i] - mean;
  std::vector<double> r(p + 1, 0.0);
  for (int k = 0; k <= p; ++k) {
    // Four partial sums: independent additions the processor overlaps (one sum is a chain of
    // dependent additions, a quarter of the speed on a record of 10^5 samples).
    double sum[4] = {0, 0, 0, 0};
    size_t i = k;
    for (; i + 4 <= n; i += 4) {
      sum[0] += c[i] * c[i - k];
      sum[1] += c[i + 1] * c[i + 1 - k];
      sum[2] += c[i + 2] * c[i + 2 - k];
      sum[3] += c[i + 3] * c[i + 3 - k];
    }
    for (; i < n; ++i) sum[0] += c[i] * c[i - k];
    r[k] = ((sum[0] + sum[1]) + (sum[2] + sum[3])) / static_cast<double>(n);
  }
  return r;
}

// The Levinson–Durbin recursion on r_0 .. r_order; `at` (if set) is called with the model of
// every order m = 1 .. order as the recursion reaches it (each depends on r_0 .. r_m only, so it
// is the model FitArModel(signal, m) gives).
template <class AtOrder>
ArModel Levinson(const std::vector<double>& r, int order, AtOrder at) {
  ArModel model;
  model.coefficients.assign(order, 0.0);
  double error = r[0];
  if (!(error > 0)) return model;  // a constant record: nothing to predict
  std::vector<double>& a = model.coefficients;
  std::vector<double> previous(order);
  for (int m = 1; m <= order; ++m) {
    double acc = r[m];
    for (int k = 1; k < m; ++k) acc += a[k - 1] * r[m - k];
    const double reflection = -acc / error;
    previous.assign(a.begin(), a.end());
    for (int k = 1; k < m; ++k) a[k - 1] = previous[k - 1] + reflection * previous[m - k - 1];
    a[m - 1] = reflection;
    error *= 1 - reflection * reflection;
    at(m, a, error);
  }
  model.residual_variance = error;
  return model;
}

double Kurtosis(const std::vector<double>& e) {
  double m2 = 0, m4 = 0;
  for (double v : e) {
    m2 += v * v;
    m4 += v * v * v * v;
  }
  if (!(m2 > 0)) return 0;
  const double n = static_cast<double>(e.size());
  return (m4 / n) / ((m2 / n) * (m2 / n));
}

void CheckOrder(std::span<const double> signal, int order) {
  internal::CheckSignal(signal, 1.0, "AR model", kMinSamples);
  if (order < 1 || static_cast<size_t>(order) >= signal.size() / 2) {
    throw std::invalid_argument("AR model: order = " + std::to_string(order) + " must be in 1.." +
                                std::to_string(signal.size() / 2 - 1) + " for " +
                                std::to_string(signal.size()) + " samples");
  }
}

}  // namespace

const char* ToString(Prewhitening prewhitening) {
  switch (prewhitening) {
    case Prewhitening::kNone:
      return "none";
    case Prewhitening::kCepstral:
      return "cepstral";
    case Prewhitening::kAutoregressive:
      return "autoregressive";
  }
  return "unknown";
}

namespace internal {

void CepstralPrewhitenBins(HalfSpectrum& x) {
  double power = 0;
  for (const std::complex<double>& v : x.bins) power += std::norm(v);
  const double floor = kEmptyBin * std::sqrt(power / static_cast<double>(x.bins.size()));
  for (std::complex<double>& v : x.bins) {
    const double magnitude = std::abs(v);
    v = magnitude > floor ? v / magnitude : 0.0;
  }
}

void ArFilterBins(HalfSpectrum& x, const ArModel& model) {
  const int n = x.n;
  auto taps = FftwBuffer<double>(n);
  auto response = FftwBuffer<fftw_complex>(n / 2 + 1);
  std::fill(taps.get(), taps.get() + n, 0.0);
  taps[0] = 1;
  for (size_t k = 0; k < model.coefficients.size() && static_cast<int>(k + 1) < n; ++k) {
    taps[k + 1] = model.coefficients[k];
  }
  fftw_execute_dft_r2c(RealForwardPlan(n), taps.get(), response.get());
  for (int k = 0; k <= n / 2; ++k)
    x.bins[k] *= std::complex<double>(response[k][0], response[k][1]);
}

}  // namespace internal

std::vector<double> CepstralPrewhiten(std::span<const double> signal) {
  internal::CheckSignal(signal, 1.0, "cepstral prewhitening", kMinSamples);
  internal::HalfSpectrum x = internal::ForwardHalfSpectrum(signal, 1.0);
  internal::CepstralPrewhitenBins(x);
  // Real inverse through a complex one on the Hermitian completion.
  const int n = x.n;
  auto full = internal::FftwBuffer<fftw_complex>(n);
  auto out = internal::FftwBuffer<fftw_complex>(n);
  for (int k = 0; k < n; ++k) {
    const std::complex<double> v = k <= n / 2 ? x.bins[k] : std::conj(x.bins[n - k]);
    full[k][0] = v.real();
    full[k][1] = v.imag();
  }
  fftw_execute_dft(internal::ComplexBackwardPlan(n), full.get(), out.get());
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) w[i] = out[i][0] / n;
  return w;
}

ArModel FitArModel(std::span<const double> signal, int order) {
  CheckOrder(signal, order);
  return Levinson(Autocorrelation(signal, order), order,
                  [](int, const std::vector<double>&, double) {});
}

std::vector<double> ArResidual(std::span<const double> signal, const ArModel& model) {
  const double mean = Mean(signal);
  const size_t n = signal.size(), p = model.coefficients.size();
  std::vector<double> e(n);
  for (size_t i = 0; i < n; ++i) {
    double v = signal[i] - mean;
    for (size_t k = 1; k <= p && k <= i; ++k)
      v += model.coefficients[k - 1] * (signal[i - k] - mean);
    e[i] = v;
  }
  return e;
}

int ChooseArOrder(std::span<const double> signal, int max_order) {
  CheckOrder(signal, max_order);
  int best_order = 1;
  double best = -1;
  // One autocorrelation and one recursion give every order's model (the same as FitArModel's).
  const std::vector<double> r = Autocorrelation(signal, max_order);
  Levinson(r, max_order, [&](int m, const std::vector<double>& a, double error) {
    if ((m & (m - 1)) != 0) return;  // powers of two only
    ArModel model{std::vector<double>(a.begin(), a.begin() + m), error};
    const double k = Kurtosis(ArResidual(signal, model));
    if (k > best) {
      best = k;
      best_order = m;
    }
  });
  return best_order;
}

}  // namespace srblab::engine
