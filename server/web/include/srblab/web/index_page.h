// The HTML index page (GET /): a form for every compute route (forms.h), then every route of
// the HTTP route table, grouped by tag, with a copy-paste curl line for its example; a test runs
// every line against a live server (tests/http/examples_test.cc). The routes come in as plain
// values (RouteEntry), made by server/http/ from its table.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srblab/api/service.h"

namespace srblab::server {

// One route as the index page and the forms show it.
struct RouteEntry {
  std::string method{};   // "GET"
  std::string pattern{};  // "/v1/runs/{id}"
  std::string label{};    // "getRun"
  std::string summary{};
  std::string tag{};  // the section it is listed in: "compute", "jobs", "runs", ...
  api::RouteKind kind = api::RouteKind::kInstant;
  std::vector<api::MediaType> accepts{};    // request body types, preferred first
  nlohmann::json schema{};                  // JSON Schema of a JSON body (null: none)
  const api::RouteInfo* compute = nullptr;  // compute routes: the api/ route they run
  std::string curl{};  // the copy-paste curl lines of its example, one per line
};

// A form pre-filled from a run ("run again with changes"): its route, request and id.
struct FormPrefill {
  std::string route;
  nlohmann::json request;
  std::string run_id;
};

// The index page of `routes`, in their order; auth: the server has a token (the script sends it).
std::string IndexPageHtml(const std::vector<RouteEntry>& routes, bool auth,
                          const FormPrefill* prefill = nullptr);

}  // namespace srblab::server
