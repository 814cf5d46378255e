// The srblab command line: `serve` (the HTTP service), `run` (one computation without HTTP, for
// scripts and batch), `version` and `--help`. Parsing is separate from running so that tests
// can check flags, environment fallbacks and the files `run` writes without a process.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "srblab/http/http_server.h"

namespace srblab::server {

// A usage mistake: printed with a hint to --help, exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using GetEnv = std::function<const char*(const char*)>;

// `srblab serve` flags (args after "serve") over their environment variables (read through
// `getenv`) over the defaults; every option is one CLI11 declaration (serve_options.cc, the
// table of docs/CONFIGURATION.md). @throws UsageError.
ServerOptions ParseServeOptions(const std::vector<std::string>& args, const GetEnv& getenv);

struct RunOptions {
  std::filesystem::path request_file;
  std::filesystem::path out_dir;
  std::string route;  // "" = from the file's {"route": ..., "request": ...}
  // --set NAME=VALUE: the other fields of a signal file's request (.csv, .wav, .flac), as the
  // query parameters of the HTTP route (bearing.rows=1 is a nested field).
  std::multimap<std::string, std::string> fields;
  // --dataset SPEC.json: a datasets request (request_file is SPEC.json). With --shard I/N it
  // writes the archive parts p ≡ I (mod N) into the store --store (sqlite in --data-dir, or
  // postgresql://...) instead of DIR/archive.tar.
  bool dataset = false;
  int shard_index = 0, shard_count = 0;  // 0: no shard, the whole archive into --out
  std::string store;
  std::filesystem::path data_dir = "./data";
};
// `srblab run` arguments (after "run"). @throws UsageError.
RunOptions ParseRunOptions(const std::vector<std::string>& args);

// Reads the request, computes it as the HTTP route would, and writes result.json, every CSV
// table and every PNG plot into out_dir (created if missing). Returns the files written.
// progress (may be empty) gets job progress 0..1. @throws api::ApiError for a refused request,
// UsageError for a missing route, std::runtime_error for I/O.
std::vector<std::filesystem::path> RunRequestFile(const RunOptions& options,
                                                  const std::function<void(double)>& progress);

// `srblab run --dataset`: the whole archive as out_dir/archive.tar (with result.json and
// manifest.csv), or one shard's parts into the shared store, the run recorded done there with
// the dataset's summary (docs/DEPLOY.md, "Datasets on Kubernetes"). Returns the files written
// (none for a shard). @throws as RunRequestFile, StoreError.
std::vector<std::filesystem::path> RunDataset(const RunOptions& options,
                                              const std::function<void(double)>& progress);

std::string UsageText();

// The whole CLI: parses argv, runs the command, returns the exit status. `serve` blocks SIGTERM
// and SIGINT and waits for them on a thread of its own: the first drains and exits 0, a second
// one exits at once with 130.
int Main(int argc, char** argv);

}  // namespace srblab::server
