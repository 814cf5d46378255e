// Request fields from name=value parameters: how the query of a CSV, WAV or FLAC upload (and
// `srblab run --field`, server/cli/) gives the fields of a signal request besides its samples.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace srblab::server {

// A query parameter's value as JSON: a number or literal if it parses as one, else a string.
nlohmann::json QueryValue(const std::string& text);
// Query parameters as the request fields of a signal body (CSV, WAV, FLAC): values through
// QueryValue, a dotted name a nested field ("bearing.rows=1" is {"bearing": {"rows": 1}}).
// @throws api::ApiError 400 for an empty name part, or a field given a value and fields.
nlohmann::json FieldsFromParameters(const std::multimap<std::string, std::string>& params);

}  // namespace srblab::server
