// The request path of a new force profile, piece by piece (bench/README.md "Request path"): the
// route's computation with its JSON result, the stored form of that result and its way back,
// a run store write, freeing the result, and the JSON text of a response. What a whole request
// costs, with the server's Server-Timing stages, is bench/request_path.py's.
// Run: build/<dir>/bench/srblab_bench --benchmark_filter='Route|StoredForm|Store|Result'
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "srblab/api/service.h"
#include "srblab/store/run_store.h"
#include "stored_result.h"

namespace srblab::server {
namespace {

using nlohmann::json;

// The README's force profile: 1 s at 20 kHz, outer race ellipse 10 × 5 mm, 0.05 mm deep.
json NormalizedForceProfile(const json& include) {
  json body = {
      {"defects",
       {{{"race", "outer"}, {"semi_axis_a_mm", 10}, {"semi_axis_b_mm", 5}, {"depth_mm", 0.05}}}}};
  if (!include.is_null()) body["include"] = include;
  return api::NormalizeRequest("force-profile", body);
}

const json& ForceProfileResult() {
  static const json result = api::Compute("force-profile", NormalizedForceProfile(nullptr));
  return result;
}

void BM_ForceProfileRouteCompute(benchmark::State& state) {
  const json request = NormalizedForceProfile(json::array());
  for (auto _ : state) benchmark::DoNotOptimize(api::Compute("force-profile", request));
}
BENCHMARK(BM_ForceProfileRouteCompute)->Unit(benchmark::kMillisecond);

void BM_NormalizeForceProfileRequest(benchmark::State& state) {
  const json body = {
      {"speed_rpm", 750},
      {"defects",
       {{{"race", "outer"}, {"semi_axis_a_mm", 10}, {"semi_axis_b_mm", 5}, {"depth_mm", 0.05}}}},
      {"include", json::array()}};
  for (auto _ : state) {
    const json normalized = api::NormalizeRequest("force-profile", body);
    benchmark::DoNotOptimize(api::RunId("force-profile", normalized));
  }
}
BENCHMARK(BM_NormalizeForceProfileRequest)->Unit(benchmark::kMicrosecond);

void BM_ForceProfileResultFree(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto copy = std::make_unique<json>(ForceProfileResult());
    state.ResumeTiming();
    copy.reset();
  }
}
BENCHMARK(BM_ForceProfileResultFree)->Unit(benchmark::kMillisecond);

void BM_ForceProfileResultCbor(benchmark::State& state) {
  const json& result = ForceProfileResult();
  for (auto _ : state) benchmark::DoNotOptimize(json::to_cbor(result));
}
BENCHMARK(BM_ForceProfileResultCbor)->Unit(benchmark::kMillisecond);

void BM_ForceProfileResultStoredForm(benchmark::State& state) {
  const json& result = ForceProfileResult();
  for (auto _ : state) benchmark::DoNotOptimize(EncodeStoredResult(result));
  const StoredResult stored = EncodeStoredResult(result);
  state.counters["document_bytes"] = static_cast<double>(stored.document.size());
  state.counters["array_bytes"] = static_cast<double>(stored.arrays.size());
}
BENCHMARK(BM_ForceProfileResultStoredForm)->Unit(benchmark::kMillisecond);

void BM_ForceProfileResultFromStoredForm(benchmark::State& state) {
  const StoredResult stored = EncodeStoredResult(ForceProfileResult());
  for (auto _ : state) benchmark::DoNotOptimize(DecodeStoredResult(stored.document, stored.arrays));
}
BENCHMARK(BM_ForceProfileResultFromStoredForm)->Unit(benchmark::kMillisecond);

void BM_ForceProfileResultFromCbor(benchmark::State& state) {
  const std::vector<uint8_t> cbor = json::to_cbor(ForceProfileResult());
  for (auto _ : state) benchmark::DoNotOptimize(DecodeStoredResult(cbor));
}
BENCHMARK(BM_ForceProfileResultFromCbor)->Unit(benchmark::kMillisecond);

void BM_ForceProfileFullResponseText(benchmark::State& state) {
  const json& result = ForceProfileResult();
  for (auto _ : state) benchmark::DoNotOptimize(result.dump());
}
BENCHMARK(BM_ForceProfileFullResponseText)->Unit(benchmark::kMillisecond);

// A done force-profile run written to a SQLite store on this machine's temp directory, a new
// id each time (as a new request is): the store's part of a new run, checkpoints included.
void BM_SqliteStorePutForceProfile(benchmark::State& state) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("srblab-bench-store-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  {
    std::unique_ptr<RunStore> store = OpenSqliteRunStore(dir);
    RunRecord run;
    run.route = "force-profile";
    run.status = RunStatus::kDone;
    run.progress = 1;
    run.request = NormalizedForceProfile(json::array());
    run.result = ForceProfileResult();
    int64_t n = 0;
    for (auto _ : state) {
      run.id = "be" + std::to_string(++n);
      store->Put(run);
    }
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_SqliteStorePutForceProfile)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srblab::server
