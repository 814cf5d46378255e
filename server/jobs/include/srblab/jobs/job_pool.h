// A bounded pool of worker threads for long computations (sweeps, transients), separate from the
// HTTP threads so that a slow job never blocks a quick request (docs/DESIGN.md "Reliability
// rules").
//
// The queue holds at most `queue_capacity` tasks waiting for a worker; TrySubmit refuses more
// (the server answers 503 with Retry-After) instead of letting work pile up without bound.
// Shutdown stops accepting, hands every task still waiting to its `discard` function (so the
// owner can record it as not run), then waits for the running ones.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace srblab::server {

// One per core this process may use (at least 1): the default worker count.
int CoreCount();

class JobPool {
 public:
  struct Task {
    std::function<void()> run;      // executed on a worker; must not throw
    std::function<void()> discard;  // called instead of run if the pool shuts down first
  };

  // workers >= 1; queue_capacity >= 0 (0: only as many tasks as idle workers).
  JobPool(int workers, std::size_t queue_capacity);
  ~JobPool();  // Shutdown()
  JobPool(const JobPool&) = delete;
  JobPool& operator=(const JobPool&) = delete;

  // Queues the task; false (and the task is dropped) when the queue is full or shutting down.
  bool TrySubmit(Task task);

  // Runs body(0) ... body(n - 1) each once and returns when all have (rethrowing the first
  // exception one threw). The calling thread, typically a worker running a job, takes indices in
  // turn; up to workers() - 1 workers that are idle right now join it. Helpers never wait in the
  // queue nor take its capacity, so jobs are neither delayed nor refused for them, and a caller
  // that finds no idle worker runs everything itself (no waiting on a busy pool, no deadlock).
  void ParallelFor(std::size_t n, const std::function<void(std::size_t)>& body);
  // ParallelFor on this pool as a function, for api::JobControl::parallel. The pool must outlive
  // every call.
  std::function<void(std::size_t, const std::function<void(std::size_t)>&)> Parallel();

  // Stops accepting, discards waiting tasks, waits for running ones and joins the workers.
  // Idempotent.
  void Shutdown();
  // Waits until no task runs or waits, or the timeout passes; true if idle.
  bool WaitIdle(std::chrono::milliseconds timeout);

  std::size_t queued() const;   // tasks waiting for a worker
  std::size_t running() const;  // tasks being executed
  int workers() const { return worker_count_; }
  std::size_t queue_capacity() const { return capacity_; }

 private:
  void WorkerLoop();
  // Queues the task only if an idle worker will take it at once.
  bool TrySubmitToIdleWorker(Task task);

  const int worker_count_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;  // a task arrived or shutdown
  std::condition_variable idle_cv_;  // a task finished
  std::deque<Task> queue_;
  std::size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace srblab::server
