#include "srblab/engine/sweep.h"

#include <cmath>
#include <string>
#include <variant>

#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

bool IsDefectParameter(SweepParameter p) {
  return p == SweepParameter::kDefectDepth || p == SweepParameter::kDefectSemiAxisA ||
         p == SweepParameter::kDefectSize || p == SweepParameter::kDefectLength;
}

// Checks that the base can take the parameter (the defect exists and has the dimension).
void CheckSweepable(const ForceProfileSpec& base, SweepParameter parameter, int defect_index) {
  if (IsDefectParameter(parameter)) {
    const int defects = static_cast<int>(base.bearing.defects.size());
    if (defect_index < 0 || defect_index >= defects) {
      RefuseParameter("defect_index", defect_index,
                      "the base bearing has " + std::to_string(defects) + " defect(s)");
    }
    const DefectShape& shape = base.bearing.defects[defect_index].shape;
    const bool needs_ellipse =
        parameter == SweepParameter::kDefectSemiAxisA || parameter == SweepParameter::kDefectSize;
    if (needs_ellipse && !std::holds_alternative<EllipticalConcavity>(shape)) {
      RefuseParameter("parameter", ToString(parameter),
                      IndexedName("defects", defect_index) + " is not an ellipse");
    }
    if (parameter == SweepParameter::kDefectLength &&
        !std::holds_alternative<RectangularSpall>(shape)) {
      RefuseParameter("parameter", ToString(parameter),
                      IndexedName("defects", defect_index) + " is not a rectangular spall");
    }
  }
  if (parameter == SweepParameter::kLoad && !(base.load && base.load->norm() > 0)) {
    RefuseParameter("parameter", ToString(parameter),
                    "needs a non-zero base load (its direction is kept)");
  }
}

// Sets the parameter of a spec that CheckSweepable accepted.
void SetParameter(SweepParameter parameter, int defect_index, double v, ForceProfileSpec* spec) {
  switch (parameter) {
    case SweepParameter::kDefectDepth:
      SetDepth(&spec->bearing.defects[defect_index].shape, v);
      break;
    case SweepParameter::kDefectSemiAxisA:
      std::get<EllipticalConcavity>(spec->bearing.defects[defect_index].shape).semi_axis_a = v;
      break;
    case SweepParameter::kDefectSize: {
      auto& d = std::get<EllipticalConcavity>(spec->bearing.defects[defect_index].shape);
      d.semi_axis_b *= v / d.semi_axis_a;
      d.semi_axis_a = v;
      break;
    }
    case SweepParameter::kDefectLength:
      std::get<RectangularSpall>(spec->bearing.defects[defect_index].shape).length = v;
      break;
    case SweepParameter::kSpeed:
      spec->speeds.inner = v;
      break;
    case SweepParameter::kLoad:
      spec->load = spec->load->normalized() * v;
      break;
    case SweepParameter::kClearance:
      spec->bearing.geometry.diametral_clearance = v;
      break;
  }
}

// The peak table of one analysed case.
SweepCaseResult MakeCaseResult(ForceProfileAnalysis analysis, bool keep_profile) {
  SweepCaseResult r;
  r.spectrum = std::move(analysis.spectra.y);
  // At the realised frequencies: a slipping bearing's BPFO line is where its cage puts it.
  const CharacteristicFrequencies& f = analysis.profile.realised_frequencies;
  r.frequencies = analysis.profile.frequencies;
  r.bpfo_amplitude = AmplitudeAt(r.spectrum, f.bpfo_hz);
  r.bpfi_amplitude = AmplitudeAt(r.spectrum, f.bpfi_hz);
  r.bpfi_lower_sideband_amplitude = AmplitudeAt(r.spectrum, f.bpfi_hz - f.shaft_hz);
  r.bpfi_upper_sideband_amplitude = AmplitudeAt(r.spectrum, f.bpfi_hz + f.shaft_hz);
  r.shaft_amplitude = AmplitudeAt(r.spectrum, f.shaft_hz);
  r.peaks = std::move(analysis.peaks);
  r.displacement = analysis.profile.displacement;
  r.warnings = analysis.profile.warnings;
  if (keep_profile) r.profile = std::move(analysis.profile);
  return r;
}

}  // namespace

const char* ToString(SweepParameter parameter) {
  switch (parameter) {
    case SweepParameter::kDefectDepth:
      return "defect_depth";
    case SweepParameter::kDefectSemiAxisA:
      return "defect_semi_axis_a";
    case SweepParameter::kDefectSize:
      return "defect_size";
    case SweepParameter::kDefectLength:
      return "defect_length";
    case SweepParameter::kSpeed:
      return "speed";
    case SweepParameter::kLoad:
      return "load";
    case SweepParameter::kClearance:
      return "clearance";
  }
  return "unknown";
}

std::vector<ForceProfileSpec> MakeSweepCases(const ForceProfileSpec& base, SweepParameter parameter,
                                             const std::vector<double>& values, int defect_index) {
  CheckSweepable(base, parameter, defect_index);
  std::vector<ForceProfileSpec> cases;
  cases.reserve(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    RequireParameter(std::isfinite(values[i]), IndexedName("values", i), values[i],
                     "must be finite");
    ForceProfileSpec spec = base;
    SetParameter(parameter, defect_index, values[i], &spec);
    cases.push_back(std::move(spec));
  }
  return cases;
}

SweepResult RunSweep(const std::vector<ForceProfileSpec>& cases, const SweepOptions& options,
                     const ProgressCallback& progress) {
  SweepResult result;
  const double n = static_cast<double>(cases.size());
  for (size_t i = 0; i < cases.size(); ++i) {
    ProgressCallback case_progress;
    if (progress) {
      case_progress = [&](double f) { return progress((i + f) / n); };
    }
    const ForceProfileAnalysisSpec spec{
        .profile = cases[i], .window = options.window, .peaks = options.peaks, .envelope = {}};
    ForceProfileAnalysis analysis;
    try {
      analysis = AnalyzeForceProfile(spec, case_progress);
    } catch (const InvalidParameter& e) {
      throw e.Within(IndexedName("cases", i));
    }
    if (analysis.profile.cancelled) {
      result.cancelled = true;
      return result;
    }
    result.cases.push_back(MakeCaseResult(std::move(analysis), options.keep_profiles));
    if (progress && !progress((i + 1) / n)) {
      result.cancelled = i + 1 < cases.size();
      if (result.cancelled) return result;
    }
  }
  return result;
}

}  // namespace srblab::engine
