// The HTML index page (GET /): a form for every compute route (pages/forms.h), then every route
// of the table (route_table.h), grouped by tag, with a copy-paste curl line for its example; a
// test runs every line against a live server (tests/server/examples_test.cc).
#pragma once

#include <string>

#include "route_table.h"

namespace srblab::server {

// A form pre-filled from a run ("run again with changes"): its route, request and id.
struct FormPrefill {
  std::string route;
  nlohmann::json request;
  std::string run_id;
};

// base_url is the address the client used ("http://127.0.0.1:8080"); auth adds the
// Authorization header (as $SRBLAB_TOKEN) to the routes that need it.
std::string BuildIndexHtml(const RouteTable& table, const ExampleValues& examples,
                           const std::string& base_url, bool auth,
                           const FormPrefill* prefill = nullptr);

// The text as one single-quoted shell word.
std::string ShellQuote(const std::string& text);

}  // namespace srblab::server
