// Diagnosis of a measured (or simulated) vibration record: is the bearing damaged, where, and how
// sure; docs DIAGNOSIS.md. One call runs the whole pipeline:
//   1. prewhitening (prewhitening.h): each of cepstral, autoregressive and none, or the one the
//      request sets;
//   2. demodulation bands: the user's, or for each prewhitening the fast kurtogram's bands of
//      largest spectral kurtosis (kurtogram.h) among bands wide enough to show the fault
//      families, up to kCandidateBandsPerPrewhitening that do not overlap much;
//   3. for every candidate (prewhitening × band), the squared envelope spectrum (SES);
//   4. the slip-aware fault families in each SES (fault_families.h), every score corrected for
//      the number of candidates tried (Bonferroni), so a score stays a false-alarm probability;
//   5. the verdict from the evidence of all candidates and a one-line summary: a fault only when
//      no other part's family competes with it, else inconclusive naming the suspects;
//   6. with the shaft angle of every sample (order tracking, order_tracking.h): the band's squared
//      envelope resampled to uniform shaft angle, its order spectrum, the same family search in
//      orders, and the verdict from it (docs/SIGNALS.md §2).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "srblab/engine/fault_families.h"
#include "srblab/engine/kinematics.h"
#include "srblab/engine/kurtogram.h"
#include "srblab/engine/prewhitening.h"
#include "srblab/engine/spall_size.h"
#include "srblab/engine/spectrum.h"

namespace srblab::engine {

enum class Verdict { kHealthy, kOuterRace, kInnerRace, kRollingElement, kCage, kInconclusive };

// "healthy", "outer_race", "inner_race", "rolling_element", "cage", "inconclusive" (the fault
// words are those of ToString(FaultType)).
const char* ToString(Verdict verdict);

// The demodulation band must show this many harmonics of the highest family fundamental, plus
// one f_R sideband: the SES of a band B wide holds no line above B, and a comb needs two teeth
// and a spare to be told from a single line.
inline constexpr int kMinHarmonicsInBand = 3;

// Shortest record diagnosed: 2 × 128 samples give a kurtogram of at least level 1 (Antoni's
// 128 samples per band, kurtogram.h).
inline constexpr int kMinDiagnosisSamples = 256;

struct FrequencyBand {
  double low_hz = 0, high_hz = 0;
};

struct DemodulationBand {
  double low_hz = 0, high_hz = 0;
  bool from_kurtogram = false;  // false: the request's band
  double level = 0;             // kurtogram level of the band (from_kurtogram)
  double kurtosis = 0;          // its spectral kurtosis (either way)
  std::string reason;           // why this band, in words
};

// Bands tried per prewhitening when the kurtogram chooses: its best and the next best that
// overlap none chosen by more than kMaxCandidateBandOverlap of the narrower one.
inline constexpr int kCandidateBandsPerPrewhitening = 3;
inline constexpr double kMaxCandidateBandOverlap = 0.5;
// Two different parts' families compete when the weaker's score (−log10 of its false-alarm
// probability) is at least this share of the stronger's: the evidence for the weaker is then
// within a square root of the stronger's probability, too close to name one part.
inline constexpr double kCompetingScoreRatio = 0.5;
// A rolling element or race family whose score reaches this (p ≤ 0.1 after the candidates'
// correction) stands behind FTF lines: they are then its modulation, not a cage fault.
inline constexpr double kSupportingScore = 1.0;

struct DiagnosisSpec {
  std::vector<double> signal;  // the record, in any unit (acceleration in g or m/s², ...)
  double sample_rate = 0;      // Hz
  // The bearing's kinematic frequencies at the record's speed (CalcCharacteristicFrequencies).
  CharacteristicFrequencies frequencies;
  std::optional<FrequencyBand> band;  // demodulation band override; else the kurtogram's
  // The one prewhitening to use; empty: all three are candidates.
  std::optional<Prewhitening> prewhitening;
  double slip_band = 0.03;  // each fundamental is searched within ± this fraction
  // θ(t_i) of the shaft at every sample (rad, increasing), for order tracking; empty: none.
  // `frequencies` are then those of the record's mean speed.
  std::vector<double> shaft_angle;
  // The bearing, for the spall size of a race fault (spall_size.h); empty: not estimated.
  std::optional<BearingGeometry> geometry;
};

// Fewest shaft revolutions an order-tracked record must span.
inline constexpr double kMinOrderRevolutions = 8;

// The diagnosis in orders: every frequency_hz / kinematic_hz / found_hz below is in orders of the
// shaft speed (multiples of f_R per revolution).
struct OrderDiagnosis {
  double samples_per_revolution = 0;
  double revolutions = 0;
  double min_shaft_hz = 0, max_shaft_hz = 0, mean_shaft_hz = 0;  // over the record, in Hz
  CharacteristicFrequencies orders;  // the kinematic orders (shaft_hz = 1)
  Spectrum envelope_spectrum;        // envelope order spectrum; resolution 1 / revolutions
  std::vector<double> background;    // its running median
  std::vector<FaultFamily> families;
  double shaft_order = 0;  // f_R as fitted on it (≈ 1)
  Verdict verdict = Verdict::kInconclusive;
  std::vector<FaultType> suspects;  // inconclusive: the parts in question
  std::string summary;
};

// One candidate analysis of the record: a prewhitening and a band, and what its SES shows.
struct DiagnosisCandidate {
  Prewhitening prewhitening = Prewhitening::kNone;
  int ar_order = 0;
  DemodulationBand band;
  FaultType best_family = FaultType::kOuterRace;  // its family of largest score
  FamilyStatus best_status = FamilyStatus::kUntestable;
  double best_score = 0;  // that family's score, corrected for the candidates tried
  // Every family's score here (corrected), indexed by FaultType.
  std::array<double, 4> family_scores{};
  bool decided = false;  // the candidate whose evidence the verdict and families are
};

struct Diagnosis {
  Verdict verdict = Verdict::kInconclusive;
  // Inconclusive: the parts whose families stand or compete (strongest first); else empty.
  std::vector<FaultType> suspects;
  // Every candidate tried, in the order tried; the families, band, kurtogram and SES below are
  // the deciding one's.
  std::vector<DiagnosisCandidate> candidates;
  std::vector<FaultFamily> families;  // all four, largest score first
  DemodulationBand band;
  Kurtogram kurtogram;             // of the prewhitened record
  Spectrum envelope_spectrum;      // SES of the band (prewhitened: relative units)
  std::vector<double> background;  // its running median, bins 0 .. families' analysed range
  double shaft_hz = 0;             // f_R as fitted on the SES (the nominal one if no line)
  Prewhitening prewhitening = Prewhitening::kNone;
  int ar_order = 0;     // the AR model's order (autoregressive prewhitening)
  std::string summary;  // one line for a person
  // With a shaft angle: the analysis in orders; verdict and summary are then its own.
  std::optional<OrderDiagnosis> orders;
  // With the spec's geometry: the race spall's length from its entry and exit events, or why not.
  std::optional<SpallSizeEstimate> spall_size;

  // The families that stand clear (FamilyStatus::kClear), largest score first; empty unless the
  // verdict is a fault.
  std::vector<FaultFamily> Faults() const;
};

// @throws InvalidParameter (engine/errors.h) naming the field: frequencies not positive, a band
//   outside [0, sample_rate/2] or narrower than 2 bins, a slip_band outside [0, 0.2]; a
//   shaft_angle ("shaft_angle") not of the signal's length, not finite, not increasing or
//   spanning fewer than kMinOrderRevolutions;
//   std::invalid_argument for a signal too short (< kMinDiagnosisSamples) or not finite, or a
//   sample rate not positive.
Diagnosis DiagnoseSignal(const DiagnosisSpec& spec);

// The kinematic frequencies with the found fundamentals of the clear families (and the fitted
// shaft frequency) in place: for PeakOptions::found, so peak labels follow the slipped lines.
CharacteristicFrequencies FoundFrequencies(const Diagnosis& diagnosis,
                                           const CharacteristicFrequencies& kinematic);

// Squared envelope spectrum of [low_hz, high_hz] (the amplitude spectrum, Hann window, of
// |x_a(t)|² of the band-passed analytic signal), resolution f_s / n; unit: the signal's squared.
// @throws std::invalid_argument as CalcEnvelopeSpectrum (spectrum.h).
Spectrum CalcSquaredEnvelopeSpectrum(std::span<const double> signal, double sample_rate,
                                     double low_hz, double high_hz);

}  // namespace srblab::engine
