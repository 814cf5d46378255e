// POST /v1/datasets (a job): a labelled set of sensor signals (docs/SIGNALS.md, "Labelled
// datasets"), a grid or a seeded random draw over fault type, position, size, depth, speed,
// load, slip, SNR and resonance; its archive (tar of WAV or CSV files and manifest.csv) is made
// in parts that the server keeps in its store and streams in order.
#include "internal/dataset.h"
#include "internal/routes.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

json ComputeDatasets(const json& request, const JobControl& control) {
  const int parts = DatasetPartCount(request);
  for (int p = 0; p < parts; ++p) {
    const std::string part = BuildDatasetPart(request, p, control);
    if (control.store_part) control.store_part(p, part);
    if (control.progress) control.progress(static_cast<double>(p + 1) / parts);
  }
  return DatasetSummary(request);
}

std::string ManifestCsv(const ResultView& result) {
  return DatasetManifestCsv(result["dataset"].json());
}

}  // namespace

RouteImpl MakeDatasetsRoute() {
  RouteImpl r;
  r.info.name = "datasets";
  r.info.path = "/v1/datasets";
  r.info.kind = RouteKind::kJob;
  r.info.summary =
      "Labelled sensor signals (a job): a grid or seeded draw over fault, size, speed, load, "
      "slip, SNR, resonance; one tar archive of WAV/CSV files and manifest.csv";
  r.info.request_schema = DatasetSchema();
  r.info.example_request = {
      {"draw", "grid"},
      {"axes",
       {{"fault", {"none", "outer", "inner"}}, {"snr_db", {0, 10}}, {"speed_rpm", {600, 900}}}}};
  r.complete = CompleteDataset;
  r.compute = ComputeDatasets;
  r.trimmable = {"dataset"};
  r.tables = {{"manifest", ManifestCsv}};
  return r;
}

}  // namespace srblab::api::internal
