// Load: 16 client threads fire rounds of 256 mixed requests (frequencies, stiffness,
// equilibrium, force profiles with short durations, bad requests, plot and CSV downloads, the
// runs list) at a real server on 127.0.0.1; every response is checked for its exact status and
// key values (computed in this process by the same api functions, or downloaded once before).
// Rounds are equal in shape but ask for new computations each time (new speeds and loads); the
// process's resident memory (the server is in this process) stays under a bound and does not
// grow from the second round to the third beyond a tolerance.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "raw_http.h"
#include "server_fixture.h"
#include "srblab/api/service.h"

namespace srblab::server {
namespace {

using nlohmann::json;
using testing::IsPng;
using testing::VmRssKib;

constexpr int kThreads = 16;
constexpr int kRequestsPerThread = 16;  // per round: 256 requests
constexpr int kRounds = 3;              // a warm-up round, then two measured ones

#if defined(__SANITIZE_ADDRESS__)
// ASan keeps freed memory in a quarantine (256 MiB by default) and adds shadow memory.
constexpr long kRssBoundKib = 1536 * 1024;
constexpr long kGrowthToleranceKib = 256 * 1024;
#else
// Measured about 230 MiB (this whole test process, renderer contexts included); the response
// cache alone may hold 64 MiB more.
constexpr long kRssBoundKib = 384 * 1024;
constexpr long kGrowthToleranceKib = 32 * 1024;
#endif

json Expected(const std::string& route, const json& body) {
  return api::Compute(route, api::NormalizeRequest(route, body));
}

class LoadTest : public testing::ServerFixture {
 protected:
  // One request of round `round`, thread `t`, index `k`; checks its answer, returns true if right.
  void OneRequest(httplib::Client& c, int round, int t, int k) {
    const int unique = (round * kThreads + t) * kRequestsPerThread + k;  // new work per round
    const std::string what = "round " + std::to_string(round) + " thread " + std::to_string(t) +
                             " request " + std::to_string(k);
    SCOPED_TRACE(what);
    switch (k % 8) {
      case 0: {
        const json body = {{"speed_rpm", 300 + unique}};
        auto r = c.Post("/v1/frequencies", body.dump(), "application/json");
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        ASSERT_EQ(r->status, 200) << r->body.substr(0, 200);
        const json got = json::parse(r->body);
        const json want = Expected("frequencies", body);
        EXPECT_EQ(got["bpfo_hz"], want["bpfo_hz"]);
        EXPECT_EQ(got["bpfi_hz"], want["bpfi_hz"]);
        break;
      }
      case 1: {
        auto r = c.Post("/v1/stiffness", R"({"contact_model": "exact"})", "application/json");
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        ASSERT_EQ(r->status, 200) << r->body.substr(0, 200);
        const json got = json::parse(r->body);
        EXPECT_EQ(got["inner"]["stiffness_N_per_m1_5"],
                  stiffness_["inner"]["stiffness_N_per_m1_5"]);
        break;
      }
      case 2: {
        const json body = {{"load_N", {{"x", 0}, {"y", -(2000 + unique)}, {"z", 0}}}};
        auto r = c.Post("/v1/equilibrium", body.dump(), "application/json");
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        ASSERT_EQ(r->status, 200) << r->body.substr(0, 200);
        const json got = json::parse(r->body);
        EXPECT_EQ(got["run_id"],
                  api::RunId("equilibrium", api::NormalizeRequest("equilibrium", body)));
        // Newton's residual is far below a millinewton at these loads.
        EXPECT_NEAR(got["bearing_force_N"]["y"].get<double>(), 2000 + unique, 1e-3);
        break;
      }
      case 3: {
        const json body = {
            {"speed_rpm", 300 + unique}, {"duration_s", 0.05}, {"include", json::array()}};
        auto r = c.Post("/v1/force-profile", body.dump(), "application/json");
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        ASSERT_EQ(r->status, 200) << r->body.substr(0, 200);
        const json got = json::parse(r->body);
        EXPECT_EQ(got["run_id"],
                  api::RunId("force-profile", api::NormalizeRequest("force-profile", body)));
        EXPECT_EQ(got["frequencies"]["bpfo_hz"],
                  Expected("frequencies", {{"speed_rpm", 300 + unique}})["bpfo_hz"]);
        EXPECT_FALSE(got.contains("force")) << "include [] drops the arrays";
        break;
      }
      case 4: {
        const bool unknown = (unique % 2) == 0;
        auto r =
            c.Post("/v1/force-profile", unknown ? R"({"speed_rpmm": 750})" : R"({"speed_rpm": -5})",
                   "application/json");
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        EXPECT_EQ(r->status, 400);
        const json got = json::parse(r->body);
        EXPECT_EQ(got["error"]["code"], unknown ? "unknown_field" : "out_of_range");
        EXPECT_EQ(got["error"]["field"], unknown ? "speed_rpmm" : "speed_rpm");
        break;
      }
      case 5: {
        auto r = c.Get((run_url_ + "/plots/spectrum.png").c_str());
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        ASSERT_EQ(r->status, 200);
        EXPECT_TRUE(IsPng(r->body));
        EXPECT_EQ(r->body, plot_);
        break;
      }
      case 6: {
        auto r = c.Get((run_url_ + "/data/force.csv").c_str());
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        ASSERT_EQ(r->status, 200);
        EXPECT_EQ(r->body, csv_);
        break;
      }
      case 7: {
        auto r = c.Get("/v1/runs?limit=5");
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        ASSERT_EQ(r->status, 200);
        const json got = json::parse(r->body);
        EXPECT_EQ(got["runs"].size(), 5u);
        EXPECT_GE(got["total"].get<int>(), 5);
        break;
      }
    }
    ++answered_;
  }

  void Round(int round) {
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([this, round, t] {
        httplib::Client c("127.0.0.1", port());
        c.set_read_timeout(60, 0);
        for (int k = 0; k < kRequestsPerThread; ++k) OneRequest(c, round, t, (k + t) % 16);
      });
    }
    for (auto& th : threads) th.join();
  }

  json stiffness_;
  std::string run_url_, plot_, csv_;
  std::atomic<int> answered_{0};
};

TEST_F(LoadTest, MixedRequestsFromSixteenThreadsAreAllRightAndMemoryStaysBounded) {
  stiffness_ = Expected("stiffness", {{"contact_model", "exact"}});
  for (int i = 0; i < 5; ++i) {  // runs for the list, one with the plot and table downloaded
    const json r = Json(PostJson(
        "/v1/force-profile",
        json{{"speed_rpm", 100 + i}, {"duration_s", 0.05}, {"include", json::array()}}.dump()));
    run_url_ = "/v1/runs/" + r["run_id"].get<std::string>();
  }
  plot_ = client().Get((run_url_ + "/plots/spectrum.png").c_str())->body;
  csv_ = client().Get((run_url_ + "/data/force.csv").c_str())->body;
  ASSERT_TRUE(IsPng(plot_));

  std::vector<long> rss;
  for (int round = 0; round < kRounds; ++round) {
    Round(round);
    rss.push_back(VmRssKib());
  }
  EXPECT_EQ(answered_, kRounds * kThreads * kRequestsPerThread) << "some requests failed";
  std::printf("load: %d requests, %d threads; VmRSS after each round: %ld %ld %ld KiB\n",
              kRounds * kThreads * kRequestsPerThread, kThreads, rss[0], rss[1], rss[2]);
  ASSERT_GT(rss[2], 0);
  EXPECT_LT(rss[2], kRssBoundKib);
  EXPECT_LT(rss[2] - rss[1], kGrowthToleranceKib) << "memory grows from round to round";
  EXPECT_EQ(client().Get("/healthz")->status, 200);
}

}  // namespace
}  // namespace srblab::server
