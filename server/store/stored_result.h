// The stored form of a result (both run store backends, run_store.h): a small JSON document and
// one blob of raw little-endian IEEE-754 float64 values, the big arrays of doubles taken out of
// the document. A 1 s force profile is about 140 000 doubles in 10 arrays and a few hundred
// other values: its document is a few KiB of readable JSON, its blob 8 bytes a value, and
// writing it is a copy rather than a walk that encodes each number.
//
// In the document each array taken out is {"$f64": [first, count]}: `count` values from value
// index `first` of the blob. A double JSON text cannot hold (NaN, ±infinity) is taken out the
// same way alone, as {"$f64": first}, wherever it is. Arrays of doubles of at least
// kMinBlobArrayLength values go to the blob, and so does every packed array (api::PackDoubles)
// of any length; shorter ones, integers and mixed arrays stay. Decoding gives back the same JSON
// value, every double bit for bit, with packed arrays as the arrays of numbers they pack.
//
// A result this cannot encode exactly (a string that is not UTF-8, another binary value, an object
// whose key is "$f64") is stored whole as CBOR in the document's place (`cbor`), as every result
// was before schema version 3; DecodeStoredResult reads that form as well.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace srblab::server {

// Arrays of doubles shorter than this stay in the document: a placeholder costs about as much.
inline constexpr std::size_t kMinBlobArrayLength = 16;

struct StoredResult {
  std::string document;         // JSON text with placeholders; empty when `cbor` holds the result
  std::vector<uint8_t> arrays;  // the values taken out, 8 bytes each, little-endian
  std::vector<uint8_t> cbor;    // the whole result as CBOR, only when it cannot be encoded so

  // The bytes a store writes for it (run_store.h: part of a run's size).
  int64_t Bytes() const {
    return static_cast<int64_t>(document.size() + arrays.size() + cbor.size());
  }
};

StoredResult EncodeStoredResult(const nlohmann::json& result);

// The result from its stored columns: the document with its blob, or the older CBOR form.
// @throws nlohmann::json::exception (parse or CBOR errors) or StoreError for a placeholder that
// points outside the blob.
nlohmann::json DecodeStoredResult(std::string_view document, std::span<const uint8_t> arrays);
nlohmann::json DecodeStoredResult(std::span<const uint8_t> cbor);

}  // namespace srblab::server
