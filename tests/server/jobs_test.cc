// Jobs end to end and in RunService: progress 0 -> 1, cancel (queued and running), 503 when
// the queue is full, a job shared by identical requests, and what a shutdown leaves behind.
// The computation is replaced (ServerOptions::job_compute) by a controllable one so that these
// tests neither wait for nor depend on the engine's speed; the real job routes are exercised in
// http_server_test.cc.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "server_fixture.h"
#include "srblab/api/service.h"
#include "srblab/server/run_service.h"

namespace srblab::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

// A computation in kSteps steps that waits for `release` before its last step and polls the
// cancel flag throughout.
struct ControlledJob {
  static constexpr int kSteps = 20;
  std::atomic<bool> release{false};
  std::atomic<int> started{0};

  JobCompute Compute() {
    return [this](const std::string&, const json&, const api::JobControl& control) -> json {
      ++started;
      control.progress(0);
      for (int i = 1; i <= kSteps; ++i) {
        while (i == kSteps && !release) {
          if (control.cancelled()) throw api::Cancelled();
          std::this_thread::sleep_for(1ms);
        }
        if (control.cancelled()) throw api::Cancelled();
        control.progress(static_cast<double>(i) / kSteps);
      }
      return json{{"steps", kSteps}};
    };
  }
};

const api::RouteInfo& JobRoute(int which = 0) {
  int seen = 0;
  for (const auto& r : api::ComputeRoutes()) {
    if (r.kind == api::RouteKind::kJob && seen++ == which) return r;
  }
  throw std::logic_error("no job route");
}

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
  const std::string id = Json(PostJson(route.path, route.example_request.dump()))["id"];
  WaitForStatus(id, "running");
  auto del = client().Delete(("/v1/runs/" + id).c_str());
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 202) << del->body;
  EXPECT_EQ(Json(del)["cancel_requested"], true);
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

// RunService directly: any id and request, several jobs on one route.
class RunServiceTest : public ::testing::Test {
 protected:
  std::unique_ptr<RunService> Make(int workers, std::size_t queue) {
    return std::make_unique<RunService>(OpenSqliteRunStore(dir_.path()), workers, queue,
                                        job_.Compute());
  }
  static std::string Id(int i) { return std::string("abcdef00").append(std::to_string(i)); }
  testing::TempDir dir_;
  ControlledJob job_;
};

TEST_F(RunServiceTest, QueuedJobsAreCancelledAtOnceAndTheQueueIsBounded) {
  auto service = Make(1, 1);
  const auto& route = JobRoute();
  EXPECT_EQ(service->SubmitJob(route, {{"n", 1}}, Id(1)).outcome,
            RunService::SubmitOutcome::kQueued);
  EXPECT_EQ(service->SubmitJob(route, {{"n", 2}}, Id(2)).outcome,
            RunService::SubmitOutcome::kQueued);
  try {
    service->SubmitJob(route, {{"n", 3}}, Id(3));
    FAIL() << "expected 503";
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.status(), 503);
    EXPECT_EQ(e.code(), "queue_full");
  }
  EXPECT_FALSE(service->Get(Id(3)));
  EXPECT_EQ(service->Cancel(Id(2)), RunService::CancelOutcome::kCancelled);
  EXPECT_EQ(service->Get(Id(2))->status, RunStatus::kCancelled);
  job_.release = true;
  testing::WaitUntil([&] { return service->Get(Id(1))->status == RunStatus::kDone; });
  EXPECT_EQ(service->Get(Id(1))->status, RunStatus::kDone);
  EXPECT_EQ(job_.started, 1) << "the cancelled job never ran";
  EXPECT_EQ(service->Cancel(Id(1)), RunService::CancelOutcome::kFinished);
  EXPECT_EQ(service->Cancel(Id(9)), RunService::CancelOutcome::kNotFound);
}

TEST_F(RunServiceTest, ShutdownFailsQueuedJobsAndLetsRunningOnesFinishInTheGrace) {
  auto service = Make(1, 4);
  const auto& route = JobRoute();
  service->SubmitJob(route, {{"n", 1}}, Id(1));
  service->SubmitJob(route, {{"n", 2}}, Id(2));
  ASSERT_TRUE(testing::WaitUntil([&] { return job_.started == 1; }));
  // The running job is released once Shutdown has failed the queued one, so that the worker
  // cannot take it first, however the threads are scheduled; the grace is not a timing.
  std::thread releaser([&] {
    testing::WaitUntil([&] { return service->store().Get(Id(2))->status == RunStatus::kFailed; });
    job_.release = true;
  });
  service->Shutdown(testing::kEventWaitBound);
  releaser.join();
  EXPECT_EQ(service->store().Get(Id(1))->status, RunStatus::kDone);
  auto queued = service->store().Get(Id(2));
  EXPECT_EQ(queued->status, RunStatus::kFailed);
  EXPECT_EQ((*queued->error)["message"], "server shut down before the job started");
  EXPECT_THROW(service->SubmitJob(route, {{"n", 3}}, Id(3)), api::ApiError);
}

TEST_F(RunServiceTest, ProgressIsStoredAtLeastEveryFivePercent) {
  // A job reporting 1 % steps: the store sees each 5 % step while it runs.
  std::vector<double> seen;
  std::unique_ptr<RunService> service;
  JobCompute compute = [&](const std::string&, const json&, const api::JobControl& c) -> json {
    for (int i = 1; i <= 100; ++i) {
      c.progress(i / 100.0);
      const double stored = service->store().Get(Id(1), false)->progress;
      if (seen.empty() || stored != seen.back()) seen.push_back(stored);
    }
    return json::object();
  };
  service = std::make_unique<RunService>(OpenSqliteRunStore(dir_.path()), 1, 1, compute);
  service->SubmitJob(JobRoute(), json::object(), Id(1));
  testing::WaitUntil([&] { return service->Get(Id(1))->status == RunStatus::kDone; });
  service->Shutdown(1s);
  ASSERT_GE(seen.size(), 20u) << ::testing::PrintToString(seen);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_LE(seen[i] - seen[i - 1], 0.05 + 1e-9) << "gap before " << seen[i];
  }
  EXPECT_EQ(seen.back(), 1.0);
}

}  // namespace
}  // namespace srblab::server
