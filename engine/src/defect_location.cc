// The table of modelled defect locations (docs/EXTENDING.md, "Adding a defect location": a new
// location is one file defining its DefectLocationModel plus one declaration and one entry here).
#include "internal/defect_location.h"

#include "srblab/engine/errors.h"

namespace srblab::engine::internal {

// Defined in defect_location_race.cc and defect_location_roller.cc.
extern const DefectLocationModel kInnerRaceLocation;
extern const DefectLocationModel kOuterRaceLocation;
extern const DefectLocationModel kRollingElementLocation;

namespace {

const DefectLocationModel* const kLocationModels[] = {&kInnerRaceLocation, &kOuterRaceLocation,
                                                      &kRollingElementLocation};

}  // namespace

const DefectLocationModel& FindDefectLocationModel(DefectLocation location) {
  for (const DefectLocationModel* model : kLocationModels) {
    if (model->location == location) return *model;
  }
  RefuseParameter("location", ToString(location),
                  "is not modelled: a defect lies on the inner race, the outer race or a roller");
}

}  // namespace srblab::engine::internal
