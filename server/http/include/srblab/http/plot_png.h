// Where server/ draws: api/ turns a result into a render::Figure (pure data), and the functions
// here render it to PNG bytes. The HTTP routes, the run store's plot cache (RunService)
// and `srblab run` all draw through it; server/CMakeLists.txt says why server/ links render.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srblab/api/compare.h"

namespace srblab::server {

// The PNG of plot `name` of a `route` result. @throws api::ApiError 404 for a plot the result
// does not offer.
std::vector<uint8_t> RenderPlotPng(const std::string& route, const nlohmann::json& result,
                                   const std::string& name);

// The PNG of a result's plot with reference values marked on it (api::BuildReferencePlot), for
// `srblab run` on an example that carries the paper's printed values.
std::vector<uint8_t> RenderReferencePlotPng(const std::string& route, const nlohmann::json& result,
                                            const nlohmann::json& reference);

// The PNG of a comparison of runs (api::CompareFigure). @throws api::ApiError as CompareFigure.
std::vector<uint8_t> RenderComparePng(const std::vector<api::ComparedRun>& runs,
                                      const api::CompareOptions& options);

}  // namespace srblab::server
