// A result as a small JSON document and a blob of float64 values (stored_result.h).
#include "stored_result.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "srblab/api/service.h"
#include "srblab/store/run_store.h"

namespace srblab::server {
namespace {

using nlohmann::json;

constexpr const char* kPlaceholderKey = "$f64";
constexpr std::size_t kValueBytes = sizeof(double);
static_assert(std::numeric_limits<double>::is_iec559, "the blob holds IEEE-754 binary64 values");

// Thrown inside the encoder for a result the document form cannot hold exactly.
struct NotEncodable {};

void PutValue(double v, uint8_t* out) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out, &v, kValueBytes);
  } else {
    const auto bits = std::bit_cast<uint64_t>(v);
    for (std::size_t i = 0; i < kValueBytes; ++i) out[i] = static_cast<uint8_t>(bits >> (8 * i));
  }
}

double GetValue(const uint8_t* in) {
  if constexpr (std::endian::native == std::endian::little) {
    double v;
    std::memcpy(&v, in, kValueBytes);
    return v;
  } else {
    uint64_t bits = 0;
    for (std::size_t i = 0; i < kValueBytes; ++i) bits |= static_cast<uint64_t>(in[i]) << (8 * i);
    return std::bit_cast<double>(bits);
  }
}

bool AllDoubles(const json::array_t& array) {
  for (const json& v : array) {
    if (!v.is_number_float()) return false;
  }
  return true;
}

class Encoder {
 public:
  explicit Encoder(std::vector<uint8_t>& blob) : blob_(blob) {}

  json Encode(const json& node) {
    switch (node.type()) {
      case json::value_t::object: {
        json out = json::object();
        for (auto it = node.begin(); it != node.end(); ++it) {
          if (it.key() == kPlaceholderKey) throw NotEncodable{};
          out.emplace(it.key(), Encode(it.value()));
        }
        return out;
      }
      case json::value_t::array: {
        // The vector itself: nlohmann's iterators cost more than the copy of a value.
        const auto& array = node.get_ref<const json::array_t&>();
        if (array.size() >= kMinBlobArrayLength && AllDoubles(array)) return TakeOut(array);
        json::array_t out;
        out.reserve(array.size());
        for (const json& v : array) out.push_back(Encode(v));
        return out;
      }
      case json::value_t::number_float: {
        const double v = node.get<double>();
        if (std::isfinite(v)) return node;
        const std::size_t first = Append(1);
        PutValue(v, &blob_[first * kValueBytes]);
        return json{{kPlaceholderKey, first}};
      }
      case json::value_t::binary:
        if (!api::IsPackedDoubles(node)) throw NotEncodable{};
        return TakeOutPacked(node.get_binary());
      default:
        return node;
    }
  }

 private:
  // Room for `count` more values; returns the index of the first.
  std::size_t Append(std::size_t count) {
    const std::size_t first = blob_.size() / kValueBytes;
    blob_.resize(blob_.size() + count * kValueBytes);
    return first;
  }

  json TakeOut(const json::array_t& array) {
    const std::size_t first = Append(array.size());
    uint8_t* out = &blob_[first * kValueBytes];
    for (const json& v : array) {
      PutValue(v.get_ref<const json::number_float_t&>(), out);
      out += kValueBytes;
    }
    return json{{kPlaceholderKey, json::array({first, array.size()})}};
  }

  // A packed array (api::PackDoubles) holds the doubles in this machine's order.
  json TakeOutPacked(const json::binary_t& bytes) {
    const std::size_t count = bytes.size() / kValueBytes;
    const std::size_t first = Append(count);
    uint8_t* out = &blob_[first * kValueBytes];
    if constexpr (std::endian::native == std::endian::little) {
      if (count) std::memcpy(out, bytes.data(), count * kValueBytes);
    } else {
      for (std::size_t i = 0; i < count; ++i) {
        double v;
        std::memcpy(&v, bytes.data() + i * kValueBytes, kValueBytes);
        PutValue(v, out + i * kValueBytes);
      }
    }
    return json{{kPlaceholderKey, json::array({first, count})}};
  }

  std::vector<uint8_t>& blob_;
};

class Decoder {
 public:
  explicit Decoder(std::span<const uint8_t> blob) : blob_(blob) {}

  // Replaces every placeholder below `node` by its values.
  void Decode(json& node) const {
    if (node.is_object()) {
      if (node.size() == 1) {
        if (auto it = node.find(kPlaceholderKey); it != node.end()) {
          node = Values(*it);
          return;
        }
      }
      for (auto& [key, value] : node.items()) Decode(value);
    } else if (node.is_array()) {
      for (json& v : node) Decode(v);
    }
  }

 private:
  json Values(const json& where) const {
    const bool scalar = where.is_number_unsigned();
    if (!scalar && !(where.is_array() && where.size() == 2 && where[0].is_number_unsigned() &&
                     where[1].is_number_unsigned())) {
      throw StoreError("stored result: malformed array placeholder " + where.dump());
    }
    const std::size_t first = scalar ? where.get<std::size_t>() : where[0].get<std::size_t>();
    const std::size_t count = scalar ? 1 : where[1].get<std::size_t>();
    const std::size_t stored = blob_.size() / kValueBytes;
    if (first > stored || count > stored - first) {
      throw StoreError("stored result: values " + std::to_string(first) + "+" +
                       std::to_string(count) + " lie outside its " + std::to_string(stored) +
                       "-value blob");
    }
    const uint8_t* in = blob_.data() + first * kValueBytes;
    if (scalar) return GetValue(in);
    json::array_t values;
    values.reserve(count);
    for (std::size_t i = 0; i < count; ++i, in += kValueBytes) values.emplace_back(GetValue(in));
    return json(std::move(values));
  }

  std::span<const uint8_t> blob_;
};

StoredResult AsCbor(const json& result) {
  StoredResult out;
  out.cbor = json::to_cbor(result);
  return out;
}

}  // namespace

StoredResult EncodeStoredResult(const json& result) {
  StoredResult out;
  try {
    out.document = Encoder(out.arrays).Encode(result).dump();  // strict: UTF-8 or it throws
  } catch (const NotEncodable&) {
    return AsCbor(result);
  } catch (const json::type_error&) {
    return AsCbor(result);
  }
  return out;
}

json DecodeStoredResult(std::string_view document, std::span<const uint8_t> arrays) {
  json result = json::parse(document);
  Decoder(arrays).Decode(result);
  return result;
}

json DecodeStoredResult(std::span<const uint8_t> cbor) { return json::from_cbor(cbor); }

}  // namespace srblab::server
