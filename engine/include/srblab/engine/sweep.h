// Parameter sweeps of force-profile spectra, docs/MODEL.md §5–6 (the paper's figs. 8, 9, 13, 14
// sweep defect size and depth).
//
// A base ForceProfileSpec is copied once per value with one parameter changed; each case runs the
// force-profile analysis (force_profile_analysis.h, without an envelope), and a peak table
// reports the F_y spectrum's amplitudes at BPFO, BPFI, f_R (and the BPFI ± f_R sidebands) plus the
// labelled peaks.
#pragma once

#include <string>
#include <vector>

#include "srblab/engine/force_profile.h"
#include "srblab/engine/force_profile_analysis.h"
#include "srblab/engine/spectrum.h"

namespace srblab::engine {

enum class SweepParameter {
  kDefectDepth,      // D_d of defects[defect_index] (any shape), in m
  kDefectSemiAxisA,  // a of defects[defect_index] (an ellipse), in m; b unchanged
  kDefectSize,       // a, in m, with b scaled to keep the base b/a (the paper's 10×5, 20×10 …)
  kDefectLength,     // L of defects[defect_index] (a rectangular spall), in m
  kSpeed,            // inner ring speed ω_in, in rad/s
  kLoad,             // magnitude of the applied load, in N, along the base load's direction
  kClearance,        // diametral clearance c_d, in m
};

const char* ToString(SweepParameter parameter);

// One spec per value: base with the parameter set to that value.
// @throws InvalidParameter: "defect_index" out of range for a defect parameter, "parameter" for
//   the wrong defect shape or kLoad without a non-zero base.load, "values[i]" not finite. The
//   values themselves are checked when each case runs (ValidateDefect, ValidateGeometry).
std::vector<ForceProfileSpec> MakeSweepCases(const ForceProfileSpec& base, SweepParameter parameter,
                                             const std::vector<double>& values,
                                             int defect_index = 0);

struct SweepOptions {
  Window window = Window::kRectangular;  // the paper's plain FFT
  PeakOptions peaks;
  bool keep_profiles = false;  // also return each case's force profile
};

struct SweepCaseResult {
  Spectrum spectrum;  // of F_y, in N
  // Amplitudes at the realised frequencies (= the kinematic ones without cage slip, §12).
  double bpfo_amplitude = 0;                 // AmplitudeAt(spectrum, BPFO), in N
  double bpfi_amplitude = 0;                 // at BPFI, in N
  double bpfi_lower_sideband_amplitude = 0;  // at BPFI − f_R, in N
  double bpfi_upper_sideband_amplitude = 0;  // at BPFI + f_R, in N
  double shaft_amplitude = 0;                // at f_R, in N
  std::vector<Peak> peaks;                   // labelled peaks (FindPeaks)
  CharacteristicFrequencies frequencies;
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // e used, in m
  std::vector<std::string> warnings;
  ForceProfile profile;  // only with keep_profiles
};

struct SweepResult {
  std::vector<SweepCaseResult> cases;  // in the order of the input cases
  bool cancelled = false;              // then `cases` holds the finished ones
};

// Runs every case (force-profile analysis, peak table); progress reports the overall fraction.
// @throws InvalidParameter from AnalyzeForceProfile, within "cases[i]".
SweepResult RunSweep(const std::vector<ForceProfileSpec>& cases, const SweepOptions& options = {},
                     const ProgressCallback& progress = {});

}  // namespace srblab::engine
