// Packed arrays of doubles inside result JSON (service.h).
#include <cstring>
#include <stdexcept>

#include "internal/routes.h"
#include "srblab/api/service.h"

namespace srblab::api {

using nlohmann::json;

json PackDoubles(std::span<const double> values) {
  json::binary_t::container_type bytes(values.size_bytes());
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), values.size_bytes());
  return json::binary(std::move(bytes), kPackedDoubles);
}

bool IsPackedDoubles(const json& value) {
  if (!value.is_binary()) return false;
  const json::binary_t& binary = value.get_binary();
  return binary.has_subtype() && binary.subtype() == kPackedDoubles &&
         binary.size() % sizeof(double) == 0;
}

std::vector<double> UnpackDoubles(const json& packed) {
  if (!IsPackedDoubles(packed)) throw std::invalid_argument("not a packed array of doubles");
  const json::binary_t& bytes = packed.get_binary();
  std::vector<double> values(bytes.size() / sizeof(double));
  if (!values.empty()) std::memcpy(values.data(), bytes.data(), bytes.size());
  return values;
}

void UnpackArrays(json& value) {
  if (IsPackedDoubles(value)) {
    value = UnpackDoubles(value);
  } else if (value.is_structured()) {
    for (json& child : value) UnpackArrays(child);
  }
}

namespace internal {

json Doubles(std::span<const double> values, bool packed) {
  if (packed) return PackDoubles(values);
  return json(std::vector<double>(values.begin(), values.end()));
}

}  // namespace internal
}  // namespace srblab::api
