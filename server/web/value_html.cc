// ValueText, ParameterTableHtml and ResultHtml (value_html.h).
#include "value_html.h"

#include <algorithm>
#include <set>
#include <vector>

#include "srblab/web/page.h"

namespace srblab::server {

using nlohmann::json;

namespace {

constexpr std::size_t kShownArrayValues = 8;  // of a numeric array, in a cell
constexpr std::size_t kMaxTableRows = 60;     // of an array of objects
constexpr std::size_t kMaxSections = 8;       // elements of an array shown one section each
constexpr int kMaxDepth = 4;

std::string Join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// A value a table cell can hold: a scalar or an array of scalars.
bool IsCell(const json& v) { return !v.is_structured() || IsScalarArray(v); }

void Flatten(const json& value, const std::string& path,
             std::vector<std::pair<std::string, const json*>>& out) {
  if (value.is_object() && !value.empty()) {
    for (const auto& [k, v] : value.items()) Flatten(v, Join(path, k), out);
  } else if (value.is_array() && !IsScalarArray(value)) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      Flatten(value[i], path + "[" + std::to_string(i) + "]", out);
    }
  } else {
    out.emplace_back(path, &value);
  }
}

std::string Row(const std::string& name, const std::string& value) {
  return "<tr><th scope=\"row\">" + HtmlEscape(name) + "</th><td>" + HtmlEscape(value) +
         "</td></tr>\n";
}

std::string Heading(int depth, const std::string& text) {
  const char level = static_cast<char>('0' + std::min(6, depth + 3));
  std::string html = "<h";
  html += level;
  html += '>';
  html += HtmlEscape(text);
  html += "</h";
  html += level;
  html += ">\n";
  return html;
}

// A table of an array of objects: one column per scalar member.
std::string ObjectsTable(const json& array) {
  // A peak's frequency and label read first.
  std::vector<std::string> columns;
  std::set<std::string> seen;
  for (const char* first : {"f_hz", "label"}) {
    if (!array.empty() && array[0].is_object() && array[0].contains(first)) {
      columns.push_back(first);
      seen.insert(first);
    }
  }
  for (const json& row : array) {
    for (const auto& [k, v] : row.items()) {
      if (IsCell(v) && seen.insert(k).second) columns.push_back(k);
    }
  }
  std::string html = "<table class=\"values\"><thead><tr>";
  for (const auto& c : columns) html += "<th scope=\"col\">" + HtmlEscape(FieldLabel(c)) + "</th>";
  html += "</tr></thead><tbody>\n";
  for (std::size_t r = 0; r < array.size() && r < kMaxTableRows; ++r) {
    html += "<tr>";
    for (const auto& c : columns) {
      html += "<td>" + (array[r].contains(c) ? HtmlEscape(ValueText(array[r][c])) : "") + "</td>";
    }
    html += "</tr>\n";
  }
  html += "</tbody></table>\n";
  if (array.size() > kMaxTableRows) {
    html += "<p class=\"note\">" + std::to_string(array.size() - kMaxTableRows) +
            " more rows: see the JSON or the CSV tables.</p>\n";
  }
  return html;
}

bool HasCompoundMembers(const json& array) {
  for (const json& row : array) {
    for (const auto& [k, v] : row.items()) {
      if (!IsCell(v)) return true;
    }
  }
  return false;
}

std::string Section(const std::string& name, const json& value, int depth);

// The scalar members of an object as one table, then its compound members as sections.
std::string ObjectHtml(const json& object, int depth) {
  std::string rows, sections;
  for (const auto& [k, v] : object.items()) {
    if (IsCell(v)) {
      rows += Row(FieldLabel(k), ValueText(v));
    } else if (depth < kMaxDepth) {
      sections += Section(k, v, depth + 1);
    }
  }
  return (rows.empty() ? "" : "<table class=\"values\"><tbody>\n" + rows + "</tbody></table>\n") +
         sections;
}

std::string Section(const std::string& name, const json& value, int depth) {
  std::string html = Heading(depth, FieldLabel(name));
  if (value.is_object()) return html + ObjectHtml(value, depth);
  if (value.empty()) return html + "<p class=\"note\">none</p>\n";
  bool objects = true;
  for (const json& v : value) objects = objects && v.is_object();
  if (!objects) return html + "<p>" + HtmlEscape(ValueText(value)) + "</p>\n";
  if (!HasCompoundMembers(value)) return html + ObjectsTable(value);
  for (std::size_t i = 0; i < value.size() && i < kMaxSections; ++i) {
    html +=
        Heading(depth + 1, name + "[" + std::to_string(i) + "]") + ObjectHtml(value[i], depth + 1);
  }
  return html;
}

}  // namespace

bool IsScalarArray(const json& v) {
  if (!v.is_array()) return false;
  for (const json& x : v) {
    if (x.is_structured()) return false;
  }
  return true;
}

std::string ValueText(const json& value) {
  if (value.is_null()) return "null";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_integer() || value.is_number_unsigned()) return value.dump();
  if (value.is_number()) return DisplayNumber(value.get<double>());
  if (value.is_array()) {
    std::string text;
    for (std::size_t i = 0; i < value.size() && i < kShownArrayValues; ++i) {
      text += (i ? ", " : "") + ValueText(value[i]);
    }
    if (value.size() > kShownArrayValues) {
      return std::to_string(value.size()) + " values: " + text + ", …";
    }
    return value.empty() ? "(none)" : text;
  }
  return value.dump();
}

std::string PathLabel(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t bracket = path.find_last_of(']');
  const std::size_t cut = dot == std::string::npos ? 0 : dot + 1;
  if (bracket != std::string::npos && bracket + 1 == path.size()) return path;
  return path.substr(0, cut) + FieldLabel(path.substr(cut));
}

std::string ParameterTableHtml(const json& request) {
  std::vector<std::pair<std::string, const json*>> leaves;
  Flatten(request, "", leaves);
  std::string html =
      "<table class=\"parameters\"><thead><tr><th scope=\"col\">field</th>"
      "<th scope=\"col\">value</th></tr></thead><tbody>\n";
  for (const auto& [path, value] : leaves) html += Row(PathLabel(path), ValueText(*value));
  return html + "</tbody></table>\n";
}

std::string ResultHtml(const json& result) {
  if (!result.is_object()) return "<p>" + HtmlEscape(ValueText(result)) + "</p>\n";
  std::string html;
  std::string rows;
  for (const auto& [k, v] : result.items()) {
    if (k == "diagnosis" || k == "warnings") continue;
    if (IsCell(v)) rows += Row(FieldLabel(k), ValueText(v));
  }
  if (!rows.empty())
    html += "<table class=\"values summary\"><tbody>\n" + rows + "</tbody></table>\n";
  for (const auto& [k, v] : result.items()) {
    if (k == "diagnosis" || k == "warnings" || IsCell(v)) continue;
    html += Section(k, v, 0);
  }
  return html;
}

}  // namespace srblab::server
