// Comparing runs' spectra (srblab/api/compare.h) on real results: two force profiles of one
// outer-race defect at two depths, and a measured signal. The peak differences are checked
// against each run's own peak list, which the force-profile route computes independently of
// the comparison; the dB change is 20 log10 of their ratio.
#include "srblab/api/compare.h"

#include <gtest/gtest.h>

#include <cmath>

#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;

constexpr double kTolerance = 1e-9;  // relative: the same numbers through another path

struct StoredRun {
  std::string id;
  json request, result;
  ComparedRun View() const {
    return {.id = id, .route = route, .request = &request, .result = &result};
  }
  std::string route;
};

StoredRun Computed(const std::string& route, const json& body) {
  StoredRun r;
  r.route = route;
  r.request = NormalizeRequest(route, body);
  r.id = RunId(route, r.request);
  r.result = Compute(route, r.request);
  return r;
}

StoredRun Profile(double depth_mm, const std::string& label = "") {
  json body = {{"duration_s", 0.5},
               {"defects",
                {{{"race", "outer"},
                  {"semi_axis_a_mm", 10},
                  {"semi_axis_b_mm", 5},
                  {"depth_mm", depth_mm}}}}};
  if (!label.empty()) body["label"] = label;
  return Computed("force-profile", body);
}

double PeakAmplitude(const json& peaks, const std::string& label) {
  double best = 0;
  for (const json& p : peaks) {
    if (p["label"] == label) best = std::max(best, p["amplitude_N"].get<double>());
  }
  return best;
}

const json& Row(const json& comparison, const std::string& label) {
  for (const json& row : comparison["peaks"]) {
    if (row["label"] == label) return row;
  }
  static const json none;
  ADD_FAILURE() << "no row " << label;
  return none;
}

TEST(Compare, ForceSpectraOfTwoDepthsTabulateEachRunsOwnPeaks) {
  const StoredRun shallow = Profile(0.02, "shallow"), deep = Profile(0.1);
  const json c = CompareSpectra({shallow.View(), deep.View()}, {});
  EXPECT_EQ(c["spectrum"], "force");  // the first kind both offer
  EXPECT_EQ(c["unit"], "N");
  EXPECT_FALSE(c["normalized"].get<bool>());
  ASSERT_EQ(c["curves"].size(), 2u);
  EXPECT_EQ(c["curves"][0]["label"], "shallow");
  EXPECT_TRUE(c["curves"][1]["label"].is_null());
  const json& bpfo = Row(c, "BPFO");
  const double a0 = PeakAmplitude(shallow.result["peaks"], "BPFO");
  const double a1 = PeakAmplitude(deep.result["peaks"], "BPFO");
  ASSERT_GT(a0, 0);
  ASSERT_GT(a1, a0);  // a deeper defect excites BPFO more (docs/VALIDATION.md)
  EXPECT_NEAR(bpfo["amplitude"][0].get<double>(), a0, kTolerance * a0);
  EXPECT_NEAR(bpfo["amplitude"][1].get<double>(), a1, kTolerance * a1);
  EXPECT_NEAR(bpfo["delta_dB"][1].get<double>(), 20 * std::log10(a1 / a0), 1e-9);
  EXPECT_DOUBLE_EQ(bpfo["delta_dB"][0].get<double>(), 0);
  EXPECT_DOUBLE_EQ(bpfo["delta_f_hz"][1].get<double>(), 0);  // same record length: same bins
  // Rows are ordered by frequency.
  double last = 0;
  for (const json& row : c["peaks"]) {
    double f = INFINITY;
    for (const json& v : row["f_hz"]) {
      if (!v.is_null()) f = std::min(f, v.get<double>());
    }
    EXPECT_GE(f, last);
    last = f;
  }
}

TEST(Compare, AMeasuredSignalBesideASimulationIsShownRelative) {
  const StoredRun simulated = Profile(0.05);
  std::vector<double> signal(4096);
  for (std::size_t i = 0; i < signal.size(); ++i)
    signal[i] = std::sin(0.3 * static_cast<double>(i));
  const StoredRun measured = Computed("diagnose", {{"signal", signal}});
  // m/s^2 is an acceleration: no force spectrum in common, the envelope is.
  const json c = CompareSpectra({simulated.View(), measured.View()}, {});
  EXPECT_EQ(c["spectrum"], "envelope");
  EXPECT_TRUE(c["unit"].is_null());
  EXPECT_TRUE(c["normalized"].get<bool>());
  ASSERT_EQ(c["warnings"].size(), 1u);
  EXPECT_EQ(c["curves"][1]["unit"], "m/s²");
  // Relative amplitudes: each curve's largest peak is 1.
  for (const json& row : c["peaks"]) {
    for (std::size_t k = 0; k < 2; ++k) {
      if (!row["relative"][k].is_null()) {
        EXPECT_LE(row["relative"][k].get<double>(), 1 + 1e-12);
      }
    }
  }
  try {
    CompareSpectra({simulated.View(), measured.View()}, {.spectrum = "force"});
    ADD_FAILURE() << "a force spectrum of an acceleration was compared";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 409);
    EXPECT_EQ(e.code(), "no_such_spectrum");
    EXPECT_EQ(e.field(), "spectrum");
  }
}

TEST(Compare, RefusesWhatCannotBeCompared) {
  const StoredRun equilibrium = Computed("equilibrium", json::object());
  const StoredRun profile = Profile(0.05);
  const auto code = [](const std::vector<ComparedRun>& runs, const CompareOptions& o) {
    try {
      CompareSpectra(runs, o);
    } catch (const ApiError& e) {
      return std::to_string(e.status()) + " " + e.code() + " " + e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(code({equilibrium.View()}, {}), "409 no_such_spectrum runs");
  EXPECT_EQ(code({}, {}), "400 missing_field runs");
  EXPECT_EQ(code({profile.View()}, {.spectrum = "sound"}), "400 not_allowed spectrum");
  EXPECT_EQ(code({profile.View()}, {.bearing = 3}), "400 out_of_range bearing");
  EXPECT_EQ(code(std::vector<ComparedRun>(kMaxComparedRuns + 1, profile.View()), {}),
            "413 too_many_items runs");
}

TEST(Compare, FigureOverlaysOneSeriesPerCurveWithinTheDisplayedBand) {
  const StoredRun a = Profile(0.05), b = Profile(0.1);
  const render::Figure fig = CompareFigure({a.View(), b.View()}, {.spectrum = "envelope"});
  ASSERT_EQ(fig.panels.size(), 1u);
  const render::Panel& panel = fig.panels[0];
  ASSERT_EQ(panel.series.size(), 2u);
  ASSERT_TRUE(panel.x.max.has_value());
  for (const render::Series& s : panel.series) {
    ASSERT_FALSE(s.x.empty());
    EXPECT_LE(s.x.back(), *panel.x.max);
    EXPECT_EQ(s.x.size(), s.y.size());
  }
  EXPECT_FALSE(panel.markers.empty());  // the reference's fault frequencies
}

}  // namespace
}  // namespace srblab::api
