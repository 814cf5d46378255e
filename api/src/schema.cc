#include "internal/schema.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "srblab/api/service.h"

namespace srblab::api::internal {
namespace {

using nlohmann::json;

std::string Where(const std::string& path) { return path.empty() ? "request body" : path; }

std::string TypeName(const json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return "integer";
  if (v.is_number_float()) return "number";
  return v.type_name();
}

[[noreturn]] void Fail(const std::string& code, const std::string& path,
                       const std::string& message) {
  throw ApiError(400, code, Where(path) + ": " + message, path);
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

json NormalizeNumber(const json& schema, const json& value, const std::string& path) {
  const std::string type = schema.at("type");
  if (!value.is_number())
    Fail("wrong_type", path, "expected a " + type + ", got " + TypeName(value));
  const double v = value.get<double>();
  if (!std::isfinite(v)) Fail("not_finite", path, "must be a finite number");
  if (type == "integer" &&
      !(value.is_number_integer() || value.is_number_unsigned() || v == std::floor(v))) {
    Fail("wrong_type", path, "expected an integer, got " + Num(v));
  }
  const bool has_min = schema.contains("minimum"), has_max = schema.contains("maximum");
  const double lo = has_min ? schema["minimum"].get<double>() : -INFINITY;
  const double hi = has_max ? schema["maximum"].get<double>() : INFINITY;
  const bool ex_lo = schema.value("exclusiveMinimum", false),
             ex_hi = schema.value("exclusiveMaximum", false);
  if ((has_min && (ex_lo ? !(v > lo) : !(v >= lo))) ||
      (has_max && (ex_hi ? !(v < hi) : !(v <= hi)))) {
    std::string range = std::string(has_min ? (ex_lo ? "(" : "[") : "(") +
                        (has_min ? Num(lo) : "-inf") + ", " + (has_max ? Num(hi) : "inf") +
                        (has_max ? (ex_hi ? ")" : "]") : ")");
    Fail("out_of_range", path, Num(v) + " is outside the allowed range " + range);
  }
  if (type == "integer") return json(static_cast<long long>(v));
  return json(v);
}

json NormalizeString(const json& schema, const json& value, const std::string& path) {
  if (!value.is_string()) Fail("wrong_type", path, "expected a string, got " + TypeName(value));
  const std::string s = value.get<std::string>();
  // maxLength counts characters, as JSON Schema says: the UTF-8 bytes that start one.
  const auto characters = static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
  if (schema.contains("maxLength") && characters > schema["maxLength"].get<std::size_t>()) {
    Fail("out_of_range", path, "longer than " + schema["maxLength"].dump() + " characters");
  }
  if (schema.contains("enum")) {
    bool ok = false;
    std::string allowed;
    for (const auto& e : schema["enum"]) {
      ok = ok || e == value;
      allowed += (allowed.empty() ? "" : ", ") + e.get<std::string>();
    }
    if (!ok) Fail("not_allowed", path, "'" + s + "' is not one of: " + allowed);
  }
  return value;
}

json NormalizeArray(const json& schema, const json& value, const std::string& path) {
  if (!value.is_array()) Fail("wrong_type", path, "expected an array, got " + TypeName(value));
  if (schema.contains("maxItems") && value.size() > schema["maxItems"].get<std::size_t>()) {
    throw ApiError(413, "too_many_items",
                   Where(path) + ": " + std::to_string(value.size()) + " items, at most " +
                       schema["maxItems"].dump() + " allowed",
                   path);
  }
  if (schema.contains("minItems") && value.size() < schema["minItems"].get<std::size_t>()) {
    Fail("too_few_items", path, "needs at least " + schema["minItems"].dump() + " items");
  }
  json out = json::array();
  const json& items = schema.at("items");
  // Plain numeric arrays (signals) are checked without building per-item paths.
  if (items.size() == 1 && items.value("type", "") == "number") {
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (!value[i].is_number())
        Fail("wrong_type", IndexPath(path, i), "expected a number, got " + TypeName(value[i]));
      if (!std::isfinite(value[i].get<double>()))
        Fail("not_finite", IndexPath(path, i), "must be a finite number");
    }
    return value;
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    out.push_back(NormalizeWithSchema(items, value[i], IndexPath(path, i)));
  }
  return out;
}

json NormalizeObject(const json& schema, const json& value, const std::string& path) {
  if (!value.is_object()) Fail("wrong_type", path, "expected an object, got " + TypeName(value));
  const json& props = schema.contains("properties") ? schema["properties"] : json::object();
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (!props.contains(it.key())) {
      std::string known;
      for (auto p = props.begin(); p != props.end(); ++p)
        known += (known.empty() ? "" : ", ") + p.key();
      Fail("unknown_field", JoinPath(path, it.key()),
           "unknown field (allowed here: " + (known.empty() ? std::string("none") : known) + ")");
    }
  }
  json out = json::object();
  for (auto p = props.begin(); p != props.end(); ++p) {
    const std::string child = JoinPath(path, p.key());
    if (value.contains(p.key())) {
      out[p.key()] = NormalizeWithSchema(p.value(), value[p.key()], child);
    } else if (p.value().contains("default")) {
      out[p.key()] = NormalizeWithSchema(p.value(), p.value()["default"], child);
    }
  }
  if (schema.contains("required")) {
    for (const auto& r : schema["required"]) {
      if (!out.contains(r.get<std::string>()))
        Fail("missing_field", JoinPath(path, r), "is required");
    }
  }
  return out;
}

}  // namespace

std::string JoinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
std::string IndexPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

int JsonDepth(const nlohmann::json& value) {
  if (!value.is_structured()) return 0;
  int deepest = 0;
  for (const auto& child : value) deepest = std::max(deepest, JsonDepth(child));
  return deepest + 1;
}

nlohmann::json NormalizeWithSchema(const nlohmann::json& schema, const nlohmann::json& value,
                                   const std::string& path) {
  if (schema.contains("oneOf")) {
    for (const auto& alt : schema["oneOf"]) {
      const std::string t = alt.value("type", "");
      const bool matches =
          (t == "string" && value.is_string()) || (t == "object" && value.is_object()) ||
          ((t == "number" || t == "integer") && value.is_number()) ||
          (t == "array" && value.is_array()) || (t == "boolean" && value.is_boolean());
      if (matches) return NormalizeWithSchema(alt, value, path);
    }
    std::string types;
    for (const auto& alt : schema["oneOf"])
      types += (types.empty() ? "" : " or ") + alt.value("type", "?");
    Fail("wrong_type", path, "expected " + types + ", got " + TypeName(value));
  }
  const std::string type = schema.value("type", "");
  if (type == "object") return NormalizeObject(schema, value, path);
  if (type == "array") return NormalizeArray(schema, value, path);
  if (type == "number" || type == "integer") return NormalizeNumber(schema, value, path);
  if (type == "string") return NormalizeString(schema, value, path);
  if (type == "boolean") {
    if (!value.is_boolean())
      Fail("wrong_type", path, "expected true or false, got " + TypeName(value));
    return value;
  }
  return value;
}

nlohmann::json NumberField(double default_value, const std::string& description) {
  return {{"type", "number"}, {"default", default_value}, {"description", description}};
}

nlohmann::json Range(nlohmann::json field, double min, double max, bool exclusive_min) {
  field["minimum"] = min;
  field["maximum"] = max;
  if (exclusive_min) field["exclusiveMinimum"] = true;
  return field;
}

nlohmann::json Vector3Field(const std::string& description, double limit) {
  const nlohmann::json component = {
      {"type", "number"}, {"default", 0.0}, {"minimum", -limit}, {"maximum", limit}};
  return {{"type", "object"},
          {"description", description},
          {"properties", {{"x", component}, {"y", component}, {"z", component}}}};
}

}  // namespace srblab::api::internal
