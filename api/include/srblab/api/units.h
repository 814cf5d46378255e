// The only unit conversions of srblab: API field units (named in every field, e.g. depth_mm)
// to the engine's SI and back. Everything else in api/ calls these.
#pragma once

#include <numbers>

namespace srblab::api::units {

inline constexpr double kMetrePerMillimetre = 1e-3;
inline constexpr double kMetrePerMicrometre = 1e-6;
inline constexpr double kRadianPerDegree = std::numbers::pi / 180;
inline constexpr double kRadPerSecondPerRpm = 2 * std::numbers::pi / 60;
inline constexpr double kRadPerSecondPerHz = 2 * std::numbers::pi;
inline constexpr double kPascalPerGigapascal = 1e9;
inline constexpr double kPascalPerMegapascal = 1e6;
inline constexpr double kDegreesPerTurn = 360;
inline constexpr double kPercentPerFraction = 100;
inline constexpr double kSecondPerMillisecond = 1e-3;
// Factors that whole signals are multiplied by (x_um = x_m · kMicrometrePerMetre). They equal
// 1 / kMetrePerMicrometre and 1 / kMetrePerMillimetre only to rounding: signals have always been
// scaled by multiplication and single values by MToUm's division, and each keeps its arithmetic
// so that stored results stay the same to the last bit.
inline constexpr double kMicrometrePerMetre = 1e6;
inline constexpr double kMillimetrePerMetre = 1e3;

inline constexpr double MmToM(double mm) { return mm * kMetrePerMillimetre; }
inline constexpr double MToMm(double m) { return m / kMetrePerMillimetre; }
inline constexpr double UmToM(double um) { return um * kMetrePerMicrometre; }
inline constexpr double MToUm(double m) { return m / kMetrePerMicrometre; }
inline constexpr double DegToRad(double deg) { return deg * kRadianPerDegree; }
inline constexpr double RadToDeg(double rad) { return rad / kRadianPerDegree; }
inline constexpr double RpmToRadS(double rpm) { return rpm * kRadPerSecondPerRpm; }
inline constexpr double RadSToRpm(double rad_s) { return rad_s / kRadPerSecondPerRpm; }
inline constexpr double RadSToHz(double rad_s) { return rad_s / kRadPerSecondPerHz; }
inline constexpr double GpaToPa(double gpa) { return gpa * kPascalPerGigapascal; }
inline constexpr double PaToGpa(double pa) { return pa / kPascalPerGigapascal; }
inline constexpr double PaToMpa(double pa) { return pa / kPascalPerMegapascal; }
inline constexpr double SToMs(double s) { return s / kSecondPerMillisecond; }
inline constexpr double PercentToFraction(double percent) { return percent / kPercentPerFraction; }
inline constexpr double FractionToPercent(double fraction) {
  return fraction * kPercentPerFraction;
}

}  // namespace srblab::api::units
