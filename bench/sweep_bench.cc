// A 21-value depth sweep (POST /v1/sweeps: the default outer race defect, 1 s at 20 kHz each)
// run as the server runs it, as a task on a JobPool of two workers: its cases one after the
// other (parallel = 0), or spread over the pool's workers with JobPool::ParallelFor
// (parallel = 1), as RunService does (bench/README.md "Sweeps on every core").
// Run: build/<dir>/bench/srblab_bench --benchmark_filter=BM_DepthSweep21
#include <benchmark/benchmark.h>

#include <future>
#include <nlohmann/json.hpp>

#include "srblab/api/service.h"
#include "srblab/jobs/job_pool.h"

namespace srblab::server {
namespace {

constexpr int kSweepValues = 21;
constexpr double kFirstDepthMm = 0.01, kDepthStepMm = 0.005;
constexpr int kWorkers = 2;  // this machine's cores

nlohmann::json DepthSweep() {
  nlohmann::json values = nlohmann::json::array();
  for (int i = 0; i < kSweepValues; ++i) values.push_back(kFirstDepthMm + i * kDepthStepMm);
  return api::NormalizeRequest(
      "sweeps", {{"vary", {{"parameter", "defects[0].depth_mm"}, {"values", values}}}});
}

void BM_DepthSweep21(benchmark::State& state) {
  const bool parallel = state.range(0) != 0;
  const nlohmann::json request = DepthSweep();
  JobPool pool(kWorkers, 1);
  for (auto _ : state) {
    std::promise<void> done;
    pool.TrySubmit({.run =
                        [&] {
                          api::JobControl control;
                          control.pack_arrays = true;  // as RunService::RunJob
                          if (parallel) {
                            control.parallel = [&](std::size_t n,
                                                   const std::function<void(std::size_t)>& body) {
                              pool.ParallelFor(n, body);
                            };
                          }
                          benchmark::DoNotOptimize(api::Compute("sweeps", request, control));
                          done.set_value();
                        },
                    .discard = {}});
    done.get_future().wait();
  }
}
BENCHMARK(BM_DepthSweep21)
    ->ArgName("parallel")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace srblab::server
