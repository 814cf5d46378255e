// A request through the api as the server runs it (NormalizeRequest, then Compute), for the
// api suites' tests.
#pragma once

#include <string>

#include "srblab/api/service.h"

namespace srblab::api::route_runs {

inline nlohmann::json RunRoute(const std::string& route, const nlohmann::json& body) {
  return Compute(route, NormalizeRequest(route, body));
}

// The refusal of a request, whether at normalization or in the computation; status 0 when the
// request is not refused.
inline ApiError RefusalOf(const std::string& route, const nlohmann::json& body) {
  try {
    RunRoute(route, body);
  } catch (const ApiError& e) {
    return e;
  }
  return ApiError(0, "", "");
}

}  // namespace srblab::api::route_runs
