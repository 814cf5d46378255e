// Security: no route turns request data into a file path — ids must be hex, plot and
// table names plain words, and traversal in any spelling (raw "..", %2e%2e, encoded slashes,
// NUL, backslashes) ends in a 400 or 404 JSON error, sent here byte for byte over a raw socket
// so no client normalizes the path first. The bearer token guards every route but /healthz
// (and CORS preflight, which browsers send without credentials).
#include <gtest/gtest.h>

#include <cctype>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raw_http.h"
#include "server_fixture.h"

namespace srblab::server {
namespace {

using nlohmann::json;
using testing::RawBody;
using testing::RawRequest;
using testing::RawStatus;

struct Traversal {
  const char* name;
  std::string target;  // request target; {ID} is a stored run's id
  int status;
  const char* code;
};

void PrintTo(const Traversal& t, std::ostream* os) { *os << t.target; }

std::vector<Traversal> TraversalCases() {
  return {
      {"RawDotDotAfterRuns", "/v1/runs/../../etc/passwd", 404, "not_found"},
      {"EncodedDotDotSegments", "/v1/runs/%2e%2e/%2e%2e/etc/passwd", 404, "not_found"},
      {"EncodedDotDotAsId", "/v1/runs/%2e%2e", 400, "invalid_run_id"},
      {"EncodedSlashesInId", "/v1/runs/%2e%2e%2f%2e%2e%2fetc%2fpasswd", 404, "not_found"},
      {"EncodedSlashesInPlotName", "/v1/runs/{ID}/plots/..%2F..%2Fetc%2Fpasswd.png", 404,
       "not_found"},
      {"DotDotToTheDatabase", "/v1/runs/{ID}/data/..%2fsrblab.db.csv", 404, "not_found"},
      {"DotDotAsTableName", "/v1/runs/{ID}/data/%2e%2e.csv", 400, "invalid_name"},
      {"DotsAsPlotName", "/v1/runs/{ID}/plots/....png", 400, "invalid_name"},
      {"NulInTableName", "/v1/runs/{ID}/data/a%00b.csv", 400, "invalid_name"},
      {"NulAfterId", "/v1/runs/{ID}%00/data/force.csv", 400, "invalid_run_id"},
      {"AbsolutePathAsTableName", "/v1/runs/{ID}/data/%2Fetc%2Fpasswd.csv", 404, "not_found"},
      {"BackslashInPlotName", "/v1/runs/{ID}/plots/C:%5Cwin.png", 400, "invalid_name"},
      {"DotDotFromARun", "/v1/runs/{ID}/../../../srblab.db", 404, "not_found"},
      {"EncodedSlashesInBearing", "/v1/bearings/..%2F..%2Fetc%2Fpasswd", 404, "not_found"},
      {"DotDotAsBearing", "/v1/bearings/%2e%2e", 404, "unknown_bearing"},
      {"DotDotAtRoot", "/../../etc/passwd", 404, "not_found"},
      {"DatabaseFileByName", "/srblab.db", 404, "not_found"},
      {"DataDirByName", "/data/srblab.db", 404, "not_found"},
  };
}

class TraversalTest : public testing::ServerFixture,
                      public ::testing::WithParamInterface<Traversal> {};

TEST_P(TraversalTest, IsRefusedWithAJsonErrorAndNoFileContents) {
  const Traversal& t = GetParam();
  const json stored = Json(PostJson("/v1/equilibrium", "{}"));
  const std::string id = stored["run_id"];
  std::string target = t.target;
  if (auto p = target.find("{ID}"); p != std::string::npos) target.replace(p, 4, id);

  const std::string response = RawRequest(port(), "GET " + target + " HTTP/1.1");
  ASSERT_EQ(RawStatus(response), t.status) << response.substr(0, 300);
  const json j = json::parse(RawBody(response), nullptr, false);
  ASSERT_TRUE(j.is_object()) << response.substr(0, 300);
  EXPECT_EQ(j["error"]["code"], t.code) << j.dump();
  EXPECT_EQ(response.find("root:"), std::string::npos) << "file contents leaked";
  EXPECT_EQ(response.find("SQLite format"), std::string::npos) << "database leaked";
}

INSTANTIATE_TEST_SUITE_P(Paths, TraversalTest, ::testing::ValuesIn(TraversalCases()),
                         [](const ::testing::TestParamInfo<Traversal>& info) {
                           return info.param.name;
                         });

class TokenEverywhereTest : public testing::ServerFixture {
 protected:
  void SetUp() override {
    options().token = "s3cret";
    Start();
  }
};

TEST_F(TokenEverywhereTest, EveryRouteButHealthzNeedsTheToken) {
  const httplib::Headers auth = {{"Authorization", "Bearer s3cret"}};
  // Every operation the service documents (the route table), with its example parameters,
  // except the ones documented as open; and a path no route serves.
  const json doc = Json(client().Get("/openapi.json", auth));
  struct Call {
    std::string method, path;
  };
  std::vector<Call> calls = {{"GET", "/v1/nowhere"}};
  for (const auto& [pattern, item] : doc["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      if (op.contains("security") && op["security"].empty()) continue;
      std::string path = pattern;
      for (const json& p : op.value("parameters", json::array())) {
        const std::string slot = "{" + p["name"].get<std::string>() + "}";
        if (p["in"] == "path") path.replace(path.find(slot), slot.size(), p["example"]);
      }
      std::string upper = method;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      calls.push_back({upper, path});
    }
  }
  EXPECT_GE(calls.size(), 20u)
      << "every route but /healthz (pin and unpin too), and an unknown path";
  const int64_t before = Json(client().Get("/v1/runs", auth))["total"];
  for (const httplib::Headers& headers :
       {httplib::Headers{}, httplib::Headers{{"Authorization", "Bearer s3cre"}},
        httplib::Headers{{"Authorization", "bearer s3cret"}},
        httplib::Headers{{"Authorization", "s3cret"}},
        httplib::Headers{{"Authorization", "Basic czNjcmV0"}}}) {
    for (const Call& c : calls) {
      httplib::Result r = c.method == "GET" ? client().Get(c.path.c_str(), headers)
                          : c.method == "DELETE"
                              ? client().Delete(c.path.c_str(), headers)
                              : client().Post(c.path.c_str(), headers, "{}", "application/json");
      ASSERT_TRUE(r) << c.method << " " << c.path;
      EXPECT_EQ(r->status, 401) << c.method << " " << c.path;
      EXPECT_EQ(Json(r)["error"]["code"], "unauthorized") << c.method << " " << c.path;
    }
  }
  // The token in the query string is not a credential.
  EXPECT_EQ(client().Get("/v1/runs?token=s3cret")->status, 401);
  EXPECT_EQ(client().Get("/healthz")->status, 200);
  EXPECT_EQ(Json(client().Get("/v1/runs", auth))["total"], before) << "a refused call stored";
}

}  // namespace
}  // namespace srblab::server
