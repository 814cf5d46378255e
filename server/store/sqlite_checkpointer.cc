// The run store's write-ahead log checkpointed off the request path (sqlite_checkpointer.h).
#include "sqlite_checkpointer.h"

#include <cstdio>

#include "srblab/store/run_store.h"

namespace srblab::server::sqlite {

WalCheckpointer::WalCheckpointer(sqlite3* writer, const std::string& path) : writer_(writer) {
  const int rc =
      sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    throw StoreError("cannot open a checkpoint connection to '" + path + "': " + why);
  }
  // Replaces SQLite's automatic checkpoint, itself a WAL hook.
  sqlite3_wal_hook(writer_, &WalCheckpointer::OnCommit, this);
  thread_ = std::thread([this] { Loop(); });
}

WalCheckpointer::~WalCheckpointer() {
  sqlite3_wal_hook(writer_, nullptr, nullptr);
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  sqlite3_close(db_);
}

int WalCheckpointer::OnCommit(void* self, sqlite3* db, const char* schema, int log_pages) {
  auto* checkpointer = static_cast<WalCheckpointer*>(self);
  if (log_pages >= kWriterCheckpointPages) {
    // SQLite's own fallback behaviour: a busy log is retried at the next commit.
    sqlite3_wal_checkpoint_v2(db, schema, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
  } else if (log_pages >= kCheckpointPages) {
    {
      std::lock_guard lock(checkpointer->mutex_);
      checkpointer->due_ = true;
    }
    checkpointer->wake_.notify_one();
  }
  return SQLITE_OK;
}

void WalCheckpointer::Loop() {
  bool failing = false;
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return due_ || stopping_; });
    if (stopping_) return;
    due_ = false;
    lock.unlock();
    const int rc =
        sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    // BUSY: another checkpoint runs; the next commit past the threshold asks again.
    if (rc != SQLITE_OK && rc != SQLITE_BUSY && !failing) {
      std::fprintf(stderr, "srblab: run store checkpoint: %s\n", sqlite3_errmsg(db_));
    }
    failing = rc != SQLITE_OK && rc != SQLITE_BUSY;
    lock.lock();
  }
}

}  // namespace srblab::server::sqlite
