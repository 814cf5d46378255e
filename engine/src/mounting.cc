// The operating clearance of docs/MODEL.md §9 (mounting.h has the equations).
#include "srblab/engine/mounting.h"

#include <cmath>
#include <string>
#include <utility>

#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

bool IsNonNegativeFinite(double v) { return std::isfinite(v) && v >= 0; }

double MeanDiameter(const BearingGeometry& g) { return 0.5 * (g.bore_diameter + g.outer_diameter); }

// Raceway expansion per unit of interference of a ring of bore `bore` and raceway `raceway` on a
// shaft of bore `shaft_bore` (Lamé, one material).
double ShaftFitFactor(double bore, double raceway, double shaft_bore) {
  const double shaft = shaft_bore / bore, ring = shaft_bore / raceway;
  return (bore / raceway) * (1 - shaft * shaft) / (1 - ring * ring);
}

// Raceway contraction per unit of interference of a ring of raceway `raceway` and outer diameter
// `outer` in a housing of outer diameter `housing` (0: infinite).
double HousingFitFactor(double raceway, double outer, double housing) {
  if (housing == 0) return raceway / outer;
  const double ring = outer / housing, race = raceway / housing;
  return (raceway / outer) * (1 - ring * ring) / (1 - race * race);
}

}  // namespace

double InnerRingRacewayDiameter(const BearingGeometry& g) {
  return MeanDiameter(g) - g.roller_diameter * std::cos(g.contact_angle);
}
double OuterRingRacewayDiameter(const BearingGeometry& g) {
  return MeanDiameter(g) + g.roller_diameter * std::cos(g.contact_angle);
}

bool IsUnmounted(const Mounting& m) {
  return m.shaft_interference == 0 && m.shaft_bore == 0 && m.housing_interference == 0 &&
         m.housing_outer_diameter == 0 && m.sleeve_drive_up == 0 &&
         m.ring_temperature_difference == 0;
}

void ValidateMounting(const Mounting& m, const BearingGeometry& g) {
  const std::pair<const char*, double> non_negative[] = {
      {"shaft_interference", m.shaft_interference},
      {"shaft_bore", m.shaft_bore},
      {"housing_interference", m.housing_interference},
      {"housing_outer_diameter", m.housing_outer_diameter},
      {"sleeve_drive_up", m.sleeve_drive_up}};
  for (const auto& [name, value] : non_negative) {
    if (!IsNonNegativeFinite(value)) RefuseParameter(name, value, "must be finite and >= 0, in m");
  }
  if (!(m.shaft_bore < g.bore_diameter)) {
    RefuseParameter(
        "shaft_bore", m.shaft_bore,
        "must be smaller than the bearing bore " + std::to_string(g.bore_diameter) + " m");
  }
  if (m.housing_outer_diameter != 0 && !(m.housing_outer_diameter > g.outer_diameter)) {
    RefuseParameter("housing_outer_diameter", m.housing_outer_diameter,
                    "must exceed the bearing outer diameter " + std::to_string(g.outer_diameter) +
                        " m (0: a housing much larger than the ring)");
  }
  if (m.shaft_interference > 0 && m.sleeve_drive_up > 0) {
    RefuseParameter("sleeve_drive_up", m.sleeve_drive_up,
                    "a tapered bore is fitted by its drive-up: give either sleeve_drive_up or "
                    "shaft_interference, not both");
  }
  RequireParameter(std::isfinite(m.ring_temperature_difference) &&
                       std::abs(m.ring_temperature_difference) <= kMaxRingTemperatureDifference,
                   "ring_temperature_difference", m.ring_temperature_difference,
                   "must be finite and within +-" +
                       std::to_string(static_cast<int>(kMaxRingTemperatureDifference)) + " K");
  const bool needs_sections =
      m.shaft_interference > 0 || m.housing_interference > 0 || m.ring_temperature_difference != 0;
  const double inner = InnerRingRacewayDiameter(g), outer = OuterRingRacewayDiameter(g);
  if (needs_sections && !(g.bore_diameter < inner && outer < g.outer_diameter)) {
    RefuseParameter("bore_diameter", g.bore_diameter,
                    "and the outer diameter leave no ring section: the raceways (d + D)/2 -+ "
                    "d_r cos(phi0) = " +
                        std::to_string(inner) + ", " + std::to_string(outer) +
                        " m must lie between them");
  }
}

double CalcMinimumClearance(const BearingGeometry& g, const ContactStiffness& s) {
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const double capacity = CalcStaticCapacityLoad(s, e_eff, g.roller_length);
  return -2 * std::pow(capacity / s.total, 2.0 / 3.0);
}

OperatingClearance CalcOperatingClearance(const BearingGeometry& g, const Mounting& m,
                                          const ContactStiffness& s) {
  OperatingClearance c;
  c.nominal = g.diametral_clearance;
  c.minimum = CalcMinimumClearance(g, s);
  if (IsUnmounted(m)) {
    c.operating = c.nominal;
    return c;
  }
  const double inner = InnerRingRacewayDiameter(g), outer = OuterRingRacewayDiameter(g);
  c.shaft_fit = m.shaft_interference * ShaftFitFactor(g.bore_diameter, inner, m.shaft_bore);
  c.housing_fit =
      m.housing_interference * HousingFitFactor(outer, g.outer_diameter, m.housing_outer_diameter);
  c.drive_up = kClearanceReductionPerDriveUp * m.sleeve_drive_up;
  c.thermal = g.ring_material.thermal_expansion * m.ring_temperature_difference * inner;
  c.operating = c.nominal - c.shaft_fit - c.housing_fit - c.drive_up - c.thermal;
  return c;
}

}  // namespace srblab::engine
