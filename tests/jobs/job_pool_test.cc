// JobPool: bounded queue, refusal when full, discard on shutdown, workers separate from callers.
#include "srblab/jobs/job_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "wait_until.h"

namespace srblab::server {
namespace {

using namespace std::chrono_literals;

// A task that blocks until released, so tests control exactly what is running.
class Gate {
 public:
  void Release() { released_.set_value(); }
  JobPool::Task Task(std::atomic<int>* ran, std::atomic<int>* discarded = nullptr) {
    return {[this, ran] {
              future_.wait();
              ++*ran;
            },
            [discarded] {
              if (discarded) ++*discarded;
            }};
  }

 private:
  std::promise<void> released_;
  std::shared_future<void> future_ = released_.get_future().share();
};

using testing::kEventWaitBound;
using testing::WaitUntil;

TEST(JobPool, RunsEveryTaskSubmitted) {
  JobPool pool(2, 16);
  std::atomic<int> ran{0};
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(pool.TrySubmit({[&ran] { ++ran; }, {}}));
  ASSERT_TRUE(pool.WaitIdle(kEventWaitBound));
  EXPECT_EQ(ran, 10);
}

TEST(JobPool, RefusesWhenQueueIsFull) {
  JobPool pool(1, 1);
  Gate gate;
  std::atomic<int> ran{0};
  ASSERT_TRUE(pool.TrySubmit(gate.Task(&ran)));  // runs (blocked)
  ASSERT_TRUE(WaitUntil([&] { return pool.running() == 1; }));
  ASSERT_TRUE(pool.TrySubmit(gate.Task(&ran)));  // waits
  EXPECT_EQ(pool.queued(), 1u);
  EXPECT_FALSE(pool.TrySubmit(gate.Task(&ran)));  // queue full
  gate.Release();
  ASSERT_TRUE(pool.WaitIdle(kEventWaitBound));
  EXPECT_EQ(ran, 2);
  EXPECT_TRUE(pool.TrySubmit({[] {}, {}}));  // room again
}

TEST(JobPool, ShutdownDiscardsWaitingTasksAndFinishesRunningOnes) {
  JobPool pool(1, 4);
  Gate gate;
  std::atomic<int> ran{0}, discarded{0};
  ASSERT_TRUE(pool.TrySubmit(gate.Task(&ran, &discarded)));
  ASSERT_TRUE(WaitUntil([&] { return pool.running() == 1; }));
  ASSERT_TRUE(pool.TrySubmit(gate.Task(&ran, &discarded)));
  ASSERT_TRUE(pool.TrySubmit(gate.Task(&ran, &discarded)));
  // The running task is released once Shutdown has discarded the two waiting ones, so that no
  // worker could take one of them first, however the threads are scheduled.
  std::thread releaser([&] {
    WaitUntil([&] { return discarded == 2; });
    gate.Release();
  });
  pool.Shutdown();
  releaser.join();
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(discarded, 2);
  EXPECT_FALSE(pool.TrySubmit({[] {}, {}}));
}

TEST(JobPool, TasksRunOnWorkerThreadsNotTheCaller) {
  JobPool pool(2, 2);
  std::promise<std::thread::id> where;
  ASSERT_TRUE(pool.TrySubmit({[&where] { where.set_value(std::this_thread::get_id()); }, {}}));
  EXPECT_NE(where.get_future().get(), std::this_thread::get_id());
}

TEST(JobPool, WorkersRunInParallel) {
  JobPool pool(2, 0);
  std::atomic<int> inside{0}, peak{0};
  auto task = [&] {
    const int now = ++inside;
    int p = peak.load();
    while (now > p && !peak.compare_exchange_weak(p, now)) {
    }
    // Stays inside until both are (bounded: one worker alone would end with peak 1).
    WaitUntil([&] { return peak == 2; });
    --inside;
  };
  ASSERT_TRUE(pool.TrySubmit({task, {}}));
  ASSERT_TRUE(pool.TrySubmit({task, {}}));  // the second idle worker takes it: no queue needed
  ASSERT_TRUE(pool.WaitIdle(kEventWaitBound));
  EXPECT_EQ(peak, 2);
}

TEST(JobPoolParallelFor, RunsEveryIndexOnceAndAnIdleWorkerJoinsTheCaller) {
  JobPool pool(2, 0);
  std::vector<std::atomic<int>> runs(8);
  std::mutex mutex;
  std::set<std::thread::id> threads;
  std::promise<void> both_running;
  const std::shared_future<void> both = both_running.get_future().share();
  std::atomic<int> entered = 0;
  pool.ParallelFor(runs.size(), [&](std::size_t i) {
    ++runs[i];
    {
      std::lock_guard lock(mutex);
      threads.insert(std::this_thread::get_id());
    }
    // The first two indices wait (bounded) for each other: only two threads get both through
    // at once, which shows the helper took part.
    if (i < 2 && ++entered == 2) both_running.set_value();
    if (i < 2) both.wait_for(kEventWaitBound);
  });
  for (const auto& r : runs) EXPECT_EQ(r, 1);
  EXPECT_EQ(threads.size(), 2u) << "the caller and one idle worker";
}

TEST(JobPoolParallelFor, WithEveryWorkerBusyTheCallerRunsAllItselfWithoutTakingQueueRoom) {
  JobPool pool(1, 0);
  Gate gate;
  std::atomic<int> ran = 0;
  ASSERT_TRUE(pool.TrySubmit(gate.Task(&ran)));
  ASSERT_TRUE(WaitUntil([&] { return pool.running() == 1; }));
  std::set<std::thread::id> threads;
  pool.ParallelFor(5, [&](std::size_t) { threads.insert(std::this_thread::get_id()); });
  EXPECT_EQ(threads, std::set<std::thread::id>{std::this_thread::get_id()});
  EXPECT_EQ(pool.queued(), 0u);
  gate.Release();
  EXPECT_TRUE(pool.WaitIdle(kEventWaitBound));
}

TEST(JobPoolParallelFor, RethrowsWhatABodyThrewAfterEveryIndexRan) {
  JobPool pool(2, 0);
  std::atomic<int> ran = 0;
  EXPECT_THROW(pool.ParallelFor(6,
                                [&](std::size_t i) {
                                  ++ran;
                                  if (i == 3) throw std::runtime_error("case 3");
                                }),
               std::runtime_error);
  EXPECT_EQ(ran, 6);
}

}  // namespace
}  // namespace srblab::server
