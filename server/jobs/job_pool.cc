// JobPool: a mutex, a deque and two condition variables; see job_pool.h for the contract.
#include "srblab/jobs/job_pool.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <stdexcept>

namespace srblab::server {

JobPool::JobPool(int workers, std::size_t queue_capacity)
    : worker_count_(workers), capacity_(queue_capacity) {
  if (workers < 1) throw std::invalid_argument("JobPool: workers must be >= 1");
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { WorkerLoop(); });
}

JobPool::~JobPool() { Shutdown(); }

bool JobPool::TrySubmit(Task task) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return false;
    // Tasks that a free worker will pick up at once do not count against the queue.
    const std::size_t free_workers = static_cast<std::size_t>(worker_count_) - running_;
    if (queue_.size() + 1 > capacity_ + free_workers) return false;
    queue_.push_back(std::move(task));
  }
  work_cv_.notify_one();
  return true;
}

bool JobPool::TrySubmitToIdleWorker(Task task) {
  {
    std::lock_guard lock(mutex_);
    const std::size_t free_workers = static_cast<std::size_t>(worker_count_) - running_;
    if (stopping_ || queue_.size() >= free_workers) return false;
    queue_.push_back(std::move(task));
  }
  work_cv_.notify_one();
  return true;
}

namespace {

// What the caller of ParallelFor and its helpers share. A helper may start after the caller has
// returned: it then finds no index left and never touches `body`, which lived on the caller's
// stack.
struct ParallelWork {
  const std::function<void(std::size_t)>* body = nullptr;
  std::size_t n = 0;
  std::atomic<std::size_t> next = 0;
  std::mutex mutex;
  std::condition_variable finished_cv;
  std::size_t finished = 0;
  std::exception_ptr error;

  // Takes indices until none is left.
  void Drain() {
    for (std::size_t i = next++; i < n; i = next++) {
      std::exception_ptr thrown;
      try {
        (*body)(i);
      } catch (...) {
        thrown = std::current_exception();
      }
      std::lock_guard lock(mutex);
      if (thrown && !error) error = thrown;
      if (++finished == n) finished_cv.notify_all();
    }
  }
};

}  // namespace

int CoreCount() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

std::function<void(std::size_t, const std::function<void(std::size_t)>&)> JobPool::Parallel() {
  return
      [this](std::size_t n, const std::function<void(std::size_t)>& body) { ParallelFor(n, body); };
}

void JobPool::ParallelFor(std::size_t n, const std::function<void(std::size_t)>& body) {
  if (n == 0) return;
  auto work = std::make_shared<ParallelWork>();
  work->body = &body;
  work->n = n;
  const std::size_t helpers = std::min(n - 1, static_cast<std::size_t>(worker_count_ - 1));
  for (std::size_t h = 0; h < helpers; ++h) {
    if (!TrySubmitToIdleWorker({.run = [work] { work->Drain(); }, .discard = {}})) break;
  }
  work->Drain();
  std::unique_lock lock(work->mutex);
  work->finished_cv.wait(lock, [&] { return work->finished == n; });
  if (work->error) std::rethrow_exception(work->error);
}

void JobPool::WorkerLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping
    Task task = std::move(queue_.front());
    queue_.pop_front();
    ++running_;
    lock.unlock();
    if (task.run) task.run();
    lock.lock();
    --running_;
    idle_cv_.notify_all();
  }
}

void JobPool::Shutdown() {
  std::deque<Task> discarded;
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    discarded.swap(queue_);
  }
  work_cv_.notify_all();
  for (Task& task : discarded) {
    if (task.discard) task.discard();
  }
  idle_cv_.notify_all();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  std::lock_guard lock(mutex_);
  threads_.clear();
}

bool JobPool::WaitIdle(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return idle_cv_.wait_for(lock, timeout, [this] { return queue_.empty() && running_ == 0; });
}

std::size_t JobPool::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t JobPool::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

}  // namespace srblab::server
