// Bearing geometry of a double-row spherical roller bearing (SRB), docs/MODEL.md §1.
//
// The parameter set is that of Ghalamchi, Sopanen and Mikkola (Shock and Vibration 2016, Table 1);
// the default is their SKF 22216-EK. All quantities are SI (m, rad, Pa). Derived quantities
// (γ, the race rolling radii) are free functions so that a BearingGeometry stays a plain value.
#pragma once

#include <numbers>
#include <string>
#include <vector>

namespace srblab::engine {

// Material constants of one body (roller or ring).
struct Material {
  double elastic_modulus = 206e9;    // E, in Pa (bearing steel; paper Table 1)
  double poisson_ratio = 0.3;        // ν, dimensionless
  double density = 7850;             // ρ, in kg/m³ (bearing steel; the roller mass of §11)
  double thermal_expansion = 12e-6;  // α, in 1/K (bearing steel; the ring temperatures of §9)
};

// SKF publishes no roller length; the estimate l = kRollerLengthPerWidth · B puts two rows of
// rollers, a guide ring and the rings' shoulders into the width (docs/MODEL.md §1).
inline constexpr double kRollerLengthPerWidth = 0.4;

struct BearingGeometry {
  std::string name = "22216-EK";
  double contact_angle = 8.25 * std::numbers::pi / 180;  // φ0 free contact angle, in rad
  double roller_diameter = 15.544e-3;                    // d_r, in m
  double inner_race_radius = 63.2e-3;       // r_in = r_By^in, axial-plane curvature, in m
  double outer_race_radius = 63.2e-3;       // r_out = r_By^out, in m
  double roller_contour_radius = 61.49e-3;  // r_r = r_Ay, in m
  double width = 33e-3;                     // B, in m
  // l, the length of one roller along its axis, in m: the estimate kRollerLengthPerWidth · B
  // (no catalogue gives it). Bounds the contact ellipse (docs/MODEL.md §10).
  double roller_length = kRollerLengthPerWidth * 33e-3;
  // c_d, in m; negative: a preload (docs/MODEL.md §9 bounds it).
  double diametral_clearance = 41e-6;
  double pitch_diameter = 132e-3;  // d_p, in m
  int rows = 2;                    // n_z
  int rollers_per_row = 21;        // N
  double bore_diameter = 80e-3;    // d, in m (SKF catalogue; the fits of §9)
  double outer_diameter = 140e-3;  // D, in m (SKF catalogue)
  Material roller_material;
  Material ring_material;
};

// Most rollers per row the engine evaluates (its per-roller arrays live on the stack).
inline constexpr int kMaxRollersPerRow = 128;

// The paper's bearing, SKF 22216-EK (Table 1).
BearingGeometry Bearing22216EK();

// Built-in catalog of named bearings; at least the paper's 22216-EK.
const std::vector<BearingGeometry>& BearingCatalog();

// Looks a bearing up by name; @throws InvalidParameter("name", ...) for one not in the catalog.
const BearingGeometry& FindCatalogBearing(const std::string& name);

// Checks that the geometry describes a bearing the model can run.
// @throws InvalidParameter (errors.h) naming the offending parameter and its value.
void ValidateGeometry(const BearingGeometry& g);

// γ = d_r cos φ0 / d_p.
double Gamma(const BearingGeometry& g);
// Race rolling radii at the contact, R_in = (d_p − d_r cos φ0)/2, R_out = (d_p + d_r cos φ0)/2, in
// m.
double InnerRollingRadius(const BearingGeometry& g);
double OuterRollingRadius(const BearingGeometry& g);
// A0 = r_out + r_in − d_r − c_d/2 (eq. 2): distance between the raceway curvature centres, in m.
double CurvatureCentreDistance(const BearingGeometry& g);
// Mass of one roller, in kg: a symmetric barrel of diameter d_r, length l and contour radius r_r,
//   m = ρ π ∫ ρ(y)² dy over |y| ≤ l/2,  ρ(y) = d_r/2 − (r_r − sqrt(r_r² − y²))   (§11).
double RollerMass(const BearingGeometry& g);

}  // namespace srblab::engine
