// The HTML views of stored runs: a run's page (GET /v1/runs/{id} with Accept: text/html), the
// run list (GET /v1/runs) and the comparison (GET /v1/compare). Each is rendered from the same
// JSON the route answers API clients with, so a page shows nothing the API does not.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace srblab::server {

struct PageContext {
  bool auth = false;       // the server has a token
  std::string base_url{};  // "http://127.0.0.1:8080", for the curl lines
};

// `run` is the run as GET /v1/runs/{id} answers it (RunJson): id, route, status, progress,
// request, and for a done run its trimmed result, plots and data URLs.
std::string RunPageHtml(const nlohmann::json& run, const PageContext& page);

// One run of the run list, as plain values.
struct RunRow {
  std::string id{};
  std::string route{};
  std::string status{};      // "queued", "running", "done", ... (RunStatusName)
  double progress = 0;       // 0..1
  std::string created_at{};  // "2026-12-22T07:14:09Z"
  nlohmann::json request{};
};

// A page of the run list, newest first: `runs` with their requests, `total` stored.
std::string RunListHtml(const std::vector<RunRow>& runs, int64_t total, int limit, int offset,
                        const PageContext& page);

// The comparison page. `comparison` is api::CompareSpectra's answer, or null with `error` (an
// error object {code, message, field}) when there is nothing to show; `query` is the request's
// query string without format (for the PNG and JSON links).
std::string ComparePageHtml(const nlohmann::json& comparison, const nlohmann::json& error,
                            const std::string& runs, const std::string& spectrum,
                            const std::string& query, const PageContext& page);

// The request's fields that differ from the route's schema defaults, as "name value" strings
// (the run list's key parameters), at most `limit` of them.
std::vector<std::string> KeyParameters(const std::string& route, const nlohmann::json& request,
                                       std::size_t limit);

}  // namespace srblab::server
