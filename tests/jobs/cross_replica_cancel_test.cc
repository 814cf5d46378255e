// Cancel across replicas: two RunServices on one store (PostgreSQL as replicas share it, and
// SQLite with two connections to one file), a job on A cancelled through B. B sets the store's
// cancel flag; A's poller finds it and stops the job, running or still queued. The jobs are
// controllable stand-ins that poll the cancel flag as the engine's loops do; the HTTP version
// with real processes is tests/deploy/two_replicas_test.py.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "run_store_fixture.h"
#include "srblab/api/service.h"
#include "srblab/jobs/run_service.h"

namespace srblab::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

// Long enough that a job only ends by being cancelled.
constexpr auto kJobRunsAtMost = 240s;
constexpr auto kWaitAtMost = 120s;

const api::RouteInfo& FirstJobRoute() {
  for (const auto& r : api::ComputeRoutes()) {
    if (r.kind == api::RouteKind::kJob) return r;
  }
  throw std::logic_error("no job route");
}

class CrossReplicaCancel : public testing::RunStoreContract {
 protected:
  JobCompute HeldUntilCancelled() {
    return [this](const std::string&, const json&, const api::JobControl& control) -> json {
      ++started_;
      const auto end = std::chrono::steady_clock::now() + kJobRunsAtMost;
      while (std::chrono::steady_clock::now() < end) {
        if (control.cancelled()) throw api::Cancelled();
        std::this_thread::sleep_for(1ms);
      }
      return json{{"finished", true}};
    };
  }

  // Waits until `pred` holds or kWaitAtMost passes; true if it held.
  template <class Pred>
  static bool WaitFor(Pred pred) {
    const auto end = std::chrono::steady_clock::now() + kWaitAtMost;
    while (!pred()) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(5ms);
    }
    return true;
  }

  static std::string Status(RunService& service, const std::string& id) {
    auto run = service.Get(id, false);
    return run ? RunStatusName(run->status) : "missing";
  }

  std::atomic<int> started_{0};
};

TEST_P(CrossReplicaCancel, AJobRunningOnOneReplicaStopsWhenAnotherCancelsIt) {
  RunService a(Open({.instance_name = "replica-a"}), 1, 4, HeldUntilCancelled());
  RunService b(Open({.instance_name = "replica-b"}), 1, 4);
  // The stand-in job ignores its request: any two distinct ones will do.
  const api::RouteInfo& route = FirstJobRoute();
  const json normalized = {{"case", 1}}, other = {{"case", 2}};
  const std::string running = "c0ffee0000000001", queued = "c0ffee0000000002";

  ASSERT_EQ(a.SubmitJob(route, normalized, running).outcome, RunService::SubmitOutcome::kQueued);
  ASSERT_TRUE(WaitFor([&] { return started_ == 1 && Status(b, running) == "running"; }));
  // A has one worker: the second job waits in A's queue.
  ASSERT_EQ(a.SubmitJob(route, other, queued).outcome, RunService::SubmitOutcome::kQueued);
  EXPECT_EQ(Status(b, queued), "queued");

  // B does not run either job: the flag goes through the store.
  EXPECT_EQ(b.Cancel(queued), RunService::CancelOutcome::kCancelRequested);
  ASSERT_TRUE(WaitFor([&] { return Status(b, queued) == "cancelled"; })) << Status(b, queued);
  EXPECT_EQ(Status(b, running), "running") << "only the flagged job stops";

  EXPECT_EQ(b.Cancel(running), RunService::CancelOutcome::kCancelRequested);
  ASSERT_TRUE(WaitFor([&] { return Status(b, running) == "cancelled"; })) << Status(b, running);
  EXPECT_EQ(started_, 1) << "the queued job never started";
  // Finished now, on both sides.
  EXPECT_EQ(b.Cancel(running), RunService::CancelOutcome::kFinished);
  EXPECT_EQ(a.Cancel(running), RunService::CancelOutcome::kFinished);
  EXPECT_EQ(b.Cancel("00000000ffffffff"), RunService::CancelOutcome::kNotFound);
}

INSTANTIATE_TEST_SUITE_P(Backends, CrossReplicaCancel, ::testing::Values("SQLite", "PostgreSQL"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace srblab::server
