// A stand-in job computation that tests control: it waits for `release` before its last step and
// polls the cancel flag throughout, so that job tests neither wait for nor depend on the
// engine's speed. Used by tests/jobs and by the HTTP job tests (tests/http/jobs_test.cc).
#pragma once

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>

#include "srblab/api/service.h"
#include "srblab/jobs/run_service.h"

namespace srblab::server::testing {

// A computation in kSteps steps that waits for `release` before its last step and polls the
// cancel flag throughout.
struct ControlledJob {
  using json = nlohmann::json;
  static constexpr int kSteps = 20;
  std::atomic<bool> release{false};
  std::atomic<int> started{0};
  // While set, a cancel is not acted on yet (the job still waits at its last step): a test can
  // then see the answer a DELETE gives for a job that is still running, with no race against
  // the worker, and clear it to let the job stop.
  std::atomic<bool> defer_cancel{false};

  JobCompute Compute() {
    return [this](const std::string&, const json&, const api::JobControl& control) -> json {
      const auto stop = [&] { return !defer_cancel && control.cancelled(); };
      ++started;
      control.progress(0);
      for (int i = 1; i <= kSteps; ++i) {
        while (i == kSteps && !release) {
          if (stop()) throw api::Cancelled();
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        if (stop()) throw api::Cancelled();
        control.progress(static_cast<double>(i) / kSteps);
      }
      return json{{"steps", kSteps}};
    };
  }
};

inline const api::RouteInfo& JobRoute(int which = 0) {
  int seen = 0;
  for (const auto& r : api::ComputeRoutes()) {
    if (r.kind == api::RouteKind::kJob && seen++ == which) return r;
  }
  throw std::logic_error("no job route");
}

}  // namespace srblab::server::testing
