// The transient analysis of the rigid rotor, docs/MODEL.md §8 and §6 (the paper's section 5): one
// call from a spec to the response and what each bearing's response is looked at with.
//
// SimulateTransient (rotor.h) gives the bearing points' displacement, velocity, acceleration and
// force; per bearing the analysis adds their means and RMS values, the amplitude spectra of the
// vertical displacement, acceleration and force, the envelope spectrum of the vertical
// acceleration (band of ResolveEnvelopeBand, signal_analysis.h) and the labelled peaks of all
// four, against that bearing's fault frequencies with the inner ring at Ω and the outer ring
// stationary (at its realised cage speed when its cage slips, docs/MODEL.md §12). The orbits are
// the bearing points' displacements (x, y) themselves.
#pragma once

#include <array>
#include <vector>

#include "srblab/engine/rotor.h"
#include "srblab/engine/signal_analysis.h"
#include "srblab/engine/spectrum.h"

namespace srblab::engine {

struct TransientAnalysisSpec {
  TransientSpec transient;
  Window window = Window::kRectangular;
  PeakOptions peaks = {.max_peaks = 12, .min_frequency_hz = 1};
  // Factor on the displacement before its spectrum is taken (1: in m). A spectrum is linear in
  // its signal but not bit for bit: a caller that reports the spectrum in another unit asks for
  // it here, so that its amplitudes are those of the converted signal exactly.
  double displacement_spectrum_scale = 1;
};

struct BearingResponseAnalysis {
  CharacteristicFrequencies frequencies;
  // At the bearing's realised mean cage speed over the record (§12); peaks are named against
  // these. = frequencies without cage slip.
  CharacteristicFrequencies realised_frequencies;
  CageSpeedStatistics cage_speed;  // realised over the record, in rad/s
  OperatingClearance clearance;    // the bearing model's (docs/MODEL.md §9)
  Eigen::Vector3d mean_displacement = Eigen::Vector3d::Zero();  // relative to the housing, in m
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero();         // on the rotor, in N
  Eigen::Vector2d rms_displacement = Eigen::Vector2d::Zero();   // x, y about the mean, in m
  Eigen::Vector2d rms_acceleration = Eigen::Vector2d::Zero();   // x, y, in m/s²
  Spectrum displacement_y;  // in m × displacement_spectrum_scale
  Spectrum acceleration_y;  // in m/s²
  Spectrum force_y;         // in N
  EnvelopeBand envelope_band;
  Spectrum envelope_acceleration_y;  // in m/s²
  std::vector<Peak> displacement_peaks, acceleration_peaks, force_peaks, envelope_peaks;
};

struct TransientAnalysis {
  TransientResult response;
  // Filled when the response is usable (response.summary) and the analysis was not cancelled.
  std::array<BearingResponseAnalysis, 2> bearings;
  bool cancelled = false;  // cancel_requested during the integration or the post-processing
};

// Share of the analysis' progress that the integration takes (post-processing the rest).
inline constexpr double kIntegrationShareOfAnalysis = 0.95;

// Simulates and analyses. options.progress gets the fraction of both; options.cancel_requested is
// polled by the integrator and before each bearing's post-processing.
// @throws InvalidParameter as SimulateTransient.
TransientAnalysis AnalyzeTransient(const TransientAnalysisSpec& spec,
                                   const TransientOptions& options = {});

}  // namespace srblab::engine
