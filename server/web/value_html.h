// JSON values as HTML tables, for the pages: a request as a parameter table (each field's unit
// from its name), a result's key values and peak lists as tables, and the shared helpers of the
// run pages. Every text that comes from a request or a result is escaped here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace srblab::server {

// A scalar as a cell shows it; a numeric array as "3 values: 0.05, 0.1, 0.15" (long ones cut).
std::string ValueText(const nlohmann::json& value);

// Every leaf of a request as one row "path | value", units from the field names.
std::string ParameterTableHtml(const nlohmann::json& request);

// The values of a (trimmed) result: its scalars, small objects and arrays of objects (peaks,
// cases) as tables, nested ones as sections. Big numeric arrays are counted, not shown.
std::string ResultHtml(const nlohmann::json& result);

// An array of scalars only (false for anything but an array).
bool IsScalarArray(const nlohmann::json& v);

// "defects[0].depth_mm" as the parameter table shows a path: the last name with its unit.
std::string PathLabel(const std::string& path);

}  // namespace srblab::server
