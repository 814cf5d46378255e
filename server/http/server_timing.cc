// The Server-Timing header from the request's stage times (server_timing.h).
#include "server_timing.h"

#include <cstdio>

#include "srblab/jobs/stage_timing.h"

namespace srblab::server {

namespace {
constexpr double kMsPerS = 1e3;
}  // namespace

std::string FinishServerTiming() {
  const std::optional<StageTimes> times = FinishRequestTiming();
  if (!times) return "";
  std::string header;
  char buf[64];
  for (int i = 0; i < kStageCount; ++i) {
    std::snprintf(buf, sizeof buf, "%s;dur=%.3f, ", StageName(static_cast<Stage>(i)),
                  times->seconds[i] * kMsPerS);
    header += buf;
  }
  std::snprintf(buf, sizeof buf, "total;dur=%.3f", times->total_s * kMsPerS);
  header += buf;
  return header;
}

}  // namespace srblab::server
