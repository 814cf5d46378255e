// FindAsset and AssetUrl (assets.h) over the table embed.cmake generates.
#include "srblab/web/assets.h"

#include <vector>

namespace srblab::server {

namespace embedded {
struct Entry {
  std::string_view name, content_type, data, sha256;
};
extern const Entry kAssets[];
extern const int kAssetCount;
}  // namespace embedded

namespace {

constexpr std::size_t kVersionDigits = 12;

const std::vector<Asset>& Assets() {
  static const std::vector<Asset> assets = [] {
    std::vector<Asset> out;
    for (int i = 0; i < embedded::kAssetCount; ++i) {
      const embedded::Entry& e = embedded::kAssets[i];
      out.push_back({e.name, e.content_type, e.data, e.sha256});
    }
    return out;
  }();
  return assets;
}

}  // namespace

const Asset* FindAsset(std::string_view name) {
  for (const Asset& a : Assets()) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

std::string AssetUrl(std::string_view name) {
  const Asset* asset = FindAsset(name);
  std::string url = "/assets/" + std::string(name);
  if (asset) url += "?v=" + std::string(asset->sha256.substr(0, kVersionDigits));
  return url;
}

}  // namespace srblab::server
