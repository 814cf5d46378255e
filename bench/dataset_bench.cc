// Dataset benchmarks: sensor signals per second as POST /v1/datasets makes them (one-second
// 20 kHz records of a 22216-EK at 750 rpm under 10 kN, random fault and SNR, WAV files in tar
// parts of 32). The goal is 200 signals/s on two cores: run the two-thread case on two cores,
//   taskset -c 0,1 build/<dir>/bench/srblab_bench --benchmark_filter=BM_Dataset
// items_per_second is signals per second (of all threads together with UseRealTime).
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>

#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;

const json& Request() {
  static const json request =
      NormalizeRequest("datasets", {{"draw", "random"},
                                    {"count", 4096},
                                    {"seed", 1},
                                    {"axes", {{"snr_db", {{"min", 0}, {"max", 20}}}}}});
  return request;
}

// Each thread makes its own parts (part index = iteration × threads + thread), as the shards do.
void BM_DatasetSignals(benchmark::State& state) {
  const json summary = DatasetSummary(Request());
  int part = state.thread_index();
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes += DatasetArchivePart("datasets", summary, part).size();
    part += state.threads();
  }
  state.SetItemsProcessed(state.iterations() * summary["signals_per_part"].get<int>());
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_DatasetSignals)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srblab::api
