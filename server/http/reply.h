// What a handler gives back, and the one place it becomes an HTTP response.
//
// A handler (http_routes.h) returns a Reply: JSON data, bytes with their media type, a page
// (HTML from server/web/), or a stream of bytes; or it throws api::ApiError (or StoreError),
// which the server's one exception handler writes in the error format. It never touches
// httplib::Response. WriteReply, called by the route wrapper (http_server.cc) for every route,
// writes the status, encodes JSON (stage "encode"), adds the security headers of a page, the
// handler's own headers (Location, Content-Disposition, ...), keeps an encoded body in the
// ResponseCache under the key the handler named; the wrapper then compresses it and adds
// Server-Timing. As in Prometheus' web/api/v1/api.go, where every handler returns its data or
// an API error and one `wrap` writes the response.
#pragma once

#include <httplib.h>

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "srblab/http/response_cache.h"

namespace srblab::server {

// The representation the wrapper negotiated for a request (page_reply.h RequestedFormat).
enum class Format { kJson, kHtml, kPng };

struct Reply {
  int status = 200;
  std::optional<nlohmann::json> json{};       // a JSON body, encoded by WriteReply
  std::shared_ptr<const std::string> body{};  // bytes as they are, of media_type
  std::string media_type{};                   // "image/png", "text/csv; charset=utf-8"
  bool page = false;                          // body is an HTML page: security headers
  std::vector<std::pair<std::string, std::string>> headers{};
  // A chunked body of media_type, written part by part (an archive of gigabytes).
  std::function<bool(std::size_t offset, httplib::DataSink& sink)> stream{};
  std::string cache_key{};  // non-empty: keep the encoded body in the ResponseCache

  static Reply Json(nlohmann::json body, int status = 200);
  static Reply Bytes(std::string bytes, std::string media_type);
  static Reply Bytes(std::shared_ptr<const std::string> bytes, std::string media_type);
  // A JSON body encoded earlier (a cached one).
  static Reply EncodedJson(std::shared_ptr<const std::string> body, int status = 200);
  static Reply Page(std::string html, int status = 200);
  static Reply Page(std::shared_ptr<const std::string> html, int status = 200);
  static Reply Png(const std::vector<uint8_t>& png);

  Reply& Header(std::string name, std::string value);
  Reply& CacheAs(std::string key);
  // The value of a header the handler set ("" if none).
  std::string HeaderValue(const std::string& name) const;
  // The body as it will be sent: JSON encoded, or the bytes ("" for a stream).
  std::string Text() const;
};

// Writes `reply` into `res` (see above); `responses` keeps it when reply.cache_key is set.
void WriteReply(Reply reply, ResponseCache& responses, httplib::Response& res);

}  // namespace srblab::server
