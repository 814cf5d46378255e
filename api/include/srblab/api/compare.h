// Comparing the spectra of stored runs: what a user does after a sweep, or to put a measured
// signal (diagnose) beside a simulated one (force-profile, transient). Pure functions of the
// runs' stored results; the server loads the runs and serves the answer as JSON, PNG or HTML
// (GET /v1/compare, docs/API.md "Compare runs").
//
// Each route's results offer spectra of some kinds (SpectrumKinds): a force profile its force
// and envelope spectra, a sweep one force spectrum per value, a transient the displacement,
// acceleration, force and envelope spectra of one bearing, a diagnose run its measured spectrum
// (of the kind its signal_unit names, or of any kind for a unit it does not know) and its
// envelope spectrum. The curves of one kind are overlaid; curves in different units are shown
// relative to each curve's largest peak. The labelled peaks ("BPFO", "2xBPFI") are matched by
// label across the curves and their differences to the first curve tabulated.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "srblab/render/figure.h"

namespace srblab::api {

// A done run as the comparison reads it.
struct ComparedRun {
  std::string id;
  std::string route;
  const nlohmann::json* request = nullptr;  // normalized request (for its label)
  const nlohmann::json* result = nullptr;   // full stored result
};

struct CompareOptions {
  std::string spectrum{};  // "force", "displacement", "acceleration", "envelope"; "" = the first
                           // kind that every run offers
  int bearing = 1;         // transient runs: bearing 1 or 2
  std::optional<bool> normalize{};  // relative amplitudes; default: when the units differ
};

// Limits of one comparison (413 too_many_items beyond).
inline constexpr std::size_t kMaxComparedRuns = 8;
inline constexpr std::size_t kMaxComparedCurves = 60;

// The kinds, in the order a default is chosen.
const std::vector<std::string>& SpectrumKinds();
// True if the results of `route` offer spectra to compare.
bool HasComparableSpectra(const std::string& route);

// {"spectrum", "normalized", "unit", "curves": [...], "peaks": [...], "warnings": [...]}
// (docs/API.md). @throws ApiError 400 (an unknown kind or bearing), 409 (a run that does not
// offer the kind, or none common; a result lacking what the spectrum needs), 413.
nlohmann::json CompareSpectra(const std::vector<ComparedRun>& runs, const CompareOptions& options);
// The overlaid spectra as a figure. Throws as CompareSpectra.
render::Figure CompareFigure(const std::vector<ComparedRun>& runs, const CompareOptions& options);

}  // namespace srblab::api
