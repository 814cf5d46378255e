// A strict validator and normaliser for the JSON Schema subset (OpenAPI 3.0 flavour) that the
// route schemas use: the single validation layer of every request.
//
// Supported keywords: type (object, array, number, integer, string, boolean), properties,
// required, default, minimum, maximum, exclusiveMinimum/exclusiveMaximum (3.0 booleans), enum,
// items, minItems, maxItems, maxLength, oneOf (picked by JSON type), description, x-default-note.
// Objects never accept unknown properties. Normalising fills every default recursively, so the
// output is the canonical request the run id hashes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace srblab::api::internal {

// Validates value against schema at JSON path `path` ("" for the root) and returns it with
// defaults filled. @throws ApiError 400 (unknown_field, wrong_type, not_finite, out_of_range,
// not_allowed, missing_field, too_many_items) naming the path and what is allowed.
nlohmann::json NormalizeWithSchema(const nlohmann::json& schema, const nlohmann::json& value,
                                   const std::string& path);

// "a.b", "a[3]" path building.
std::string JoinPath(const std::string& parent, const std::string& key);
std::string IndexPath(const std::string& parent, std::size_t index);

// Depth of nesting of a JSON value (objects and arrays), for the depth limit.
int JsonDepth(const nlohmann::json& value);

// Schema builders used by the route tables.
nlohmann::json NumberField(double default_value, const std::string& description);
nlohmann::json Range(nlohmann::json field, double min, double max, bool exclusive_min = false);
// Largest force accepted anywhere (N): far past any bearing's static capacity (the engine flags
// loads above the ISO 76 limit); the bound only keeps the solvers in floating-point range.
inline constexpr double kMaxLoadN = 1e8;

// An {x, y, z} object whose absent components are 0, each within [−limit, limit]. Add a
// "default" to the result for the value used when the whole object is absent.
nlohmann::json Vector3Field(const std::string& description, double limit);

}  // namespace srblab::api::internal
