// RunPageHtml (run_pages.h): one run's page.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "srblab/web/links.h"
#include "srblab/web/page.h"
#include "srblab/web/run_pages.h"
#include "value_html.h"

namespace srblab::server {

using nlohmann::json;

namespace {

// A request whose body would be longer than this is shown as a CSV upload in its curl line
// when its route takes one (a measured signal), not as megabytes of JSON.
constexpr std::size_t kMaxInlineCurlBytes = 16384;

std::string StatusHtml(const json& run) {
  const std::string status = run.value("status", "");
  const std::string url = RunUrl(run.value("id", ""));
  std::string html = "<div class=\"run-status\"" + HtmlAttr("data-status", status);
  const bool live = status == "queued" || status == "running";
  if (live) html += HtmlAttr("data-poll", url);
  html += "><p><span class=\"status status-" + HtmlEscape(status) + "\">" + HtmlEscape(status) +
          "</span>";
  if (live) {
    const double progress = run.value("progress", 0.0);
    html += " <progress max=\"1\"" + HtmlAttr("value", DisplayNumber(progress)) + "></progress> " +
            "<span class=\"percent\">" + DisplayNumber(100 * progress) + " %</span>" +
            " <button type=\"button\" class=\"cancel\"" + HtmlAttr("data-cancel", url) +
            ">Cancel</button>";
  }
  html += "</p>\n<p class=\"times\">created " + HtmlEscape(run.value("created_at", "")) +
          ", updated " + HtmlEscape(run.value("updated_at", "")) +
          (run.value("pinned", false) ? ", pinned" : "") + "</p>\n";
  if (run.contains("error") && run["error"].is_object()) {
    const json& e = run["error"];
    html += "<p class=\"run-error\" role=\"alert\">" + HtmlEscape(e.value("code", "")) + ": " +
            HtmlEscape(e.value("message", "")) + "</p>\n";
  }
  return html + "</div>\n";
}

// The verdict of a diagnosis (result.diagnosis), when the result has one.
std::string DiagnosisHtml(const json& result) {
  if (!result.is_object() || !result.contains("diagnosis") || !result["diagnosis"].is_object()) {
    return "";
  }
  const json& d = result["diagnosis"];
  std::string html =
      "<section class=\"verdict\"><h2>Diagnosis</h2>\n<p class=\"verdict-line\">"
      "<strong" +
      HtmlAttr("data-verdict", d.value("verdict", "")) + ">" + HtmlEscape(d.value("verdict", "")) +
      "</strong>";
  if (d.contains("summary") && d["summary"].is_string()) {
    html += " <span class=\"summary\">" + HtmlEscape(d["summary"].get<std::string>()) + "</span>";
  }
  json rest = d;
  rest.erase("verdict");
  rest.erase("summary");
  return html + "</p>\n" + ResultHtml(rest) + "</section>\n";
}

std::string WarningsHtml(const json& result) {
  if (!result.is_object() || !result.contains("warnings") || !result["warnings"].is_array() ||
      result["warnings"].empty()) {
    return "";
  }
  std::string html = "<ul class=\"warnings\">";
  for (const json& w : result["warnings"]) html += "<li>" + HtmlEscape(ValueText(w)) + "</li>";
  return html + "</ul>\n";
}

std::string PlotsHtml(const json& run, bool auth) {
  if (!run.contains("plots") || run["plots"].empty()) return "";
  const std::string route = run["route"], id = run["id"];
  std::string html = "<section id=\"plots\"><h2>Plots</h2>\n";
  // The route's main plot (the one Accept: image/png answers) first.
  std::vector<std::pair<std::string, std::string>> plots;
  std::string main_plot;
  try {
    main_plot = api::FindRoute(route).main_plot;
  } catch (const api::ApiError&) {  // a route this build no longer has: stored order
  }
  for (const auto& [name, url] : run["plots"].items()) {
    plots.emplace(name == main_plot ? plots.begin() : plots.end(), name, url.get<std::string>());
  }
  for (const auto& [name, url] : plots) {
    const std::string file = FileName(route, id, name, "png");
    // With a token an <img src> cannot send it: the script fetches data-src and shows it.
    html += "<figure class=\"plot\"><img" + HtmlAttr(auth ? "data-src" : "src", url) +
            HtmlAttr("alt", FieldLabel(name) + " plot of run " + id.substr(0, 8)) +
            " width=\"1200\" height=\"800\"><figcaption>" + HtmlEscape(FieldLabel(name)) +
            " <a class=\"download\"" + HtmlAttr("href", url) + HtmlAttr("download", file) + ">" +
            HtmlEscape(file) + "</a></figcaption></figure>\n";
  }
  return html + "</section>\n";
}

std::string DownloadsHtml(const json& run) {
  if (!run.contains("data") || run["data"].empty()) return "";
  const std::string route = run["route"], id = run["id"];
  std::string html = "<section id=\"downloads\"><h2>Tables (CSV)</h2>\n<ul class=\"downloads\">";
  for (const auto& [name, url] : run["data"].items()) {
    const std::string file = FileName(route, id, name, "csv");
    html += "<li><a class=\"download\"" + HtmlAttr("href", url) + HtmlAttr("download", file) + ">" +
            HtmlEscape(file) + "</a></li>";
  }
  return html + "</ul></section>\n";
}

// The request as a query string, every value JSON (the CSV upload's other fields).
std::string QueryOf(const json& request, const std::string& skip) {
  std::multimap<std::string, std::string> params;
  for (const auto& [k, v] : request.items()) {
    if (k != skip) params.emplace(k, v.dump());
  }
  return QueryString(params);
}

std::string CurlHtml(const json& run, const PageContext& page) {
  const std::string route = run["route"];
  const json& request = run["request"];
  const api::RouteInfo& info = api::FindRoute(route);
  const std::string curl =
      std::string("curl -s") + (page.auth ? " -H \"Authorization: Bearer $SRBLAB_TOKEN\"" : "");
  const std::string body = request.dump(-1, ' ', false, json::error_handler_t::replace);
  const bool csv = Accepts(info.accepts, api::MediaType::kCsv);
  std::string line, note;
  if (body.size() > kMaxInlineCurlBytes && csv && request.contains("signal")) {
    line = curl + " " + ShellQuote(page.base_url + info.path + "?" + QueryOf(request, "signal")) +
           " -H 'Content-Type: text/csv' --data-binary @signal.csv";
    note = "<p class=\"note\">signal.csv: the measured signal, one value per line.</p>\n";
  } else {
    line = curl + " " + page.base_url + info.path + " -H 'Content-Type: application/json' -d " +
           ShellQuote(body);
  }
  return "<section id=\"curl\"><h2>Copy as curl</h2>\n<p>The same request from a shell (the "
         "same run id: it is served from the store).</p>\n<pre id=\"curl-line\">" +
         HtmlEscape(line) + "</pre>\n" + note +
         "<button type=\"button\" class=\"copy\" data-copy=\"curl-line\">Copy</button></section>\n";
}

}  // namespace

std::string RunPageHtml(const json& run, const PageContext& page) {
  const std::string id = run.value("id", ""), route = run.value("route", "");
  const json& request = run["request"];
  const bool labelled = request.is_object() && request.contains("label");
  std::string html = "<h1><code>" + HtmlEscape(route) + "</code> run <code>" +
                     HtmlEscape(id.substr(0, 8)) + "</code></h1>\n";
  if (labelled) {
    html += "<p class=\"run-label\">" + HtmlEscape(ValueText(request["label"])) + "</p>\n";
  }
  html += StatusHtml(run);
  html += "<p class=\"actions\"><a class=\"again\"" +
          HtmlAttr("href", "/?from=" + id + "#form-" + route) + ">Run again with changes</a> · <a" +
          HtmlAttr("href", RunUrl(id) + "?format=json") + ">JSON</a> · <a" +
          HtmlAttr("href", "/v1/compare?runs=" + id) +
          ">Compare</a> · <a href=\"/v1/runs\">All runs</a></p>\n";
  if (run.contains("result")) {
    const json& result = run["result"];
    html += DiagnosisHtml(result) + WarningsHtml(result);
    html += "<section id=\"results\"><h2>Key results</h2>\n" + ResultHtml(result) + "</section>\n";
  }
  html += PlotsHtml(run, page.auth) + DownloadsHtml(run);
  html += "<section id=\"request\"><h2>Request</h2>\n" + ParameterTableHtml(request) +
          "</section>\n" + CurlHtml(run, page);
  const std::string title = "srblab " + route + " " + id.substr(0, 8) +
                            (labelled ? ": " + ValueText(request["label"]) : "");
  return PageHtml({.title = title, .auth = page.auth, .nav_here = "runs"}, html);
}

}  // namespace srblab::server
