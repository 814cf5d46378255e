#include "srblab/engine/contact.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

// Hamrock & Brewe's curve fits (Brewe & Hamrock 1977, as used by Harris and by the paper).
constexpr double kHbEllipticityCoeff = 1.0339;
constexpr double kHbEllipticityExponent = 0.636;
constexpr double kHbSecondConst = 1.0003;
constexpr double kHbSecondCoeff = 0.5968;
constexpr double kHbFirstConst = 1.5277;
constexpr double kHbFirstCoeff = 0.6023;

// Bracket for the exact ellipticity: κ = 1 is a circle; κ of 1e4 is far beyond any roller contact.
constexpr double kMaxEllipticity = 1e4;
constexpr int kBisectionSteps = 200;

// Harris' curvature-difference function of κ: [(κ²+1)ℰ − 2ℱ] / [(κ²−1)ℰ]; rises from 0 to 1.
double CurvatureDifferenceOfEllipticity(double kappa) {
  const double k2 = kappa * kappa;
  const double e = std::sqrt(1.0 - 1.0 / k2);
  const double first = std::comp_ellint_1(e);
  const double second = std::comp_ellint_2(e);
  return ((k2 + 1.0) * second - 2.0 * first) / ((k2 - 1.0) * second);
}

double SolveEllipticity(double curvature_difference) {
  if (curvature_difference <= 0) return 1.0;
  // Bisection in log κ: the function is monotone and the bracket is wide.
  double lo = 0.0, hi = std::log(kMaxEllipticity);
  for (int i = 0; i < kBisectionSteps && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (CurvatureDifferenceOfEllipticity(std::exp(mid)) < curvature_difference) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return std::exp(0.5 * (lo + hi));
}

}  // namespace

double EffectiveModulus(const Material& a, const Material& b) {
  const double compliance = (1 - a.poisson_ratio * a.poisson_ratio) / a.elastic_modulus +
                            (1 - b.poisson_ratio * b.poisson_ratio) / b.elastic_modulus;
  return 2.0 / compliance;
}

PointContact CalcPointContact(const ContactCurvatures& c, double e_eff, ContactModel model) {
  const double rho_x = c.body_a_x + c.body_b_x;
  const double rho_y = c.body_a_y + c.body_b_y;
  if (!(rho_x > 0) || !(rho_y > 0)) {
    std::ostringstream os;
    os << "(rho_x " << rho_x << ", rho_y " << rho_y << ")";
    RefuseParameter("curvatures", os.str(), "relative curvatures must be positive, in 1/m");
  }
  PointContact p;
  p.radius_x = 1.0 / rho_x;
  p.radius_y = 1.0 / rho_y;
  p.curvature_sum = rho_x + rho_y;
  if (model == ContactModel::kHamrockBrewe) {
    // α is the radius ratio of the flatter to the more curved direction, ≥ 1.
    const double alpha = std::max(rho_x, rho_y) / std::min(rho_x, rho_y);
    p.ellipticity = kHbEllipticityCoeff * std::pow(alpha, kHbEllipticityExponent);
    p.elliptic_second = kHbSecondConst + kHbSecondCoeff / alpha;
    p.elliptic_first = kHbFirstConst + kHbFirstCoeff * std::log(alpha);
  } else {
    const double f_rho = std::abs(rho_x - rho_y) / p.curvature_sum;
    p.ellipticity = SolveEllipticity(f_rho);
    const double e = std::sqrt(std::max(0.0, 1.0 - 1.0 / (p.ellipticity * p.ellipticity)));
    p.elliptic_first = std::comp_ellint_1(e);
    p.elliptic_second = std::comp_ellint_2(e);
  }
  p.stiffness =
      std::numbers::pi * p.ellipticity * e_eff *
      std::sqrt(2.0 * p.elliptic_second / (9.0 * p.curvature_sum * std::pow(p.elliptic_first, 3)));
  return p;
}

ContactEllipse CalcContactEllipse(const PointContact& p, double e_eff, double q) {
  if (q <= 0) return {};
  const double r = 1.0 / p.curvature_sum;
  const double k = p.ellipticity;
  return {.semi_axis_along_roller =
              std::cbrt(6 * k * k * p.elliptic_second * q * r / (std::numbers::pi * e_eff)),
          .semi_axis_rolling =
              std::cbrt(6 * p.elliptic_second * q * r / (std::numbers::pi * k * e_eff))};
}

double CalcMaxContactPressure(const PointContact& p, double e_eff, double q) {
  if (q <= 0) return 0;
  const ContactEllipse e = CalcContactEllipse(p, e_eff, q);
  return 3 * q / (2 * std::numbers::pi * e.semi_axis_along_roller * e.semi_axis_rolling);
}

double CalcTruncationLoad(const PointContact& p, double e_eff, double roller_length) {
  const double half = 0.5 * roller_length;
  const double k = p.ellipticity;
  return half * half * half * std::numbers::pi * e_eff * p.curvature_sum /
         (6 * k * k * p.elliptic_second);
}

double CalcLineContactPressure(const PointContact& p, double e_eff, double q,
                               double roller_length) {
  if (q <= 0) return 0;
  return std::sqrt(q * e_eff / (2 * std::numbers::pi * roller_length * p.radius_x));
}

double CalcRollerContactPressure(const PointContact& p, double e_eff, double q,
                                 double roller_length) {
  const double point = CalcMaxContactPressure(p, e_eff, q);
  if (!(q > CalcTruncationLoad(p, e_eff, roller_length))) return point;
  return std::max(point, CalcLineContactPressure(p, e_eff, q, roller_length));
}

double CalcStaticCapacityLoad(const ContactStiffness& s, double e_eff, double roller_length,
                              double pressure_limit) {
  // Per contact: below the truncation load Q_l the Hertz pressure C Q^(1/3) reaches the limit at
  // Q_1 = Q (p_lim / p(Q))³; beyond Q_l the line contact's pressure must stay within it too, up
  // to Q_line = p_lim² 2π l R_x / E'. The loads allowed are [0, min(Q_1, Q_l)] and
  // (Q_l, min(Q_1, Q_line)].
  auto capacity = [&](const PointContact& p) {
    const double ratio = pressure_limit / CalcMaxContactPressure(p, e_eff, 1.0);
    const double point = ratio * ratio * ratio;
    const double truncation = CalcTruncationLoad(p, e_eff, roller_length);
    if (point <= truncation) return point;
    const double line =
        pressure_limit * pressure_limit * 2 * std::numbers::pi * roller_length * p.radius_x / e_eff;
    return std::max(truncation, std::min(point, line));
  };
  return std::min(capacity(s.inner), capacity(s.outer));
}

double SeriesStiffness(double k1, double k2) {
  return std::pow(std::pow(1.0 / k1, 2.0 / 3.0) + std::pow(1.0 / k2, 2.0 / 3.0), -1.5);
}

ContactCurvatures InnerContactCurvatures(const BearingGeometry& g) {
  const double cos_phi = std::cos(g.contact_angle);
  return {.body_a_x = 2.0 / g.roller_diameter,
          .body_a_y = 1.0 / g.roller_contour_radius,
          .body_b_x = 2.0 * cos_phi / (g.pitch_diameter - g.roller_diameter * cos_phi),
          .body_b_y = -1.0 / g.inner_race_radius};
}

ContactCurvatures OuterContactCurvatures(const BearingGeometry& g) {
  const double cos_phi = std::cos(g.contact_angle);
  return {.body_a_x = 2.0 / g.roller_diameter,
          .body_a_y = 1.0 / g.roller_contour_radius,
          .body_b_x = -2.0 * cos_phi / (g.pitch_diameter + g.roller_diameter * cos_phi),
          .body_b_y = -1.0 / g.outer_race_radius};
}

ContactStiffness CalcContactStiffness(const BearingGeometry& g, ContactModel model) {
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  ContactStiffness s;
  s.inner = CalcPointContact(InnerContactCurvatures(g), e_eff, model);
  s.outer = CalcPointContact(OuterContactCurvatures(g), e_eff, model);
  s.total = SeriesStiffness(s.inner.stiffness, s.outer.stiffness);
  return s;
}

}  // namespace srblab::engine
