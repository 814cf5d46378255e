// The pages from plain values, with no server: srblab::web alone (this suite links no HTTP).
// Text a user chose (a run's label, an error message, a request field) reaches every page
// escaped; the markup the page script reads is present.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srblab/api/service.h"
#include "srblab/web/index_page.h"
#include "srblab/web/page.h"
#include "srblab/web/run_pages.h"

namespace srblab::server {
namespace {

using nlohmann::json;

constexpr const char* kScript = "<script>alert(1)</script>";
constexpr const char* kEscaped = "&lt;script&gt;alert(1)&lt;/script&gt;";

void ExpectEscaped(const std::string& html, const std::string& what) {
  EXPECT_EQ(html.find(kScript), std::string::npos) << what << ": raw <script> from user text";
  EXPECT_NE(html.find(kEscaped), std::string::npos) << what << ": the text is not shown escaped";
}

const api::RouteInfo& FirstStoredInstantRoute() {
  for (const api::RouteInfo& r : api::ComputeRoutes()) {
    if (r.stored && r.kind == api::RouteKind::kInstant && !r.main_plot.empty()) return r;
  }
  throw std::logic_error("no stored instant route");
}

TEST(WebPages, TheErrorPageEscapesItsMessageAndCode) {
  const std::string html = ErrorPageHtml(kScript, 404, kScript, false);
  ExpectEscaped(html, "error page");
  EXPECT_NE(html.find("<h1>404 "), std::string::npos);
}

TEST(WebPages, TheRunPageEscapesTheLabelAndTheErrorOfAPlainRun) {
  const api::RouteInfo& route = FirstStoredInstantRoute();
  const json run = {{"id", "0123456789abcdef"},
                    {"route", route.name},
                    {"status", "failed"},
                    {"progress", 0},
                    {"pinned", false},
                    {"created_at", "2026-12-22T07:00:00Z"},
                    {"updated_at", "2026-12-22T07:00:01Z"},
                    {"request", {{"label", kScript}}},
                    {"error", {{"code", "x"}, {"message", kScript}}}};
  ExpectEscaped(RunPageHtml(run, {.auth = false, .base_url = "http://127.0.0.1:1"}), "run page");
}

TEST(WebPages, TheRunListShowsEveryRowWithItsLabelEscaped) {
  const api::RouteInfo& route = FirstStoredInstantRoute();
  const std::vector<RunRow> rows = {
      {.id = "aaaaaaaa11", .route = route.name, .status = "done", .request = {{"label", kScript}}},
      {.id = "bbbbbbbb22", .route = route.name, .status = "running", .progress = 0.5}};
  const std::string html = RunListHtml(rows, 2, 20, 0, {});
  ExpectEscaped(html, "run list");
  EXPECT_NE(html.find("value=\"aaaaaaaa11\""), std::string::npos);
  EXPECT_NE(html.find("value=\"bbbbbbbb22\""), std::string::npos);
  EXPECT_NE(html.find("50 %"), std::string::npos) << "a running row shows its progress";
}

TEST(WebPages, TheIndexEscapesRouteTextAndHasAFormPerComputeRoute) {
  std::vector<RouteEntry> routes;
  int compute = 0;
  for (const api::RouteInfo& info : api::ComputeRoutes()) {
    routes.push_back({.method = "POST",
                      .pattern = info.path,
                      .label = info.name,
                      .summary = info.summary,
                      .tag = "compute",
                      .kind = info.kind,
                      .accepts = info.accepts,
                      .schema = info.request_schema,
                      .compute = &info});
    ++compute;
  }
  routes.push_back({.method = "GET", .pattern = "/x", .summary = kScript, .curl = kScript});
  const std::string html = IndexPageHtml(routes, false);
  ExpectEscaped(html, "index");
  int forms = 0;
  for (std::size_t at = html.find("class=\"route-form\""); at != std::string::npos;
       at = html.find("class=\"route-form\"", at + 1)) {
    ++forms;
  }
  EXPECT_EQ(forms, compute);
}

TEST(WebPages, TheComparePageEscapesTheRunsItWasGiven) {
  const json error = {{"code", "unknown_run"}, {"message", kScript}, {"field", "runs"}};
  ExpectEscaped(ComparePageHtml(nullptr, error, kScript, "", "", {}), "compare page");
}

}  // namespace
}  // namespace srblab::server
