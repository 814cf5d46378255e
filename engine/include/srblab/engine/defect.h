// Localized defects of a spherical roller bearing, docs/MODEL.md §5 (the paper's section 3,
// Appendix A, eqs. 9–12).
//
// A defect has a location, a shape and a placement at t = 0:
//   location  the surface that carries it (DefectLocation): the inner race, which turns with the
//             inner ring, φ_D(t) = φ_D0 + inner_ring_angle; the outer race, φ_D(t) = φ_D0 +
//             outer_ring_angle (0 for a stationary outer ring); a rolling element: roller `roller`
//             of its row, whose surface spins past both races (docs/MODEL.md §5, "Rolling element
//             defect").
//   shape     its surface profile h(s), R_D(s), ψ(s) along the arc length s (defect_shape.h).
//   rows, position_angle   the track(s) it lies on and φ_D0, measured from +x counter-clockwise
//             (3π/2 is the bottom of the bearing); on a roller, φ_D0 is the angle on the roller's
//             surface from its outer contact (the point facing the outer race), counter-clockwise
//             seen along +z like β.
// Where the location puts the defect decides which contact of which roller it is under at each
// instant and s there; the contact law is the same for every location and shape: the roller in
// the defect follows its surface (eq. 9), δ = d_r − d − h(s); the defected surface's
// rolling-direction curvature becomes −1/R_D(s) (concave; on a roller, 2/d_r − 1/R_D(s): the
// roller keeps its own curvature), giving the point-contact stiffness of that contact and, in
// series with the healthy other one, k_con,D(s); the force is
// F = k_con,D(s) δ^(3/2) cos ψ(s) (eq. 12) along the roller's usual contact normal. k_con,D and
// cos ψ are tabulated once per defect (CalcDefectGeometry) and interpolated per evaluation.
#pragma once

#include <cstddef>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "srblab/engine/bearing.h"
#include "srblab/engine/contact.h"
#include "srblab/engine/defect_shape.h"

namespace srblab::engine {

// The surface a defect lies on.
enum class DefectLocation {
  kInnerRace,
  kOuterRace,
  kRollingElement,  // one roller of one row (Defect::roller)
};

// Which track(s) the defect lies on; each row of an SRB rolls on its own track (docs/MODEL.md §5).
enum class DefectRows {
  kRow1,  // row index 0 (s_1 = −1), the default
  kRow2,  // row index 1 (s_2 = +1)
  kBoth,
};

struct Defect {
  DefectLocation location = DefectLocation::kOuterRace;
  DefectShape shape;  // default: the paper's ellipse, a = 10 mm, b = 5 mm, 0.05 mm deep
  DefectRows rows = DefectRows::kRow1;
  double position_angle = 1.5 * std::numbers::pi;  // φ_D0 at t = 0, in rad from +x, CCW
  int roller = 0;  // a rolling-element defect's roller i of its row (0: at β_0 at t = 0)
};

// True when the defect lies on row `row` (0-based); inline, as the force evaluation asks it per
// sample.
inline bool DefectOnRow(const Defect& defect, int row) {
  return defect.rows == DefectRows::kBoth || (row == 0) == (defect.rows == DefectRows::kRow1);
}

// The two contacts of every roller; its load passes through both in series (docs/MODEL.md §4).
enum class RollerContact { kInnerRace = 0, kOuterRace = 1 };

// The contact law of one defect at one roller contact, tabulated on a uniform grid
// s_i = i · table_step, i = 0..n−1, over 0 ≤ s ≤ w/2 (every shape is symmetric in s). Values at
// any s come from linear interpolation in |s|, clamped beyond the table.
struct DefectContactLaw {
  RollerContact contact = RollerContact::kOuterRace;  // the contact the defect changes
  double counter_radius = 0;       // radius of the body rolling over the defect (shape's r), in m
  double table_step = 0;           // Δs, in m
  std::vector<double> arc_length;  // s_i, in m
  std::vector<double> depth;       // h(s_i), in m
  std::vector<double> curvature_radius;   // R_D(s_i), in m (∞: healthy curvature kept)
  std::vector<double> contact_stiffness;  // point-contact k of the defected contact, N/m^1.5
  std::vector<double> stiffness;          // k_con,D(s_i), in series with the other contact, N/m^1.5
  std::vector<double> tilt;               // ψ(s_i), in rad
  std::vector<double> cos_tilt;           // cos ψ(s_i)

  double StiffnessAt(double s) const;         // k_con,D, in N/m^1.5 (s in m)
  double ContactStiffnessAt(double s) const;  // the defected contact's own k, in N/m^1.5
  double CosTiltAt(double s) const;           // cos ψ
};

// Derived geometry and the tabulated contact law of one defect on one bearing.
struct DefectGeometry {
  Defect defect;
  double surface_radius = 0;        // rolling radius of the defected surface (R_in, R_out), in m
  double chord_width = 0;           // w: extent along the surface where h > 0, in m
  double angular_width = 0;         // φ_w = w / surface_radius, in rad
  double min_curvature_radius = 0;  // min of R_D(s) over the defect, in m (∞ if not resolved)
  // The defected surface's turn per rad of θ_out − θ_c: R_out / (d_r/2) on a roller (its spin,
  // CalcRollerSpinAngle), 0 on a race.
  double spin_ratio = 0;
  double healthy_stiffness = 0;  // k_tot of the healthy races, in N/m^1.5
  // One law per roller contact the defect can be under: one for a race defect.
  std::vector<DefectContactLaw> contacts;
  // Things the model allows but the caller should know (e.g. wider than the roller spacing).
  std::vector<std::string> warnings;

  // h(s) at contacts[contact], exact (the shape's Depth), in m, for s in m; 0 outside. Inline:
  // the force evaluation asks it per roller in the defect and sample.
  double DepthAt(double s, std::size_t contact = 0) const {
    const double r = contacts[contact].counter_radius;
    return std::visit([s, r](const auto& shape) { return shape.Depth(s, r); }, defect.shape);
  }
};

// Points in each defect table (over half the chord): k_con,D varies slowly with R_D, so linear
// interpolation on 257 points is far below the model's accuracy (tests bound it).
inline constexpr int kDefectTablePoints = 257;

// Checks that a defect is one the model can run on this (valid, see ValidateGeometry) bearing.
// @throws InvalidParameter naming a field of the defect: a location not modelled; a non-finite
//   position_angle; rows on row 2 of a single-row bearing; a rolling element on both rows or
//   with a roller index outside [0, N); the shape's own refusals (non-finite
//   or non-positive sizes, depth beyond b, the continuous-contact condition min R_D > d_r/2 as
//   "min_curvature_radius"); an angular width over π ("angular_width": not localized).
void ValidateDefect(const Defect& defect, const BearingGeometry& geometry);

// Validates, then derives the defect's geometry and tabulates its contact law (docs/MODEL.md §5).
// @throws InvalidParameter as ValidateDefect.
DefectGeometry CalcDefectGeometry(const Defect& defect, const BearingGeometry& geometry,
                                  ContactModel contact_model = ContactModel::kHamrockBrewe);

const char* ToString(DefectLocation location);
const char* ToString(DefectRows rows);

}  // namespace srblab::engine
