// ComputeFormHtml (forms.h). The markup conventions the page script reads:
//   - every value of the request is a node: an element with data-kind = object, array, set,
//     numbers, number, integer, string, enum, boolean or oneof; a member of an object has
//     data-key (its property name); data-schema is its schema path ("defects[].depth_mm");
//   - a node's control is the first input, select or textarea inside it; its error slot is its
//     child p.field-error;
//   - an object without a default that may be left out is a fieldset with data-optional, a
//     checkbox in its legend, and disabled while unchecked (a disabled fieldset is left out);
//   - an array of objects keeps its items in div.items, each a div.item, and a <template> of a
//     new item; a oneof keeps one fieldset[data-alt] per alternative, all but one disabled;
//   - an empty number or text field is left out, so the API fills its default.
#include "srblab/web/forms.h"

#include <algorithm>

#include "srblab/web/links.h"
#include "srblab/web/page.h"

namespace srblab::server {

using nlohmann::json;

namespace {

// A numeric array longer than this is not put back into a pre-filled form (a measured signal
// of millions of samples is uploaded again as its file instead).
constexpr std::size_t kMaxPrefilledValues = 20000;
// The field a non-JSON body fills: a CSV (or recorder file) body is the measured signal, the
// other fields come as query parameters (http_util.h ParseRequestBody).
constexpr const char* kUploadedField = "signal";

std::string Scalar(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    std::string text = v.dump();
    if (text.ends_with(".0")) text.resize(text.size() - 2);
    return text;
  }
  return v.dump();
}

std::string NumberList(const json& values) {
  std::string text;
  for (const json& v : values) text += (text.empty() ? "" : ", ") + Scalar(v);
  return text;
}

// "range [0, 1000] mm", "over 0", "default 0.05".
std::string Hint(const json& schema) {
  std::string hint = schema.value("description", "");
  const bool lo = schema.contains("minimum"), hi = schema.contains("maximum");
  if (lo || hi) {
    const bool ex_lo = schema.value("exclusiveMinimum", false) == true;
    const bool ex_hi = schema.value("exclusiveMaximum", false) == true;
    const std::string range =
        std::string(lo ? (ex_lo ? "(" : "[") : "(") + (lo ? Scalar(schema["minimum"]) : "-inf") +
        ", " + (hi ? Scalar(schema["maximum"]) : "inf") + (hi ? (ex_hi ? ")" : "]") : ")");
    hint += (hint.empty() ? "" : "; ") + std::string("range ") + range;
  }
  if (schema.contains("default") && !schema["default"].is_structured()) {
    hint += (hint.empty() ? "" : "; ") + std::string("default ") + Scalar(schema["default"]);
  }
  if (schema.contains("maxItems") && schema.value("type", "") == "array") {
    hint += (hint.empty() ? "" : "; ") + std::string("at most ") + schema["maxItems"].dump();
  }
  return hint.empty() ? "" : "<small class=\"hint\">" + HtmlEscape(hint) + "</small>";
}

const char* const kErrorSlot = "<p class=\"field-error\" role=\"alert\" hidden></p>";

struct Context {
  const RouteEntry& route;
  bool upload = false;  // the route accepts a non-JSON body (a measured signal file)
};

std::string Node(const Context& ctx, const json& schema, const json* value, const std::string& key,
                 const std::string& path, bool required);

std::string NodeAttrs(const char* kind, const std::string& key, const std::string& path) {
  return HtmlAttr("data-kind", kind) + (key.empty() ? "" : HtmlAttr("data-key", key)) +
         HtmlAttr("data-schema", path);
}

std::string Caption(const std::string& key, const std::string& fallback) {
  return HtmlEscape(FieldLabel(key.empty() ? fallback : key));
}

std::string ChildPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string ScalarNode(const json& schema, const json* value, const std::string& key,
                       const std::string& path) {
  const std::string type = schema.value("type", "string");
  const std::string caption = Caption(key, "value");
  std::string control;
  const char* kind = "string";
  if (schema.contains("enum")) {
    kind = "enum";
    control = "<select>";
    if (!value) control += "<option value=\"\">(default)</option>";
    for (const json& option : schema["enum"]) {
      const std::string text = Scalar(option);
      control += "<option" + HtmlAttr("value", text) +
                 (value && *value == option ? " selected" : "") + ">" + HtmlEscape(text) +
                 "</option>";
    }
    control += "</select>";
  } else if (type == "boolean") {
    kind = "boolean";
    control = std::string("<input type=\"checkbox\"") +
              (value && value->is_boolean() && value->get<bool>() ? " checked" : "") + ">";
  } else if (type == "number" || type == "integer") {
    kind = type == "number" ? "number" : "integer";
    control = std::string("<input type=\"text\" inputmode=\"") +
              (type == "number" ? "decimal" : "numeric") + "\"" +
              (value ? HtmlAttr("value", Scalar(*value)) : "") + ">";
  } else {
    control =
        "<input type=\"text\"" +
        (schema.contains("maxLength") ? HtmlAttr("maxlength", schema["maxLength"].dump()) : "") +
        (value && value->is_string() ? HtmlAttr("value", value->get<std::string>()) : "") + ">";
  }
  return "<div class=\"field\"" + NodeAttrs(kind, key, path) + "><label><span class=\"name\">" +
         caption + "</span> " + control + "</label>" + Hint(schema) + kErrorSlot + "</div>\n";
}

// An array of numbers: one text field of comma-separated values; for a route that takes a
// measured signal as a file, the field of that signal offers the upload too.
std::string NumbersNode(const Context& ctx, const json& schema, const json* value,
                        const std::string& key, const std::string& path) {
  const bool signal = ctx.upload && key == kUploadedField;
  std::string text;
  std::string note;
  if (value && value->is_array()) {
    if (value->size() <= kMaxPrefilledValues) {
      text = NumberList(*value);
    } else {
      note = "<small class=\"hint\">The run's " + std::to_string(value->size()) +
             " values are not repeated here: choose the file again.</small>";
    }
  }
  const std::string kind =
      schema["items"].value("type", "number") == "integer" ? "integers" : "numbers";
  std::string html = "<div class=\"field\"" + NodeAttrs("numbers", key, path) +
                     HtmlAttr("data-items", kind) + "><label><span class=\"name\">" +
                     Caption(key, "values") + "</span> ";
  if (signal) {
    html +=
        "<textarea rows=\"3\" placeholder=\"values, separated by commas, spaces or new "
        "lines\">" +
        HtmlEscape(text) + "</textarea></label>" + note;
    std::string types;
    for (api::MediaType t : ctx.route.accepts) {
      if (t == api::MediaType::kJson) continue;
      if (!types.empty()) types += ',';
      types += MediaTypeName(t);
    }
    html += "<label class=\"upload\">or a file <input type=\"file\"" +
            HtmlAttr("accept", ".csv,.txt,.wav,.flac," + types) + HtmlAttr("data-types", types) +
            "></label><small class=\"hint\">A file is sent as it is, with its own content type (" +
            HtmlEscape(types) + "), the other fields as query parameters.</small>";
  } else {
    html += "<input type=\"text\"" + HtmlAttr("value", text) + "></label>" + note;
  }
  return html + Hint(schema) + kErrorSlot + "</div>\n";
}

// An array of enum strings ("include"): one checkbox per value.
std::string SetNode(const json& schema, const json* value, const std::string& key,
                    const std::string& path) {
  std::string html = "<fieldset class=\"set\"" + NodeAttrs("set", key, path) + "><legend>" +
                     Caption(key, "values") + "</legend>";
  for (const json& option : schema["items"]["enum"]) {
    const bool on = value && value->is_array() &&
                    std::find(value->begin(), value->end(), option) != value->end();
    html += "<label><input type=\"checkbox\"" + HtmlAttr("value", Scalar(option)) +
            (on ? " checked" : "") + "> " + HtmlEscape(Scalar(option)) + "</label> ";
  }
  return html + Hint(schema) + kErrorSlot + "</fieldset>\n";
}

std::string ItemHtml(const Context& ctx, const json& items, const json* value,
                     const std::string& path, bool removable) {
  return "<div class=\"item\">" +
         std::string(removable ? "<button type=\"button\" class=\"remove\">Remove</button>" : "") +
         Node(ctx, items, value, "", path, true) + "</div>\n";
}

std::string ArrayNode(const Context& ctx, const json& schema, const json* value,
                      const std::string& key, const std::string& path) {
  const json& items = schema["items"];
  const std::string item_path = path + "[]";
  const std::size_t min = schema.value("minItems", 0u);
  const bool bounded = schema.contains("maxItems");
  const bool fixed = bounded && schema["maxItems"].get<std::size_t>() == min;
  std::string html = "<fieldset class=\"array\"" + NodeAttrs("array", key, path) +
                     (bounded ? HtmlAttr("data-max-items", schema["maxItems"].dump()) : "") +
                     "><legend>" + Caption(key, "items") + "</legend>" + Hint(schema) + kErrorSlot +
                     "<div class=\"items\">\n";
  if (value && value->is_array()) {
    for (const json& item : *value) html += ItemHtml(ctx, items, &item, item_path, !fixed);
  }
  html += "</div>";
  if (!fixed) {
    html += "<template>" + ItemHtml(ctx, items, nullptr, item_path, true) +
            "</template><button type=\"button\" class=\"add\">Add " + HtmlEscape(FieldLabel(key)) +
            " item</button>";
  }
  return html + "</fieldset>\n";
}

std::string ObjectBody(const Context& ctx, const json& schema, const json* value,
                       const std::string& path);

std::string ObjectNode(const Context& ctx, const json& schema, const json* value,
                       const std::string& key, const std::string& path, bool required) {
  const bool optional = !required && !schema.contains("default") && !key.empty();
  const bool on = !optional || (value && value->is_object());
  std::string legend = Caption(key, "object");
  if (optional) {
    legend = "<label><input type=\"checkbox\" class=\"toggle\"" +
             std::string(on ? " checked" : "") + "> " + legend + "</label>";
  }
  return "<fieldset class=\"object\"" + NodeAttrs("object", key, path) +
         (optional ? " data-optional" : "") + (on ? "" : " disabled") + "><legend>" + legend +
         "</legend>" + Hint(schema) + kErrorSlot + ObjectBody(ctx, schema, value, path) +
         "</fieldset>\n";
}

// Which alternative of a oneOf a value is (by its JSON type, as the validator picks it).
std::size_t AlternativeOf(const json& alternatives, const json* value) {
  for (std::size_t i = 0; value && i < alternatives.size(); ++i) {
    const std::string t = alternatives[i].value("type", "");
    if ((t == "string" && value->is_string()) || (t == "object" && value->is_object()) ||
        (t == "array" && value->is_array()) || (t == "boolean" && value->is_boolean()) ||
        ((t == "number" || t == "integer") && value->is_number())) {
      return i;
    }
  }
  return 0;
}

std::string OneOfNode(const Context& ctx, const json& schema, const json* value,
                      const std::string& key, const std::string& path) {
  const json& alternatives = schema["oneOf"];
  const std::size_t chosen = AlternativeOf(alternatives, value);
  std::string choose = "<select class=\"choose\">";
  for (std::size_t i = 0; i < alternatives.size(); ++i) {
    choose += "<option" + HtmlAttr("value", std::to_string(i)) + (i == chosen ? " selected" : "") +
              ">" +
              HtmlEscape(alternatives[i].value("description", "option " + std::to_string(i))) +
              "</option>";
  }
  choose += "</select>";
  std::string html = "<fieldset class=\"oneof\"" + NodeAttrs("oneof", key, path) + "><legend>" +
                     Caption(key, "value") + " " + choose + "</legend>" + Hint(schema) + kErrorSlot;
  for (std::size_t i = 0; i < alternatives.size(); ++i) {
    html += "<fieldset class=\"alt\"" + HtmlAttr("data-alt", std::to_string(i)) +
            (i == chosen ? "" : " disabled hidden") + ">" +
            Node(ctx, alternatives[i], i == chosen ? value : nullptr, "", path, true) +
            "</fieldset>\n";
  }
  return html + "</fieldset>\n";
}

bool IsCompound(const json& schema) {
  const std::string type = schema.value("type", "");
  return schema.contains("oneOf") || type == "object" || type == "array";
}

// The members of an object: the label first, then plain fields, then groups.
std::string ObjectBody(const Context& ctx, const json& schema, const json* value,
                       const std::string& path) {
  const json props = schema.value("properties", json::object());
  const json required = schema.value("required", json::array());
  std::vector<std::string> order;
  if (props.contains("label")) order.push_back("label");
  for (int compound = 0; compound < 2; ++compound) {
    for (const auto& [name, prop] : props.items()) {
      if (name != "label" && IsCompound(prop) == (compound == 1)) order.push_back(name);
    }
  }
  std::string html;
  for (const std::string& name : order) {
    const json* v =
        value && value->is_object() && value->contains(name) ? &(*value)[name] : nullptr;
    const bool is_required = std::find(required.begin(), required.end(), name) != required.end();
    html += Node(ctx, props[name], v, name, ChildPath(path, name), is_required);
  }
  return html;
}

std::string Node(const Context& ctx, const json& schema, const json* value, const std::string& key,
                 const std::string& path, bool required) {
  if (!value && schema.contains("default")) value = &schema["default"];
  if (schema.contains("oneOf")) return OneOfNode(ctx, schema, value, key, path);
  const std::string type = schema.value("type", "");
  if (type == "object") return ObjectNode(ctx, schema, value, key, path, required);
  if (type == "array") {
    const json& items = schema["items"];
    const std::string item_type = items.value("type", "");
    if (item_type == "string" && items.contains("enum")) return SetNode(schema, value, key, path);
    if (item_type == "number" || item_type == "integer") {
      return NumbersNode(ctx, schema, value, key, path);
    }
    return ArrayNode(ctx, schema, value, key, path);
  }
  return ScalarNode(schema, value, key, path);
}

}  // namespace

std::string ComputeFormHtml(const RouteEntry& route, const json& values) {
  Context ctx{.route = route};
  for (api::MediaType t : route.accepts) ctx.upload = ctx.upload || t != api::MediaType::kJson;
  const json* prefill = values.is_object() ? &values : nullptr;
  const std::string name = route.compute ? route.compute->name : route.label;
  std::string accepts;
  for (api::MediaType t : route.accepts) {
    if (!accepts.empty()) accepts += ' ';
    accepts += MediaTypeName(t);
  }
  return "<form class=\"compute\" novalidate" + HtmlAttr("data-route", name) +
         HtmlAttr("data-path", route.pattern) + HtmlAttr("data-accepts", accepts) +
         HtmlAttr("data-stored", route.compute && route.compute->stored ? "1" : "0") + ">\n" +
         "<p class=\"form-error\" role=\"alert\" hidden></p>\n<div data-kind=\"object\" "
         "data-schema=\"\" class=\"root\">\n" +
         ObjectBody(ctx, route.schema, prefill, "") +
         "</div>\n<p class=\"actions\"><button type=\"submit\">" +
         (route.kind == api::RouteKind::kJob ? "Queue the job" : "Compute") +
         "</button> <span class=\"form-status\" role=\"status\"></span></p>\n"
         "<div class=\"form-result\" hidden></div>\n</form>\n";
}

}  // namespace srblab::server
