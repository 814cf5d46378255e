// Response compression at the levels srblab uses and at the libraries' defaults that cpp-httplib
// applied before (brotli quality 11, zlib level 6), on the JSON text of a 1 s force profile with
// every array inline (bench/README.md "Response compression").
// Run: build/<dir>/bench/srblab_bench --benchmark_filter=BM_CompressForceProfileJson
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>
#include <string>

#include "response_compression.h"
#include "srblab/api/service.h"

namespace srblab::server {
namespace {

// brotli's and zlib's default levels, what httplib's compressors use.
constexpr int kBrotliDefaultQuality = 11;
constexpr int kZlibDefaultLevel = 6;

const std::string& ForceProfileJsonText() {
  static const std::string text = [] {
    const nlohmann::json body = {
        {"defects",
         {{{"race", "outer"}, {"semi_axis_a_mm", 10}, {"semi_axis_b_mm", 5}, {"depth_mm", 0.05}}}},
        {"include", {"all"}}};
    const nlohmann::json normalized = api::NormalizeRequest("force-profile", body);
    return api::Compute("force-profile", normalized).dump();
  }();
  return text;
}

void BM_CompressForceProfileJson(benchmark::State& state) {
  const CompressionChoice choice{static_cast<ContentEncoding>(state.range(0)),
                                 static_cast<int>(state.range(1))};
  const std::string& text = ForceProfileJsonText();
  std::size_t out = 0;
  for (auto _ : state) out = Compress(choice, text).size();
  state.counters["input_MB"] = static_cast<double>(text.size()) / 1e6;
  state.counters["ratio"] = static_cast<double>(out) / static_cast<double>(text.size());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_CompressForceProfileJson)
    ->ArgNames({"encoding", "level"})
    ->Args({static_cast<int>(ContentEncoding::kBrotli), kBrotliQuality})
    ->Args({static_cast<int>(ContentEncoding::kGzip), kGzipLevel})
    ->Args({static_cast<int>(ContentEncoding::kGzip), kZlibDefaultLevel})
    ->Args({static_cast<int>(ContentEncoding::kBrotli), kBrotliDefaultQuality})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srblab::server
