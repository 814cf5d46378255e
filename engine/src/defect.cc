#include "srblab/engine/defect.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <variant>

#include "internal/defect_location.h"
#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// A localized defect covers less than half its surface (the roller search assumes it).
constexpr double kMaxAngularWidth = std::numbers::pi;

double Interpolate(const std::vector<double>& table, double step, double s) {
  const double x = std::abs(s) / step;
  const int last = static_cast<int>(table.size()) - 1;
  if (!(x < last)) return table[last];
  const int i = static_cast<int>(x);
  const double f = x - i;
  return table[i] + f * (table[i + 1] - table[i]);
}

// The placement of a defect, checked: its location's site and what every location requires.
internal::DefectSite CheckedSite(const Defect& d, const BearingGeometry& g) {
  const internal::DefectSite site = internal::FindDefectLocationModel(d.location).site(d, g);
  RequireParameter(std::isfinite(d.position_angle), "position_angle", d.position_angle,
                   "must be finite, in rad");
  if (g.rows < 2 && d.rows != DefectRows::kRow1) {
    RefuseParameter("rows", ToString(d.rows), "the bearing has a single row");
  }
  for (const internal::DefectContactSite& contact : site.contacts) {
    std::visit([&](const auto& shape) { shape.Validate(contact.counter_radius); }, d.shape);
  }
  const double half_width =
      std::visit([](const auto& shape) { return shape.HalfWidth(); }, d.shape);
  const double angular_width = 2 * half_width / site.surface_radius;
  if (angular_width > kMaxAngularWidth) {
    RefuseParameter("angular_width", angular_width,
                    "exceeds pi rad: not a localized defect (surface radius " +
                        std::to_string(site.surface_radius) + " m)");
  }
  return site;
}

// The contact law of the defect at one contact (docs/MODEL.md §5): per table point, the shape's
// profile and the point-contact stiffness with the defected curvature −1/R_D, in series with the
// healthy other contact.
DefectContactLaw TabulateContactLaw(const Defect& d, const internal::DefectContactSite& site,
                                    double half_chord, const ContactStiffness& healthy,
                                    double e_eff, ContactModel contact_model) {
  const PointContact* const healthy_contact[] = {&healthy.inner, &healthy.outer};
  const int own = static_cast<int>(site.contact);
  const double own_k = healthy_contact[own]->stiffness;
  const double other_k = healthy_contact[1 - own]->stiffness;
  DefectContactLaw law;
  law.contact = site.contact;
  law.counter_radius = site.counter_radius;
  const int n = kDefectTablePoints;
  law.table_step = half_chord / (n - 1);
  for (auto* table : {&law.arc_length, &law.depth, &law.curvature_radius, &law.contact_stiffness,
                      &law.stiffness, &law.tilt, &law.cos_tilt}) {
    table->resize(n);
  }
  for (int i = 0; i < n; ++i) {
    const double s = i * law.table_step;
    const SurfacePoint p = std::visit(
        [&](const auto& shape) { return shape.Profile(s, site.counter_radius); }, d.shape);
    law.arc_length[i] = s;
    law.depth[i] = p.depth;
    law.curvature_radius[i] = p.curvature_radius;
    if (std::isinf(p.curvature_radius)) {
      law.contact_stiffness[i] = own_k;
    } else {
      ContactCurvatures c = site.curvatures;
      c.*site.defected_curvature = site.kept_curvature - 1.0 / p.curvature_radius;
      law.contact_stiffness[i] = CalcPointContact(c, e_eff, contact_model).stiffness;
    }
    law.stiffness[i] = SeriesStiffness(law.contact_stiffness[i], other_k);
    law.tilt[i] = p.tilt;
    law.cos_tilt[i] = std::cos(p.tilt);
  }
  return law;
}

void AddWarnings(const BearingGeometry& g, DefectGeometry* out) {
  const double spacing = 2 * std::numbers::pi / g.rollers_per_row;
  const bool on_race = out->defect.location != DefectLocation::kRollingElement;
  if (on_race && out->angular_width > spacing) {
    std::ostringstream os;
    os.precision(4);
    os << "defect angular width " << out->angular_width * kRadToDeg
       << " deg exceeds the roller spacing " << spacing * kRadToDeg
       << " deg: more than one roller of a row is in it at a time";
    out->warnings.push_back(os.str());
  }
  for (const DefectContactLaw& law : out->contacts) {
    std::vector<std::string> shape_warnings;
    std::visit([&](const auto& shape) { shape.AddWarnings(law.counter_radius, &shape_warnings); },
               out->defect.shape);
    for (const std::string& w : shape_warnings) {
      if (std::find(out->warnings.begin(), out->warnings.end(), w) == out->warnings.end()) {
        out->warnings.push_back(w);
      }
    }
  }
}

}  // namespace

double DefectContactLaw::StiffnessAt(double s) const {
  return Interpolate(stiffness, table_step, s);
}
double DefectContactLaw::ContactStiffnessAt(double s) const {
  return Interpolate(contact_stiffness, table_step, s);
}
double DefectContactLaw::CosTiltAt(double s) const { return Interpolate(cos_tilt, table_step, s); }

void ValidateDefect(const Defect& d, const BearingGeometry& g) { CheckedSite(d, g); }

DefectGeometry CalcDefectGeometry(const Defect& d, const BearingGeometry& g,
                                  ContactModel contact_model) {
  const internal::DefectSite site = CheckedSite(d, g);
  DefectGeometry out;
  out.defect = d;
  out.surface_radius = site.surface_radius;
  out.spin_ratio = site.spin_ratio;
  const double half_chord =
      std::visit([](const auto& shape) { return shape.HalfWidth(); }, d.shape);
  out.chord_width = 2 * half_chord;
  out.angular_width = out.chord_width / out.surface_radius;
  const ContactStiffness healthy = CalcContactStiffness(g, contact_model);
  out.healthy_stiffness = healthy.total;
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  out.min_curvature_radius = std::numeric_limits<double>::infinity();
  for (const internal::DefectContactSite& contact : site.contacts) {
    out.contacts.push_back(
        TabulateContactLaw(d, contact, half_chord, healthy, e_eff, contact_model));
    const std::vector<double>& radii = out.contacts.back().curvature_radius;
    out.min_curvature_radius =
        std::min(out.min_curvature_radius, *std::min_element(radii.begin(), radii.end()));
  }
  AddWarnings(g, &out);
  return out;
}

const char* ToString(DefectLocation location) {
  switch (location) {
    case DefectLocation::kInnerRace:
      return "inner";
    case DefectLocation::kOuterRace:
      return "outer";
    case DefectLocation::kRollingElement:
      return "rolling_element";
  }
  return "unknown";
}

const char* ToString(const DefectShape& shape) {
  return std::visit([](const auto& s) { return s.kName; }, shape);
}

const char* ToString(DefectRows rows) {
  switch (rows) {
    case DefectRows::kRow1:
      return "row1";
    case DefectRows::kRow2:
      return "row2";
    case DefectRows::kBoth:
      return "both";
  }
  return "unknown";
}

}  // namespace srblab::engine
