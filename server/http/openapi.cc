// BuildOpenApi and the builders of openapi.h. Linted by `redocly lint` (recommended rules) in
// the ctest OpenApi.RedoclyLint (tests/openapi/lint.sh); its examples are executed against a
// live server by tests/server/examples_test.cc.
#include "openapi.h"

#include <algorithm>
#include <cctype>

#include "http_util.h"

namespace srblab::server {

using nlohmann::json;

namespace {

// The license the document declares. The repository has no license file yet: until it has,
// nothing is granted, and the document says so rather than inventing terms (an SPDX
// "LicenseRef-" identifier names a license that is not on the SPDX list).
constexpr const char* kLicenseName = "Proprietary: no license granted";
constexpr const char* kLicenseId = "LicenseRef-srblab-no-license-granted";

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Replaces a boolean exclusive bound by the numeric one of JSON Schema 2020-12.
void ConvertExclusiveBound(json& schema, const char* exclusive, const char* bound) {
  if (!schema.contains(exclusive) || !schema[exclusive].is_boolean()) return;
  const bool on = schema[exclusive].get<bool>();
  schema.erase(exclusive);
  if (on && schema.contains(bound)) {
    schema[exclusive] = schema[bound];
    schema.erase(bound);
  }
}

// The answers every route may give besides its own: a malformed request, a missing token, an
// unknown id or name in the path, another method, a bug.
json WithCommonErrors(const Route& route, json responses) {
  responses["400"] = ErrorReply("Bad request: the error names the code and the field");
  if (route.needs_token()) {
    responses["401"] = ErrorReply("Missing or wrong bearer token (when the server has one)");
  }
  if (route.pattern.find('{') != std::string::npos) {
    responses["404"] = ErrorReply("No such run, bearing, plot or table");
  }
  responses["405"] = ErrorReply("Method not allowed on this path (see the Allow header)");
  responses["500"] = ErrorReply("Internal error (a bug: please report it)");
  return responses;
}

json RequestBody(const Route& route) {
  json content = json::object();
  for (api::MediaType type : route.accepts) {
    switch (type) {
      case api::MediaType::kJson:
        content[MediaTypeName(type)] = {{"schema", ToJsonSchema2020(route.schema)}};
        if (!route.doc.example_body.is_null()) {
          content[MediaTypeName(type)]["example"] = route.doc.example_body;
        }
        break;
      case api::MediaType::kCsv:
        content[MediaTypeName(type)] = {
            {"schema",
             {{"type", "string"},
              {"description",
               "A measured signal: one value per line, or t,value columns (header allowed); "
               "the other fields of the request as query parameters"}}}};
        break;
      case api::MediaType::kWav:
      case api::MediaType::kFlac:
        content[MediaTypeName(type)] = {
            {"schema",
             {{"type", "string"},
              {"format", "binary"},
              {"description",
               std::string("A recorder file (") +
                   (type == api::MediaType::kWav ? "WAV, also as audio/x-wav" : "FLAC") +
                   "): PCM 8/16/24/32-bit or float, the sample rate from its header, the "
                   "channel (0-based, default 0) and the other fields of the request as query "
                   "parameters"}}}};
        break;
    }
  }
  return {{"required", false}, {"content", content}};
}

json Operation(const Route& route, const ExampleValues& examples) {
  json op = {
      {"operationId", route.label}, {"summary", route.doc.summary}, {"tags", {route.doc.tag}}};
  json parameters = route.doc.parameters;
  for (json& p : parameters) {
    const std::string name = p["name"];
    if (route.doc.example_params.contains(name)) {
      const std::string text = ExampleValue(route.doc.example_params[name], examples);
      const json& schema = p["schema"];
      p["example"] = schema.value("type", "") == "integer" ? json(std::stoll(text)) : json(text);
    }
  }
  if (!parameters.empty()) op["parameters"] = parameters;
  if (!route.accepts.empty()) op["requestBody"] = RequestBody(route);
  op["responses"] = WithCommonErrors(route, route.doc.responses);
  if (!route.needs_token()) op["security"] = json::array();
  return op;
}

std::string InfoDescription() {
  return "Spherical roller bearing calculator: frequencies, contact stiffness, equilibrium, "
         "defect force profiles, sweeps, rotor transients and diagnosis of measured signals, "
         "with PNG plots and CSV downloads. Every field has a default: {} is the paper's "
         "22216-EK at 750 rpm. Limits: body " +
         std::to_string(api::Limits::kMaxBodyBytes) + " bytes, " +
         std::to_string(static_cast<long long>(api::Limits::kMaxSamples)) +
         " samples per channel, " + std::to_string(static_cast<int>(api::Limits::kMaxDurationS)) +
         " s simulated, JSON depth " + std::to_string(api::Limits::kMaxJsonDepth) + ", " +
         std::to_string(api::Limits::kMaxSweepValues) + " sweep values, " +
         std::to_string(api::Limits::kMaxDefects) + " defects.";
}

json ErrorSchema() {
  return {{"type", "object"},
          {"required", {"error"}},
          {"properties",
           {{"error",
             {{"type", "object"},
              {"required", {"code", "message", "field"}},
              {"properties",
               {{"code", {{"type", "string"}, {"example", "out_of_range"}}},
                {"message", {{"type", "string"}}},
                {"field",
                 {{"type", {"string", "null"}},
                  {"description", "JSON path of the offending field, null if none"},
                  {"example", "speed_rpm"}}}}}}}}}};
}

json RunSchema(const json& error_object) {
  const json links = {{"type", "object"}, {"additionalProperties", {{"type", "string"}}}};
  return {
      {"type", "object"},
      {"required", {"id", "route", "status", "progress", "pinned", "request", "url"}},
      {"properties",
       {{"id", {{"type", "string"}, {"pattern", kRunIdPattern}}},
        {"route", {{"type", "string"}}},
        {"status",
         {{"type", "string"}, {"enum", {"queued", "running", "done", "failed", "cancelled"}}}},
        {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
        {"pinned", {{"type", "boolean"}, {"description", "retention never evicts a pinned run"}}},
        {"created_at", {{"type", "string"}, {"format", "date-time"}}},
        {"updated_at", {{"type", "string"}, {"format", "date-time"}}},
        {"url", {{"type", "string"}}},
        {"request", {{"type", "object"}}},
        {"result", {{"type", "object"}}},
        {"error", error_object},
        {"plots", links},
        {"data", links},
        {"cancel_requested", {{"type", "boolean"}}}}}};
}

json ComponentSchemas() {
  const json error = ErrorSchema();
  const json links = {{"type", "object"}, {"additionalProperties", {{"type", "string"}}}};
  return {
      {"Error", error},
      {"Run", RunSchema(error["properties"]["error"])},
      {"RunList",
       {{"type", "object"},
        {"properties",
         {{"runs", {{"type", "array"}, {"items", SchemaRef("Run")}}},
          {"total", {{"type", "integer"}}},
          {"limit", {{"type", "integer"}}},
          {"offset", {{"type", "integer"}}},
          {"next", {{"type", {"string", "null"}}}}}}}},
      {"ComputeResult",
       {{"type", "object"},
        {"description",
         "The route's result fields (the summary, peaks and warnings; big arrays only when the "
         "request's include names them, or include is [\"all\"]), plus run_id, and the URLs of "
         "every plot (plots) and CSV table (data)"},
        {"properties", {{"run_id", {{"type", "string"}}}, {"plots", links}, {"data", links}}},
        {"additionalProperties", true}}},
      {"Comparison",
       {{"type", "object"},
        {"description",
         "Overlaid spectra of runs and the differences of their labelled peaks "
         "(arrays in peaks[] have one element per curve, null where a curve "
         "lacks that peak; deltas are to curve 0)"},
        {"properties",
         {{"spectrum", {{"type", "string"}}},
          {"bearing", {{"type", "integer"}}},
          {"normalized", {{"type", "boolean"}}},
          {"unit", {{"type", {"string", "null"}}}},
          {"reference", {{"type", "string"}}},
          {"curves", {{"type", "array"}, {"items", {{"type", "object"}}}}},
          {"peaks", {{"type", "array"}, {"items", {{"type", "object"}}}}},
          {"warnings", {{"type", "array"}, {"items", {{"type", "string"}}}}}}}}},
      {"Health",
       {{"type", "object"},
        {"properties", {{"status", {{"type", "string"}}}, {"version", {{"type", "string"}}}}}}}};
}

}  // namespace

json SchemaRef(const std::string& name) { return {{"$ref", "#/components/schemas/" + name}}; }

json JsonContent(const json& schema) { return {{"application/json", {{"schema", schema}}}}; }

json ErrorReply(const std::string& description) {
  return {{"description", description}, {"content", JsonContent(SchemaRef("Error"))}};
}

json PathParam(const std::string& name, const std::string& description, json schema) {
  return {{"name", name},
          {"in", "path"},
          {"required", true},
          {"description", description},
          {"schema", std::move(schema)}};
}

json QueryParam(const std::string& name, const std::string& description, json schema) {
  return {{"name", name},
          {"in", "query"},
          {"required", false},
          {"description", description},
          {"schema", std::move(schema)}};
}

json ToJsonSchema2020(const json& schema) {
  if (!schema.is_object()) return schema;
  json out = schema;
  ConvertExclusiveBound(out, "exclusiveMinimum", "minimum");
  ConvertExclusiveBound(out, "exclusiveMaximum", "maximum");
  if (out.value("nullable", false) && out.contains("type") && out["type"].is_string()) {
    out["type"] = {out["type"], "null"};
  }
  out.erase("nullable");
  // Recurse only where a keyword holds schemas (a default value is data, not a schema).
  for (const char* key : {"items", "additionalProperties", "not"}) {
    if (out.contains(key)) out[key] = ToJsonSchema2020(out[key]);
  }
  for (const char* key : {"oneOf", "anyOf", "allOf"}) {
    if (!out.contains(key)) continue;
    for (json& s : out[key]) s = ToJsonSchema2020(s);
  }
  if (out.contains("properties")) {
    for (auto& [name, s] : out["properties"].items()) s = ToJsonSchema2020(s);
  }
  return out;
}

json BuildOpenApi(const HttpRoutes& table, const ExampleValues& examples,
                  const std::string& server_url, bool auth) {
  json paths = json::object();
  for (const Route& route : table.routes) {
    paths[route.pattern][Lower(MethodName(route.method))] = Operation(route, examples);
  }
  json doc = {
      {"openapi", "3.1.0"},
      {"info",
       {{"title", "srblab"},
        {"version", Version()},
        {"description", InfoDescription()},
        {"license", {{"name", kLicenseName}, {"identifier", kLicenseId}}}}},
      {"servers", {{{"url", server_url}, {"description", "the server that sent this document"}}}},
      {"paths", paths},
      {"components",
       {{"schemas", ComponentSchemas()},
        {"securitySchemes",
         {{"bearer",
           {{"type", "http"},
            {"scheme", "bearer"},
            {"description", "The server's --token (SRBLAB_TOKEN), when it has one"}}}}}}}};
  // Without a token the server asks for no credentials: an empty requirement list says so.
  doc["security"] = auth ? json::array({{{"bearer", json::array()}}}) : json::array();
  return doc;
}

}  // namespace srblab::server
