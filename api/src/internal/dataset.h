// A labelled dataset of sensor signals (docs/SIGNALS.md, "Labelled datasets"): a normalized
// datasets request expands into `count` signal requests, each a pure function of the request
// and its index (a grid point, or a draw from the seed and the index), so any part of the
// archive can be made anywhere, in any order, and comes out the same.
//
// The archive is a POSIX ustar stream cut into parts: part p holds the signals
// [p · kSignalsPerPart, (p + 1) · kSignalsPerPart) as tar entries; the last part holds
// manifest.csv and the end-of-archive blocks. The concatenated parts are the archive.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srblab/api/service.h"

namespace srblab::api::internal {

inline constexpr int kSignalsPerPart = 32;

nlohmann::json DatasetSchema();
// Checks the count and the archive's size bound. @throws ApiError 400 naming the field.
nlohmann::json CompleteDataset(nlohmann::json request);

// One signal's parameters (the manifest row) and its signal request.
struct DatasetItem {
  nlohmann::json parameters;  // {fault, position_deg, length_mm, depth_mm, speed_rpm, ...}
  std::string label;          // the verdict a diagnosis should give: healthy, outer_race, ...
};
int DatasetCount(const nlohmann::json& request);
// Signal `index`'s draw: its parameters (noise_seed included) and label, without normalizing its
// signal request, which is all that the manifest and the label counts need.
DatasetItem DatasetDrawAt(const nlohmann::json& request, int index);
// The normalized POST /v1/signal request that makes the item's signal.
nlohmann::json DatasetSignalRequest(const nlohmann::json& request, const DatasetItem& item);

// Number of parts, the last one being the manifest's.
int DatasetPartCount(const nlohmann::json& request);
// The bytes of part `part`. @throws ApiError 404 for a part out of range, Cancelled.
std::string BuildDatasetPart(const nlohmann::json& request, int part,
                             const JobControl& control = {});
std::string DatasetManifestCsv(const nlohmann::json& request);

// A ustar entry: the 512-byte header of a regular file and its data padded to 512 bytes.
// @throws std::invalid_argument for a name over 100 bytes.
std::string TarEntry(const std::string& name, const std::string& data);
// The end of a tar archive: two zero blocks.
std::string TarEnd();

}  // namespace srblab::api::internal
