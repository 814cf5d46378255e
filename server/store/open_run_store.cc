// OpenRunStore: the `--store` value (SRBLAB_STORE) to a RunStore backend (run_store.h).
#include <string_view>

#include "srblab/store/run_store.h"

namespace srblab::server {

std::unique_ptr<RunStore> OpenRunStore(const std::string& store,
                                       const std::filesystem::path& data_dir,
                                       const PostgresStoreOptions& postgres,
                                       Durability durability) {
  const std::string_view s(store);
  if (s.empty() || s == "sqlite") return OpenSqliteRunStore(data_dir, durability);
  if (s.starts_with("postgresql://") || s.starts_with("postgres://")) {
    return OpenPostgresRunStore(store, postgres);
  }
  // The value may hold a password: name only its scheme.
  const std::size_t colon = s.find("://");
  const std::string what = colon == std::string_view::npos
                               ? std::string("value (not shown: it may hold a password)")
                               : "scheme '" + std::string(s.substr(0, colon)) + "'";
  throw StoreError("unknown run store " + what +
                   ": use sqlite (the default) or a postgresql://user:password@host/db URL");
}

}  // namespace srblab::server
