// The stored form of a result (server/stored_result.h): a JSON document with the big arrays of
// doubles in a float64 blob. The round trip is checked bit for bit against the input (doubles
// compared by their bit patterns, so that NaN, -0 and subnormals count), the blob against the
// IEEE-754 little-endian bytes written out by hand, and the forms the document cannot hold fall
// back to CBOR.
#include "stored_result.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "srblab/api/service.h"
#include "srblab/store/run_store.h"

namespace srblab::server {
namespace {

using nlohmann::json;

// True when a and b are the same JSON value with every double of the same bit pattern (json's
// operator== calls NaN unequal to itself and -0 equal to 0).
bool BitIdentical(const json& a, const json& b) {
  if (a.is_number_float() || b.is_number_float()) {
    return a.is_number_float() && b.is_number_float() &&
           std::bit_cast<uint64_t>(a.get<double>()) == std::bit_cast<uint64_t>(b.get<double>());
  }
  if (a.type() != b.type() && !(a.is_number_integer() && b.is_number_integer())) return false;
  if (a.is_object()) {
    if (a.size() != b.size()) return false;
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key()) || !BitIdentical(it.value(), b[it.key()])) return false;
    }
    return true;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!BitIdentical(a[i], b[i])) return false;
    }
    return true;
  }
  return a == b;
}

json Ramp(std::size_t n, double step) {
  json values = json::array();
  for (std::size_t i = 0; i < n; ++i) values.push_back(static_cast<double>(i) * step);
  return values;
}

TEST(StoredResult, BigArraysOfDoublesGoToTheBlobAndComeBackBitForBit) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  json awkward = Ramp(kMinBlobArrayLength, 0.1);
  awkward[1] = kNaN;
  awkward[2] = -kInf;
  awkward[3] = -0.0;
  awkward[4] = std::numeric_limits<double>::denorm_min();
  awkward[5] = std::numeric_limits<double>::max();
  const json result = {
      {"force", {{"t_s", Ramp(20000, 1.0 / 20000)}, {"y_N", awkward}}},
      {"peaks", {{{"f_hz", 115.95}, {"amplitude_N", 347.8}, {"label", "BPFO"}}}},
      {"short", {1.5, -2.25}},
      {"rows", Ramp(40, 1.0)},  // doubles with whole values stay doubles
      {"ints", json::array({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17})},
      {"lonely_nan", kNaN},
      {"nothing", nullptr},
      {"text", "µm ± π"}};
  const StoredResult stored = EncodeStoredResult(result);
  ASSERT_TRUE(stored.cbor.empty()) << "this result has the document form";
  EXPECT_EQ(stored.arrays.size(), (20000 + kMinBlobArrayLength + 40 + 1) * sizeof(double));
  EXPECT_LT(stored.document.size(), 1000u) << stored.document;
  EXPECT_EQ(stored.document.find("0.1"), std::string::npos) << "no big array left in the text";
  const json back = DecodeStoredResult(stored.document, stored.arrays);
  EXPECT_TRUE(BitIdentical(back, result)) << back.dump();
  EXPECT_TRUE(back["ints"][0].is_number_integer()) << "integers stay in the document as they are";
  EXPECT_TRUE(back["rows"][0].is_number_float());
  EXPECT_EQ(stored.Bytes(), static_cast<int64_t>(stored.document.size() + stored.arrays.size()));
}

TEST(StoredResult, TheBlobIsLittleEndianBinary64) {
  json result = {{"v", Ramp(kMinBlobArrayLength, 1.0)}};
  result["v"][1] = -2.5;  // sign 1, exponent 0x400, fraction 0x4000000000000: 0xC004000000000000
  const StoredResult stored = EncodeStoredResult(result);
  ASSERT_EQ(stored.arrays.size(), kMinBlobArrayLength * 8);
  const std::vector<uint8_t> expected = {0, 0, 0, 0, 0, 0, 0x04, 0xC0};
  EXPECT_EQ(std::vector<uint8_t>(stored.arrays.begin() + 8, stored.arrays.begin() + 16), expected);
  EXPECT_EQ(stored.document, R"({"v":{"$f64":[0,16]}})");
}

TEST(StoredResult, PackedArraysAreStoredAsTheArraysTheyPack) {
  const std::vector<double> values = {0.25, -1e-300, 3.0};  // shorter than the threshold
  const json packed = {{"spectrum", {{"y_N", api::PackDoubles(values)}}}};
  const json plain = {{"spectrum", {{"y_N", values}}}};
  const StoredResult from_packed = EncodeStoredResult(packed);
  EXPECT_EQ(from_packed.arrays.size(), values.size() * sizeof(double));
  EXPECT_TRUE(BitIdentical(DecodeStoredResult(from_packed.document, from_packed.arrays), plain));
  json unpacked = packed;
  api::UnpackArrays(unpacked);
  EXPECT_TRUE(BitIdentical(unpacked, plain));
}

TEST(StoredResult, WhatTheDocumentCannotHoldIsStoredAsCbor) {
  const json placeholder_key = {{"$f64", 3}};
  const json not_utf8 = {{"label", std::string("\xff\xfe")}};
  const json other_binary = {{"b", json::binary({1, 2, 3})}};
  for (const json& result : {placeholder_key, not_utf8, other_binary}) {
    const StoredResult stored = EncodeStoredResult(result);
    EXPECT_TRUE(stored.document.empty());
    EXPECT_TRUE(stored.arrays.empty());
    ASSERT_FALSE(stored.cbor.empty());
    EXPECT_EQ(DecodeStoredResult(stored.cbor), result);
    EXPECT_EQ(stored.Bytes(), static_cast<int64_t>(json::to_cbor(result).size()));
  }
}

TEST(StoredResult, APlaceholderOutsideItsBlobIsAStoreError) {
  const std::vector<uint8_t> two_values(16, 0);
  EXPECT_THROW(DecodeStoredResult(R"({"v":{"$f64":[1,2]}})", two_values), StoreError);
  EXPECT_THROW(DecodeStoredResult(R"({"v":{"$f64":[0,"x"]}})", two_values), StoreError);
  EXPECT_NO_THROW(DecodeStoredResult(R"({"v":{"$f64":[0,2]}})", two_values));
}

}  // namespace
}  // namespace srblab::server
