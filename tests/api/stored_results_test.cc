// Plots and CSV tables of stored results: each route offers a fixed list of names; an unknown name
// is a 404 that lists them, and a stored result lacking a field they read (one stored by another
// version) is a 409 naming the field, never undefined behaviour or another plot.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "route_runs.h"
#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using route_runs::RunRoute;
using ::testing::HasSubstr;

// A short force profile that keeps every array, roller loads included.
json SmallForceProfile() {
  return RunRoute("force-profile",
                  {{"duration_s", 0.05},
                   {"defects", {{{"race", "outer"}}}},
                   {"include", {"force", "spectrum", "envelope_spectrum", "roller_loads"}}});
}

ApiError PlotRefusal(const std::string& route, const json& result, const std::string& name) {
  try {
    BuildPlot(route, result, name);
  } catch (const ApiError& e) {
    return e;
  }
  return ApiError(0, "", "");
}

ApiError CsvRefusal(const std::string& route, const json& result, const std::string& name) {
  try {
    BuildCsv(route, result, name);
  } catch (const ApiError& e) {
    return e;
  }
  return ApiError(0, "", "");
}

TEST(StoredResults, UnknownPlotOrTableIsNotFoundAndListsTheAvailableOnes) {
  const json r = SmallForceProfile();
  const ApiError plot = PlotRefusal("force-profile", r, "spectrogram");
  EXPECT_EQ(plot.status(), 404);
  EXPECT_EQ(plot.code(), "unknown_plot");
  EXPECT_EQ(plot.field(), "name");
  EXPECT_THAT(plot.what(), HasSubstr("spectrum, force, envelope_spectrum, roller_loads"));
  const ApiError table = CsvRefusal("force-profile", r, "spectrogram");
  EXPECT_EQ(table.status(), 404);
  EXPECT_EQ(table.code(), "unknown_data");
  EXPECT_THAT(table.what(), HasSubstr("force, spectrum, envelope_spectrum, peaks, roller_loads"));
  // Every route: an empty name is no plot either (it used to fall through to another plot).
  EXPECT_EQ(PlotRefusal("force-profile", r, "").status(), 404);
  EXPECT_EQ(PlotRefusal("frequencies", json::object(), "spectrum").status(), 404);
}

TEST(StoredResults, AnOptionalTableIsOfferedOnlyWhenTheResultHasIt) {
  json r = SmallForceProfile();
  EXPECT_NO_THROW(BuildCsv("force-profile", r, "roller_loads"));
  r.erase("roller_loads");
  const std::vector<std::string> tables = DataNames("force-profile", r);
  EXPECT_EQ(std::count(tables.begin(), tables.end(), "roller_loads"), 0);
  EXPECT_EQ(CsvRefusal("force-profile", r, "roller_loads").status(), 404);
}

TEST(StoredResults, AResultLackingAFieldIsAConflictNamingTheField) {
  json r = SmallForceProfile();
  r.erase("spectrum");
  const ApiError plot = PlotRefusal("force-profile", r, "spectrum");
  EXPECT_EQ(plot.status(), 409);
  EXPECT_EQ(plot.code(), "incomplete_result");
  EXPECT_THAT(plot.what(), HasSubstr("'spectrum'"));
  EXPECT_EQ(CsvRefusal("force-profile", r, "spectrum").status(), 409);
  // The other plots do not read it and still work.
  EXPECT_NO_THROW(BuildPlot("force-profile", r, "force"));

  json nested = SmallForceProfile();
  nested["envelope_spectrum"].erase("y_N");
  EXPECT_THAT(PlotRefusal("force-profile", nested, "envelope_spectrum").what(),
              HasSubstr("envelope_spectrum.y_N"));
  EXPECT_EQ(CsvRefusal("force-profile", nested, "envelope_spectrum").status(), 409);

  json peak = SmallForceProfile();
  ASSERT_FALSE(peak["peaks"].empty());
  peak["peaks"][0].erase("f_hz");
  EXPECT_THAT(PlotRefusal("force-profile", peak, "spectrum").what(), HasSubstr("peaks[0].f_hz"));
  EXPECT_THAT(CsvRefusal("force-profile", peak, "peaks").what(), HasSubstr("peaks[0].f_hz"));
}

TEST(StoredResults, ColumnsOfDifferentLengthsAreAConflict) {
  json r = SmallForceProfile();
  r["force"]["y_N"].erase(r["force"]["y_N"].size() - 1);
  const ApiError e = CsvRefusal("force-profile", r, "force");
  EXPECT_EQ(e.status(), 409);
  EXPECT_THAT(e.what(), HasSubstr("force.y_N"));
}

TEST(StoredResults, AFieldOfTheWrongKindIsAConflict) {
  json r = SmallForceProfile();
  r["speed_rpm"] = "fast";
  EXPECT_EQ(PlotRefusal("force-profile", r, "spectrum").status(), 409);
  json rollers = SmallForceProfile();
  rollers["rollers_at_start"]["row"] = 3;
  EXPECT_EQ(PlotRefusal("force-profile", rollers, "roller_loads").status(), 409);
}

// A diagnose signal: BPFO-modulated 3 kHz carrier, 0.1 s at 20 kHz.
json DiagnoseBody() {
  json signal = json::array();
  for (int i = 0; i < 2000; ++i) {
    const double t = i / 20000.0;
    signal.push_back((1 + 0.5 * std::cos(2 * std::numbers::pi * 116 * t)) *
                     std::sin(2 * std::numbers::pi * 3000 * t));
  }
  return {{"signal", signal}, {"sample_rate_hz", 20000}};
}

struct RouteCase {
  std::string route;
  json body;
};

std::vector<RouteCase> StoredRoutes() {
  return {{"equilibrium", json::object()},
          {"force-profile",
           {{"duration_s", 0.05},
            {"defects", {{{"race", "inner"}}}},
            {"include", {"force", "spectrum", "envelope_spectrum", "roller_loads"}}}},
          {"diagnose", DiagnoseBody()},
          {"sweeps",
           {{"base", {{"duration_s", 0.05}, {"defects", {{{"race", "outer"}}}}}},
            {"vary", {{"parameter", "speed_rpm"}, {"values", {600, 900}}}}}},
          {"transient",
           {{"duration_s", 0.02},
            {"run_in_s", 0.005},
            {"sample_rate_hz", 5000},
            {"include", {"signals", "spectra"}}}}};
}

// With any one top-level field removed, every plot and table either builds or refuses with a
// 404 (a table of that field is no longer offered) or a 409; nothing else escapes.
TEST(StoredResults, EveryPlotAndTableOfEveryRouteSurvivesAnyMissingField) {
  for (const RouteCase& c : StoredRoutes()) {
    const json full = RunRoute(c.route, c.body);
    const std::vector<std::string> plots = PlotNames(c.route, full);
    const std::vector<std::string> tables = DataNames(c.route, full);
    for (const auto& name : plots) EXPECT_NO_THROW(BuildPlot(c.route, full, name)) << name;
    for (const auto& name : tables) EXPECT_NO_THROW(BuildCsv(c.route, full, name)) << name;
    int conflicts = 0;
    for (auto it = full.begin(); it != full.end(); ++it) {
      json partial = full;
      partial.erase(it.key());
      for (const auto& name : plots) {
        try {
          BuildPlot(c.route, partial, name);
        } catch (const ApiError& e) {
          EXPECT_EQ(e.status(), 409) << c.route << " plot " << name << " without " << it.key();
          ++conflicts;
        }
      }
      for (const auto& name : tables) {
        try {
          BuildCsv(c.route, partial, name);
        } catch (const ApiError& e) {
          EXPECT_TRUE(e.status() == 409 || e.status() == 404)
              << c.route << " table " << name << " without " << it.key() << ": " << e.what();
          ++conflicts;
        }
      }
    }
    EXPECT_GT(conflicts, 0) << c.route << ": no field is read by any plot or table?";
  }
}

}  // namespace
}  // namespace srblab::api
