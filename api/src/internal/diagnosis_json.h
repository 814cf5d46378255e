// The diagnose route's result fields from the engine's Diagnosis (engine/diagnosis.h,
// docs/DIAGNOSIS.md), and its two diagnosis plots: the squared envelope spectrum with the found
// family's harmonic cursors and the verdict in its title, and the kurtogram as a heat map.
#pragma once

#include <nlohmann/json.hpp>

#include "internal/result_view.h"
#include "srblab/engine/diagnosis.h"
#include "srblab/render/figure.h"

namespace srblab::api::internal {

// {"verdict", "summary", "faults" (the clear families), "families" (all four), "band_hz",
// "band", "shaft_hz", "prewhitening", "slip_band_percent", "thresholds"}; slips in percent.
nlohmann::json DiagnosisToJson(const engine::Diagnosis& d, double slip_band);

// The SES up to the highest frequency the families were looked for at, with its running-median
// background: {"band_low_hz", "band_high_hz", "resolution_hz", "f_hz", "amplitude",
// "background"}.
nlohmann::json SquaredEnvelopeSpectrumToJson(const engine::Diagnosis& d);

// {"sample_rate_hz", "levels", "kurtosis": [[row 0], [row 1], ...]} (row r has 2^k or 3·2^(k−1)
// bands of f_s / 2 / bands each, from 0 Hz up).
nlohmann::json KurtogramToJson(const engine::Kurtogram& k);

// The envelope spectrum plot: SES, background, the harmonics (and sidebands) of the top fault
// as markers, the verdict in the title.
render::Figure SquaredEnvelopeSpectrumFigure(const ResultView& result);
// The kurtogram: level × frequency heat map of the spectral kurtosis, the demodulation band
// outlined.
render::Figure KurtogramFigure(const ResultView& result);
// Rows of {level, low_hz, high_hz, kurtosis}, one per kurtogram band.
std::string KurtogramCsv(const ResultView& result);

}  // namespace srblab::api::internal
