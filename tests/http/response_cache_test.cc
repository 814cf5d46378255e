// ResponseCache: hits, least-recently-used eviction within the byte budget, oversized entries.
#include "srblab/http/response_cache.h"

#include <gtest/gtest.h>

namespace srblab::server {
namespace {

std::shared_ptr<const std::string> Body(std::size_t n) {
  return std::make_shared<const std::string>(n, 'x');
}

TEST(ResponseCache, EvictsTheLeastRecentlyUsedBeyondTheBudget) {
  ResponseCache cache(100);
  cache.Put("a", Body(20));
  cache.Put("b", Body(20));
  cache.Put("c", Body(20));
  ASSERT_TRUE(cache.Get("a"));  // a is now the most recent
  cache.Put("d", Body(20));
  cache.Put("e", Body(20));  // 100 bytes: all fit
  cache.Put("f", Body(20));  // 120: the least recent (b) goes
  EXPECT_FALSE(cache.Get("b"));
  EXPECT_TRUE(cache.Get("a"));
  EXPECT_TRUE(cache.Get("f"));
  EXPECT_LE(cache.bytes(), 100u);
}

TEST(ResponseCache, DoesNotKeepEntriesOverAQuarterOfTheBudget) {
  ResponseCache cache(100);
  cache.Put("big", Body(26));
  EXPECT_FALSE(cache.Get("big"));
  cache.Put("ok", Body(25));
  EXPECT_EQ(cache.Get("ok")->size(), 25u);
}

TEST(ResponseCache, ReplacingAKeyKeepsTheByteCountRight) {
  ResponseCache cache(100);
  cache.Put("a", Body(10));
  cache.Put("a", Body(20));
  EXPECT_EQ(cache.bytes(), 20u);
}

}  // namespace
}  // namespace srblab::server
