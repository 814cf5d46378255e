// ResponseCache: an LRU list plus a hash map under one mutex (response_cache.h).
#include "srblab/http/response_cache.h"

namespace srblab::server {

std::shared_ptr<const std::string> ResponseCache::Get(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  order_.splice(order_.begin(), order_, it->second.order);
  return it->second.body;
}

void ResponseCache::Put(const std::string& key, std::shared_ptr<const std::string> body) {
  if (!body || body->size() > budget_ / 4) return;
  std::lock_guard lock(mutex_);
  if (auto it = entries_.find(key); it != entries_.end()) {
    bytes_ -= it->second.body->size();
    order_.erase(it->second.order);
    entries_.erase(it);
  }
  order_.push_front(key);
  bytes_ += body->size();
  entries_.emplace(key, Entry{std::move(body), order_.begin()});
  while (bytes_ > budget_ && !order_.empty()) {
    auto victim = entries_.find(order_.back());
    bytes_ -= victim->second.body->size();
    entries_.erase(victim);
    order_.pop_back();
  }
}

std::size_t ResponseCache::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

}  // namespace srblab::server
