// What both run store backends share (run_store.h): status names and times.
#include "srblab/store/run_store.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <stdexcept>

namespace srblab::server {

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kQueued:
      return "queued";
    case RunStatus::kRunning:
      return "running";
    case RunStatus::kDone:
      return "done";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kCancelled:
      return "cancelled";
  }
  return "failed";
}

RunStatus ParseRunStatus(const std::string& name) {
  for (RunStatus s : {RunStatus::kQueued, RunStatus::kRunning, RunStatus::kDone, RunStatus::kFailed,
                      RunStatus::kCancelled}) {
    if (name == RunStatusName(s)) return s;
  }
  throw std::invalid_argument("unknown run status '" + name + "'");
}

bool IsFinished(RunStatus status) {
  return status == RunStatus::kDone || status == RunStatus::kFailed ||
         status == RunStatus::kCancelled;
}

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string FormatTimeMs(int64_t ms) {
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms % 1000));
  return out;
}

}  // namespace srblab::server
