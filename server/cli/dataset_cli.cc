// `srblab run --dataset` (cli.h): a datasets request made by this process, whole or one shard of
// it into the shared run store, so that N processes (an Indexed Job's pods) make one archive.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "srblab/api/service.h"
#include "srblab/cli/cli.h"
#include "srblab/jobs/job_pool.h"
#include "srblab/store/run_store.h"

namespace srblab::server {

using nlohmann::json;

namespace {

json ReadRequest(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  try {
    json body = json::parse(in);
    if (body.is_object() && body.contains("route") && body.contains("request")) {
      if (body["route"] != "datasets") {
        throw UsageError("run --dataset: the file's route is not datasets");
      }
      return body["request"];
    }
    return body;
  } catch (const json::parse_error& e) {
    throw api::ApiError(400, "invalid_json",
                        file.string() + " is not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
}

// The shard's parts into the store; the run is recorded (once, by whichever shard comes first)
// and finished done with the summary by every shard: a part not written yet is made by the
// server when the archive is downloaded, so the archive is the same at any time.
void RunShard(const RunOptions& options, const json& normalized,
              const std::function<void(double)>& progress) {
  std::unique_ptr<RunStore> store = OpenRunStore(options.store, options.data_dir);
  const std::string id = api::RunId("datasets", normalized);
  const json summary = api::DatasetSummary(normalized);
  if (!store->GetState(id)) {
    RunRecord run;
    run.id = id;
    run.route = "datasets";
    run.status = RunStatus::kRunning;
    run.request = normalized;
    run.created_ms = run.updated_ms = NowMs();
    store->Put(run);
  }
  const int parts = summary["parts"];
  JobPool pool(CoreCount(), 0);
  api::JobControl control;
  control.parallel = pool.Parallel();
  for (int p = options.shard_index; p < parts; p += options.shard_count) {
    const std::string bytes = api::DatasetArchivePart("datasets", summary, p, control);
    store->PutPlot(id, api::DatasetPartName(p), std::vector<uint8_t>(bytes.begin(), bytes.end()));
    if (progress) progress(static_cast<double>(p + 1) / parts);
  }
  const auto state = store->GetState(id);
  if (state && state->status != RunStatus::kDone) {
    store->Finish(id, RunStatus::kDone, summary, std::nullopt);
  }
  std::printf("%s\n", id.c_str());
}

}  // namespace

std::vector<std::filesystem::path> RunDataset(const RunOptions& options,
                                              const std::function<void(double)>& progress) {
  const json normalized = api::NormalizeRequest("datasets", ReadRequest(options.request_file));
  if (options.shard_count > 0) {
    RunShard(options, normalized, progress);
    return {};
  }
  std::filesystem::create_directories(options.out_dir);
  const std::filesystem::path archive = options.out_dir / "archive.tar";
  std::ofstream out(archive, std::ios::binary | std::ios::trunc);
  JobPool pool(CoreCount(), 0);
  api::JobControl control;
  control.progress = progress;
  control.parallel = pool.Parallel();
  control.store_part = [&out](int, const std::string& bytes) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  };
  const json result = api::Compute("datasets", normalized, control);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + archive.string());
  const std::filesystem::path result_path = options.out_dir / "result.json";
  std::ofstream(result_path) << json{{"route", "datasets"},
                                     {"run_id", api::RunId("datasets", normalized)},
                                     {"request", normalized},
                                     {"result", result}}
                                    .dump(1)
                             << "\n";
  const std::filesystem::path manifest = options.out_dir / "manifest.csv";
  std::ofstream(manifest, std::ios::binary) << api::BuildCsv("datasets", result, "manifest");
  return {archive, result_path, manifest};
}

}  // namespace srblab::server
