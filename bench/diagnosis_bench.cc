// Diagnosis benchmarks: DiagnoseSignal on 10 s at 48 kHz (480 000 samples), target
// ≤ 150 ms on one core: cepstral prewhitening, the kurtogram, the squared envelope spectrum of
// its band and the four fault families; and the whole diagnose route, JSON text in and out.
// Run: taskset -c 1 build/<dir>/bench/srblab_bench --benchmark_filter=BM_Diagnose
//
// The record is the CWRU outer race record 130 (12 kHz, tests/testdata/measured/) upsampled ×4
// by FFT interpolation: its spectrum zero-padded from 0–6 kHz to 0–24 kHz, so the 48 kHz record
// holds the same signal (and the same fault) with an empty band above 6 kHz.
#include <benchmark/benchmark.h>
#include <fftw3.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "srblab/api/service.h"
#include "srblab/engine/diagnosis.h"

namespace srblab::engine {
namespace {

constexpr int kUpsampling = 4;
constexpr int kSamples = 480000;  // 10 s at 48 kHz

std::vector<double> ReadCwru130() {
  std::ifstream in(std::string(SRBLAB_SOURCE_DIR) +
                   "/tests/testdata/measured/cwru_130_outer_12k_1796rpm.csv");
  std::vector<double> x;
  double v;
  while (in >> v) x.push_back(v);
  if (x.size() * kUpsampling < static_cast<size_t>(kSamples)) {
    throw std::runtime_error("diagnosis bench: CWRU record 130 missing or short");
  }
  return x;
}

// FFT interpolation by kUpsampling (one-off set-up; fftw_plan_* here runs before any timing).
std::vector<double> Upsample(const std::vector<double>& x) {
  const int n = static_cast<int>(x.size()), m = n * kUpsampling;
  std::vector<double> in(x), out(m);
  std::vector<fftw_complex> spectrum(m / 2 + 1);
  fftw_plan forward = fftw_plan_dft_r2c_1d(n, in.data(), spectrum.data(), FFTW_ESTIMATE);
  fftw_execute(forward);
  fftw_destroy_plan(forward);
  for (int k = n / 2 + 1; k <= m / 2; ++k) spectrum[k][0] = spectrum[k][1] = 0;
  if (n % 2 == 0) {  // the old Nyquist bin is split between ±f_s/2 in the longer record
    spectrum[n / 2][0] *= 0.5;
    spectrum[n / 2][1] *= 0.5;
  }
  fftw_plan backward = fftw_plan_dft_c2r_1d(m, spectrum.data(), out.data(), FFTW_ESTIMATE);
  fftw_execute(backward);
  fftw_destroy_plan(backward);
  for (double& v : out) v /= n;
  out.resize(kSamples);
  return out;
}

void BM_DiagnoseCwru48k(benchmark::State& state) {
  DiagnosisSpec spec;
  spec.signal = Upsample(ReadCwru130());
  spec.sample_rate = 12000.0 * kUpsampling;
  const double fr = 1796 / 60.0;  // CWRU's published multiples of f_R (2 × BSF = 4.7135)
  spec.frequencies = {.shaft_hz = fr,
                      .ftf_hz = 0.39828 * fr,
                      .bpfo_hz = 3.5848 * fr,
                      .bpfi_hz = 5.4152 * fr,
                      .bsf_hz = 4.7135 / 2 * fr};
  const Diagnosis check = DiagnoseSignal(spec);  // warms the FFTW plans, checks the answer
  if (check.verdict != Verdict::kOuterRace) state.SkipWithError(check.summary.c_str());
  for (auto _ : state) benchmark::DoNotOptimize(DiagnoseSignal(spec));
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_DiagnoseCwru48k)->Unit(benchmark::kMillisecond);

// The whole diagnose route on the CWRU record 130 as it is (12 kHz, 121 991 samples): the JSON
// body's text parsed, NormalizeRequest, Compute (statistics, spectrum, the diagnosis, labelled
// peaks), the response trimmed to the default include and written as text, as the server does
// for a new request (without HTTP and the store).
void BM_DiagnoseRouteCwru130(benchmark::State& state) {
  nlohmann::json body = {{"signal", ReadCwru130()},
                         {"sample_rate_hz", 12000},
                         {"speed_rpm", 1796},
                         {"bearing",
                          {{"name", "SKF 6205-2RS JEM"},
                           {"rows", 1},
                           {"rollers_per_row", 9},
                           {"roller_diameter_mm", 7.94},
                           {"pitch_diameter_mm", 39.04},
                           {"contact_angle_deg", 0}}},
                         // Both spectra inline: the response a plotting client asks for.
                         {"include", {"spectrum", "envelope_spectrum"}}};
  const std::string text = body.dump();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const nlohmann::json request = nlohmann::json::parse(text);
    const nlohmann::json normalized = api::NormalizeRequest("diagnose", request);
    const nlohmann::json result = api::Compute("diagnose", normalized);
    if (result["diagnosis"]["verdict"] != "outer_race") state.SkipWithError("not outer_race");
    const std::string out = api::TrimResult("diagnose", result, normalized).dump();
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["request_bytes"] = static_cast<double>(text.size());
  state.counters["response_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_DiagnoseRouteCwru130)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srblab::engine
