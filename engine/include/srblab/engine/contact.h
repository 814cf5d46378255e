// Hertzian point-contact stiffness of a roller on its races, docs/MODEL.md §2 (paper eq. 1).
//
// Each roller touches each race in an elliptical contact with F = k δ^(3/2), where
//   k = π κ E' sqrt( 2ℰ / (9 Σρ ℱ³) )
// κ = a/b is the contact ellipticity and ℱ, ℰ the complete elliptic integrals of the first and
// second kind of eccentricity e = sqrt(1 − 1/κ²). Two ways to get κ, ℰ, ℱ are offered:
// the Hamrock–Brewe curve fits this family of models uses, and the exact solution of Hertz's
// ellipticity equation. The inner and outer contacts act in series:
//   k_tot = ( (1/k_in)^(2/3) + (1/k_out)^(2/3) )^(−3/2).
#pragma once

#include "srblab/engine/bearing.h"

namespace srblab::engine {

enum class ContactModel {
  kHamrockBrewe,  // κ = 1.0339 α^0.636, ℰ = 1.0003 + 0.5968/α, ℱ = 1.5277 + 0.6023 ln α
  kExact,  // solve (κ²+1)ℰ(e) − 2ℱ(e) = F_ρ (κ²−1)ℰ(e) with std::comp_ellint_1/2
};

// Principal curvatures of the two bodies at a contact, in 1/m (convex positive, concave negative).
struct ContactCurvatures {
  double body_a_x = 0;  // ρ_Ax (rolling direction)
  double body_a_y = 0;  // ρ_Ay (axial plane)
  double body_b_x = 0;  // ρ_Bx
  double body_b_y = 0;  // ρ_By
};

// One elliptical point contact.
struct PointContact {
  double radius_x = 0;         // R_x = 1/ρx, in m
  double radius_y = 0;         // R_y = 1/ρy, in m
  double curvature_sum = 0;    // Σρ = ρx + ρy, in 1/m
  double ellipticity = 1;      // κ = a/b
  double elliptic_first = 0;   // ℱ, complete elliptic integral of the first kind
  double elliptic_second = 0;  // ℰ, complete elliptic integral of the second kind
  double stiffness = 0;        // k in F = k δ^(3/2), in N/m^1.5
};

struct ContactStiffness {
  PointContact inner;
  PointContact outer;
  double total = 0;  // k_tot of the two contacts in series, in N/m^1.5
};

// Effective modulus E' with 2/E' = (1−ν1²)/E1 + (1−ν2²)/E2, in Pa.
double EffectiveModulus(const Material& a, const Material& b);

// Stiffness of one elliptical point contact with effective modulus e_eff (Pa).
// @throws InvalidParameter("curvatures", ...) if either relative curvature ρx, ρy is not
//   positive.
PointContact CalcPointContact(const ContactCurvatures& c, double e_eff, ContactModel model);

// Semi-axes of the Hertz contact ellipse of a contact carrying load q (N), in m (Harris):
//   a = (6κ²ℰ q R / (π E'))^(1/3) along the roller axis (the axial direction y, where the relative
//   curvature is smaller), b = (6ℰ q R / (π κ E'))^(1/3) along the rolling direction, R = 1/Σρ.
struct ContactEllipse {
  double semi_axis_along_roller = 0;  // a, in m
  double semi_axis_rolling = 0;       // b, in m
};
ContactEllipse CalcContactEllipse(const PointContact& p, double e_eff, double q);

// Peak Hertz pressure p_max = 3Q / (2π a b) of a contact carrying load q (N), in Pa.
double CalcMaxContactPressure(const PointContact& p, double e_eff, double q);

// Static-capacity limit on the peak contact pressure of roller bearings, in Pa
// (ISO 76:2006, 4000 MPa for self-aligning roller bearings).
inline constexpr double kIso76RollerPressureLimit = 4000e6;

// Load (N) at which the ellipse's length 2a reaches the roller length l (m), from a = l/2:
// Q_l = (l/2)³ π E' / (6 κ² ℰ R) (docs/MODEL.md §10).
double CalcTruncationLoad(const PointContact& p, double e_eff, double roller_length);

// Peak pressure of a line contact of length l (Hamrock's rectangular conjunction), in Pa:
// p = sqrt(Q E' / (2π l R_x)), R_x the rolling-direction radius.
double CalcLineContactPressure(const PointContact& p, double e_eff, double q, double roller_length);

// Peak pressure of a roller contact whose ellipse the roller length l may truncate, in Pa: the
// Hertz p_max while 2a ≤ l; beyond, the larger of it and the line contact's over l (§10).
double CalcRollerContactPressure(const PointContact& p, double e_eff, double q,
                                 double roller_length);

// Largest roller load (N) whose peak pressure (CalcRollerContactPressure) stays within
// pressure_limit (Pa) at both contacts of stiffness s.
double CalcStaticCapacityLoad(const ContactStiffness& s, double e_eff, double roller_length,
                              double pressure_limit = kIso76RollerPressureLimit);

// Series stiffness of two Hertz contacts, k = ((1/k1)^(2/3) + (1/k2)^(2/3))^(−3/2), in N/m^1.5.
double SeriesStiffness(double k1, double k2);

// Roller–race curvatures of a bearing (docs/MODEL.md §2).
ContactCurvatures InnerContactCurvatures(const BearingGeometry& g);
ContactCurvatures OuterContactCurvatures(const BearingGeometry& g);

// Inner, outer and total contact stiffness of a bearing.
ContactStiffness CalcContactStiffness(const BearingGeometry& g,
                                      ContactModel model = ContactModel::kHamrockBrewe);

}  // namespace srblab::engine
