// Handlers as functions: each is called with a request value (an httplib::Request built here,
// never sent) and its returned Reply is looked at; there is no HTTP server, no socket and no
// wrapper. The state handlers share (RunService on a SQLite store in a temporary directory, the
// response cache, the route table) is built as the server builds it.
#include "handlers.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "http_routes.h"
#include "route_wrapper.h"
#include "srblab/api/service.h"
#include "srblab/http/plot_png.h"
#include "temp_dir.h"

namespace srblab::server {
namespace {

using nlohmann::json;

class HandlersTest : public ::testing::Test {
 protected:
  HandlersTest()
      : service_(OpenSqliteRunStore(dir_.path()), 1, 4, {}, {}, &RenderPlotPng),
        table_(BuildHttpRoutes()),
        ctx_(options_, service_, responses_, metrics_, table_) {}

  const Route& RouteOf(const std::string& label) const {
    for (const Route& r : table_.routes) {
      if (r.label == label) return r;
    }
    throw std::logic_error("no route " + label);
  }

  // The handler of route `label` on `req`, with the format the wrapper would negotiate.
  Reply Call(const std::string& label, const httplib::Request& req,
             std::vector<std::string> path = {}) {
    const Route& route = RouteOf(label);
    server::Call call{.http = req, .path = std::move(path), .format = Negotiate(route, req)};
    return route.handler(ctx_, route, call);
  }

  static httplib::Request JsonPost(const std::string& body) {
    httplib::Request req;
    req.method = "POST";
    req.body = body;
    req.headers.emplace("Content-Type", "application/json");
    return req;
  }

  testing::TempDir dir_;
  ServerOptions options_;
  ResponseCache responses_{1 << 20};
  Metrics metrics_;
  RunService service_;
  HttpRoutes table_;
  ServerContext ctx_;
};

TEST_F(HandlersTest, HealthReturnsItsJsonAndTouchesNoResponse) {
  const Reply r = Call("health", httplib::Request());
  EXPECT_EQ(r.status, 200);
  ASSERT_TRUE(r.json.has_value());
  EXPECT_EQ((*r.json)["status"], "ok");
  EXPECT_EQ((*r.json)["version"], Version());
}

TEST_F(HandlersTest, AnInstantComputeReturnsTheRunItStoredWithItsLocation) {
  // The id is the hash of the normalized request (api::RunId), computed here independently.
  const std::string expected_id =
      api::RunId("equilibrium", api::NormalizeRequest("equilibrium", json::object()));
  const Reply r = Call("equilibrium", JsonPost("{}"));
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.HeaderValue("X-Srblab-Run-Id"), expected_id);
  EXPECT_EQ(r.HeaderValue("Content-Location"), "/v1/runs/" + expected_id);
  EXPECT_EQ(r.cache_key, "instant:" + expected_id) << "a done run's answer is kept";
  const json body = json::parse(r.Text());
  EXPECT_EQ(body["run_id"], expected_id);
  EXPECT_FALSE(body["plots"].empty());
  ASSERT_TRUE(service_.Get(expected_id));
  EXPECT_EQ(service_.Get(expected_id)->status, RunStatus::kDone);
}

TEST_F(HandlersTest, AskingForPngReturnsThePlotBytesWithTheirMediaType) {
  httplib::Request req = JsonPost("{}");
  req.headers.emplace("Accept", "image/png");
  const Reply r = Call("equilibrium", req);
  EXPECT_EQ(r.media_type, "image/png");
  ASSERT_TRUE(r.body);
  const std::string png_signature = "\x89PNG\r\n\x1a\n";  // PNG spec, section 5.2
  EXPECT_EQ(r.body->substr(0, 8), png_signature);
}

TEST_F(HandlersTest, ARunReadAsAPageIsAPageReplyAndUnknownIdsThrowTheApiError) {
  const std::string id = json::parse(Call("equilibrium", JsonPost("{}")).Text())["run_id"];
  httplib::Request page;
  page.params.emplace("format", "html");
  const Reply r = Call("getRun", page, {id});
  EXPECT_TRUE(r.page);
  EXPECT_NE(r.body->find("<!doctype html>"), std::string::npos);
  EXPECT_EQ(r.cache_key.substr(0, 5), "page:");

  try {
    Call("getRun", httplib::Request(), {"0123456789abcdef01234567"});
    FAIL() << "an unknown run was answered";
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.status(), 404);
    EXPECT_EQ(e.code(), "unknown_run");
  }
}

TEST_F(HandlersTest, AnUnknownPlotThrowsA404ListingTheRunsPlots) {
  const json stored = json::parse(Call("equilibrium", JsonPost("{}")).Text());
  const std::string id = stored["run_id"];
  try {
    Call("getPlot", httplib::Request(), {id, "nope"});
    FAIL() << "an unknown plot was answered";
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.status(), 404);
    json expected = json::array();
    for (const auto& [name, url] : stored["plots"].items()) expected.push_back(name);
    json available = e.details()["available"];
    std::sort(available.begin(), available.end());  // the run's links are keyed by name
    EXPECT_EQ(available, expected);
  }
}

TEST_F(HandlersTest, EveryRouteOfTheTableHasAHandlerAndADoc) {
  for (const Route& r : table_.routes) {
    EXPECT_NE(r.handler, nullptr) << r.label;
    EXPECT_FALSE(r.doc.summary.empty()) << r.label;
    EXPECT_FALSE(r.doc.tag.empty()) << r.label;
  }
}

}  // namespace
}  // namespace srblab::server
