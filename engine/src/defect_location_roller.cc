// A defect on one roller (docs/MODEL.md §5, "Rolling element defect"): it travels with its roller
// (β of roller `roller` of its row) and spins with it. On the roller's surface, measured like β
// from the point facing the outer race, its centre is at χ(t) = φ_D0 + spin angle; the outer
// contact sits at 0 and the inner contact at π, so the defect is under the outer contact at
// s = (d_r/2) · wrap(0 − χ) and under the inner one at s = (d_r/2) · wrap(π − χ): once each per
// spin revolution, at 2 × BSF. The roller keeps its own rolling curvature in the defect (the
// defect's 1/R_D is taken from it), and what rolls over the defect is the contact's healthy
// relative radius R_x = 1/(ρ_Ax + ρ_Bx): continuous contact asks R_D > R_x at each race.
#include <cmath>
#include <numbers>
#include <string>

#include "internal/defect_location.h"
#include "srblab/engine/errors.h"

namespace srblab::engine::internal {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// The index of each contact's law in the site (and so in DefectGeometry::contacts).
constexpr int kInnerLaw = 0;
constexpr int kOuterLaw = 1;

DefectContactSite RollerContactSite(RollerContact contact, const ContactCurvatures& curvatures,
                                    double roller_curvature) {
  return {.contact = contact,
          .counter_radius = 1.0 / (curvatures.body_a_x + curvatures.body_b_x),
          .curvatures = curvatures,
          .defected_curvature = &ContactCurvatures::body_a_x,
          .kept_curvature = roller_curvature};
}

DefectSite RollerSite(const Defect& defect, const BearingGeometry& g) {
  if (defect.rows == DefectRows::kBoth) {
    RefuseParameter("rows", ToString(defect.rows), "a roller belongs to one row: give row 1 or 2");
  }
  if (defect.roller < 0 || defect.roller >= g.rollers_per_row) {
    RefuseParameter("roller", defect.roller,
                    "must lie in [0, " + std::to_string(g.rollers_per_row - 1) +
                        "]: roller i of the row, 0 at beta_0 at t = 0");
  }
  const double roller_curvature = 2.0 / g.roller_diameter;
  return {.surface_radius = 0.5 * g.roller_diameter,
          .contacts = {RollerContactSite(RollerContact::kInnerRace, InnerContactCurvatures(g),
                                         roller_curvature),
                       RollerContactSite(RollerContact::kOuterRace, OuterContactCurvatures(g),
                                         roller_curvature)},
          .spin_ratio = OuterRollingRadius(g) / (0.5 * g.roller_diameter)};
}

// x − 2π round(x / 2π), in (−π, π]: floor, not trigonometry, on the hot path.
double Wrap(double x) { return x - kTwoPi * std::floor(x / kTwoPi + 0.5); }

int FindRollerHits(const DefectGeometry& dg, const RowPose& row, DefectHit* hits) {
  // The spin angle (CalcRollerSpinAngle) from the pose, with the ratio of its site.
  const double spin = dg.spin_ratio * (row.pose.outer_ring_angle - row.pose.cage_angle);
  const double chi = dg.defect.position_angle + spin;
  const double half_width = 0.5 * dg.angular_width;
  const int roller = row.row * row.rollers_per_row + dg.defect.roller;
  int count = 0;
  const double outer = Wrap(-chi);
  if (std::abs(outer) < half_width) {
    hits[count++] = {
        .roller = roller, .contact_law = kOuterLaw, .arc_length = dg.surface_radius * outer};
  }
  const double inner = Wrap(std::numbers::pi - chi);
  if (std::abs(inner) < half_width) {
    hits[count++] = {
        .roller = roller, .contact_law = kInnerLaw, .arc_length = dg.surface_radius * inner};
  }
  return count;
}

}  // namespace

// Declared next to the table in defect_location.cc.
extern const DefectLocationModel kRollingElementLocation;

const DefectLocationModel kRollingElementLocation = {
    .location = DefectLocation::kRollingElement, .site = RollerSite, .find_hits = FindRollerHits};

}  // namespace srblab::engine::internal
