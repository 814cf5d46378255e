// Request parsing and response helpers shared by every route (http_util.h).
#include "http_util.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <regex>

#include "srblab/jobs/run_service.h"

namespace srblab::server {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxLoggedPath = 200;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Media type without parameters, lowercase: "application/json; charset=utf-8" ->
// "application/json".
std::string MediaTypeOf(const std::string& header) {
  return Lower(Trim(header.substr(0, header.find(';'))));
}

// Rejects nesting deeper than the API limit before nlohmann builds the tree.
void CheckJsonDepth(const std::string& body) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > api::Limits::kMaxJsonDepth) {
        throw api::ApiError(400, "too_deep",
                            "JSON nests deeper than " + std::to_string(api::Limits::kMaxJsonDepth) +
                                " levels (at byte " + std::to_string(i) + ")");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// "[json.exception.parse_error.101] parse error at line 1, column 5: ..." -> after "] ".
std::string WithoutExceptionId(std::string what) {
  if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
  return what;
}

json ParseJsonObject(const std::string& text) {
  if (Trim(text).empty()) return json::object();
  CheckJsonDepth(text);
  json body;
  try {
    body = json::parse(text);
  } catch (const json::parse_error& e) {
    throw api::ApiError(400, "invalid_json",
                        "request body is not valid JSON (byte " + std::to_string(e.byte) +
                            "): " + WithoutExceptionId(e.what()));
  } catch (const json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e400'": not a parse_error, same answer.
    throw api::ApiError(400, "invalid_json",
                        "request body is not usable JSON: " + WithoutExceptionId(e.what()));
  }
  if (!body.is_object()) {
    throw api::ApiError(400, "invalid_type",
                        std::string("request body must be a JSON object, not ") + body.type_name(),
                        "");
  }
  return body;
}

// The signal media type a Content-Type names (aliases included), if any.
std::optional<api::MediaType> SignalMediaType(const std::string& type) {
  static const std::pair<const char*, api::MediaType> kTypes[] = {
      {"text/csv", api::MediaType::kCsv},       {"audio/wav", api::MediaType::kWav},
      {"audio/x-wav", api::MediaType::kWav},    {"audio/wave", api::MediaType::kWav},
      {"audio/vnd.wave", api::MediaType::kWav}, {"audio/flac", api::MediaType::kFlac},
      {"audio/x-flac", api::MediaType::kFlac}};
  for (const auto& [name, media] : kTypes) {
    if (type == name) return media;
  }
  return std::nullopt;
}

}  // namespace

// A query parameter's value as JSON: a number or literal if it parses as one; a JSON object,
// array or string if it is one (how a page sends the other fields of an uploaded signal:
// bearing={"base":"22216-EK",...}, label="3"); else the text as a string.
json QueryValue(const std::string& text) {
  if (!text.empty() && (text[0] == '{' || text[0] == '[' || text[0] == '"') &&
      static_cast<int>(text.size()) <= 1 << 16) {
    try {
      CheckJsonDepth(text);
      return json::parse(text);
    } catch (const json::exception&) {  // not JSON after all: the text itself
    }
  }
  if (!text.empty() && (std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '-' ||
                        text == "true" || text == "false")) {
    try {
      json v = json::parse(text);
      if (v.is_number() || v.is_boolean()) return v;
    } catch (const json::exception&) {  // not a number ("22216-EK"), or one that overflows
    }
  }
  return text;
}

json FieldsFromParameters(const std::multimap<std::string, std::string>& params) {
  json fields = json::object();
  for (const auto& [key, value] : params) {
    json* node = &fields;
    std::size_t start = 0;
    for (;;) {
      const std::size_t dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
      if (part.empty()) {
        throw api::ApiError(400, "invalid_parameter",
                            "query parameter '" + LogSafe(key) +
                                "': a field path is names joined by dots (bearing.rows)",
                            LogSafe(key));
      }
      if (!node->is_object()) {
        throw api::ApiError(400, "conflicting_fields",
                            "query parameter '" + LogSafe(key) + "': '" + key.substr(0, start - 1) +
                                "' is given a value and fields too",
                            LogSafe(key));
      }
      if (dot == std::string::npos) {
        if (node->contains(part) && (*node)[part].is_object()) {
          throw api::ApiError(
              400, "conflicting_fields",
              "query parameter '" + LogSafe(key) + "' is given a value and fields too",
              LogSafe(key));
        }
        (*node)[part] = QueryValue(value);
        break;
      }
      if (!node->contains(part)) (*node)[part] = json::object();
      node = &(*node)[part];
      start = dot + 1;
    }
  }
  return fields;
}

void SendJson(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), kJsonType);
}

void SendError(httplib::Response& res, int status, const std::string& code,
               const std::string& message, const std::string& field) {
  SendJson(res, status,
           {{"error",
             {{"code", code},
              {"message", message},
              {"field", field.empty() ? json(nullptr) : json(field)}}}});
}

void SendApiError(httplib::Response& res, const api::ApiError& e) {
  const int status = (e.status() >= 400 && e.status() <= 599) ? e.status() : 500;
  SendJson(res, status, {{"error", ErrorObject(e)}});
  if (status == 503) res.set_header("Retry-After", std::to_string(kRetryAfterS));
}

bool AcceptsPng(const httplib::Request& req) {
  const std::string accept = req.get_header_value("Accept");
  std::size_t pos = 0;
  while (pos <= accept.size()) {
    const std::size_t comma = accept.find(',', pos);
    const std::string item =
        accept.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (MediaTypeOf(item) == "image/png") return true;
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return false;
}

json ParseRequestBody(const std::vector<api::MediaType>& accepts, const httplib::Request& req) {
  if (req.body.empty() && !req.has_header("Content-Type")) return json::object();
  const std::string type = MediaTypeOf(req.get_header_value("Content-Type"));
  const bool json_type = type == kJsonType || (type.size() > 5 && type.ends_with("+json")) ||
                         (type.empty() && !req.body.empty());
  if (json_type && Accepts(accepts, api::MediaType::kJson)) return ParseJsonObject(req.body);
  if (const auto media = SignalMediaType(type); media && Accepts(accepts, *media)) {
    return api::SignalRequestFromBody(*media, req.body, FieldsFromParameters(req.params));
  }
  if (req.body.empty()) return json::object();
  std::string names;
  for (api::MediaType t : accepts)
    names += (names.empty() ? "" : " or ") + std::string(MediaTypeName(t));
  throw api::ApiError(415, "unsupported_media_type",
                      "Content-Type '" + req.get_header_value("Content-Type") + "' is not " +
                          names + "; send -H 'Content-Type: " + MediaTypeName(accepts.front()) +
                          "'",
                      "");
}

std::string ValidRunId(const std::string& raw) {
  static const std::regex kHex("[0-9a-fA-F]{8,128}");
  if (!std::regex_match(raw, kHex)) {
    throw api::ApiError(
        400, "invalid_run_id",
        "run id must be 8 to 128 hexadecimal digits, got '" + raw.substr(0, 140) + "'", "id");
  }
  return Lower(raw);
}

std::string ValidName(const std::string& raw, const char* what) {
  static const std::regex kName("[A-Za-z0-9_-]{1,64}");
  if (!std::regex_match(raw, kName)) {
    throw api::ApiError(400, "invalid_name",
                        std::string(what) + " names are 1 to 64 letters, digits, '_' or '-'",
                        "name");
  }
  return raw;
}

int IntParam(const httplib::Request& req, const char* name, int fallback, int lo, int hi) {
  if (!req.has_param(name)) return fallback;
  const std::string text = req.get_param_value(name);
  static const std::regex kInt("[0-9]{1,10}");
  long long v = -1;
  if (std::regex_match(text, kInt)) v = std::stoll(text);
  if (v < lo || v > hi) {
    throw api::ApiError(400, "out_of_range",
                        std::string(name) + " must be an integer in [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "], got '" + text.substr(0, 40) + "'",
                        name);
  }
  return static_cast<int>(v);
}

bool BoolParam(const httplib::Request& req, const char* name) {
  if (!req.has_param(name)) return false;
  const std::string v = Lower(req.get_param_value(name));
  return v.empty() || v == "1" || v == "true" || v == "yes";
}

std::string LogSafe(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, kMaxLoggedPath)) {
    out += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  if (s.size() > kMaxLoggedPath) out += "...";
  return out;
}

bool ConstantTimeEquals(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  }
  return diff == 0;
}

std::string BaseUrl(const httplib::Request& req, const std::string& host, int port) {
  static const std::regex kHost("[A-Za-z0-9.:\\[\\]-]{1,255}");
  const std::string header = req.get_header_value("Host");
  if (std::regex_match(header, kHost)) return "http://" + header;
  return "http://" + host + ":" + std::to_string(port);
}

}  // namespace srblab::server
