// RunService directly, on a SQLite store and a controlled job: cancel of queued jobs, the
// bounded queue, shutdown with a grace, and how often progress reaches the store. No HTTP.
#include "srblab/jobs/run_service.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "controlled_job.h"
#include "srblab/api/service.h"
#include "temp_dir.h"
#include "wait_until.h"

namespace srblab::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::ControlledJob;
using testing::JobRoute;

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
