// The free-text label of a compute request: kept in the normalized request (so in the run id),
// absent when not given (so no existing run id moves), bounded in characters, not bytes, and
// refused with control or bidirectional-override characters.
#include <gtest/gtest.h>

#include <string>

#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;

std::string Repeat(const std::string& piece, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += piece;
  return out;
}

ApiError Refusal(const json& body) {
  try {
    NormalizeRequest("force-profile", body);
  } catch (const ApiError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << body.dump();
  return ApiError(0, "", "");
}

TEST(Label, EveryComputeRouteTakesOne) {
  for (const RouteInfo& route : ComputeRoutes()) {
    ASSERT_TRUE(route.request_schema["properties"].contains("label")) << route.name;
    EXPECT_EQ(route.request_schema["properties"]["label"]["type"], "string") << route.name;
  }
}

TEST(Label, IsPartOfTheRunIdAndAbsentWhenNotGiven) {
  const json plain = NormalizeRequest("equilibrium", json::object());
  EXPECT_FALSE(plain.contains("label"));
  const json a = NormalizeRequest("equilibrium", {{"label", "pump 3, drive end"}});
  const json b = NormalizeRequest("equilibrium", {{"label", "pump 4, drive end"}});
  EXPECT_EQ(a["label"], "pump 3, drive end");
  // The same computation under two labels is two runs, and neither is the unlabelled one.
  EXPECT_NE(RunId("equilibrium", a), RunId("equilibrium", b));
  EXPECT_NE(RunId("equilibrium", a), RunId("equilibrium", plain));
  json without = a;
  without.erase("label");
  EXPECT_EQ(without, plain);
}

TEST(Label, LengthIsCountedInCharacters) {
  // "ä" is two bytes of UTF-8: 200 of them are 400 bytes and one label of 200 characters.
  EXPECT_NO_THROW(NormalizeRequest("force-profile", {{"label", Repeat("ä", 200)}}));
  const ApiError e = Refusal({{"label", Repeat("ä", 201)}});
  EXPECT_EQ(e.status(), 400);
  EXPECT_EQ(e.code(), "out_of_range");
  EXPECT_EQ(e.field(), "label");
}

TEST(Label, MarkupIsPlainTextHere) {
  // Escaping is the pages' work (tests/http/pages_test.cc): the API keeps the text as sent.
  const json n = NormalizeRequest("force-profile", {{"label", "<script>alert(1)</script>"}});
  EXPECT_EQ(n["label"], "<script>alert(1)</script>");
}

TEST(Label, ControlAndBidiOverrideCharactersAreRefused) {
  const std::pair<std::string, std::string> cases[] = {{"line\nbreak", "U+000A"},
                                                       {"tab\there", "U+0009"},
                                                       {"del\x7f", "U+007F"},
                                                       {"c1 \xc2\x85 next line", "U+0085"},
                                                       {"rtl \xe2\x80\xae override", "U+202E"},
                                                       {"isolate \xe2\x81\xa6", "U+2066"}};
  for (const auto& [label, code] : cases) {
    const ApiError e = Refusal({{"label", label}});
    EXPECT_EQ(e.status(), 400) << code;
    EXPECT_EQ(e.code(), "invalid_text") << code;
    EXPECT_EQ(e.field(), "label") << code;
    EXPECT_NE(std::string(e.what()).find(code), std::string::npos) << e.what();
  }
  // Other non-ASCII text is a label like any other.
  EXPECT_NO_THROW(NormalizeRequest("force-profile", {{"label", "Pumpe 3, Antriebsseite — 東"}}));
}

}  // namespace
}  // namespace srblab::api
