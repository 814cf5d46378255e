#include "srblab/engine/bearing.h"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

// Largest free contact angle accepted: beyond it the bearing is an axial (thrust) design.
constexpr double kMaxContactAngle = std::numbers::pi / 4;

bool IsPositiveFinite(double value) { return std::isfinite(value) && value > 0; }

void ValidateMaterial(const std::string& prefix, const Material& m) {
  if (!IsPositiveFinite(m.elastic_modulus)) {
    RefuseParameter(prefix + ".elastic_modulus", m.elastic_modulus,
                    "must be a positive finite modulus in Pa");
  }
  if (!std::isfinite(m.poisson_ratio) || m.poisson_ratio < 0 || m.poisson_ratio >= 0.5) {
    RefuseParameter(prefix + ".poisson_ratio", m.poisson_ratio, "must lie in [0, 0.5)");
  }
  RequireParameter(IsPositiveFinite(m.density), prefix + ".density", m.density,
                   "must be a positive finite density in kg/m^3");
  RequireParameter(std::isfinite(m.thermal_expansion) && m.thermal_expansion >= 0,
                   prefix + ".thermal_expansion", m.thermal_expansion,
                   "must be finite and >= 0, in 1/K");
}

// The barrel roller's profile radius at y from its middle, d_r/2 − (r_r − sqrt(r_r² − y²)).
double RollerProfileRadius(const BearingGeometry& g, double y) {
  const double r = g.roller_contour_radius;
  return 0.5 * g.roller_diameter - (r - std::sqrt(r * r - y * y));
}

// The roller must end before its contour arc does, with a positive end diameter.
void ValidateRollerLength(const BearingGeometry& g) {
  const double half = 0.5 * g.roller_length;
  if (!(half < g.roller_contour_radius) || !(RollerProfileRadius(g, half) > 0)) {
    RefuseParameter("roller_length", g.roller_length,
                    "is too long for the roller contour radius " +
                        std::to_string(g.roller_contour_radius) +
                        " m: the barrel's end diameter must stay positive");
  }
}

// The lengths that must be positive, with their names.
void ValidateLengths(const BearingGeometry& g) {
  const std::pair<const char*, double> lengths[] = {
      {"roller_diameter", g.roller_diameter},
      {"inner_race_radius", g.inner_race_radius},
      {"outer_race_radius", g.outer_race_radius},
      {"roller_contour_radius", g.roller_contour_radius},
      {"width", g.width},
      {"roller_length", g.roller_length},
      {"pitch_diameter", g.pitch_diameter},
      {"bore_diameter", g.bore_diameter},
      {"outer_diameter", g.outer_diameter}};
  for (const auto& [name, value] : lengths) {
    if (!IsPositiveFinite(value))
      RefuseParameter(name, value, "must be a positive finite length in m");
  }
}

}  // namespace

BearingGeometry Bearing22216EK() { return BearingGeometry{}; }

const std::vector<BearingGeometry>& BearingCatalog() {
  static const std::vector<BearingGeometry> catalog = {Bearing22216EK()};
  return catalog;
}

const BearingGeometry& FindCatalogBearing(const std::string& name) {
  for (const auto& b : BearingCatalog()) {
    if (b.name == name) return b;
  }
  std::string known;
  for (const auto& b : BearingCatalog()) known += (known.empty() ? "" : ", ") + b.name;
  RefuseParameter("name", "'" + name + "'", "is not in the bearing catalog (" + known + ")");
}

void ValidateGeometry(const BearingGeometry& g) {
  if (!std::isfinite(g.contact_angle) || g.contact_angle < 0 ||
      g.contact_angle >= kMaxContactAngle) {
    RefuseParameter("contact_angle", g.contact_angle, "must lie in [0, pi/4) rad");
  }
  ValidateLengths(g);
  // A negative clearance is a preload; its physical bound (the static capacity at zero load)
  // needs the contact model and is checked with the setup (ValidateBearingSetup, §9).
  if (!std::isfinite(g.diametral_clearance)) {
    RefuseParameter("diametral_clearance", g.diametral_clearance, "must be finite, in m");
  }
  if (!(std::abs(g.diametral_clearance) < g.roller_diameter)) {
    RefuseParameter("diametral_clearance", g.diametral_clearance,
                    "must be smaller in magnitude than the roller diameter " +
                        std::to_string(g.roller_diameter) + " m");
  }
  if (!(g.bore_diameter < g.outer_diameter)) {
    RefuseParameter(
        "bore_diameter", g.bore_diameter,
        "must be smaller than the outer diameter " + std::to_string(g.outer_diameter) + " m");
  }
  if (g.pitch_diameter <= g.roller_diameter) {
    RefuseParameter("pitch_diameter", g.pitch_diameter,
                    "must exceed the roller diameter " + std::to_string(g.roller_diameter) + " m");
  }
  if (g.rows < 1 || g.rows > 2) RefuseParameter("rows", g.rows, "must be 1 or 2");
  if (g.rollers_per_row < 1 || g.rollers_per_row > kMaxRollersPerRow) {
    RefuseParameter("rollers_per_row", g.rollers_per_row,
                    "must lie in [1, " + std::to_string(kMaxRollersPerRow) + "]");
  }
  // Rollers must fit side by side on the pitch circle.
  const double spacing = std::numbers::pi * g.pitch_diameter / g.rollers_per_row;
  if (g.roller_diameter > spacing) {
    RefuseParameter("rollers_per_row", g.rollers_per_row,
                    "rollers do not fit on the pitch circle (spacing " + std::to_string(spacing) +
                        " m < roller diameter)");
  }
  // A conforming contact needs the race to be flatter than the roller contour in the axial plane,
  // otherwise the axial relative curvature ρ_Ay + ρ_By is not positive (docs/MODEL.md §2).
  const std::pair<const char*, double> races[] = {{"inner_race_radius", g.inner_race_radius},
                                                  {"outer_race_radius", g.outer_race_radius}};
  for (const auto& [name, radius] : races) {
    if (radius <= g.roller_contour_radius) {
      RefuseParameter(name, radius,
                      "must exceed the roller contour radius " +
                          std::to_string(g.roller_contour_radius) + " m");
    }
  }
  if (CurvatureCentreDistance(g) <= 0) {
    RefuseParameter(
        "inner_race_radius", g.inner_race_radius,
        "gives a non-positive curvature centre distance A0 = r_out + r_in - d_r - c_d/2");
  }
  ValidateRollerLength(g);
  ValidateMaterial("roller_material", g.roller_material);
  ValidateMaterial("ring_material", g.ring_material);
}

double Gamma(const BearingGeometry& g) {
  return g.roller_diameter * std::cos(g.contact_angle) / g.pitch_diameter;
}
double InnerRollingRadius(const BearingGeometry& g) {
  return 0.5 * (g.pitch_diameter - g.roller_diameter * std::cos(g.contact_angle));
}
double OuterRollingRadius(const BearingGeometry& g) {
  return 0.5 * (g.pitch_diameter + g.roller_diameter * std::cos(g.contact_angle));
}
double CurvatureCentreDistance(const BearingGeometry& g) {
  return g.outer_race_radius + g.inner_race_radius - g.roller_diameter -
         0.5 * g.diametral_clearance;
}

double RollerMass(const BearingGeometry& g) {
  // ρ(y) = c + sqrt(R² − y²) with c = d_r/2 − R: ∫ρ² dy over [−h, h] in closed form.
  const double r = g.roller_contour_radius, h = 0.5 * g.roller_length;
  const double c = 0.5 * g.roller_diameter - r;
  const double root = std::sqrt(r * r - h * h);
  const double integral =
      2 * h * (c * c + r * r) - 2 * h * h * h / 3 + 2 * c * (h * root + r * r * std::asin(h / r));
  return g.roller_material.density * std::numbers::pi * integral;
}

}  // namespace srblab::engine
