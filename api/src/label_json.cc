#include "internal/label_json.h"

#include <cstdint>
#include <cstdio>
#include <string>

#include "srblab/api/service.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

// Decodes the code point at s[i], advancing i; returns -1 for bytes that are not UTF-8.
int32_t NextCodePoint(const std::string& s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  int length = 0;
  int32_t cp = 0;
  if (lead < 0x80) {
    ++i;
    return lead;
  } else if ((lead & 0xE0) == 0xC0) {
    length = 2;
    cp = lead & 0x1F;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3;
    cp = lead & 0x0F;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4;
    cp = lead & 0x07;
  } else {
    return -1;
  }
  if (i + length > s.size()) return -1;
  for (int k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return -1;
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  // Overlong forms, surrogates and values past U+10FFFF are not UTF-8 either.
  static constexpr int32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kSmallest[length] || (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF) return -1;
  i += length;
  return cp;
}

bool IsRefused(int32_t cp) {
  return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F) || (cp >= 0x202A && cp <= 0x202E) ||
         (cp >= 0x2066 && cp <= 0x2069);
}

}  // namespace

json LabelFieldSchema() {
  return {{"type", "string"},
          {"maxLength", kMaxLabelCharacters},
          {"description",
           "free text naming the run (\"pump 3, drive end\"): stored with it and shown on its "
           "page and in the run list; part of the run id. No control characters"}};
}

void CheckLabel(const json& request) {
  if (!request.is_object() || !request.contains("label")) return;
  const std::string& label = request["label"].get_ref<const std::string&>();
  std::size_t i = 0, characters = 0;
  while (i < label.size()) {
    const int32_t cp = NextCodePoint(label, i);
    ++characters;
    if (cp < 0) {
      throw ApiError(400, "invalid_text",
                     "label: not valid UTF-8 (at character " + std::to_string(characters) + ")",
                     "label");
    }
    if (IsRefused(cp)) {
      char code[16];
      std::snprintf(code, sizeof code, "U+%04X", static_cast<unsigned>(cp));
      throw ApiError(400, "invalid_text",
                     "label: control character " + std::string(code) + " at character " +
                         std::to_string(characters) + " (a label is one line of plain text)",
                     "label");
    }
  }
}

}  // namespace srblab::api::internal
