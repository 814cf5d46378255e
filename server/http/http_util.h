// What every HTTP handler needs from a request and for a response, with no route in it: the one
// error format ({"error": {"code", "message", "field"}}, docs/API.md "Errors"), JSON and CSV
// bodies parsed by the media types a route accepts, checked path and query parameters, and the
// download names of plots and tables. Kept apart from http_server.cc so that the route handlers
// (routes.cc, run_routes.cc) and the server's hooks share one implementation.
#pragma once

#include <httplib.h>

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srblab/api/service.h"
#include "srblab/http/request_fields.h"
#include "srblab/web/links.h"

namespace srblab::server {

inline constexpr const char* kJsonType = "application/json";
inline constexpr int kRetryAfterS = 5;  // the Retry-After of every 503

// The response body as JSON; invalid UTF-8 (echoed from a hostile request into a message) is
// replaced, never thrown on.
void SendJson(httplib::Response& res, int status, const nlohmann::json& body);
void SendError(httplib::Response& res, int status, const std::string& code,
               const std::string& message, const std::string& field = "");
// An ApiError as its status (500 if it is not an HTTP error status), with Retry-After on 503.
void SendApiError(httplib::Response& res, const api::ApiError& e);
// True if the Accept header lists image/png (a browser's "image/apng" or "*/*" does not count).
bool AcceptsPng(const httplib::Request& req);
// The body of a compute request as its JSON request, by Content-Type among `accepts`: JSON as
// it is (an empty body is {}); CSV, WAV (audio/wav, audio/x-wav, audio/wave, audio/vnd.wave) and
// FLAC (audio/flac, audio/x-flac) as a measured signal with the other fields from the query
// (api::SignalRequestFromBody).
// @throws api::ApiError 400 (malformed, too deep, not an object), 415 (a type not accepted).
nlohmann::json ParseRequestBody(const std::vector<api::MediaType>& accepts,
                                const httplib::Request& req);

// Path parameters: a run id (8 to 128 hex digits, lowercased) and a plot or table name (plain
// letters, digits, '_' and '-'). @throws api::ApiError 400 naming the parameter.
std::string ValidRunId(const std::string& raw);
std::string ValidName(const std::string& raw, const char* what);
// Query parameters. @throws api::ApiError 400 out_of_range.
int IntParam(const httplib::Request& req, const char* name, int fallback, int lo, int hi);
bool BoolParam(const httplib::Request& req, const char* name);

// Printable ASCII only and bounded: paths come from clients and go to the log.
std::string LogSafe(const std::string& s);
// Compares a secret without an early exit (only its length can leak).
bool ConstantTimeEquals(const std::string& a, const std::string& b);
// The address the client used ("http://127.0.0.1:8080"), from a well-formed Host header, else
// from the listening address.
std::string BaseUrl(const httplib::Request& req, const std::string& host, int port);

}  // namespace srblab::server
