// The operating clearance: preload and the mounting effects that change the clearance,
// docs/MODEL.md §9 (beyond the paper).
//
// The model runs on the operating clearance c_op, the nominal diametral clearance c_d less what
// mounting takes from it:
//   c_op = c_d − Δ_shaft − Δ_housing − Δ_drive-up − Δ_thermal
//   Δ_shaft   = I_s (d / D_i) (1 − (d_s/d)²) / (1 − (d_s/D_i)²)       inner ring on its shaft
//   Δ_housing = I_h (D_o / D) (1 − (D/D_h)²) / (1 − (D_o/D_h)²)       outer ring in its housing
//               (Lamé's thick cylinders of one material: the raceway diameter's change per unit
//               of diametral interference; D_h = ∞ for a housing much larger than the ring)
//   Δ_drive-up = kClearanceReductionPerDriveUp · s                   tapered bore, taper 1:12
//   Δ_thermal = α ΔT D_i                                             inner ring ΔT warmer
// with the ring sections bounded by the bore d, the outer diameter D and the raceways
// D_i = d_m − d_r cos φ0, D_o = d_m + d_r cos φ0 about the mean diameter d_m = (d + D)/2.
// A negative c_op is a preload; it is bounded by c_min, the clearance at which the preload alone
// (zero load: every roller compressed by −c_op/2) brings the peak contact pressure to the ISO 76
// static limit (CalcStaticCapacityLoad, contact.h).
#pragma once

#include "srblab/engine/bearing.h"
#include "srblab/engine/contact.h"

namespace srblab::engine {

// How the bearing is mounted; every field's zero is "no effect".
struct Mounting {
  double shaft_interference = 0;      // I_s, diametral interference of the bore on its seat, in m
  double shaft_bore = 0;              // d_s, bore of a hollow shaft, in m (0: solid)
  double housing_interference = 0;    // I_h, diametral interference of the outer ring, in m
  double housing_outer_diameter = 0;  // D_h, in m (0: a housing much larger than the ring)
  double sleeve_drive_up = 0;         // s, axial drive-up of a 1:12 tapered bore, in m
  double ring_temperature_difference = 0;  // ΔT = T_inner − T_outer, in K
};

// Reduction of the diametral clearance per unit of axial drive-up on a 1:12 taper, from SKF's
// drive-up data for spherical roller bearings with a tapered bore (SKF mounting card "Drive-up
// data for spherical roller bearings and CARB toroidal roller bearings with a tapered bore": for
// bores over 80 up to 100 mm, 0.040–0.050 mm reduction of radial internal clearance for
// 0.66–0.79 mm of drive-up, 0.061–0.063 per mm; the rows from 50 to 500 mm lie within
// 0.056–0.070). SKF's radial internal clearance is the model's diametral c_d. 1/16 = 0.0625.
inline constexpr double kClearanceReductionPerDriveUp = 1.0 / 16;
// Largest temperature difference between the rings accepted, in K: beyond it bearing steel
// loses its hardness and the linear expansion is no longer the question.
inline constexpr double kMaxRingTemperatureDifference = 200;

// The clearance budget of a mounted bearing, every term a diametral clearance in m.
struct OperatingClearance {
  double nominal = 0;      // c_d
  double shaft_fit = 0;    // Δ_shaft, taken from c_d
  double housing_fit = 0;  // Δ_housing
  double drive_up = 0;     // Δ_drive-up
  double thermal = 0;      // Δ_thermal (negative when the inner ring is colder)
  double operating = 0;    // c_op = c_d − the four reductions
  double minimum = 0;      // c_min, the preload bound (< 0)
};

// Raceway diameters of the ring sections the fits deform, D_i and D_o (see above), in m.
double InnerRingRacewayDiameter(const BearingGeometry& g);
double OuterRingRacewayDiameter(const BearingGeometry& g);

// c_min of a (valid) geometry with contact stiffness s (CalcContactStiffness):
// −2 (Q_cap / k_tot)^(2/3), Q_cap the static-capacity roller load.
double CalcMinimumClearance(const BearingGeometry& g, const ContactStiffness& s);

// The clearance budget; does not check it (ValidateMounting, and c_op ≥ c_min in
// ValidateBearingSetup, bearing_force.h).
OperatingClearance CalcOperatingClearance(const BearingGeometry& g, const Mounting& m,
                                          const ContactStiffness& s);

// Checks the mounting on a valid geometry.
// @throws InvalidParameter naming the field: negative or non-finite interferences or drive-up, a
//   shaft bore not within [0, d), a housing not larger than the ring, both a cylindrical shaft fit
//   and a drive-up, a temperature difference beyond kMaxRingTemperatureDifference, ring sections
//   (D_i, D_o) outside the bore and outer diameter when a fit needs them.
void ValidateMounting(const Mounting& m, const BearingGeometry& g);

// True when every field is zero (the bearing runs on its nominal clearance).
bool IsUnmounted(const Mounting& m);

}  // namespace srblab::engine
