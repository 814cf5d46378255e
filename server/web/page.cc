// The page frame, escaping, field labels, and the error and token pages (page.h).
#include "srblab/web/page.h"

#include <cctype>
#include <cstdio>
#include <string_view>

#include "srblab/api/service.h"
#include "srblab/web/assets.h"

namespace srblab::server {

namespace {

// Unit suffixes of field names, longest first where one ends another.
constexpr std::pair<std::string_view, std::string_view> kUnitSuffixes[] = {
    {"_N_s_per_m", "N·s/m"},
    {"_N_per_m1_5", "N/m^1.5"},
    {"_N_per_m", "N/m"},
    {"_kg_per_m3", "kg/m³"},
    {"_kg_m2", "kg·m²"},
    {"_m_per_s2", "m/s²"},
    {"_mm_per_s", "mm/s"},
    {"_percent", "%"},
    {"_GPa", "GPa"},
    {"_rpm", "rpm"},
    {"_deg", "°"},
    {"_mm", "mm"},
    {"_um", "µm"},
    {"_hz", "Hz"},
    {"_dB", "dB"},
    {"_kg", "kg"},
    {"_N", "N"},
    {"_s", "s"}};

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string HtmlAttr(const std::string& name, const std::string& value) {
  return " " + name + "=\"" + HtmlEscape(value) + "\"";
}

std::string FieldLabel(const std::string& name) {
  std::string words = name, unit;
  for (const auto& [suffix, shown] : kUnitSuffixes) {
    if (name.size() > suffix.size() && name.ends_with(suffix)) {
      words = name.substr(0, name.size() - suffix.size());
      unit = shown;
      break;
    }
  }
  for (char& c : words) {
    if (c == '_') c = ' ';
  }
  return unit.empty() ? words : words + " (" + unit + ")";
}

std::string DisplayNumber(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

const char* const kPageCsp =
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; "
    "frame-ancestors 'none'";

std::string PageHtml(const PageFrame& frame, const std::string& main) {
  const auto link = [&](const char* href, const char* id, const char* text) {
    return std::string("<a href=\"") + href + "\"" +
           (frame.nav_here == id ? " aria-current=\"page\"" : "") + ">" + text + "</a>";
  };
  return "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         "<title>" +
         HtmlEscape(frame.title) + "</title><link rel=\"stylesheet\" href=\"" +
         AssetUrl("style.css") + "\"><script src=\"" + AssetUrl("app.js") +
         "\" defer></script></head>\n<body data-auth=\"" + (frame.auth ? "1" : "0") +
         "\">\n<header><nav><a class=\"brand\" href=\"/\">srblab</a> " +
         link("/#forms", "new", "New run") + " " + link("/v1/runs", "runs", "Runs") + " " +
         link("/v1/compare", "compare", "Compare") + " " +
         link("/openapi.json", "api", "API (OpenAPI)") +
         (frame.auth ? " <span class=\"token-state\"><button type=\"button\" "
                       "class=\"forget-token\" hidden>Forget the token</button></span>"
                     : "") +
         "</nav></header>\n<main>\n" + main + "</main>\n</body></html>\n";
}

std::string ErrorPageHtml(const std::string& code, int status, const std::string& message,
                          bool auth) {
  const std::string main = "<h1>" + std::to_string(status) + " " + HtmlEscape(code) +
                           "</h1>\n<p class=\"run-error\" role=\"alert\">" + HtmlEscape(message) +
                           "</p>\n<p><a href=\"/v1/runs\">The runs</a> · <a href=\"/\">New "
                           "run</a></p>\n";
  return PageHtml({.title = "srblab: " + code, .auth = auth}, main);
}

std::string TokenPageHtml(bool token_was_wrong) {
  const std::string main =
      "<section id=\"token-entry\" data-token-wrong=\"" + std::string(token_was_wrong ? "1" : "0") +
      "\"><h1>This server needs a token</h1>\n"
      "<p>Its pages need the same bearer token as its API. Enter it once: it is kept in this "
      "tab's <code>sessionStorage</code> only (gone when the tab closes), sent as "
      "<code>Authorization: Bearer</code> by this page's own requests, and never put in a URL "
      "or a cookie.</p>\n"
      "<form id=\"token-form\"><label>Token <input type=\"password\" id=\"token-input\" "
      "autocomplete=\"off\" required></label> <button type=\"submit\">Open the page</button>"
      "</form>\n<p class=\"token-error\" role=\"alert\"" +
      std::string(token_was_wrong ? "" : " hidden") +
      ">The token was not accepted.</p>\n<noscript><p>Without JavaScript, use the API with "
      "<code>curl -H \"Authorization: Bearer $SRBLAB_TOKEN\"</code>.</p></noscript></section>\n";
  return PageHtml({.title = "srblab: token needed", .auth = true}, main);
}

}  // namespace srblab::server
