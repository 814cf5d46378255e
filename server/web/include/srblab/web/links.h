// What the pages and the HTTP routes (server/http/) share about addresses and media types: the
// URL of a run, the Content-Type names of the body types a route accepts, download file names,
// and the quoting of the curl lines the pages print. Plain strings: no HTTP library here.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "srblab/api/service.h"

namespace srblab::server {

// "/v1/runs/<id>".
std::string RunUrl(const std::string& id);

// The Content-Type the client should send for a media type ("application/json", "text/csv").
const char* MediaTypeName(api::MediaType type);
// Whether a route's body media types (api::RouteInfo::accepts) hold `type`.
bool Accepts(const std::vector<api::MediaType>& accepts, api::MediaType type);

// Download file name: srblab-<route>-<first 8 of id>-<name>.<ext>.
std::string FileName(const std::string& route, const std::string& id, const std::string& name,
                     const char* ext);

// The text as one single-quoted shell word.
std::string ShellQuote(const std::string& text);

// name=value pairs as a URL query, in key order, each value percent-encoded as cpp-httplib's
// encode_query_param does (letters, digits and -_.!~*'() kept), so that a page's link is the one
// the server parses back.
std::string QueryString(const std::multimap<std::string, std::string>& params);

}  // namespace srblab::server
