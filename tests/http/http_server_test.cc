// End-to-end: a real server on a free loopback port, talked to over HTTP with httplib::Client.
// Happy paths with values checked against the engine, PNG and CSV downloads, the run store
// across a restart, jobs, auth, CORS, metrics, OpenAPI and the index page.
// Eigen (through the engine headers) before httplib.h: httplib pulls in <resolv.h>, whose
// `#define _res` breaks Eigen's parameter names.
// clang-format off
#include "srblab/engine/bearing.h"
#include "srblab/engine/kinematics.h"
// clang-format on

#include "srblab/http/http_server.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

#include "server_fixture.h"
#include "srblab/api/service.h"
#include "srblab/api/units.h"
#include "srblab/render/image.h"
#include "srblab/store/run_store.h"

namespace srblab::server {
namespace {

using nlohmann::json;
using testing::IsPng;
using testing::ServerFixture;

// Frequencies are closed forms evaluated in double precision on both sides.
constexpr double kFrequencyRelTol = 1e-12;

// Parses CSV text: header names, then rows of numbers (quoted text cells are kept as NaN).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};
Csv ParseCsv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (first) {
      csv.header = cells;
      first = false;
      continue;
    }
    std::vector<double> row;
    for (const auto& c : cells) {
      if (!c.empty() && c[0] == '"') {
        row.push_back(std::nan(""));
        continue;
      }
      std::size_t used = 0;
      row.push_back(std::stod(c, &used));
      EXPECT_EQ(used, c.size()) << "not a number: " << c;
    }
    csv.rows.push_back(row);
  }
  return csv;
}

class HttpServerTest : public ServerFixture {};

TEST_F(HttpServerTest, HealthzAnswersOk) {
  auto r = client().Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(Json(r)["status"], "ok");
  EXPECT_EQ(Json(r)["version"], Version());
}

TEST_F(HttpServerTest, FrequenciesOfTheDefaultRequestEqualTheEngine) {
  const auto g = engine::Bearing22216EK();
  const auto expected = engine::CalcCharacteristicFrequencies(g, {api::units::RpmToRadS(750), 0});
  auto r = PostJson("/v1/frequencies", "{}");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = Json(r);
  EXPECT_NEAR(j["bpfo_hz"].get<double>(), expected.bpfo_hz, kFrequencyRelTol * expected.bpfo_hz);
  EXPECT_NEAR(j["bpfi_hz"].get<double>(), expected.bpfi_hz, kFrequencyRelTol * expected.bpfi_hz);
  EXPECT_NEAR(j["ftf_hz"].get<double>(), expected.ftf_hz, kFrequencyRelTol * expected.ftf_hz);
  EXPECT_NEAR(j["bsf_hz"].get<double>(), expected.bsf_hz, kFrequencyRelTol * expected.bsf_hz);
  EXPECT_NEAR(j["shaft_hz"].get<double>(), 12.5, 1e-12);
  EXPECT_NEAR(j["bpfo_hz"].get<double>(), 115.95, 0.01);  // the paper's value at 750 rpm
}

TEST_F(HttpServerTest, FrequenciesScaleWithSpeed) {
  auto slow = Json(PostJson("/v1/frequencies", R"({"speed_rpm": 750})"));
  auto fast = Json(PostJson("/v1/frequencies", R"({"speed_rpm": 1500})"));
  EXPECT_NEAR(fast["bpfo_hz"].get<double>(), 2 * slow["bpfo_hz"].get<double>(), 1e-9);
}

TEST_F(HttpServerTest, StiffnessAnswersBothContactModels) {
  for (const char* model : {"hamrock_brewe", "exact"}) {
    auto r = PostJson("/v1/stiffness", json{{"contact_model", model}}.dump());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const json j = Json(r);
    EXPECT_EQ(j["contact_model"], model);
    const double ki = j["inner"]["stiffness_N_per_m1_5"], ko = j["outer"]["stiffness_N_per_m1_5"];
    const double kt = j["total_N_per_m1_5"];
    // Series combination of two Hertz springs: K = (Ki^(-2/3) + Ko^(-2/3))^(-3/2) < min(Ki, Ko).
    EXPECT_NEAR(kt, std::pow(std::pow(ki, -2.0 / 3) + std::pow(ko, -2.0 / 3), -1.5), 1e-6 * kt);
    EXPECT_GT(ki, 1e9);
  }
}

TEST_F(HttpServerTest, EquilibriumIsStoredWithPlotAndCsv) {
  auto r = PostJson("/v1/equilibrium", "{}");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = Json(r);
  ASSERT_TRUE(j.contains("run_id"));
  ASSERT_TRUE(j["plots"].contains("roller_loads"));
  auto png = client().Get(j["plots"]["roller_loads"].get<std::string>().c_str());
  ASSERT_TRUE(png);
  EXPECT_EQ(png->status, 200);
  EXPECT_TRUE(IsPng(png->body));
  auto csv = client().Get(j["data"]["rollers"].get<std::string>().c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 200);
  EXPECT_FALSE(ParseCsv(csv->body).rows.empty());
}

TEST_F(HttpServerTest, ForceProfileGivesRunIdPlotsAndData) {
  auto r = PostJson("/v1/force-profile", "{}");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 300);
  const json j = Json(r);
  const std::string id = j["run_id"];
  EXPECT_EQ(r->get_header_value("X-Srblab-Run-Id"), id);
  EXPECT_TRUE(j.contains("frequencies"));
  EXPECT_TRUE(j.contains("peaks"));
  EXPECT_FALSE(j.contains("roller_loads")) << "big arrays are trimmed unless asked for";
  EXPECT_EQ(j["plots"]["spectrum"], "/v1/runs/" + id + "/plots/spectrum.png");

  // The plot decodes to the figure's 1200 × 800.
  auto png = client().Get(j["plots"]["spectrum"].get<std::string>().c_str());
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  uint32_t w = 0, h = 0;
  ASSERT_TRUE(IsPng(png->body, &w, &h));
  const render::Image image =
      render::DecodePng(std::vector<uint8_t>(png->body.begin(), png->body.end()));
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.height, 800);
  EXPECT_EQ(w, 1200u);

  // The force CSV: header and 20 000 numeric rows (1 s at 20 kHz).
  auto csv = client().Get(j["data"]["force"].get<std::string>().c_str());
  ASSERT_TRUE(csv);
  ASSERT_EQ(csv->status, 200);
  EXPECT_EQ(csv->get_header_value("Content-Disposition"),
            "attachment; filename=\"srblab-force-profile-" + id.substr(0, 8) + "-force.csv\"");
  const Csv table = ParseCsv(csv->body);
  EXPECT_EQ(table.header, (std::vector<std::string>{"t_s", "x_N", "y_N", "z_N"}));
  EXPECT_EQ(table.rows.size(), 20000u);
  EXPECT_DOUBLE_EQ(table.rows[1][0], 1.0 / 20000);

  // The same request is the same run.
  auto again = Json(PostJson("/v1/force-profile", R"({ })"));
  EXPECT_EQ(again["run_id"], id);
  auto run = Json(client().Get(("/v1/runs/" + id).c_str()));
  EXPECT_EQ(run["status"], "done");
  EXPECT_EQ(run["progress"], 1.0);
  EXPECT_EQ(run["route"], "force-profile");
  EXPECT_TRUE(run["result"].contains("peaks"));
  auto full = Json(client().Get(("/v1/runs/" + id + "?full=1").c_str()));
  EXPECT_TRUE(full["result"].contains("force"));
}

TEST_F(HttpServerTest, IncludeChoosesTheBigArraysReturnedInline) {
  auto j = Json(PostJson("/v1/force-profile", R"({"include": ["force"]})"));
  ASSERT_TRUE(j.contains("force")) << j.dump().substr(0, 300);
  EXPECT_EQ(j["force"]["t_s"].size(), 20000u);
  EXPECT_FALSE(j.contains("spectrum"));
  auto none = Json(PostJson("/v1/force-profile", R"({"include": []})"));
  EXPECT_FALSE(none.contains("force"));
  EXPECT_TRUE(none["data"].contains("force")) << "still downloadable as CSV";
  auto all = Json(PostJson("/v1/force-profile", R"({"include": ["all"]})"));
  for (const char* big : {"force", "spectrum", "envelope_spectrum"}) {
    EXPECT_TRUE(all.contains(big)) << big;
  }
}

TEST_F(HttpServerTest, ByDefaultAResponseHoldsTheSummaryAndTheLinksNotTheArrays) {
  auto r = PostJson("/v1/force-profile", R"({"duration_s": 0.5})");
  ASSERT_TRUE(r);
  // The arrays of 0.5 s at 20 kHz are ~1 MB of JSON; the summary and links are a few kB.
  constexpr size_t kCompactBytes = 64 * 1024;
  EXPECT_LT(r->body.size(), kCompactBytes);
  auto j = Json(r);
  for (const char* big : {"force", "spectrum", "envelope_spectrum"}) {
    EXPECT_FALSE(j.contains(big)) << big;
  }
  EXPECT_FALSE(j["peaks"].empty());
  EXPECT_TRUE(j.contains("warnings"));
  EXPECT_TRUE(j["plots"].contains("spectrum"));
  EXPECT_TRUE(j["data"].contains("force"));
  EXPECT_TRUE(j["data"].contains("spectrum"));
}

TEST_F(HttpServerTest, AcceptImagePngReturnsTheMainPlot) {
  auto r = client().Post("/v1/force-profile", {{"Accept", "image/png"}}, "{}", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 300);
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  EXPECT_TRUE(IsPng(r->body));
  // A browser's Accept (image/apng, */*) still gets JSON.
  auto b = client().Post("/v1/force-profile", {{"Accept", "text/html,image/apng,*/*;q=0.8"}}, "{}",
                         "application/json");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->get_header_value("Content-Type"), "application/json");
}

TEST_F(HttpServerTest, RunsListNewestFirst) {
  const std::string a = Json(PostJson("/v1/force-profile", R"({"speed_rpm": 600})"))["run_id"];
  const std::string b = Json(PostJson("/v1/force-profile", R"({"speed_rpm": 900})"))["run_id"];
  auto r = client().Get("/v1/runs?limit=1");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json list = Json(r);
  ASSERT_EQ(list["runs"].size(), 1u);
  EXPECT_EQ(list["runs"][0]["id"], b);
  EXPECT_EQ(list["total"], 2);
  EXPECT_EQ(list["next"], "/v1/runs?limit=1&offset=1");
  const json second = Json(client().Get("/v1/runs?limit=1&offset=1"));
  EXPECT_EQ(second["runs"][0]["id"], a);
}

TEST_F(HttpServerTest, RunsAndPlotsSurviveARestart) {
  const json first = Json(PostJson("/v1/force-profile", "{}"));
  const std::string id = first["run_id"];
  auto before = client().Get(first["plots"]["spectrum"].get<std::string>().c_str());
  ASSERT_TRUE(before);
  ASSERT_EQ(before->status, 200);

  Restart();

  auto run = Json(client().Get(("/v1/runs/" + id).c_str()));
  EXPECT_EQ(run["status"], "done");
  auto after = client().Get(("/v1/runs/" + id + "/plots/spectrum.png").c_str());
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
  EXPECT_EQ(after->body, before->body) << "served from the plot cache";
  // A plot never rendered before the restart is rendered from the stored result.
  auto force = client().Get(("/v1/runs/" + id + "/plots/force.png").c_str());
  ASSERT_TRUE(force);
  EXPECT_EQ(force->status, 200);
  EXPECT_TRUE(IsPng(force->body));
  EXPECT_EQ(Json(PostJson("/v1/force-profile", "{}"))["run_id"], id);
}

TEST_F(HttpServerTest, JobsLeftRunningByAKilledServerAreReportedFailed) {
  Stop();
  {
    auto store = OpenSqliteRunStore(data_dir());
    RunRecord run;
    run.id = "0123456789abcdef01234567";
    run.route = "transient";
    run.status = RunStatus::kRunning;
    run.progress = 0.4;
    run.request = json::object();
    store->Put(run);
  }
  Start();
  const json run = Json(client().Get("/v1/runs/0123456789abcdef01234567"));
  EXPECT_EQ(run["status"], "failed");
  EXPECT_EQ(run["error"]["message"], "interrupted by server restart");
  EXPECT_DOUBLE_EQ(run["progress"].get<double>(), 0.4);
}

TEST_F(HttpServerTest, BearingsCatalogHasThePapersBearing) {
  auto list = Json(client().Get("/v1/bearings"));
  ASSERT_TRUE(list["bearings"].is_array());
  bool found = false;
  for (const auto& b : list["bearings"]) found = found || b["name"] == "22216-EK";
  EXPECT_TRUE(found) << list.dump();
  auto one = client().Get("/v1/bearings/22216-EK");
  ASSERT_TRUE(one);
  EXPECT_EQ(one->status, 200);
  EXPECT_EQ(Json(one)["name"], "22216-EK");
}

TEST_F(HttpServerTest, OpenApiDescribesEveryRoute) {
  auto r = client().Get("/openapi.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json doc = Json(r);
  EXPECT_EQ(doc["openapi"], "3.1.0");
  for (const auto& route : api::ComputeRoutes()) {
    EXPECT_TRUE(doc["paths"].contains(route.path)) << route.path;
    EXPECT_TRUE(doc["paths"][route.path].contains("post"));
  }
  for (const char* p : {"/v1/runs", "/v1/runs/{id}", "/v1/runs/{id}/plots/{name}.png",
                        "/v1/runs/{id}/data/{name}.csv", "/v1/bearings", "/healthz", "/metrics"}) {
    EXPECT_TRUE(doc["paths"].contains(p)) << p;
  }
  EXPECT_TRUE(doc["components"]["schemas"].contains("Error"));
}

TEST_F(HttpServerTest, IndexPageListsRoutesWithCurlExamples) {
  auto r = client().Get("/");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_NE(r->get_header_value("Content-Type").find("text/html"), std::string::npos);
  for (const auto& route : api::ComputeRoutes()) {
    EXPECT_NE(r->body.find("curl -s http://127.0.0.1:" + std::to_string(port()) + route.path),
              std::string::npos)
        << route.path;
  }
}

TEST_F(HttpServerTest, MetricsCountRequestsByRouteAndStatus) {
  PostJson("/v1/frequencies", "{}");
  client().Get("/nope");
  // A request is counted by the logger after its response is written, possibly just after the
  // client has read it (and the two loggers may finish in either order): wait for both.
  const std::string counted_200 =
      R"(srblab_http_requests_total{route="/v1/frequencies",method="POST",status="200"} 1)";
  auto both_counted = [&](const httplib::Result& res) {
    return res && res->body.find(R"(status="404"})") != std::string::npos &&
           res->body.find(counted_200) != std::string::npos;
  };
  httplib::Result r = client().Get("/metrics");
  testing::WaitUntil([&] {
    if (both_counted(r)) return true;
    r = client().Get("/metrics");
    return false;
  });
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_NE(r->body.find(counted_200), std::string::npos) << r->body;
  EXPECT_NE(r->body.find(R"(status="404"} 1)"), std::string::npos);
  EXPECT_NE(r->body.find("srblab_http_request_duration_seconds_bucket{route=\"/v1/frequencies\""),
            std::string::npos);
  EXPECT_NE(r->body.find("srblab_jobs_queued 0"), std::string::npos);
  EXPECT_NE(r->body.find("srblab_runs_stored "), std::string::npos);
}

TEST_F(HttpServerTest, ErrorsHaveTheOneFormat) {
  auto r = client().Get("/v1/nothing-here");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  const json j = Json(r);
  ASSERT_TRUE(j["error"].is_object());
  EXPECT_EQ(j["error"]["code"], "not_found");
  EXPECT_TRUE(j["error"]["message"].is_string());
  EXPECT_TRUE(j["error"].contains("field"));
}

// A job route: progress from 0 to 1 and the result, or (until its engine part lands) a job
// that fails cleanly with not_implemented.
TEST_F(HttpServerTest, JobRunsToCompletionWithProgress) {
  for (const auto& route : api::ComputeRoutes()) {
    if (route.kind != api::RouteKind::kJob) continue;
    auto r = PostJson(route.path, route.example_request.dump());
    ASSERT_TRUE(r);
    ASSERT_TRUE(r->status == 202 || r->status == 200) << route.name << ": " << r->body;
    const json sub = Json(r);
    const std::string id = sub["id"];
    if (r->status == 202) {
      EXPECT_EQ(r->get_header_value("Location"), "/v1/runs/" + id);
      EXPECT_TRUE(sub["status"] == "queued" || sub["status"] == "running");
    }
    json run;
    double last_progress = 0;
    testing::WaitUntil([&] {  // the job's end, however long the machine takes
      run = Json(client().Get(("/v1/runs/" + id).c_str()));
      const double p = run["progress"];
      EXPECT_GE(p, last_progress) << "progress never goes back";
      last_progress = p;
      return run["status"] != "queued" && run["status"] != "running";
    });
    if (run["status"] == "failed" && run["error"]["code"] == "not_implemented") {
      std::printf("[ note ] %s: not implemented yet in api/\n", route.name.c_str());
      continue;
    }
    ASSERT_EQ(run["status"], "done") << run.dump().substr(0, 400);
    EXPECT_EQ(run["progress"], 1.0);
    EXPECT_TRUE(run.contains("result"));
    if (!route.main_plot.empty()) {
      ASSERT_TRUE(run["plots"].contains(route.main_plot)) << run["plots"].dump();
      auto png = client().Get(run["plots"][route.main_plot].get<std::string>().c_str());
      ASSERT_TRUE(png);
      EXPECT_EQ(png->status, 200) << route.name;
      EXPECT_TRUE(IsPng(png->body)) << route.name;
    }
    for (const auto& [name, url] : run["data"].items()) {
      auto csv = client().Get(url.get<std::string>().c_str());
      ASSERT_TRUE(csv);
      EXPECT_EQ(csv->status, 200) << route.name << " " << name;
      EXPECT_FALSE(ParseCsv(csv->body).header.empty()) << route.name << " " << name;
    }
    // Submitting it again answers 200 with the finished run.
    auto again = PostJson(route.path, route.example_request.dump());
    EXPECT_EQ(again->status, 200);
  }
}

// A pure 1 kHz sine of unit amplitude: RMS 1/√2, and the same numbers whether the signal comes
// as a JSON array or as a text/csv body with the other fields in the query.
TEST_F(HttpServerTest, DiagnoseTakesJsonOrCsvSignals) {
  constexpr double kRate = 20000, kF = 1000;
  constexpr int kN = 4000;  // 0.2 s: a whole number of periods, so the RMS is exact
  json signal = json::array();
  std::string csv;
  for (int i = 0; i < kN; ++i) {
    const double v = std::sin(2 * M_PI * kF * i / kRate);
    signal.push_back(v);
    char line[40];
    std::snprintf(line, sizeof line, "%.17g\n", v);
    csv += line;
  }
  auto r = PostJson("/v1/diagnose",
                    json{{"signal", signal}, {"sample_rate_hz", kRate}, {"speed_rpm", 750}}.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 300);
  const json j = Json(r);
  EXPECT_NEAR(j["statistics"]["rms"].get<double>(), 1 / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(j["samples"], kN);
  EXPECT_NEAR(j["frequencies"]["bpfo_hz"].get<double>(), 115.95, 0.01);

  auto c = client().Post("/v1/diagnose?sample_rate_hz=20000&speed_rpm=750", csv, "text/csv");
  ASSERT_TRUE(c);
  ASSERT_EQ(c->status, 200) << c->body.substr(0, 300);
  const json k = Json(c);
  EXPECT_NEAR(k["statistics"]["rms"].get<double>(), j["statistics"]["rms"].get<double>(), 1e-12);
  if (j.contains("run_id")) {
    EXPECT_EQ(k["run_id"], j["run_id"]) << "same normalized request, same run";
  }
  auto png = client().Post("/v1/diagnose?sample_rate_hz=20000&speed_rpm=750",
                           {{"Accept", "image/png"}}, csv, "text/csv");
  ASSERT_TRUE(png);
  EXPECT_EQ(png->status, 200);
  EXPECT_TRUE(IsPng(png->body));
}

class LoggingTest : public ServerFixture {
 protected:
  void SetUp() override {}  // started inside the test, with stderr captured
};

TEST_F(LoggingTest, OneLinePerRequestWithMethodPathStatusAndMilliseconds) {
  ::testing::internal::CaptureStderr();
  options().log_requests = true;
  Start();
  PostJson("/v1/frequencies", "{}");
  client().Get("/v1/runs/zz");
  Stop();
  const std::string log = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(std::regex_search(log, std::regex("POST /v1/frequencies 200 [0-9.]+ms\n"))) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("GET /v1/runs/zz 400 [0-9.]+ms\n"))) << log;
}

class AuthTest : public ServerFixture {
 protected:
  void SetUp() override {
    options().token = "s3cret";
    Start();
  }
};

TEST_F(AuthTest, BearerTokenGuardsAllButHealthz) {
  EXPECT_EQ(client().Get("/healthz")->status, 200);
  auto no = PostJson("/v1/frequencies", "{}");
  ASSERT_TRUE(no);
  EXPECT_EQ(no->status, 401);
  EXPECT_EQ(Json(no)["error"]["code"], "unauthorized");
  EXPECT_EQ(no->get_header_value("WWW-Authenticate"), "Bearer realm=\"srblab\"");
  auto wrong = client().Get("/v1/runs", {{"Authorization", "Bearer nope"}});
  EXPECT_EQ(wrong->status, 401);
  auto yes = client().Post("/v1/frequencies", {{"Authorization", "Bearer s3cret"}}, "{}",
                           "application/json");
  EXPECT_EQ(yes->status, 200);
}

class CorsTest : public ServerFixture {
 protected:
  void SetUp() override {
    options().cors_origin = "https://lab.example";
    Start();
  }
};

TEST_F(CorsTest, AllowOriginOnResponsesAndPreflight) {
  auto r = PostJson("/v1/frequencies", "{}");
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Origin"), "https://lab.example");
  auto pre = client().Options("/v1/frequencies");
  ASSERT_TRUE(pre);
  EXPECT_EQ(pre->status, 204);
  EXPECT_NE(pre->get_header_value("Access-Control-Allow-Methods").find("POST"), std::string::npos);
  EXPECT_NE(pre->get_header_value("Access-Control-Allow-Headers").find("Content-Type"),
            std::string::npos);
}

TEST_F(HttpServerTest, CorsIsOffByDefault) {
  auto r = PostJson("/v1/frequencies", "{}");
  EXPECT_FALSE(r->has_header("Access-Control-Allow-Origin"));
}

}  // namespace
}  // namespace srblab::server
