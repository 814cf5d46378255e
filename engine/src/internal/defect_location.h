// Defect locations: where a defect lies and which rollers it is under at an instant
// (docs/MODEL.md §5). This is the placement half of a defect; the shape (defect_shape.h) and the
// contact law (CalcDefectGeometry's tables, applied in bearing_force.cc) do not depend on it.
//
// Each modelled location is one DefectLocationModel, defined in its own file and listed once in
// defect_location.cc (docs/EXTENDING.md, "Adding a defect location").
#pragma once

#include <vector>

#include "srblab/engine/bearing.h"
#include "srblab/engine/bearing_force.h"
#include "srblab/engine/contact.h"
#include "srblab/engine/defect.h"

namespace srblab::engine::internal {

// One roller contact a defect at this location can be under.
struct DefectContactSite {
  RollerContact contact;  // the contact whose law the defect changes
  double counter_radius;  // radius of the body rolling over the defect, in m
  // The healthy curvatures of that contact and the one the defect surface replaces by
  // kept_curvature − 1/R_D: ρ_Bx of a race, which the paper's construction replaces by −1/R_D
  // (kept 0); ρ_Ax of a roller, which keeps its own 2/d_r (docs/MODEL.md §5).
  ContactCurvatures curvatures;
  double ContactCurvatures::*defected_curvature;
  double kept_curvature = 0;
};

// Where a defect lies on a bearing.
struct DefectSite {
  double surface_radius;  // rolling radius of the defected surface: s = radius · angle, in m
  std::vector<DefectContactSite> contacts;
  double spin_ratio = 0;  // DefectGeometry::spin_ratio
};

// Roller i of row `row` sits at β = 2πi/N + pose.cage_angle + row_offset (docs/MODEL.md §3).
struct RowPose {
  int row;
  int rollers_per_row;  // N
  double row_offset;    // β_0 + s_j Δ, in rad
  const BearingPose& pose;
};

// A roller contact under the defect: roller j·N + i, its law in DefectGeometry::contacts, and the
// arc length s from the defect's centre (the depth there may still be 0).
struct DefectHit {
  int roller;
  int contact_law;
  double arc_length;
};

// Most hits of one defect in one row: a localized defect (angular width ≤ π) covers at most
// N/2 + 1 roller positions, one contact each.
inline constexpr int kMaxDefectHitsPerRow = kMaxRollersPerRow;

struct DefectLocationModel {
  DefectLocation location;
  // Where `defect` lies on `geometry`. @throws InvalidParameter when this location cannot host it.
  DefectSite (*site)(const Defect& defect, const BearingGeometry& geometry);
  // The roller contacts of one row under the defect at an instant, into hits (at most
  // kMaxDefectHitsPerRow); returns their number. The hot path of every force evaluation with a
  // defect: no allocation, no trigonometry.
  int (*find_hits)(const DefectGeometry& defect, const RowPose& row, DefectHit* hits);
};

// The model of a location. @throws InvalidParameter("location", ...) for one not modelled.
const DefectLocationModel& FindDefectLocationModel(DefectLocation location);

}  // namespace srblab::engine::internal
