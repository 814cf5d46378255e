// Pages as HTTP responses: which representation a request asks for (JSON, HTML or PNG), and a
// page (server/web/) sent with the security headers every page carries.
#pragma once

#include <httplib.h>

#include <string>

#include "reply.h"

namespace srblab::server {

// Format: reply.h

// The representation a request asks for: ?format=json|html|png wins; else Accept: image/png
// named explicitly, then text/html preferred at least as much as application/json (what a
// browser's navigation sends); else JSON (also for */* and a missing Accept).
// @throws api::ApiError 400 for another format value, or png where `png_ok` is false.
Format RequestedFormat(const httplib::Request& req, bool png_ok);

// True when RequestedFormat would answer HTML (and never throws): the token page's test.
bool WantsPage(const httplib::Request& req);

// Sends a page with the security headers (CSP, nosniff, no referrer) and Vary: Accept.
void SendPage(httplib::Response& res, int status, const std::string& html);

// The 401 token page (web's TokenPageHtml) with WWW-Authenticate. JSON clients get the JSON 401.
void SendTokenPage(httplib::Response& res, bool token_was_wrong);

}  // namespace srblab::server
