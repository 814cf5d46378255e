// Mass properties of the rigid rotor and the paper's rotor (docs/MODEL.md §8, Table 4).
#include <cmath>
#include <numbers>
#include <string>

#include "srblab/engine/errors.h"
#include "srblab/engine/rotor.h"

namespace srblab::engine {

Rotor PaperRotor() {
  auto steel = [](double length, double diameter) {
    return RotorSegment{.length = length,
                        .outer_diameter = diameter,
                        .inner_diameter = 0,
                        .density = kSteelDensity};
  };
  // Table 4's stations l1, l2, l3 from the shaft start and l6, l5, l4 from its end (100, 130,
  // 160 mm): the diameter steps at l1 and l3, the bearing centres at l2 (docs/VALIDATION.md).
  return {.segments = {steel(0.100, 0.070), steel(0.060, 0.080), steel(0.280, 0.088),
                       steel(0.060, 0.080), steel(0.100, 0.070)},
          .discs = {}};
}

std::array<double, 2> PaperBearingPositions() {
  // Centres of the second and fourth segments (the Ø80 seats): l2 = 130 mm from either end.
  const Rotor rotor = PaperRotor();
  const auto& s = rotor.segments;
  const double first = s[0].length + 0.5 * s[1].length;
  const double second = s[0].length + s[1].length + s[2].length + 0.5 * s[3].length;
  return {first, second};
}

std::array<RotorBearing, 2> PaperRotorBearings() {
  const std::array<double, 2> positions = PaperBearingPositions();
  std::array<RotorBearing, 2> bearings;
  for (int k = 0; k < 2; ++k) bearings[k].position = positions[k];
  return bearings;
}

namespace {

void ValidateSegment(const RotorSegment& s, std::size_t i) {
  const std::string at = IndexedName("segments", i) + ".";
  RequireParameter(std::isfinite(s.length) && s.length > 0, at + "length", s.length,
                   "must be finite and > 0, in m");
  RequireParameter(std::isfinite(s.outer_diameter) && s.outer_diameter > 0, at + "outer_diameter",
                   s.outer_diameter, "must be finite and > 0, in m");
  RequireParameter(std::isfinite(s.inner_diameter) && s.inner_diameter >= 0 &&
                       s.inner_diameter < s.outer_diameter,
                   at + "inner_diameter", s.inner_diameter,
                   "must be >= 0 and less than outer_diameter, in m");
  RequireParameter(std::isfinite(s.density) && s.density > 0, at + "density", s.density,
                   "must be finite and > 0, in kg/m^3");
}

void ValidateDisc(const RotorDisc& d, std::size_t i, double shaft_length) {
  const std::string at = IndexedName("discs", i) + ".";
  constexpr const char* kNonNegative = "must be finite and >= 0";
  RequireParameter(std::isfinite(d.mass) && d.mass >= 0, at + "mass", d.mass, kNonNegative);
  RequireParameter(std::isfinite(d.transverse_inertia) && d.transverse_inertia >= 0,
                   at + "transverse_inertia", d.transverse_inertia, kNonNegative);
  RequireParameter(std::isfinite(d.polar_inertia) && d.polar_inertia >= 0, at + "polar_inertia",
                   d.polar_inertia, kNonNegative);
  RequireParameter(d.position >= 0 && d.position <= shaft_length, at + "position", d.position,
                   "must lie on the shaft, within [0, total segment length]");
}

}  // namespace

MassProperties CalcMassProperties(const Rotor& rotor) {
  if (rotor.segments.empty()) {
    RefuseParameter("segments", "[]", "the rotor needs at least one segment");
  }
  // First moments about the shaft start, then the parallel-axis shift to the centre of mass.
  double mass = 0, first_moment = 0, second_moment = 0, polar = 0;
  double start = 0;
  for (std::size_t i = 0; i < rotor.segments.size(); ++i) {
    const RotorSegment& s = rotor.segments[i];
    ValidateSegment(s, i);
    const double d2 = s.outer_diameter * s.outer_diameter + s.inner_diameter * s.inner_diameter;
    const double m = s.density * std::numbers::pi *
                     (s.outer_diameter * s.outer_diameter - s.inner_diameter * s.inner_diameter) *
                     s.length / 4;
    const double centre = start + 0.5 * s.length;
    mass += m;
    first_moment += m * centre;
    second_moment += m * (d2 / 16 + s.length * s.length / 12) + m * centre * centre;
    polar += m * d2 / 8;
    start += s.length;
  }
  const double length = start;
  for (std::size_t i = 0; i < rotor.discs.size(); ++i) {
    const RotorDisc& d = rotor.discs[i];
    ValidateDisc(d, i, length);
    mass += d.mass;
    first_moment += d.mass * d.position;
    second_moment += d.transverse_inertia + d.mass * d.position * d.position;
    polar += d.polar_inertia;
  }
  MassProperties p;
  p.length = length;
  p.mass = mass;
  p.centre_of_mass = first_moment / mass;
  p.transverse_inertia = second_moment - mass * p.centre_of_mass * p.centre_of_mass;
  p.polar_inertia = polar;
  return p;
}

}  // namespace srblab::engine
