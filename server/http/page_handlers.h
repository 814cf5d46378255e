// The handlers of the routes the pages add to the table (routes.cc): the comparison of runs
// (JSON for curl, PNG, or its page) and the page assets; and what the run handlers
// (run_routes.cc) and the index need to answer a browser with a page (server/web/ makes it).
#pragma once

#include <httplib.h>

#include <memory>
#include <vector>

#include "http_routes.h"
#include "srblab/web/index_page.h"
#include "srblab/web/run_pages.h"

namespace srblab::server {

// CompareRuns and GetAsset are declared in handlers.h.

PageContext PageContextOf(const ServerContext& ctx, const httplib::Request& req);

// The index page's form pre-filled from run ?from=<id> (null when the request names none).
// @throws api::ApiError 400/404/410 for a bad or missing run.
std::unique_ptr<FormPrefill> PrefillFromRun(ServerContext& ctx, const httplib::Request& req);

// The routes of the table as the index page lists them, each with the curl lines of its example
// (against base_url, with the token header when auth).
std::vector<RouteEntry> IndexEntries(const HttpRoutes& table, const ExampleValues& examples,
                                     const std::string& base_url, bool auth);

}  // namespace srblab::server
