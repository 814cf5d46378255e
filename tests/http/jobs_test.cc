// Jobs end to end: progress 0 -> 1, cancel (queued and running), 503 when the queue is full, a
// job shared by identical requests, and what a shutdown leaves behind (RunService alone:
// tests/jobs/run_service_test.cc).
// The computation is replaced (ServerOptions::job_compute) by a controllable one so that these
// tests neither wait for nor depend on the engine's speed; the real job routes are exercised in
// http_server_test.cc.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "controlled_job.h"
#include "server_fixture.h"
#include "srblab/api/service.h"
#include "srblab/jobs/run_service.h"

namespace srblab::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::ControlledJob;
using testing::JobRoute;

class JobsTest : public testing::ServerFixture {
 protected:
  void SetUp() override {
    options().workers = 1;
    options().queue = 0;
    options().job_compute = job_.Compute();
    Start();
  }
  void TearDown() override {
    job_.release = true;
    Stop();
  }
  json WaitForStatus(const std::string& id, const std::string& status) {
    json run;
    if (testing::WaitUntil([&] {
          run = Json(client().Get(("/v1/runs/" + id).c_str()));
          return run["status"] == status;
        })) {
      return run;
    }
    ADD_FAILURE() << "run " << id << " never became " << status << ": " << run.dump();
    return run;
  }
  ControlledJob job_;
};

TEST_F(JobsTest, ProgressGoesFromZeroToOne) {
  const auto& route = JobRoute();
  auto r = PostJson(route.path, route.example_request.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json sub = Json(r);
  const std::string id = sub["id"];
  EXPECT_EQ(r->get_header_value("Location"), "/v1/runs/" + id);
  EXPECT_EQ(sub["progress"], 0.0);

  // Held before its last step: running, most of the way.
  // Wait for the held step itself: a poll can land between 0.9 and 0.95.
  constexpr double kHeldProgress =
      static_cast<double>(ControlledJob::kSteps - 1) / ControlledJob::kSteps;
  json run = WaitForStatus(id, "running");
  testing::WaitUntil([&] {
    run = Json(client().Get(("/v1/runs/" + id).c_str()));
    return run["progress"].get<double>() >= kHeldProgress - 1e-12;
  });
  EXPECT_NEAR(run["progress"].get<double>(), kHeldProgress, 1e-12);
  // The same request while it runs is the same job.
  auto again = PostJson(route.path, route.example_request.dump());
  EXPECT_EQ(again->status, 202);
  EXPECT_EQ(Json(again)["id"], id);
  EXPECT_EQ(job_.started, 1);

  job_.release = true;
  run = WaitForStatus(id, "done");
  EXPECT_EQ(run["progress"], 1.0);
  EXPECT_EQ(run["result"]["steps"], ControlledJob::kSteps);
  // Done: a new identical request answers 200 with the finished run, without computing.
  auto done = PostJson(route.path, route.example_request.dump());
  EXPECT_EQ(done->status, 200);
  EXPECT_EQ(Json(done)["status"], "done");
  EXPECT_EQ(job_.started, 1);
}

TEST_F(JobsTest, DeleteCancelsARunningJob) {
  const auto& route = JobRoute();
  // The job acts on the cancel only once the DELETE has answered: otherwise a worker that stops
  // before the DELETE reads the run back makes the answer 200 cancelled, which is right too.
  job_.defer_cancel = true;
  const std::string id = Json(PostJson(route.path, route.example_request.dump()))["id"];
  WaitForStatus(id, "running");
  auto del = client().Delete(("/v1/runs/" + id).c_str());
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 202) << del->body;
  EXPECT_EQ(Json(del)["cancel_requested"], true);
  job_.defer_cancel = false;
  const json run = WaitForStatus(id, "cancelled");
  EXPECT_LT(run["progress"].get<double>(), 1.0);
  EXPECT_FALSE(run.contains("result"));
  // Cancelled again: the same answer; a cancelled request can be submitted again.
  EXPECT_EQ(client().Delete(("/v1/runs/" + id).c_str())->status, 200);
  auto resubmit = PostJson(route.path, route.example_request.dump());
  EXPECT_EQ(resubmit->status, 202);
}

TEST_F(JobsTest, FullQueueAnswers503WithRetryAfter) {
  const std::string id = Json(PostJson(JobRoute(0).path, JobRoute(0).example_request.dump()))["id"];
  WaitForStatus(id, "running");
  // One worker, no queue: a second, different job is refused.
  auto r = PostJson(JobRoute(1).path, JobRoute(1).example_request.dump());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503) << r->body;
  EXPECT_EQ(r->get_header_value("Retry-After"), "5");
  EXPECT_EQ(Json(r)["error"]["code"], "queue_full");
  // Nothing was stored for the refused job.
  EXPECT_EQ(Json(client().Get("/v1/runs"))["total"], 1);
  auto metrics = client().Get("/metrics");
  EXPECT_NE(metrics->body.find("srblab_jobs_running 1"), std::string::npos);
  job_.release = true;
  WaitForStatus(id, "done");
  EXPECT_EQ(PostJson(JobRoute(1).path, JobRoute(1).example_request.dump())->status, 202);
}

TEST_F(JobsTest, ShutdownInterruptsARunningJobAndRestartReportsIt) {
  options().drain_timeout = 50ms;
  Restart();
  const auto& route = JobRoute();
  const std::string id = Json(PostJson(route.path, route.example_request.dump()))["id"];
  WaitForStatus(id, "running");
  Stop();  // the job does not finish within the drain timeout: it is cancelled
  Start();
  const json run = Json(client().Get(("/v1/runs/" + id).c_str()));
  EXPECT_EQ(run["status"], "failed");
  EXPECT_EQ(run["error"]["message"], "interrupted by server shutdown");
}

}  // namespace
}  // namespace srblab::server
