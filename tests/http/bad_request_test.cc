// Hostile and mistaken requests: each gets its specific 4xx status, error code and field, in
// the one error format, and none of them changes the store (at least 20 cases; docs/RELIABILITY.md
// lists them).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "server_fixture.h"

namespace srblab::server {
namespace {

using nlohmann::json;

struct BadRequest {
  std::string name;  // test name suffix
  std::string method;
  std::string path;  // "{ID}" is replaced with a stored (done) run's id
  std::string body;
  std::string content_type = "application/json";
  int status;
  std::string code;
  json field = nullptr;  // expected "field" (null: none)
  httplib::Headers headers = {};
};

void PrintTo(const BadRequest& c, std::ostream* os) {
  *os << c.method << " " << c.path.substr(0, 60);
}

std::string CsvLines(int n) {
  std::string csv;
  for (int i = 0; i < n; ++i) csv += (i % 2 ? "0.5\n" : "-0.5\n");
  return csv;
}

// A recorder file of tests/testdata/audio/ (written by make_audio.py there).
std::string AudioFile(const std::string& name) {
  std::ifstream in(std::string(SRBLAB_TESTDATA_DIR) + "/audio/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string Nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

std::vector<BadRequest> Cases() {
  const std::string fp = "/v1/force-profile";
  return {
      {"UnknownField", "POST", "/v1/frequencies", R"({"speed_rpmm": 750})", "application/json", 400,
       "unknown_field", "speed_rpmm"},
      {"WrongType", "POST", "/v1/frequencies", R"({"speed_rpm": "fast"})", "application/json", 400,
       "wrong_type", "speed_rpm"},
      {"NaNLiteral", "POST", "/v1/frequencies", R"({"speed_rpm": NaN})", "application/json", 400,
       "invalid_json"},
      {"InfinityLiteral", "POST", fp, R"({"speed_rpm": Infinity})", "application/json", 400,
       "invalid_json"},
      {"OutOfRange", "POST", "/v1/frequencies", R"({"speed_rpm": -5})", "application/json", 400,
       "out_of_range", "speed_rpm"},
      {"QueryNumberOverflow", "POST", "/v1/diagnose?sample_rate_hz=1e400", CsvLines(32), "text/csv",
       400, "wrong_type", "sample_rate_hz"},
      {"NumberOverflow", "POST", fp, R"({"speed_rpm": 1e400})", "application/json", 400,
       "invalid_json"},
      {"TruncatedJson", "POST", fp, R"({"speed_rpm": 750)", "application/json", 400,
       "invalid_json"},
      {"InvalidUtf8", "POST", fp, "{\"bearing\": \"\xff\"}", "application/json", 400,
       "invalid_json"},
      {"BodyNotAnObject", "POST", fp, "[1, 2]", "application/json", 400, "invalid_type"},
      {"TooDeep", "POST", fp, "{\"a\": " + Nested(100) + "}", "application/json", 400, "too_deep"},
      {"WrongContentType", "POST", fp, "speed=750", "application/x-www-form-urlencoded", 415,
       "unsupported_media_type"},
      {"CsvOnlyForDiagnose", "POST", fp, "1\n2\n", "text/csv", 415, "unsupported_media_type"},
      {"BadCsvSignal", "POST", "/v1/diagnose", "0.1\n0.2\nabc\n", "text/csv", 400, "bad_csv",
       "signal"},
      {"TruncatedWav", "POST", "/v1/diagnose", AudioFile("truncated.wav"), "audio/wav", 400,
       "bad_audio", "signal"},
      {"FlacSentAsWav", "POST", "/v1/diagnose", AudioFile("mislabelled_flac.wav"), "audio/wav", 400,
       "media_type_mismatch", "signal"},
      {"UnknownSourceRun", "POST", "/v1/diagnose",
       R"({"source": {"run_id": "0123456789abcdef01234567"}})", "application/json", 404,
       "unknown_run", "source.run_id"},
      {"TooBig", "POST", fp, "{\"x\": \"" + std::string(17u << 20, 'a') + "\"}", "application/json",
       413, "payload_too_large"},
      {"UnknownDefectRace", "POST", fp, R"({"defects": [{"race": "middle"}]})", "application/json",
       400, "not_allowed", "defects[0].race"},
      {"TooManySamples", "POST", fp, R"({"duration_s": 60, "sample_rate_hz": 1000000})",
       "application/json", 413, "too_many_samples", "duration_s"},
      {"NoPlotForAcceptPng",
       "POST",
       "/v1/stiffness",
       "{}",
       "application/json",
       406,
       "not_acceptable",
       nullptr,
       {{"Accept", "image/png"}}},
      {"BadRunId", "GET", "/v1/runs/not-a-hex-id", "", "", 400, "invalid_run_id", "id"},
      {"BadRunIdInPlot", "GET", "/v1/runs/zz%3B%20rm/plots/spectrum.png", "", "", 400,
       "invalid_run_id", "id"},
      {"PathTraversal", "GET", "/v1/runs/..%2F..%2Fetc/plots/spectrum.png", "", "", 404,
       "not_found"},
      {"UnknownRun", "GET", "/v1/runs/0123456789abcdef01234567", "", "", 404, "unknown_run", "id"},
      {"UnknownPlot", "GET", "/v1/runs/{ID}/plots/nope.png", "", "", 404, "unknown_plot", "name"},
      {"BadPlotName", "GET", "/v1/runs/{ID}/plots/a.b.png", "", "", 400, "invalid_name", "name"},
      {"UnknownData", "GET", "/v1/runs/{ID}/data/nope.csv", "", "", 404, "unknown_data", "name"},
      {"CountWithAGrid", "POST", "/v1/datasets", R"({"count": 8})", "application/json", 400,
       "conflicting_fields", "count"},
      {"CancelFinishedRun", "DELETE", "/v1/runs/{ID}", "", "", 409, "run_finished", "id"},
      {"UnknownBearing", "GET", "/v1/bearings/NOPE-1", "", "", 404, "unknown_bearing", "name"},
      {"ListLimitZero", "GET", "/v1/runs?limit=0", "", "", 400, "out_of_range", "limit"},
      {"ListOffsetNegative", "GET", "/v1/runs?offset=-1", "", "", 400, "out_of_range", "offset"},
      {"GetOnComputeRoute", "GET", "/v1/frequencies", "", "", 405, "method_not_allowed"},
      {"DeleteOnBearings", "DELETE", "/v1/bearings", "", "", 405, "method_not_allowed"},
      {"PutOnRun", "PUT", "/v1/runs/{ID}", "{}", "application/json", 405, "method_not_allowed"},
      {"PinUnknownRun", "POST", "/v1/runs/0123456789abcdef01234567/pin", "", "", 404, "unknown_run",
       "id"},
      {"UnpinUnknownRun", "DELETE", "/v1/runs/0123456789abcdef01234567/pin", "", "", 404,
       "unknown_run", "id"},
      {"PinBadRunId", "POST", "/v1/runs/xyz/pin", "", "", 400, "invalid_run_id", "id"},
      {"GetOnPin", "GET", "/v1/runs/{ID}/pin", "", "", 405, "method_not_allowed"},
      {"PutOnPin", "PUT", "/v1/runs/{ID}/pin", "{}", "application/json", 405, "method_not_allowed"},
      {"UnknownRoute", "GET", "/v1/nowhere", "", "", 404, "not_found"},
      {"UnknownComputeRoute", "POST", "/v1/teleport", "{}", "application/json", 404, "not_found"},
  };
}

class BadRequestTest : public testing::ServerFixture,
                       public ::testing::WithParamInterface<BadRequest> {};

TEST_P(BadRequestTest, GetsItsSpecificErrorAndChangesNothing) {
  const BadRequest& c = GetParam();
  // A stored run to aim at (equilibrium is instant and has a plot and a table).
  auto stored = PostJson("/v1/equilibrium", "{}");
  ASSERT_TRUE(stored);
  ASSERT_EQ(stored->status, 200) << stored->body;
  const std::string id = Json(stored)["run_id"];
  const int64_t runs_before = Json(client().Get("/v1/runs"))["total"];

  std::string path = c.path;
  if (auto p = path.find("{ID}"); p != std::string::npos) path.replace(p, 4, id);
  auto send = [&]() -> httplib::Result {
    if (c.method == "GET") return client().Get(path.c_str(), c.headers);
    if (c.method == "POST") {
      return client().Post(path.c_str(), c.headers, c.body, c.content_type.c_str());
    }
    if (c.method == "PUT") {
      return client().Put(path.c_str(), c.headers, c.body, c.content_type.c_str());
    }
    return client().Delete(path.c_str(), c.headers);
  };
  const httplib::Result r = send();
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, c.status) << r->body.substr(0, 300);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json j = Json(r);
  ASSERT_TRUE(j.is_object() && j.contains("error")) << r->body.substr(0, 300);
  EXPECT_EQ(j["error"]["code"], c.code) << j.dump();
  EXPECT_FALSE(j["error"]["message"].get<std::string>().empty());
  EXPECT_EQ(j["error"]["field"], c.field) << j.dump();
  if (c.status == 405) {
    EXPECT_FALSE(r->get_header_value("Allow").empty());
  }

  EXPECT_EQ(Json(client().Get("/v1/runs"))["total"], runs_before) << "a bad request stored a run";
  // The server is still fine.
  EXPECT_EQ(client().Get("/healthz")->status, 200);
}

INSTANTIATE_TEST_SUITE_P(Cases, BadRequestTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<BadRequest>& info) {
                           return info.param.name;
                         });

TEST(BadRequestCases, AtLeastTwentyDistinctCases) { EXPECT_GE(Cases().size(), 20u); }

// The two misses of the last issue: a name the run does not offer answers with the names it does
// (the run's own `plots` and `data` links are the reference), and a field that has no effect in
// the chosen mode names both fields.
class MissTest : public testing::ServerFixture {};

TEST_F(MissTest, AnUnknownPlotOrTableNameListsTheRunsAvailableNames) {
  auto stored = PostJson("/v1/equilibrium", "{}");
  ASSERT_TRUE(stored);
  ASSERT_EQ(stored->status, 200) << stored->body;
  const std::string id = Json(stored)["run_id"];
  const json run = Json(client().Get(("/v1/runs/" + id).c_str()));
  for (const auto& [kind, suffix] : {std::pair<std::string, std::string>{"plots", ".png"},
                                     std::pair<std::string, std::string>{"data", ".csv"}}) {
    json expected = json::array();
    for (const auto& [name, url] : run[kind].items()) expected.push_back(name);
    ASSERT_FALSE(expected.empty()) << kind;
    auto r = client().Get(("/v1/runs/" + id + "/" + kind + "/nope" + suffix).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404);
    json available = Json(r)["error"]["available"];
    ASSERT_TRUE(available.is_array()) << r->body;
    std::sort(available.begin(), available.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(available, expected) << kind;
  }
}

TEST_F(MissTest, ACountWithTheDefaultGridIsRefusedNamingBothFields) {
  for (const char* body : {R"({"count": 8})", R"({"count": 8, "draw": "grid"})"}) {
    auto r = PostJson("/v1/datasets", body);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << body;
    const json error = Json(r)["error"];
    EXPECT_EQ(error["code"], "conflicting_fields");
    EXPECT_EQ(error["field"], "count");
    EXPECT_EQ(error["fields"], json::array({"count", "draw"}));
    const std::string message = error["message"];
    EXPECT_NE(message.find("count"), std::string::npos) << message;
    EXPECT_NE(message.find("draw"), std::string::npos) << message;
  }
  EXPECT_EQ(Json(client().Get("/v1/runs"))["total"], 0) << "a refused request stored a run";
}

}  // namespace
}  // namespace srblab::server
