// IndexPageHtml (index_page.h).
#include "srblab/web/index_page.h"

#include <map>

#include "srblab/web/forms.h"
#include "srblab/web/links.h"
#include "srblab/web/page.h"

namespace srblab::server {

using nlohmann::json;

namespace {

const std::map<std::string, std::string> kSectionTitles = {{"compute", "Compute"},
                                                           {"jobs", "Jobs"},
                                                           {"runs", "Runs, plots, data"},
                                                           {"bearings", "Catalog"},
                                                           {"service", "Service"}};

// One form per compute route, each in a <details> opened when it is the one pre-filled.
std::string FormsHtml(const std::vector<RouteEntry>& routes, const FormPrefill* prefill) {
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
  for (const RouteEntry& route : routes) {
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

std::string IndexPageHtml(const std::vector<RouteEntry>& routes, bool auth,
                          const FormPrefill* prefill) {
  std::string html =
      "<h1>srblab</h1>\n"
      "<p>Spherical roller bearing calculator. Every field has a default: <code>{}</code> is the "
      "paper's 22216-EK at 750&nbsp;rpm. Errors are <code>{\"error\": {\"code\", \"message\", "
      "\"field\"}}</code>. Full description: <a href=\"/openapi.json\">/openapi.json</a>; stored "
      "runs: <a href=\"/v1/runs\">/v1/runs</a>.</p>\n" +
      FormsHtml(routes, prefill) + "<section id=\"reference\"><h2>Routes</h2>\n";
  std::string section;
  for (const RouteEntry& route : routes) {
    if (route.tag != section) {
      section = route.tag;
      const auto title = kSectionTitles.find(section);
      html +=
          "<h3>" + HtmlEscape(title == kSectionTitles.end() ? section : title->second) + "</h3>\n";
    }
    html += "<h4><code>" + route.method + " " + HtmlEscape(route.pattern) + "</code>" +
            (route.kind == api::RouteKind::kJob ? " (job)" : "") + "</h4>\n<p>" +
            HtmlEscape(route.summary) + "</p>\n<pre>" + HtmlEscape(route.curl) + "</pre>\n";
  }
  return PageHtml({.title = "srblab", .auth = auth, .nav_here = "new"}, html + "</section>\n");
}

}  // namespace srblab::server
