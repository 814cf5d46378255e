// The table of compute routes: each route file (route_*.cc) contributes one RouteImpl with its
// schema, its post-schema checks, its computation, and the plots and CSV tables its result offers
// as {name, builder} lists (docs/EXTENDING.md, "Adding a plot").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "internal/result_view.h"
#include "srblab/api/service.h"
#include "srblab/render/figure.h"

namespace srblab::api::internal {

// A plot a route's results offer: its name and the function that draws it from a stored result.
// A plot of an optional result field is offered only when the result has that (top-level) field.
struct PlotBuilder {
  std::string name;
  render::Figure (*build)(const ResultView& result);
  std::string requires_field = "";
};

// A CSV table a route's results offer. A table of an optional result field is offered only
// when the result has that (top-level) field.
struct TableBuilder {
  std::string name;
  std::string (*build)(const ResultView& result);
  std::string requires_field = "";
};

// A signal a route's results offer as a WAV file: its samples and its unit, from a stored result
// whose "sample_rate_hz" is the rate.
struct AudioBuilder {
  std::string name;
  ResultView (*samples)(const ResultView& result);
  const char* unit;
};

struct RouteImpl {
  RouteInfo info;
  // Before the schema: a request that names another stored run as its input gets it through
  // `runs` (diagnose's `source`); returns the request to validate instead, or nullopt to
  // validate the body as it is; nullptr: none. @throws ApiError.
  std::optional<nlohmann::json> (*prepare)(const nlohmann::json& body,
                                           const RunLookup& runs) = nullptr;
  // Checks beyond the schema (relations between fields, completing the bearing); returns the
  // final normalized request; nullptr: none. @throws ApiError.
  nlohmann::json (*complete)(nlohmann::json request) = nullptr;
  // JSON → spec, one engine call, result → JSON. @throws ApiError, Cancelled, or an engine
  // refusal (engine/errors.h) that Compute maps to its field.
  nlohmann::json (*compute)(const nlohmann::json& request, const JobControl& control) = nullptr;
  // The first plot is the route's main plot (RouteInfo::main_plot).
  std::vector<PlotBuilder> plots;
  std::vector<TableBuilder> tables;
  std::vector<AudioBuilder> audio;
  // Result fields that are big arrays, dropped from responses unless listed in "include".
  std::vector<std::string> trimmable;
};

RouteImpl MakeFrequenciesRoute();
RouteImpl MakeStiffnessRoute();
RouteImpl MakeEquilibriumRoute();
RouteImpl MakeForceProfileRoute();
RouteImpl MakeDiagnoseRoute();
RouteImpl MakeSweepsRoute();
RouteImpl MakeTransientRoute();
RouteImpl MakeSignalRoute();
RouteImpl MakeDatasetsRoute();

const std::vector<RouteImpl>& RouteTable();
const RouteImpl& FindRouteImpl(const std::string& name);

// CSV text of equal-length columns of numbers (or strings, quoted): a header line, then one row
// per element. @throws ApiError 409 for a column that is not an array or of another length.
std::string WriteCsv(const std::vector<std::string>& names, const std::vector<ResultView>& columns);

// The "include" value asking for every big array a route computes without being asked by name.
inline constexpr const char* kIncludeAll = "all";

// The "include" property every route with big arrays offers: the trimmable names and "all",
// by default empty, so that a response holds the summary and links, not megabytes of arrays.
nlohmann::json IncludeFieldSchema(const std::vector<std::string>& trimmable);

// A big array of a result: a JSON array of numbers, or packed (PackDoubles) when the caller
// asked for packed arrays (JobControl::pack_arrays).
nlohmann::json Doubles(std::span<const double> values, bool packed);

// "22216-EK, 750 rpm" style suffixes of figure titles.
std::string RpmLabel(const ResultView& speed_rpm);

}  // namespace srblab::api::internal
