// The OpenAPI 3.1 document of the service (GET /openapi.json), generated from the route table
// (http_routes.h) so that it cannot drift from the routes served, and the small builders the
// table's declarations use for parameters and responses.
//
// OpenAPI 3.1, not 3.0: its schemas are JSON Schema 2020-12, which generic validators and
// linters apply without an OpenAPI-specific dialect. api/ writes its request schemas in the
// OpenAPI 3.0 subset its validator reads (boolean exclusiveMinimum beside minimum, nullable);
// ToJsonSchema2020 translates them here, once, for the document.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "http_routes.h"

namespace srblab::server {

inline constexpr const char* kRunIdPattern = "^[0-9a-f]{8,128}$";

// {"$ref": "#/components/schemas/<name>"}.
nlohmann::json SchemaRef(const std::string& name);
// {"application/json": {"schema": schema}}.
nlohmann::json JsonContent(const nlohmann::json& schema);
// A response object whose body is the error format.
nlohmann::json ErrorReply(const std::string& description);
nlohmann::json PathParam(const std::string& name, const std::string& description,
                         nlohmann::json schema = {{"type", "string"}});
nlohmann::json QueryParam(const std::string& name, const std::string& description,
                          nlohmann::json schema);

// An OpenAPI 3.0 schema as JSON Schema 2020-12: {"minimum": 0, "exclusiveMinimum": true}
// becomes {"exclusiveMinimum": 0}, {"type": "string", "nullable": true} becomes
// {"type": ["string", "null"]}; everything else is kept.
nlohmann::json ToJsonSchema2020(const nlohmann::json& schema);

// The whole document: every route of the table with its examples, servers = [server_url],
// the bearer security scheme (required on every route but the open ones when auth is on).
nlohmann::json BuildOpenApi(const HttpRoutes& table, const ExampleValues& examples,
                            const std::string& server_url, bool auth);

}  // namespace srblab::server
