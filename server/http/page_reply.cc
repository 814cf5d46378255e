// Pages as HTTP responses (page_reply.h): negotiation and the security headers.
#include "page_reply.h"

#include <cctype>
#include <cstdio>
#include <string_view>

#include "srblab/api/service.h"
#include "srblab/web/page.h"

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

void SendPage(httplib::Response& res, int status, const std::string& html) {
  res.status = status;
  res.set_content(html, "text/html; charset=utf-8");
  res.set_header("Content-Security-Policy", kPageCsp);
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("Cache-Control", "no-cache");
  res.set_header("Vary", "Accept");
}

void SendTokenPage(httplib::Response& res, bool token_was_wrong) {
  SendPage(res, 401, TokenPageHtml(token_was_wrong));
  res.set_header("WWW-Authenticate", "Bearer realm=\"srblab\"");
}

}  // namespace srblab::server
