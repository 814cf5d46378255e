// Reference values marked on a result's plot: a published figure's printed values, or a
// measurement's lines, drawn over srblab's own curve so that the agreement shows at a glance
// (the gallery of docs/VALIDATION.md; `srblab run` draws it for an example with a "reference").
#include <cstdio>
#include <string>

#include "internal/schema.h"
#include "srblab/api/service.h"

namespace srblab::api {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxReferencePoints = 64;
constexpr std::size_t kMaxReferenceText = 400;

json ReferenceSchema() {
  const json text = {{"type", "string"}, {"maxLength", kMaxReferenceText}};
  const json point = {
      {"type", "object"},
      {"required", {"figure", "f_hz"}},
      {"properties",
       {{"figure", text},
        {"f_hz", {{"type", "number"}, {"minimum", 0}, {"maximum", 1e6}}},
        {"value",
         {{"type", "number"},
          {"description", "printed amplitude; absent for a line known only by its frequency"}}},
        {"unit", {{"type", "string"}, {"maxLength", 16}, {"default", ""}}},
        {"line", text},
        {"reading", text},
        {"alternative", text},
        {"settled", {{"type", "boolean"}, {"default", false}}},
        {"amplitude", text},
        {"frequency", text}}}};
  return {{"type", "object"},
          {"required", {"plot", "points"}},
          {"properties",
           {{"source", text},
            {"plot", {{"type", "string"}, {"maxLength", 64}}},
            {"panel", {{"type", "integer"}, {"minimum", 0}, {"maximum", 16}, {"default", 0}}},
            {"f_max_hz",
             {{"type", "number"},
              {"minimum", 0},
              {"maximum", 1e6},
              {"exclusiveMinimum", true},
              {"description", "upper end of the frequency axis, e.g. the paper figure's"}}},
            {"points", {{"type", "array"}, {"items", point}, {"maxItems", kMaxReferencePoints}}}}}};
}

// The curve's largest value within 1.5 of its sample spacings of f (a line between two bins
// spreads over both), or NaN where the curve has no sample near f.
double CurveValueNear(const render::Series& curve, double f) {
  if (curve.x.size() < 2) return std::nan("");
  const double reach = 1.5 * (curve.x[1] - curve.x[0]);
  double best = std::nan("");
  for (std::size_t i = 0; i < curve.x.size(); ++i) {
    if (std::abs(curve.x[i] - f) <= reach && !(curve.y[i] <= best)) best = curve.y[i];
  }
  return best;
}

std::string DisplayUnit(const std::string& unit) { return unit == "um" ? "µm" : unit; }

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.5g", value);
  return text;
}

}  // namespace

render::Figure BuildReferencePlot(const std::string& route, const json& result,
                                  const json& reference) {
  const json r = internal::NormalizeWithSchema(ReferenceSchema(), reference, "reference");
  render::Figure figure = BuildPlot(route, result, r["plot"].get<std::string>());
  const std::size_t panel_index = r["panel"].get<std::size_t>();
  if (panel_index >= figure.panels.size()) {
    throw ApiError(400, "out_of_range",
                   "reference.panel: plot " + r["plot"].get<std::string>() + " has " +
                       std::to_string(figure.panels.size()) + " panel(s)",
                   "reference.panel");
  }
  render::Panel& panel = figure.panels[panel_index];
  if (r.contains("f_max_hz")) panel.x.max = r["f_max_hz"].get<double>();
  // The reference labels say both numbers; srblab's own peak labels would crowd them.
  panel.annotations.clear();
  if (!panel.series.empty()) panel.series.front().label = "srblab";
  // Vermillion on the default blue curve: the Okabe-Ito pair with the strongest contrast.
  render::Series printed;
  printed.label = "printed in the paper";
  printed.kind = render::SeriesKind::kScatter;
  printed.color = render::Palette()[1];
  printed.line_width_px = 3;
  for (const json& p : r["points"]) {
    const double f = p["f_hz"].get<double>();
    const std::string figure_name = p["figure"].get<std::string>();
    if (!p.contains("value")) {
      panel.markers.push_back(
          {.x = f, .label = figure_name + ": " + Format(f) + " Hz", .color = render::Palette()[1]});
      continue;
    }
    const double value = p["value"].get<double>();
    const std::string unit = " " + DisplayUnit(p["unit"].get<std::string>());
    printed.x.push_back(f);
    printed.y.push_back(value);
    std::string text = figure_name + " " + Format(value) + unit;
    if (!panel.series.empty()) {
      const double own = CurveValueNear(panel.series.front(), f);
      if (std::isfinite(own)) text += " · srblab " + Format(own) + unit;
    }
    panel.annotations.push_back({.x = f, .y = std::max(value, 0.0), .text = text});
  }
  if (!printed.x.empty()) panel.series.push_back(std::move(printed));
  figure.title += " — with the paper's printed values";
  return figure;
}

}  // namespace srblab::api
