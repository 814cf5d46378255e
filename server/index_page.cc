// BuildIndexHtml (index_page.h).
#include "index_page.h"

#include <cctype>
#include <map>

#include "http_util.h"
#include "pages/forms.h"
#include "pages/page.h"

namespace srblab::server {

using nlohmann::json;

namespace {

const std::map<std::string, std::string> kSectionTitles = {{"compute", "Compute"},
                                                           {"jobs", "Jobs"},
                                                           {"runs", "Runs, plots, data"},
                                                           {"bearings", "Catalog"},
                                                           {"service", "Service"}};

// A URL as one shell word: quoted only if it holds more than letters, digits and ":/._-".
std::string ShellWord(const std::string& url) {
  for (char c : url) {
    if (!std::isalnum(static_cast<unsigned char>(c)) &&
        std::string(":/._-").find(c) == std::string::npos) {
      return ShellQuote(url);
    }
  }
  return url;
}

// How curl should keep a successful answer: PNG to a file named after the plot, CSV under the
// name the server gives (Content-Disposition), anything else on stdout.
std::string OutputArgs(const Route& route, const ExampleValues& examples) {
  const std::string file = route.example_params.contains("name")
                               ? ExampleValue(route.example_params["name"], examples)
                               : route.label;
  for (const auto& [status, response] : route.responses.items()) {
    if (status.empty() || status[0] != '2' || !response.contains("content")) continue;
    const json& content = response["content"];
    if (content.size() == 1 && content.contains("image/png")) return " -o " + file + ".png";
    if (content.size() == 1 && content.contains("text/csv")) return " -O -J";
  }
  return "";
}

// The curl lines of one route's example (a compute route with a plot gets a second, PNG line).
std::string CurlLines(const Route& route, const ExampleValues& examples,
                      const std::string& base_url, bool auth) {
  const std::string curl =
      std::string("curl -s") +
      (auth && route.needs_token ? " -H \"Authorization: Bearer $SRBLAB_TOKEN\"" : "");
  const std::string url = ShellWord(base_url + ExamplePath(route, examples));
  const bool has_body = !route.example_body.is_null();
  std::string method;
  if (route.method == Method::kDelete) method = " -X DELETE";
  // An empty body, with its Content-Length: a POST without one is refused (411 in spirit, 400).
  if (route.method == Method::kPost && !has_body) method = " -X POST -d ''";
  if (!has_body) return curl + method + OutputArgs(route, examples) + " " + url + "\n";
  const std::string body =
      " -H 'Content-Type: application/json' -d " + ShellQuote(route.example_body.dump());
  std::string lines = curl + " " + url + body + "\n";
  if (route.compute && !route.compute->main_plot.empty()) {
    lines += curl + " -o " + route.label + ".png " + url +
             " -H 'Content-Type: application/json' -H 'Accept: image/png' -d " +
             ShellQuote(route.example_body.dump()) + "\n";
  }
  return lines;
}

// One form per compute route, each in a <details> opened when it is the one pre-filled.
std::string FormsHtml(const RouteTable& table, const FormPrefill* prefill) {
  std::string html =
      "<section id=\"forms\"><h2>New run</h2>\n<p>Every field shows its default; a field "
      "left empty takes the API's default. A stored run opens its page, where its plots, tables "
      "and a curl line are.</p>\n";
  if (prefill) {
    html += "<p class=\"prefill\">The <code>" + HtmlEscape(prefill->route) +
            "</code> form is filled with the request of run <a href=\"" +
            HtmlEscape(RunUrl(prefill->run_id)) + "\"><code>" +
            HtmlEscape(prefill->run_id.substr(0, 8)) + "</code></a>.</p>\n";
  }
  for (const Route& route : table.routes) {
    if (!route.compute) continue;
    const bool filled = prefill && prefill->route == route.compute->name;
    html += "<details class=\"route-form\" id=\"form-" + HtmlEscape(route.compute->name) + "\"" +
            (filled ? " open" : "") + "><summary><code>" + HtmlEscape(route.compute->name) +
            "</code> " + HtmlEscape(route.summary) +
            (route.kind == api::RouteKind::kJob ? " (job)" : "") + "</summary>\n" +
            ComputeFormHtml(route, filled ? prefill->request : nlohmann::json()) + "</details>\n";
  }
  return html + "</section>\n";
}

}  // namespace

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string BuildIndexHtml(const RouteTable& table, const ExampleValues& examples,
                           const std::string& base_url, bool auth, const FormPrefill* prefill) {
  std::string html =
      "<h1>srblab</h1>\n"
      "<p>Spherical roller bearing calculator. Every field has a default: <code>{}</code> is the "
      "paper's 22216-EK at 750&nbsp;rpm. Errors are <code>{\"error\": {\"code\", \"message\", "
      "\"field\"}}</code>. Full description: <a href=\"/openapi.json\">/openapi.json</a>; stored "
      "runs: <a href=\"/v1/runs\">/v1/runs</a>.</p>\n" +
      FormsHtml(table, prefill) + "<section id=\"reference\"><h2>Routes</h2>\n";
  std::string section;
  for (const Route& route : table.routes) {
    if (route.tag != section) {
      section = route.tag;
      const auto title = kSectionTitles.find(section);
      html +=
          "<h3>" + HtmlEscape(title == kSectionTitles.end() ? section : title->second) + "</h3>\n";
    }
    html += "<h4><code>" + std::string(MethodName(route.method)) + " " + HtmlEscape(route.pattern) +
            "</code>" + (route.kind == api::RouteKind::kJob ? " (job)" : "") + "</h4>\n<p>" +
            HtmlEscape(route.summary) + "</p>\n<pre>" +
            HtmlEscape(CurlLines(route, examples, base_url, auth)) + "</pre>\n";
  }
  return PageHtml({.title = "srblab", .auth = auth, .nav_here = "new"}, html + "</section>\n");
}

}  // namespace srblab::server
