// One roller with speed effects, docs/MODEL.md §11 (internal/roller_contact.h has the equations).
#include "internal/roller_contact.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace srblab::engine::internal {
namespace {

// Newton iterations of either model: both converge quadratically from their starts (the shared
// model monotonically from below), in under ten steps for any load a roller can carry.
constexpr int kMaxNewtonSteps = 60;
// Backtracking halvings of a step of the separate model before it is taken as converged.
constexpr int kMaxHalvings = 50;
// The shared model stops when a step moves Q by less than this fraction: rounding.
constexpr double kLoadStepTolerance = 1e-15;
// The separate model stops when the net force on the roller is below kBalanceTolerance of its
// loads, or a step moves it by less than kPositionStepTolerance. Rounding sets both: δ = |P| − ρ
// with |P| ≈ 55 mm keeps |P|'s 5e-18 m, ~1e-12 of a µm-sized δ and so of the loads.
constexpr double kBalanceTolerance = 1e-11;
constexpr double kPositionStepTolerance = 1e-16;  // m
// Added to the Hessian's diagonal, relative to its size: far below any contact's stiffness.
constexpr double kRegularisation = 1e-12;
// Sufficient decrease of the energy in the separate model's line search (Armijo's c₁).
constexpr double kArmijo = 1e-4;
// Below this fraction of the energy's scale, its changes are rounding: Newton's steps are taken
// whole.
constexpr double kEnergyRounding = 1e-13;
// The start's wedge angle: bisected to 2^-16 of tan φ0 (2 µrad for 22216-EK; a roller of a
// loaded row turns by ~1e-4 rad, one in its clearance by ~1e-2): a start, which Newton polishes.
constexpr int kWedgeBisections = 16;

double Load(double k, double delta) { return delta > 0 ? k * delta * std::sqrt(delta) : 0.0; }
double LoadRate(double k, double delta) { return delta > 0 ? 1.5 * k * std::sqrt(delta) : 0.0; }

// K = dQ/dδ n nᵀ + (Q/|d|)(I − n nᵀ): the stiffness of a contact force Q(|d| − ρ) n, n = d/|d|.
Eigen::Matrix2d ContactStiffness(double k, double delta, double distance,
                                 const Eigen::Vector2d& n) {
  const Eigen::Matrix2d nn = n * n.transpose();
  return LoadRate(k, delta) * nn + Load(k, delta) / distance * (Eigen::Matrix2d::Identity() - nn);
}

// The shared model's inner load: the root of (Q/k_i)^(2/3) + ((Q + P)/k_o)^(2/3) = δ for δ above
// (P/k_o)^(2/3). The left side is increasing and concave in Q, so Newton from a point below the
// root climbs to it without overshoot; k_tot δ^1.5 − P is such a point (it under-counts the outer
// deflection).
double SolveSharedInnerLoad(double k_inner, double k_outer, double preload, double delta) {
  // Compliances k^(−2/3), and q^(1/3) once per step: two cube roots, no pow.
  const double ci = 1 / std::cbrt(k_inner * k_inner), co = 1 / std::cbrt(k_outer * k_outer);
  const double sum = ci + co, series = 1 / (sum * std::sqrt(sum));
  double q = std::max(series * delta * std::sqrt(delta) - preload, 0.0);
  if (q == 0) q = k_inner * 1e-30;  // the slope is infinite at 0: start just above it
  for (int i = 0; i < kMaxNewtonSteps; ++i) {
    const double root_in = std::cbrt(q), root_out = std::cbrt(q + preload);
    const double gap = ci * root_in * root_in + co * root_out * root_out - delta;
    const double slope = (2.0 / 3.0) * (ci / root_in + co / root_out);
    const double step = -gap / slope;
    q += step;
    if (!(std::abs(step) > kLoadStepTolerance * (q + preload))) break;
  }
  return q;
}

// (q / k)^(2/3), the deflection of a contact of stiffness k under q.
double Deflection(double k, double q) {
  const double root = std::cbrt(q / k);
  return root * root;
}

RollerContactState SolveShared(const SpeedContactLaw& law, double k_inner, double k_outer,
                               const Eigen::Vector2d& centre, double depth_inner,
                               double depth_outer, bool with_stiffness) {
  RollerContactState s;
  const double a = centre.norm();
  const Eigen::Vector2d n = centre / a;
  s.inner_normal = s.outer_normal = n;
  const double delta = a - law.inner_offset - law.outer_offset - depth_inner - depth_outer;
  const double preload = law.centrifugal * std::max(n.x(), 0.0);  // F_c along the line
  s.outer_deflection = Deflection(k_outer, preload);
  if (!(delta > s.outer_deflection)) {  // in its clearance to the inner race
    s.outer_load = preload;
    s.inner_deflection = delta - s.outer_deflection;
    return s;
  }
  s.inner_load = SolveSharedInnerLoad(k_inner, k_outer, preload, delta);
  s.outer_load = s.inner_load + preload;
  s.inner_deflection = Deflection(k_inner, s.inner_load);
  s.outer_deflection = Deflection(k_outer, s.outer_load);
  if (with_stiffness) {
    // Q_i(δ, n_r): dQ_i = (dδ − g_c dn_r) / g_Q with ∇δ = n, ∇n_r = (e_r − n_r n) / A.
    const double ci = 1 / std::cbrt(k_inner * k_inner), co = 1 / std::cbrt(k_outer * k_outer);
    const double g_q = (2.0 / 3.0) * (ci / std::cbrt(s.inner_load) + co / std::cbrt(s.outer_load));
    const double g_c =
        (2.0 / 3.0) * co / std::cbrt(s.outer_load) * (n.x() > 0 ? law.centrifugal : 0.0);
    const Eigen::Vector2d grad_nr = (Eigen::Vector2d::UnitX() - n.x() * n) / a;
    const Eigen::Vector2d grad_q = (n - g_c * grad_nr) / g_q;
    s.ring_stiffness = n * grad_q.transpose() +
                       s.inner_load / a * (Eigen::Matrix2d::Identity() - n * n.transpose());
  }
  return s;
}

// The separate model's contacts at roller centre p.
struct PlaneContacts {
  double outer_distance, inner_distance, outer_delta, inner_delta;
  Eigen::Vector2d outer_normal, inner_normal;
};

PlaneContacts ContactsAt(const SpeedContactLaw& law, const Eigen::Vector2d& centre,
                         const Eigen::Vector2d& p, double depth_inner, double depth_outer) {
  PlaneContacts c;
  c.outer_distance = p.norm();
  c.outer_normal = p / c.outer_distance;
  const Eigen::Vector2d to_inner = centre - p;
  c.inner_distance = to_inner.norm();
  c.inner_normal = to_inner / c.inner_distance;
  c.outer_delta = c.outer_distance - law.outer_offset - depth_outer;
  c.inner_delta = c.inner_distance - law.inner_offset - depth_inner;
  return c;
}

// ∇U = Q_o n_o − Q_i n_i − F_c e_r: minus the net force on the roller.
Eigen::Vector2d EnergyGradient(const SpeedContactLaw& law, double k_inner, double k_outer,
                               const PlaneContacts& c) {
  return Load(k_outer, c.outer_delta) * c.outer_normal -
         Load(k_inner, c.inner_delta) * c.inner_normal - law.centrifugal * Eigen::Vector2d::UnitX();
}

// U relative to the start p0 (the linear term measured from there keeps U's rounding small).
double Energy(const SpeedContactLaw& law, double k_inner, double k_outer, const PlaneContacts& c,
              const Eigen::Vector2d& p, const Eigen::Vector2d& p0) {
  const auto part = [](double k, double delta) {
    return delta > 0 ? 0.4 * k * delta * delta * std::sqrt(delta) : 0.0;
  };
  return part(k_outer, c.outer_delta) + part(k_inner, c.inner_delta) -
         law.centrifugal * (p.x() - p0.x());
}

// The angle θ by which the roller turns about O from the line of centres towards the radial
// plane, from the tangential balance with small angles: F_c sin|α| = θ (Q_i A/(A − p) +
// F_c cos α) with δ_i(θ) = δ_i,line + c θ², c = A p / (2 (A − p)) (the roller at radius p from O,
// I at A). Its left side rises with θ; bisection on (0, tan|α|], where it has turned F_c
// entirely.
double WedgeAngle(const SpeedContactLaw& law, double k_inner, double a, double p,
                  double inner_deflection, double line_angle) {
  const double alpha = std::abs(line_angle);
  if (!(alpha > 0) || !(law.centrifugal > 0)) return 0;
  const double lever = a / (a - p), c = 0.5 * a * p / (a - p);
  const double pull = law.centrifugal * std::sin(alpha), along = law.centrifugal * std::cos(alpha);
  const auto excess = [&](double theta) {
    return theta * (Load(k_inner, inner_deflection + c * theta * theta) * lever + along) - pull;
  };
  double lo = 0, hi = std::tan(alpha);
  for (int i = 0; i < kWedgeBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

RollerContactState SolveSeparate(const SpeedContactLaw& law, double k_inner, double k_outer,
                                 const Eigen::Vector2d& centre, double depth_inner,
                                 double depth_outer, bool with_stiffness) {
  // Start where the shared model puts the roller, turned about O by the wedge angle θ of
  // WedgeAngle: Newton then only polishes.
  const RollerContactState line =
      SolveShared(law, k_inner, k_outer, centre, depth_inner, depth_outer, false);
  const double radius = law.outer_offset + depth_outer + line.outer_deflection;
  const Eigen::Vector2d& n = line.outer_normal;
  const double line_angle = std::atan2(n.y(), n.x());
  const double turn = std::copysign(
      WedgeAngle(law, k_inner, centre.norm(), radius, line.inner_deflection, line_angle),
      -line_angle);
  // n turned by `turn` (to first order: it is a start), at the shared model's radius.
  const Eigen::Vector2d start = radius * (n + turn * Eigen::Vector2d(-n.y(), n.x())).normalized();
  Eigen::Vector2d p = start;
  PlaneContacts c = ContactsAt(law, centre, p, depth_inner, depth_outer);
  Eigen::Vector2d gradient = EnergyGradient(law, k_inner, k_outer, c);
  double energy = Energy(law, k_inner, k_outer, c, p, start);
  const double scale = line.outer_load + law.centrifugal;
  for (int i = 0; i < kMaxNewtonSteps && gradient.norm() > kBalanceTolerance * scale; ++i) {
    Eigen::Matrix2d hessian =
        ContactStiffness(k_outer, c.outer_delta, c.outer_distance, c.outer_normal) +
        ContactStiffness(k_inner, c.inner_delta, c.inner_distance, c.inner_normal);
    // U is convex, so its Hessian is positive semi-definite; a roller touching nothing has none:
    // a small regularisation keeps the step finite.
    hessian.diagonal().array() += kRegularisation * (hessian.norm() + k_outer * 1e-6);
    Eigen::Vector2d step = -hessian.lu().solve(gradient);
    const double predicted = -gradient.dot(step);  // U's first-order decrease, > 0
    // Far from the minimum, backtrack until U falls (Armijo); close to it U's changes drown in
    // rounding and Newton's full step converges quadratically on its own.
    const bool resolvable = predicted > kEnergyRounding * (std::abs(energy) + scale * p.norm());
    for (int h = 0; resolvable && h < kMaxHalvings; ++h, step *= 0.5) {
      const PlaneContacts trial = ContactsAt(law, centre, p + step, depth_inner, depth_outer);
      if (Energy(law, k_inner, k_outer, trial, p + step, start) <=
          energy - kArmijo * predicted * std::pow(0.5, h)) {
        break;
      }
    }
    p += step;
    c = ContactsAt(law, centre, p, depth_inner, depth_outer);
    gradient = EnergyGradient(law, k_inner, k_outer, c);
    energy = Energy(law, k_inner, k_outer, c, p, start);
    if (!(step.norm() > kPositionStepTolerance)) break;
  }
  RollerContactState s;
  s.inner_load = Load(k_inner, c.inner_delta);
  s.outer_load = Load(k_outer, c.outer_delta);
  s.inner_deflection = c.inner_delta;
  s.outer_deflection = c.outer_delta;
  s.inner_normal = c.inner_normal;
  s.outer_normal = c.outer_normal;
  if (with_stiffness && s.inner_load > 0) {
    // The roller re-settles as I moves: ∂(Q_i n_i)/∂I = K_i (K_i + K_o)⁻¹ K_o (springs in series).
    const Eigen::Matrix2d k_i =
        ContactStiffness(k_inner, c.inner_delta, c.inner_distance, c.inner_normal);
    const Eigen::Matrix2d k_o =
        ContactStiffness(k_outer, c.outer_delta, c.outer_distance, c.outer_normal);
    s.ring_stiffness = k_i * (k_i + k_o).lu().solve(k_o);
  }
  return s;
}

}  // namespace

RollerContactState SolveRollerContact(const SpeedContactLaw& law, double k_inner, double k_outer,
                                      double radial, double axial, double depth_inner,
                                      double depth_outer, bool with_stiffness) {
  const Eigen::Vector2d centre(radial, axial);
  return law.separate_angles
             ? SolveSeparate(law, k_inner, k_outer, centre, depth_inner, depth_outer,
                             with_stiffness)
             : SolveShared(law, k_inner, k_outer, centre, depth_inner, depth_outer, with_stiffness);
}

}  // namespace srblab::engine::internal
