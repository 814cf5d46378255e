// Negotiate, CallOf and ServeRoute (route_wrapper.h).
#include "route_wrapper.h"

#include "http_util.h"
#include "page_reply.h"
#include "response_compression.h"
#include "server_timing.h"

namespace srblab::server {

Format Negotiate(const Route& route, const httplib::Request& req) {
  switch (route.offers) {
    case Offers::kJson:
      return Format::kJson;
    case Offers::kJsonOrPng:
      return AcceptsPng(req) ? Format::kPng : Format::kJson;
    case Offers::kJsonOrPage:
      return RequestedFormat(req, false);
    case Offers::kJsonPageOrPng:
      return RequestedFormat(req, true);
  }
  return Format::kJson;
}

Call CallOf(const Route& route, const httplib::Request& req) {
  Call call{.http = req};
  for (std::size_t i = 1; i < req.matches.size(); ++i) call.path.push_back(req.matches[i].str());
  call.format = Negotiate(route, req);
  return call;
}

void ServeRoute(ServerContext& ctx, const Route& route, const httplib::Request& req,
                httplib::Response& res) {
  const std::string accept_encoding = TakeAcceptEncoding(req);
  Reply reply = route.handler(ctx, route, CallOf(route, req));
  // A representation chosen by Accept may differ between two requests of one URL (a page says
  // so itself, page_reply.h).
  const bool negotiated =
      route.offers == Offers::kJsonOrPage || route.offers == Offers::kJsonPageOrPng;
  if (negotiated && !reply.page) reply.Header("Vary", "Accept");
  WriteReply(std::move(reply), ctx.responses, res);
  CompressResponse(accept_encoding, res);
  if (std::string timing = FinishServerTiming(); !timing.empty()) {
    res.set_header("Server-Timing", timing);
  }
}

}  // namespace srblab::server
