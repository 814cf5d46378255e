// Holds srblab to the paper's printed values (docs/VALIDATION.md): every example that carries a
// "reference" block is run, and each printed value is looked up in srblab's spectrum at its
// printed frequency. Every point, settled or not, must sit on a spectral line within one bin of
// the frequency the paper prints; a settled point's amplitude must also agree with the printed
// one within kSettledTolerance. The rotor cases' BPFI ± f_R lines are checked where the
// kinematics of the figures' 12.8 Hz shaft put them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const fs::path kExamples = fs::path(SRBLAB_SOURCE_DIR) / "examples";

// The agreement a settled reading claims (docs/VALIDATION.md): its deviations are 0.1–1.9 %,
// the competing readings of the same printed value differ by more than 3 %.
constexpr double kSettledTolerance = 0.03;
// A spectral line stands this many times above the median of the bins around it.
constexpr double kLineOverBackground = 3.0;
constexpr int kBackgroundHalfWidthBins = 25;

json Load(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

// The value at a dotted path with indices, "spectra.bearings[0].f_hz".
const json& At(const json& root, const std::string& path) {
  const json* node = &root;
  std::size_t start = 0;
  while (start < path.size()) {
    std::size_t end = path.find('.', start);
    if (end == std::string::npos) end = path.size();
    std::string part = path.substr(start, end - start);
    std::size_t bracket = part.find('[');
    node = &node->at(part.substr(0, bracket));
    while (bracket != std::string::npos) {
      const std::size_t close = part.find(']', bracket);
      node = &node->at(std::stoul(part.substr(bracket + 1, close - bracket - 1)));
      bracket = part.find('[', close);
    }
    start = end + 1;
  }
  return *node;
}

struct Line {
  // From the ratio r of the largest bin's larger neighbour to it: r / (1 + r) bins towards that
  // neighbour, exact for a tone in a rectangular-window spectrum (its bins follow |sinc|).
  double frequency_hz = 0;
  double amplitude = 0;   // the largest bin within one bin of the printed frequency
  double background = 0;  // median of the bins around
};

// The line nearest f_hz of a spectrum (f, a): the largest bin within one bin of it.
Line LineNear(const std::vector<double>& f, const std::vector<double>& a, double f_hz) {
  const double resolution = f[1] - f[0];
  const long centre = std::lround(f_hz / resolution);
  long best = centre;
  for (long k = centre - 1; k <= centre + 1; ++k) {
    if (k > 0 && k + 1 < static_cast<long>(a.size()) && a[k] > a[best]) best = k;
  }
  const double left = a[best - 1], mid = a[best], right = a[best + 1];
  const double ratio = mid > 0 ? std::max(left, right) / mid : 0.0;
  const double offset = (right > left ? 1 : -1) * ratio / (1 + ratio);
  std::vector<double> around;
  for (long k = best - kBackgroundHalfWidthBins; k <= best + kBackgroundHalfWidthBins; ++k) {
    if (k > 0 && k < static_cast<long>(a.size()) && std::abs(k - best) > 1) around.push_back(a[k]);
  }
  std::nth_element(around.begin(), around.begin() + around.size() / 2, around.end());
  return {.frequency_hz = (best + offset) * resolution,
          .amplitude = mid,
          .background = around[around.size() / 2]};
}

struct Case {
  std::string name;
  json file;
};

std::vector<Case> ReferenceCases() {
  std::vector<Case> cases;
  for (const auto& e : fs::directory_iterator(kExamples)) {
    if (e.path().extension() != ".json") continue;
    json file = Load(e.path());
    if (file.contains("reference")) cases.push_back({e.path().stem().string(), std::move(file)});
  }
  std::sort(cases.begin(), cases.end(),
            [](const Case& a, const Case& b) { return a.name < b.name; });
  return cases;
}

json RunExample(const json& file) {
  return Compute(file["route"], NormalizeRequest(file["route"], file["request"]));
}

class PaperReference : public ::testing::TestWithParam<Case> {};

TEST_P(PaperReference, PrintedValuesSitOnSrblabsLinesAndSettledOnesAgree) {
  const json& file = GetParam().file;
  const json result = RunExample(file);
  for (const json& p : file["reference"]["points"]) {
    const std::string what = p["figure"].get<std::string>() + " " + p["line"].get<std::string>();
    const auto f = At(result, p["frequency"]).get<std::vector<double>>();
    const auto a = At(result, p["amplitude"]).get<std::vector<double>>();
    const Line line = LineNear(f, a, p["f_hz"].get<double>());
    const double resolution = f[1] - f[0];
    EXPECT_GT(line.amplitude, kLineOverBackground * line.background)
        << what << ": no spectral line near " << p["f_hz"];
    if (p["settled"].get<bool>()) {
      EXPECT_NEAR(line.frequency_hz, p["f_hz"].get<double>(), resolution)
          << what << ": srblab's line is not within one bin of the printed frequency";
      if (p.contains("value")) {
        const double printed = p["value"].get<double>();
        EXPECT_NEAR(line.amplitude / printed - 1, 0, kSettledTolerance)
            << what << ": srblab " << line.amplitude << " against the printed " << printed;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, PaperReference, ::testing::ValuesIn(ReferenceCases()),
                         [](const auto& info) {
                           std::string s = info.param.name;
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

// The figures' shaft speed (Figs. 18 and 19: "Shaft frequency 12.8 Hz") and the paper's
// Appendix B: BPFI = N f_R/2 (1 + d_r cos φ0 / d_p) for 22216-EK (docs/MODEL.md §3).
constexpr double kFiguresShaftHz = 12.8;

TEST(PaperRotor, InnerDefectShowsTheShaftLineAndBpfiSidebandsWhereTheFiguresSpeedPutsThem) {
  const json result = RunExample(Load(kExamples / "paper_rotor_inner.json"));
  const double gamma = 15.544 * std::cos(8.25 * std::numbers::pi / 180) / 132;
  const double bpfi = 21 * kFiguresShaftHz / 2 * (1 + gamma);
  const auto f = At(result, "spectra.bearings[0].f_hz").get<std::vector<double>>();
  const auto a = At(result, "spectra.bearings[0].displacement_y_um").get<std::vector<double>>();
  for (const double line_hz : {kFiguresShaftHz, bpfi - kFiguresShaftHz, bpfi + kFiguresShaftHz}) {
    const Line line = LineNear(f, a, line_hz);
    EXPECT_GT(line.amplitude, kLineOverBackground * line.background) << line_hz << " Hz";
    EXPECT_NEAR(line.frequency_hz, line_hz, f[1] - f[0]) << line_hz << " Hz";
  }
}

}  // namespace
}  // namespace srblab::api
