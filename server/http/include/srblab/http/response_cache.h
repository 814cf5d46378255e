// A bounded in-memory cache of finished response bodies, keyed by run id (and variant).
//
// A stored run never changes once done (its id is the hash of its request), so the JSON the
// server sent for it can be sent again byte for byte. Rebuilding it means decoding the stored
// result and copying it through TrimResult: for a 1 s force profile that is tens of
// milliseconds of nlohmann tree work; a hit is a map lookup. Least recently used entries are
// evicted beyond the byte budget; entries over a quarter of the budget are not kept.
#pragma once

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace srblab::server {

class ResponseCache {
 public:
  explicit ResponseCache(std::size_t budget_bytes) : budget_(budget_bytes) {}

  std::shared_ptr<const std::string> Get(const std::string& key);
  void Put(const std::string& key, std::shared_ptr<const std::string> body);
  std::size_t bytes() const;

 private:
  struct Entry {
    std::shared_ptr<const std::string> body;
    std::list<std::string>::iterator order;
  };
  const std::size_t budget_;
  mutable std::mutex mutex_;
  std::list<std::string> order_;  // most recent first
  std::unordered_map<std::string, Entry> entries_;
  std::size_t bytes_ = 0;
};

}  // namespace srblab::server
