// Run URLs, media type names, file names and shell quoting (links.h).
#include "srblab/web/links.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace srblab::server {

std::string RunUrl(const std::string& id) { return "/v1/runs/" + id; }

const char* MediaTypeName(api::MediaType type) {
  switch (type) {
    case api::MediaType::kJson:
      return "application/json";
    case api::MediaType::kCsv:
      return "text/csv";
    case api::MediaType::kWav:
      return "audio/wav";
    case api::MediaType::kFlac:
      return "audio/flac";
  }
  return "application/json";
}

bool Accepts(const std::vector<api::MediaType>& accepts, api::MediaType type) {
  return std::find(accepts.begin(), accepts.end(), type) != accepts.end();
}

std::string FileName(const std::string& route, const std::string& id, const std::string& name,
                     const char* ext) {
  return "srblab-" + route + "-" + id.substr(0, 8) + "-" + name + "." + ext;
}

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

std::string QueryString(const std::multimap<std::string, std::string>& params) {
  static const std::string kKept = "-_.!~*'()";
  std::string query;
  for (const auto& [key, value] : params) {
    if (!query.empty()) query += '&';
    query += key + "=";
    for (char c : value) {
      const auto byte = static_cast<unsigned char>(c);
      if ((byte < 0x80 && std::isalnum(byte)) || kKept.find(c) != std::string::npos) {
        query += c;
      } else {
        char hex[4];
        std::snprintf(hex, sizeof hex, "%%%02X", byte);
        query += hex;
      }
    }
  }
  return query;
}

}  // namespace srblab::server
