// RunListHtml and KeyParameters (run_pages.h).
#include <algorithm>

#include "srblab/api/compare.h"
#include "srblab/api/service.h"
#include "srblab/web/links.h"
#include "srblab/web/page.h"
#include "srblab/web/run_pages.h"
#include "value_html.h"

namespace srblab::server {

using nlohmann::json;

namespace {

// The leaves of `value` that differ from their defaults. `def` is the default of this node: the
// route's normalized empty request where there is one (defaults filled and completed, e.g. a
// catalog bearing's dimensions), else the schema's own defaults.
void Differences(const json& schema, const json& value, const json* def, const std::string& path,
                 std::vector<std::string>& out) {
  if (!def && schema.contains("default")) def = &schema["default"];
  if (def && *def == value) return;
  if (schema.contains("oneOf")) {
    for (const json& alt : schema["oneOf"]) {
      if (alt.value("type", "") == (value.is_object() ? "object" : "string")) {
        return Differences(alt, value, def && def->type() == value.type() ? def : nullptr, path,
                           out);
      }
    }
    return;
  }
  const std::string type = schema.value("type", "");
  if (type == "object" && value.is_object() && schema.contains("properties")) {
    for (const auto& [k, v] : value.items()) {
      if (!schema["properties"].contains(k) || k == "label" || k == "include") continue;
      const json* child = def && def->is_object() && def->contains(k) ? &(*def)[k] : nullptr;
      Differences(schema["properties"][k], v, child, path.empty() ? k : path + "." + k, out);
    }
    return;
  }
  if (type == "array" && value.is_array() && !IsScalarArray(value) && schema.contains("items")) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      const json* child = def && def->is_array() && i < def->size() ? &(*def)[i] : nullptr;
      Differences(schema["items"], value[i], child, path + "[" + std::to_string(i) + "]", out);
    }
    return;
  }
  out.push_back(PathLabel(path) + " " + ValueText(value));
}

// The normalized empty request of every route that has one (diagnose needs its signal).
const json& NormalizedDefaults(const std::string& route) {
  static const json defaults = [] {
    json out = json::object();
    for (const api::RouteInfo& info : api::ComputeRoutes()) {
      try {
        out[info.name] = api::NormalizeRequest(info.name, json::object());
      } catch (const api::ApiError&) {
        out[info.name] = nullptr;
      }
    }
    return out;
  }();
  static const json none;
  return defaults.contains(route) ? defaults[route] : none;
}

// Fields named at the top of a request first, nested ones after.
std::size_t Depth(const std::string& shown) {
  const std::string path = shown.substr(0, shown.find(' '));
  return static_cast<std::size_t>(std::count(path.begin(), path.end(), '.') +
                                  std::count(path.begin(), path.end(), '['));
}

std::string PagingHtml(int64_t total, int limit, int offset) {
  const auto link = [&](int to, const char* text) {
    return "<a" +
           HtmlAttr("href",
                    "/v1/runs?limit=" + std::to_string(limit) + "&offset=" + std::to_string(to)) +
           ">" + text + "</a>";
  };
  std::string html = "<p class=\"paging\">runs " + std::to_string(total == 0 ? 0 : offset + 1) +
                     " to " + std::to_string(std::min<int64_t>(total, offset + limit)) + " of " +
                     std::to_string(total);
  if (offset > 0) html += " · " + link(std::max(0, offset - limit), "newer");
  if (offset + limit < total) html += " · " + link(offset + limit, "older");
  return html + "</p>\n";
}

std::string SpectrumSelect() {
  std::string html = "<select name=\"spectrum\"><option value=\"\">first common</option>";
  for (const std::string& kind : api::SpectrumKinds()) {
    html += "<option" + HtmlAttr("value", kind) + ">" + HtmlEscape(kind) + "</option>";
  }
  return html + "</select>";
}

}  // namespace

std::vector<std::string> KeyParameters(const std::string& route, const json& request,
                                       std::size_t limit) {
  std::vector<std::string> out;
  try {
    const json& defaults = NormalizedDefaults(route);
    Differences(api::FindRoute(route).request_schema, request,
                defaults.is_object() ? &defaults : nullptr, "", out);
  } catch (const api::ApiError&) {  // a route this build no longer has: no parameters shown
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const std::string& a, const std::string& b) { return Depth(a) < Depth(b); });
  if (out.size() > limit) {
    const std::size_t more = out.size() - limit;
    out.resize(limit);
    out.push_back(std::to_string(more) + " more");
  }
  return out;
}

std::string RunListHtml(const std::vector<RunRow>& runs, int64_t total, int limit, int offset,
                        const PageContext& page) {
  constexpr std::size_t kShownParameters = 4;
  std::string html = "<h1>Runs</h1>\n" + PagingHtml(total, limit, offset);
  html +=
      "<form class=\"compare-runs\" action=\"/v1/compare\" method=\"get\">\n"
      "<table class=\"runs\"><thead><tr><th scope=\"col\">compare</th><th scope=\"col\">run"
      "</th><th scope=\"col\">route</th><th scope=\"col\">label</th><th scope=\"col\">key "
      "parameters</th><th scope=\"col\">status</th><th scope=\"col\">created</th></tr>"
      "</thead><tbody>\n";
  for (const RunRow& run : runs) {
    std::string parameters;
    for (const std::string& p : KeyParameters(run.route, run.request, kShownParameters)) {
      parameters += "<li>" + HtmlEscape(p) + "</li>";
    }
    const std::string& status = run.status;
    const bool live = status == "queued" || status == "running";
    html += "<tr><td><input type=\"checkbox\" name=\"runs\"" + HtmlAttr("value", run.id) +
            HtmlAttr("aria-label", "compare run " + run.id.substr(0, 8)) + "></td><td><a" +
            HtmlAttr("href", RunUrl(run.id)) + "><code>" + HtmlEscape(run.id.substr(0, 8)) +
            "</code></a></td><td>" + HtmlEscape(run.route) + "</td><td class=\"label\">" +
            (run.request.contains("label") ? HtmlEscape(ValueText(run.request["label"])) : "") +
            "</td><td><ul class=\"params\">" + parameters +
            "</ul></td><td><span class=\"status "
            "status-" +
            HtmlEscape(status) + "\">" + HtmlEscape(status) + "</span>" +
            (live ? std::string(" ") + DisplayNumber(100 * run.progress) + " %" : std::string()) +
            "</td><td>" + HtmlEscape(run.created_at) + "</td></tr>\n";
  }
  html +=
      "</tbody></table>\n<p><button type=\"submit\">Compare the selected runs</button> "
      "spectrum " +
      SpectrumSelect() + "</p></form>\n" + PagingHtml(total, limit, offset);
  return PageHtml({.title = "srblab runs", .auth = page.auth, .nav_here = "runs"}, html);
}

}  // namespace srblab::server
