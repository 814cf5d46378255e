// How a server test waits for an event it is not told of directly (a worker's eviction, a job's
// end, a thread taking a task, a counter in /metrics): WaitUntil looks again every millisecond
// until the condition holds. Its bound is not a timing: it only turns a broken build's endless
// wait into a failure before ctest's own timeout (300 s), far beyond what the slowest machine
// takes for any event waited for here. No test may instead sleep for a while and hope the event
// came, nor bound a wait by a time a loaded machine can reach (the house rule).
#pragma once

#include <chrono>
#include <thread>

namespace srblab::server::testing {

inline constexpr std::chrono::seconds kEventWaitBound{240};

template <typename Condition>
bool WaitUntil(Condition condition) {
  const auto give_up = std::chrono::steady_clock::now() + kEventWaitBound;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace srblab::server::testing
