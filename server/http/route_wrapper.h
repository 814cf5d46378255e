// The one wrapper every route of the table is served through (Prometheus' `wrap`): it
// negotiates the representation the route offers (JSON, HTML, PNG; CSV, WAV and tar routes have
// one), calls the handler with the request as a value, writes its Reply (reply.h: status,
// headers, caching), compresses the body, and adds Server-Timing.
#pragma once

#include <httplib.h>

#include "http_routes.h"

namespace srblab::server {

// The representation `route` answers `req` in. @throws api::ApiError 400 for a ?format= the
// route does not offer.
Format Negotiate(const Route& route, const httplib::Request& req);

// The handler's Call for `req`: the path parameters of the route's pattern and the format.
Call CallOf(const Route& route, const httplib::Request& req);

// Serves `req` on `route` into `res`. Exceptions from the handler pass through to the server's
// one exception handler (http_server.cc), which writes them in the error format.
void ServeRoute(ServerContext& ctx, const Route& route, const httplib::Request& req,
                httplib::Response& res);

}  // namespace srblab::server
