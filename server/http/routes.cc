// The route table (http_routes.h): every route of the HTTP API, declared once, in the order the
// index page and docs/API.md list them, followed by the service and catalog handlers. The run
// and compute handlers are in run_routes.cc.
#include <httplib.h>

#include <cstdio>
#include <regex>

#include "http_routes.h"
#include "http_util.h"
#include "openapi.h"
#include "page_handlers.h"
#include "page_reply.h"
#include "run_routes.h"
#include "srblab/api/compare.h"

namespace srblab::server {

using nlohmann::json;

namespace {

// ---- Service and catalog handlers ----------------------------------------------------------

void Index(ServerContext& ctx, const Route&, const httplib::Request& req, httplib::Response& res) {
  std::unique_ptr<FormPrefill> prefill;
  try {
    prefill = PrefillFromRun(ctx, req);
  } catch (const api::ApiError& e) {
    return SendErrorPage(res, e.code(), e.status(), e.what(), !ctx.options.token.empty());
  }
  const bool auth = !ctx.options.token.empty();
  SendPage(res, 200,
           IndexPageHtml(IndexEntries(ctx.table, ctx.Examples(),
                                      BaseUrl(req, ctx.options.host, ctx.port), auth),
                         auth, prefill.get()));
}

void Health(ServerContext&, const Route&, const httplib::Request&, httplib::Response& res) {
  SendJson(res, 200, {{"status", "ok"}, {"version", Version()}});
}

void MetricsText(ServerContext& ctx, const Route&, const httplib::Request&,
                 httplib::Response& res) {
  const JobPool& pool = ctx.service.pool();
  Metrics::Gauges g;
  g.jobs_queued = static_cast<int64_t>(pool.queued());
  g.jobs_running = static_cast<int64_t>(pool.running());
  g.job_workers = pool.workers();
  g.job_queue_capacity = static_cast<int64_t>(pool.queue_capacity());
  g.runs_stored = ctx.service.store().Count();
  g.store_bytes = ctx.service.store().StoredBytes();
  g.runs_evicted = ctx.service.evicted();
  res.set_content(ctx.metrics.Render(g), "text/plain; version=0.0.4; charset=utf-8");
}

void OpenApi(ServerContext& ctx, const Route&, const httplib::Request& req,
             httplib::Response& res) {
  SendJson(res, 200,
           BuildOpenApi(ctx.table, ctx.Examples(), BaseUrl(req, ctx.options.host, ctx.port),
                        !ctx.options.token.empty()));
}

void ListBearings(ServerContext&, const Route&, const httplib::Request&, httplib::Response& res) {
  SendJson(res, 200, api::BearingCatalogJson());
}

void GetBearing(ServerContext&, const Route&, const httplib::Request& req, httplib::Response& res) {
  SendJson(res, 200, api::CatalogBearingJson(req.matches[1].str()));
}

// ---- Declarations --------------------------------------------------------------------------

const json kPng = {{"image/png", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}};

json Ok(const std::string& description, json content) {
  return {{"description", description}, {"content", std::move(content)}};
}

// A compute route (api::ComputeRoutes()): POST its body, get the result (instant) or a job.
Route ComputeRoute(const api::RouteInfo& info) {
  Route r{.method = Method::kPost,
          .pattern = info.path,
          .label = info.name,
          .handler = Compute,
          .accepts = info.accepts,
          .kind = info.kind,
          .schema = info.request_schema,
          .compute = &info,
          .summary = info.summary,
          .tag = info.kind == api::RouteKind::kJob ? "jobs" : "compute",
          .example_body = info.example_request};
  json ok = JsonContent(SchemaRef(info.kind == api::RouteKind::kJob ? "Run" : "ComputeResult"));
  if (!info.main_plot.empty()) ok.update(kPng);
  if (info.kind == api::RouteKind::kJob) {
    r.responses["200"] = Ok("The same request is already done: the finished run", ok);
    r.responses["202"] = {{"description", "Queued (or already queued/running): poll the Location"},
                          {"headers", {{"Location", {{"schema", {{"type", "string"}}}}}}},
                          {"content", JsonContent(SchemaRef("Run"))}};
    r.responses["503"] = ErrorReply("Job queue full or shutting down (see Retry-After)");
  } else {
    r.responses["200"] =
        Ok("The result (big arrays trimmed unless listed in `include`), its run_id, and the URLs "
           "of its plots and CSV tables." +
               (info.main_plot.empty()
                    ? std::string()
                    : " With Accept: image/png, the main plot '" + info.main_plot + "'."),
           ok);
  }
  r.responses["406"] = ErrorReply("Accept: image/png on a route without a plot");
  r.responses["413"] = ErrorReply("Body or requested work over a documented limit");
  r.responses["415"] = ErrorReply("Content-Type is not one the route accepts");
  r.responses["422"] = ErrorReply("Well-formed request the model cannot run");
  return r;
}

const json kRunId = PathParam("id", "Run id (hex digest of the normalized request)",
                              {{"type", "string"}, {"pattern", kRunIdPattern}});
const json kGone = ErrorReply("The run was evicted by the store's retention limits");
const json kHtml = {{"text/html", {{"schema", {{"type", "string"}}}}}};
const json kFormat = QueryParam("format",
                                "json or html: overrides the Accept header (a browser's "
                                "text/html gets the page; */* or none gets JSON)",
                                {{"type", "string"}, {"enum", {"json", "html"}}});

json JsonOrPage(const std::string& schema) {
  json content = JsonContent(SchemaRef(schema));
  content.update(kHtml);
  return content;
}

std::vector<Route> RunRoutes() {
  return {
      {.method = Method::kGet,
       .pattern = "/v1/runs",
       .label = "listRuns",
       .handler = ListRuns,
       .summary = "Stored runs, newest first",
       .tag = "runs",
       .parameters = {QueryParam("limit", "Page size",
                                 {{"type", "integer"},
                                  {"minimum", 1},
                                  {"maximum", kMaxListLimit},
                                  {"default", kDefaultListLimit}}),
                      QueryParam("offset", "Runs to skip",
                                 {{"type", "integer"}, {"minimum", 0}, {"default", 0}}),
                      kFormat},
       .responses = {{"200", Ok("A page of runs (as JSON, or the HTML run list with checkboxes "
                                "to compare runs)",
                                JsonOrPage("RunList"))}},
       .example_params = {{"limit", 5}}},
      {.method = Method::kGet,
       .pattern = "/v1/runs/{id}",
       .label = "getRun",
       .handler = GetRun,
       .summary = "A run: status, progress, request, trimmed result, plot and CSV URLs",
       .tag = "runs",
       .parameters = {kRunId,
                      QueryParam("full", "Return the untrimmed result", {{"type", "boolean"}}),
                      kFormat},
       .responses = {{"200", Ok("The run (as JSON, or its HTML page: status with live progress, "
                                "request, key results, plots, downloads, curl line)",
                                JsonOrPage("Run"))},
                     {"410", kGone}},
       .example_params = {{"id", "{run}"}}},
      {.method = Method::kDelete,
       .pattern = "/v1/runs/{id}",
       .label = "cancelRun",
       .handler = CancelRun,
       .summary = "Cancel a queued or running job (on whichever replica runs it)",
       .tag = "runs",
       .parameters = {kRunId},
       .responses = {{"200", Ok("Cancelled (it had not started)", JsonContent(SchemaRef("Run")))},
                     {"202", Ok("Cancel requested; the job stops at its next check",
                                JsonContent(SchemaRef("Run")))},
                     {"409", ErrorReply("The run is already done or failed")},
                     {"410", kGone}},
       .example_params = {{"id", "{job}"}}},
      {.method = Method::kPost,
       .pattern = "/v1/runs/{id}/pin",
       .label = "pinRun",
       .handler = PinRun,
       .summary = "Keep a run: retention never evicts a pinned run",
       .tag = "runs",
       .parameters = {kRunId},
       .responses = {{"200", Ok("The pinned run", JsonContent(SchemaRef("Run")))}, {"410", kGone}},
       .example_params = {{"id", "{run}"}}},
      {.method = Method::kDelete,
       .pattern = "/v1/runs/{id}/pin",
       .label = "unpinRun",
       .handler = UnpinRun,
       .summary = "Unpin a run: retention may evict it again, oldest first",
       .tag = "runs",
       .parameters = {kRunId},
       .responses = {{"200", Ok("The unpinned run", JsonContent(SchemaRef("Run")))},
                     {"410", kGone}},
       .example_params = {{"id", "{run}"}}},
  };
}

// A done run's plots and tables, rendered or written from its stored result.
std::vector<Route> RunOutputRoutes() {
  return {
      {.method = Method::kGet,
       .pattern = "/v1/runs/{id}/plots/{name}.png",
       .label = "getPlot",
       .handler = GetPlot,
       .summary = "A plot of a done run as PNG (rendered from the stored result, then cached)",
       .tag = "runs",
       .parameters = {kRunId, PathParam("name", "Plot name (see the run's `plots`)")},
       .responses = {{"200", Ok("PNG image", kPng)},
                     {"409", ErrorReply("The run is not done, or its stored result lacks what "
                                        "the plot needs")},
                     {"410", kGone}},
       .example_params = {{"id", "{run}"}, {"name", "{plot}"}}},
      {.method = Method::kGet,
       .pattern = "/v1/runs/{id}/data/{name}.csv",
       .label = "getTable",
       .handler = GetTable,
       .summary = "A table of a done run as CSV (Content-Disposition: attachment)",
       .tag = "runs",
       .parameters = {kRunId, PathParam("name", "Table name (see the run's `data`)")},
       .responses = {{"200", Ok("CSV with a header row",
                                {{"text/csv", {{"schema", {{"type", "string"}}}}}})},
                     {"409", ErrorReply("The run is not done, or its stored result lacks what "
                                        "the table needs")},
                     {"410", kGone}},
       .example_params = {{"id", "{run}"}, {"name", "{table}"}}},
      {.method = Method::kGet,
       .pattern = "/v1/runs/{id}/archive.tar",
       .label = "getArchive",
       .handler = GetArchive,
       .summary = "A datasets run's archive: tar of signals/NNNNNN.wav|csv and manifest.csv, "
                  "streamed part by part (parts the job has not stored yet are made on the fly)",
       .tag = "runs",
       .parameters = {kRunId},
       .responses = {{"200", Ok("POSIX tar (chunked)",
                                {{"application/x-tar",
                                  {{"schema", {{"type", "string"}, {"format", "binary"}}}}}})},
                     {"404", ErrorReply("The run is not a datasets run")},
                     {"410", kGone}},
       .example_params = {{"id", "{dataset_run}"}}},
      {.method = Method::kGet,
       .pattern = "/v1/runs/{id}/audio/{name}.wav",
       .label = "getAudio",
       .handler = GetAudio,
       .summary = "A signal of a done run as a WAV file, written by libsndfile (see the run's "
                  "`audio`)",
       .tag = "runs",
       .parameters =
           {kRunId, PathParam("name", "Signal name (see the run's `audio`)"),
            QueryParam("encoding",
                       "float: 32-bit float samples in the signal's unit; pcm_24: "
                       "24-bit PCM, the peak at full scale (the file's comment says "
                       "what full scale is)",
                       {{"type", "string"}, {"enum", {"float", "pcm_24"}}, {"default", "float"}})},
       .responses = {{"200", Ok("WAV file (mono, the run's sample rate)",
                                {{"audio/wav",
                                  {{"schema", {{"type", "string"}, {"format", "binary"}}}}}})},
                     {"404", ErrorReply("The run has no such signal")},
                     {"409", ErrorReply("The run is not done, or its sample rate is not a whole "
                                        "number of Hz")},
                     {"410", kGone}},
       .example_params = {{"id", "{signal_run}"}, {"name", "signal"}}},
  };
}

// The comparison of stored runs' spectra (api/compare.h), for curl users and the pages.
Route CompareRoute() {
  json kinds = json::array();
  for (const std::string& kind : api::SpectrumKinds()) kinds.push_back(kind);
  json ok = JsonContent(SchemaRef("Comparison"));
  ok.update(kPng);
  ok.update(kHtml);
  return {.method = Method::kGet,
          .pattern = "/v1/compare",
          .label = "compareRuns",
          .handler = CompareRuns,
          .summary =
              "Overlaid spectra of done runs (force, displacement, acceleration or "
              "envelope) with a difference table of their labelled peaks",
          .tag = "runs",
          .parameters =
              {QueryParam("runs",
                          "Run ids, comma-separated (or the parameter repeated), at most " +
                              std::to_string(api::kMaxComparedRuns) +
                              "; the first is the "
                              "reference of the differences",
                          {{"type", "string"}}),
               QueryParam("spectrum", "Which spectrum; default: the first kind every run offers",
                          {{"type", "string"}, {"enum", kinds}}),
               QueryParam("bearing", "Transient runs: the bearing whose spectra are compared",
                          {{"type", "integer"}, {"minimum", 1}, {"maximum", 2}, {"default", 1}}),
               QueryParam("normalize",
                          "Amplitudes relative to each curve's largest peak (default: when the "
                          "curves' units differ)",
                          {{"type", "boolean"}}),
               QueryParam("format", "json, html or png: overrides the Accept header",
                          {{"type", "string"}, {"enum", {"json", "html", "png"}}})},
          .responses = {{"200", Ok("The comparison as JSON; as PNG with Accept: image/png; as "
                                   "its HTML page with a browser's Accept: text/html",
                                   ok)},
                        {"409", ErrorReply("A run not done, or without the spectrum asked for")},
                        {"410", kGone},
                        {"413", ErrorReply("More runs or curves than a comparison takes")}},
          .example_params = {{"runs", "{spectrum_runs}"}}};
}

std::vector<Route> CatalogAndServiceRoutes() {
  const json object = JsonContent({{"type", "object"}});
  return {
      {.pattern = "/v1/bearings",
       .label = "listBearings",
       .handler = ListBearings,
       .summary = "The built-in bearing catalog (API units)",
       .tag = "bearings",
       .responses = {{"200", Ok("Catalog", object)}}},
      {.pattern = "/v1/bearings/{name}",
       .label = "getBearing",
       .handler = GetBearing,
       .summary = "One catalog bearing",
       .tag = "bearings",
       .parameters = {PathParam("name", "Catalog name, e.g. 22216-EK")},
       .responses = {{"200", Ok("Bearing", object)}},
       .example_params = {{"name", "{bearing}"}}},
      {.pattern = "/healthz",
       .label = "health",
       .handler = Health,
       .summary = "Liveness (never needs the token)",
       .tag = "service",
       .needs_token = false,
       .responses = {{"200", Ok("OK", JsonContent(SchemaRef("Health")))}}},
      {.pattern = "/metrics",
       .label = "metrics",
       .handler = MetricsText,
       .summary = "Prometheus text: requests by route and status, latency, jobs, runs stored",
       .tag = "service",
       .responses = {{"200", Ok("Prometheus exposition format 0.0.4",
                                {{"text/plain", {{"schema", {{"type", "string"}}}}}})}}},
      {.pattern = "/openapi.json",
       .label = "openapi",
       .handler = OpenApi,
       .summary = "This document",
       .tag = "service",
       .responses = {{"200", Ok("OpenAPI 3.1", object)}}},
      {.pattern = "/assets/{name}",
       .label = "getAsset",
       .handler = GetAsset,
       .summary = "The pages' script and stylesheet (served by the binary; no token needed: they "
                  "hold no data)",
       .tag = "service",
       .needs_token = false,
       .parameters = {PathParam("name", "app.js or style.css"),
                      QueryParam("v", "Content hash the pages link with (cached for a year)",
                                 {{"type", "string"}})},
       .responses = {{"200",
                      Ok("The file", {{"text/javascript", {{"schema", {{"type", "string"}}}}},
                                      {"text/css", {{"schema", {{"type", "string"}}}}}})}},
       .example_params = {{"name", "app.js"}}},
      {.pattern = "/",
       .label = "index",
       .handler = Index,
       .summary = "A form for every compute route and every route with a copy-paste curl example "
                  "(HTML); ?from=<run id> fills the run's form with its request",
       .tag = "service",
       .responses = {{"200",
                      Ok("HTML page", {{"text/html", {{"schema", {{"type", "string"}}}}}})}}},
  };
}

}  // namespace

const char* MethodName(Method method) {
  switch (method) {
    case Method::kGet:
      return "GET";
    case Method::kPost:
      return "POST";
    case Method::kDelete:
      return "DELETE";
  }
  return "GET";
}

HttpRoutes BuildHttpRoutes() {
  HttpRoutes table;
  for (const api::RouteInfo& info : api::ComputeRoutes())
    table.routes.push_back(ComputeRoute(info));
  for (Route& r : RunRoutes()) table.routes.push_back(std::move(r));
  for (Route& r : RunOutputRoutes()) table.routes.push_back(std::move(r));
  table.routes.push_back(CompareRoute());
  for (Route& r : CatalogAndServiceRoutes()) table.routes.push_back(std::move(r));
  for (Route& r : table.routes) r.matcher = std::regex(PatternRegex(r.pattern));
  return table;
}

std::string HttpRoutes::AllowedMethods(const std::string& path) const {
  std::string allow;
  for (const Route& r : routes) {
    if (!std::regex_match(path, r.matcher)) continue;
    const std::string name = MethodName(r.method);
    if (allow.find(name) == std::string::npos) allow += (allow.empty() ? "" : ", ") + name;
  }
  return allow;
}

bool HttpRoutes::IsOpen(const std::string& path) const {
  for (const Route& r : routes) {
    if (!r.needs_token && std::regex_match(path, r.matcher)) return true;
  }
  return false;
}

std::string PatternRegex(const std::string& pattern) {
  static const std::string kSpecial = R"(\^$.|?*+()[]{}-)";
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '{') {
      const std::size_t close = pattern.find('}', i);
      if (close != std::string::npos) {
        out += "([^/]+)";
        i = close;
        continue;
      }
    }
    if (kSpecial.find(pattern[i]) != std::string::npos) out += '\\';
    out += pattern[i];
  }
  return out;
}

const ExampleValues& ServerContext::Examples() {
  std::call_once(examples_once_, [this] {
    try {
      examples_ = ComputeExampleValues();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "srblab: cannot prepare the route examples: %s\n", e.what());
    }
  });
  return examples_;
}

std::string ExampleValue(const json& value, const ExampleValues& examples) {
  std::string text = value.is_string() ? value.get<std::string>() : value.dump();
  const std::pair<const char*, const std::string*> kTokens[] = {
      {"{run}", &examples.run_id},
      {"{plot}", &examples.plot},
      {"{table}", &examples.table},
      {"{job}", &examples.job_id},
      {"{spectrum_runs}", &examples.spectrum_runs},
      {"{bearing}", &examples.bearing},
      {"{signal_run}", &examples.signal_run_id},
      {"{dataset_run}", &examples.dataset_run_id}};
  for (const auto& [token, replacement] : kTokens) {
    if (text == token) return *replacement;
  }
  return text;
}

std::string ExamplePath(const Route& route, const ExampleValues& examples) {
  std::string path = route.pattern;
  std::string query;
  for (const auto& [name, value] : route.example_params.items()) {
    const std::string text = ExampleValue(value, examples);
    const std::string slot = "{" + name + "}";
    if (const auto at = path.find(slot); at != std::string::npos) {
      path.replace(at, slot.size(), text);
    } else {
      query += (query.empty() ? "?" : "&") + name + "=" + text;
    }
  }
  return path + query;
}

}  // namespace srblab::server
