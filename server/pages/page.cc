// The page frame, negotiation, escaping and security headers (page.h).
#include "page.h"

#include <cctype>
#include <cstdio>
#include <string_view>

#include "assets.h"
#include "srblab/api/service.h"

namespace srblab::server {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// The q value Accept gives a media type (by exact name; 0 when it is not listed).
double AcceptQuality(const std::string& accept, std::string_view type) {
  double best = 0;
  std::size_t pos = 0;
  while (pos <= accept.size()) {
    const std::size_t comma = accept.find(',', pos);
    const std::string item = accept.substr(pos, comma == std::string::npos ? comma : comma - pos);
    const std::size_t semi = item.find(';');
    if (Lower(Trim(item.substr(0, semi))) == type) {
      double q = 1;
      if (semi != std::string::npos) {
        const std::string params = Lower(item.substr(semi + 1));
        const std::size_t at = params.find("q=");
        if (at != std::string::npos && std::sscanf(params.c_str() + at + 2, "%lf", &q) != 1) q = 0;
      }
      best = std::max(best, q);
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return best;
}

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

Format RequestedFormat(const httplib::Request& req, bool png_ok) {
  if (req.has_param("format")) {
    const std::string f = Lower(req.get_param_value("format"));
    if (f == "json") return Format::kJson;
    if (f == "html") return Format::kHtml;
    if (f == "png" && png_ok) return Format::kPng;
    throw api::ApiError(
        400, "not_allowed",
        "format: '" + f.substr(0, 20) + "' is not one of: json, html" + (png_ok ? ", png" : ""),
        "format");
  }
  const std::string accept = req.get_header_value("Accept");
  if (png_ok && AcceptQuality(accept, "image/png") > 0) return Format::kPng;
  const double html =
      std::max(AcceptQuality(accept, "text/html"), AcceptQuality(accept, "application/xhtml+xml"));
  if (html > 0 && html >= AcceptQuality(accept, "application/json")) return Format::kHtml;
  return Format::kJson;
}

bool WantsPage(const httplib::Request& req) {
  try {
    return RequestedFormat(req, true) == Format::kHtml;
  } catch (const api::ApiError&) {
    return false;
  }
}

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

void SendPage(httplib::Response& res, int status, const std::string& html) {
  res.status = status;
  res.set_content(html, "text/html; charset=utf-8");
  res.set_header("Content-Security-Policy", kPageCsp);
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("Cache-Control", "no-cache");
  res.set_header("Vary", "Accept");
}

void SendErrorPage(httplib::Response& res, const std::string& code, int status,
                   const std::string& message, bool auth) {
  const std::string main = "<h1>" + std::to_string(status) + " " + HtmlEscape(code) +
                           "</h1>\n<p class=\"run-error\" role=\"alert\">" + HtmlEscape(message) +
                           "</p>\n<p><a href=\"/v1/runs\">The runs</a> · <a href=\"/\">New "
                           "run</a></p>\n";
  SendPage(res, status, PageHtml({.title = "srblab: " + code, .auth = auth}, main));
}

void SendTokenPage(httplib::Response& res, bool token_was_wrong) {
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
  SendPage(res, 401, PageHtml({.title = "srblab: token needed", .auth = true}, main));
  res.set_header("WWW-Authenticate", "Bearer realm=\"srblab\"");
}

}  // namespace srblab::server
