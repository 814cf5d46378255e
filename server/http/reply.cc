// Reply and WriteReply (reply.h).
#include "reply.h"

#include "page_reply.h"
#include "srblab/jobs/stage_timing.h"

namespace srblab::server {

namespace {
constexpr const char* kJsonMediaType = "application/json";

std::shared_ptr<const std::string> Encode(const nlohmann::json& body) {
  StageTimer timer(Stage::kEncode);
  return std::make_shared<const std::string>(
      body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}
}  // namespace

Reply Reply::Json(nlohmann::json body, int status) {
  Reply r;
  r.status = status;
  r.json = std::move(body);
  return r;
}

Reply Reply::Bytes(std::string bytes, std::string media_type) {
  return Bytes(std::make_shared<const std::string>(std::move(bytes)), std::move(media_type));
}

Reply Reply::Bytes(std::shared_ptr<const std::string> bytes, std::string media_type) {
  Reply r;
  r.body = std::move(bytes);
  r.media_type = std::move(media_type);
  return r;
}

Reply Reply::EncodedJson(std::shared_ptr<const std::string> body, int status) {
  Reply r = Bytes(std::move(body), kJsonMediaType);
  r.status = status;
  return r;
}

Reply Reply::Page(std::string html, int status) {
  return Page(std::make_shared<const std::string>(std::move(html)), status);
}

Reply Reply::Page(std::shared_ptr<const std::string> html, int status) {
  Reply r = Bytes(std::move(html), "text/html; charset=utf-8");
  r.status = status;
  r.page = true;
  return r;
}

Reply Reply::Png(const std::vector<uint8_t>& png) {
  return Bytes(std::string(png.begin(), png.end()), "image/png");
}

Reply& Reply::Header(std::string name, std::string value) {
  headers.emplace_back(std::move(name), std::move(value));
  return *this;
}

Reply& Reply::CacheAs(std::string key) {
  cache_key = std::move(key);
  return *this;
}

std::string Reply::HeaderValue(const std::string& name) const {
  for (const auto& [n, v] : headers) {
    if (n == name) return v;
  }
  return "";
}

std::string Reply::Text() const {
  if (json) return *Encode(*json);
  return body ? *body : std::string();
}

void WriteReply(Reply reply, ResponseCache& responses, httplib::Response& res) {
  res.status = reply.status;
  if (reply.json) {
    reply.body = Encode(*reply.json);
    reply.media_type = kJsonMediaType;
  }
  if (reply.page) {
    SendPage(res, reply.status, *reply.body);
  } else if (reply.stream) {
    res.set_chunked_content_provider(reply.media_type, std::move(reply.stream));
  } else if (reply.body) {
    res.set_content(*reply.body, reply.media_type);
  }
  for (const auto& [name, value] : reply.headers) res.set_header(name, value);
  if (!reply.cache_key.empty() && reply.body) {
    responses.Put(reply.cache_key, std::move(reply.body));
  }
}

}  // namespace srblab::server
