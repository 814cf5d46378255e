// The force-profile analysis, docs/MODEL.md §4–6 (the paper's section 4): one call from a spec
// to everything a force profile is looked at with.
//
//   profile    F(t_i) on the inner ring (CalcForceProfile, force_profile.h)
//   spectra    amplitude spectra of F_x, F_y, F_z (spectrum.h)
//   envelope   the envelope spectrum of F_y in the band of ResolveEnvelopeBand (signal_analysis.h)
//   peaks      the labelled peaks of the F_y spectrum and of its envelope spectrum
//   rollers    the roller loads at t = 0 (for the polar load plot)
// An outer race defect shows BPFO and its harmonics in the F_y spectrum, an inner race defect
// BPFI ± f_R and f_R (docs/MODEL.md §5).
#pragma once

#include <optional>
#include <vector>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/force_profile.h"
#include "srblab/engine/signal_analysis.h"
#include "srblab/engine/spectrum.h"

namespace srblab::engine {

struct ForceProfileAnalysisSpec {
  ForceProfileSpec profile;
  Window window = Window::kRectangular;  // the paper's plain FFT
  PeakOptions peaks;
  // The envelope band; empty: no envelope spectrum (a sweep compares plain spectra only).
  std::optional<EnvelopeBandSpec> envelope = EnvelopeBandSpec{};
};

// Amplitude spectra of the three force components, in N.
struct ForceSpectra {
  Spectrum x, y, z;
};

struct ForceProfileAnalysis {
  ForceProfile profile;  // when profile.cancelled, nothing else is filled
  ForceSpectra spectra;
  std::optional<EnvelopeBand> envelope_band;  // set when the spec asked for an envelope
  Spectrum envelope_spectrum;                 // of F_y, in N
  std::vector<Peak> peaks;                    // of spectra.y
  std::vector<Peak> envelope_peaks;           // of envelope_spectrum
  RollerLoads rollers_at_start;               // at t = 0, at profile.displacement
  // Wall time of the spectra, envelope and peak stages in s: what a caller that times the whole
  // call (the server's Server-Timing header) cannot see from outside. Measured at the stage
  // boundaries only, never inside a loop.
  double spectra_seconds = 0;
};

// Share of the analysis' progress that the force profile takes (the spectra take the rest).
inline constexpr double kProfileShareOfAnalysis = 0.8;

// Runs the whole analysis. progress gets the fraction done and may cancel (then
// profile.cancelled is set and the rest is empty).
// @throws InvalidParameter as CalcForceProfile, and ResolveEnvelopeBand ("envelope").
ForceProfileAnalysis AnalyzeForceProfile(const ForceProfileAnalysisSpec& spec,
                                         const ProgressCallback& progress = {});

}  // namespace srblab::engine
