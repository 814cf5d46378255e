// ComparePageHtml (run_pages.h).
#include "srblab/api/compare.h"
#include "srblab/web/links.h"
#include "srblab/web/page.h"
#include "srblab/web/run_pages.h"
#include "value_html.h"

namespace srblab::server {

using nlohmann::json;

namespace {

std::string Cell(const json& v, bool signed_value = false) {
  if (v.is_null()) return "<td class=\"missing\">–</td>";
  const double x = v.get<double>();
  return "<td>" + std::string(signed_value && x > 0 ? "+" : "") + HtmlEscape(DisplayNumber(x)) +
         "</td>";
}

std::string SelectorHtml(const std::string& runs, const std::string& spectrum) {
  std::string html =
      "<form class=\"compare\" action=\"/v1/compare\" method=\"get\"><label>run ids "
      "<input type=\"text\" name=\"runs\" size=\"60\"" +
      HtmlAttr("value", runs) +
      " placeholder=\"id1,id2,...\"></label> <label>spectrum <select name=\"spectrum\">"
      "<option value=\"\">first common</option>";
  for (const std::string& kind : api::SpectrumKinds()) {
    html += "<option" + HtmlAttr("value", kind) + (kind == spectrum ? " selected" : "") + ">" +
            HtmlEscape(kind) + "</option>";
  }
  return html +
         "</select></label> <button type=\"submit\">Compare</button></form>\n<p "
         "class=\"note\">Pick "
         "runs in the <a href=\"/v1/runs\">run list</a>, or paste ids: force-profile, sweeps, "
         "transient and diagnose runs (a measured signal beside a simulated one).</p>\n";
}

std::string CurvesHtml(const json& comparison) {
  std::string html =
      "<table class=\"values curves\"><thead><tr><th scope=\"col\">#</th>"
      "<th scope=\"col\">run</th><th scope=\"col\">route</th><th scope=\"col\">"
      "label</th><th scope=\"col\">spectrum</th><th scope=\"col\">unit</th>"
      "<th scope=\"col\">resolution (Hz)</th><th scope=\"col\">largest peak</th>"
      "</tr></thead><tbody>\n";
  int k = 0;
  for (const json& c : comparison["curves"]) {
    const std::string id = c["run"];
    html += "<tr><td>" + std::to_string(++k) + "</td><td><a" + HtmlAttr("href", RunUrl(id)) +
            "><code>" + HtmlEscape(id.substr(0, 8)) + "</code></a></td><td>" +
            HtmlEscape(c.value("route", "")) + "</td><td>" +
            (c["label"].is_string() ? HtmlEscape(c["label"].get<std::string>()) : "") +
            "</td><td>" + HtmlEscape(c.value("name", "")) + "</td><td>" +
            HtmlEscape(c.value("unit", "")) + "</td>" + Cell(c["resolution_hz"]) +
            Cell(c["largest_peak"]) + "</tr>\n";
  }
  return html + "</tbody></table>\n";
}

std::string PeaksHtml(const json& comparison) {
  const std::size_t n = comparison["curves"].size();
  const bool relative = comparison.value("normalized", false);
  std::string html =
      "<table class=\"values differences\"><thead><tr><th scope=\"col\" "
      "rowspan=\"2\">peak</th>";
  for (std::size_t k = 0; k < n; ++k) {
    html += "<th scope=\"colgroup\"" + HtmlAttr("colspan", k == 0 ? "2" : "4") + ">#" +
            std::to_string(k + 1) + (k == 0 ? " (reference)" : "") + "</th>";
  }
  html += "</tr><tr>";
  for (std::size_t k = 0; k < n; ++k) {
    html += std::string("<th scope=\"col\">f (Hz)</th><th scope=\"col\">") +
            (relative ? "relative" : "amplitude") + "</th>";
    if (k > 0) html += "<th scope=\"col\">Δf (Hz)</th><th scope=\"col\">Δ (dB)</th>";
  }
  html += "</tr></thead><tbody>\n";
  for (const json& row : comparison["peaks"]) {
    html += "<tr><th scope=\"row\">" + HtmlEscape(row.value("label", "")) + "</th>";
    for (std::size_t k = 0; k < n; ++k) {
      html += Cell(row["f_hz"][k]) + Cell(row[relative ? "relative" : "amplitude"][k]);
      if (k > 0) html += Cell(row["delta_f_hz"][k], true) + Cell(row["delta_dB"][k], true);
    }
    html += "</tr>\n";
  }
  return html + "</tbody></table>\n";
}

}  // namespace

std::string ComparePageHtml(const json& comparison, const json& error, const std::string& runs,
                            const std::string& spectrum, const std::string& query,
                            const PageContext& page) {
  std::string html = "<h1>Compare runs</h1>\n" + SelectorHtml(runs, spectrum);
  if (error.is_object()) {
    html += "<p class=\"run-error\" role=\"alert\">" + HtmlEscape(error.value("code", "")) + ": " +
            HtmlEscape(error.value("message", "")) + "</p>\n";
  }
  if (comparison.is_object()) {
    const std::string png = "/v1/compare?" + query + "&format=png";
    html += "<p>" + HtmlEscape(comparison.value("spectrum", "")) + " spectra" +
            (comparison.value("normalized", false)
                 ? ", each relative to its largest peak"
                 : " in " + HtmlEscape(comparison.value("unit", json("")).is_string()
                                           ? comparison["unit"].get<std::string>()
                                           : "")) +
            " · <a" + HtmlAttr("href", "/v1/compare?" + query + "&format=json") + ">JSON</a></p>\n";
    for (const json& w : comparison["warnings"]) {
      html += "<p class=\"warning\">" + HtmlEscape(ValueText(w)) + "</p>\n";
    }
    html += "<figure class=\"plot\"><img" + HtmlAttr(page.auth ? "data-src" : "src", png) +
            " alt=\"overlaid spectra\" width=\"1200\" height=\"800\"><figcaption><a "
            "class=\"download\"" +
            HtmlAttr("href", png) +
            " download=\"srblab-compare.png\">srblab-compare.png</a>"
            "</figcaption></figure>\n";
    html += "<h2>Spectra</h2>\n" + CurvesHtml(comparison) +
            "<h2>Labelled peaks</h2>\n<p class=\"note\">Each curve's largest peak of each label; "
            "differences to curve #1.</p>\n" +
            PeaksHtml(comparison);
    html +=
        "<h2>Copy as curl</h2>\n<pre id=\"curl-line\">" +
        HtmlEscape(std::string("curl -s") +
                   (page.auth ? " -H \"Authorization: Bearer $SRBLAB_TOKEN\"" : "") + " '" +
                   page.base_url + "/v1/compare?" + query + "'") +
        "</pre>\n<button type=\"button\" class=\"copy\" data-copy=\"curl-line\">Copy</button>\n";
  }
  return PageHtml({.title = "srblab compare", .auth = page.auth, .nav_here = "compare"}, html);
}

}  // namespace srblab::server
