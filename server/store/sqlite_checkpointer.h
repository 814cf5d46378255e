// Checkpoints the SQLite run store's write-ahead log on a thread of its own, so that copying the
// log into the database and its two fsyncs are not part of the request that happens to commit
// past SQLite's threshold (a checkpoint after a 1 s force profile's commit cost more CPU than the
// commit itself, measured in bench/README.md "Request path").
//
// SQLite's automatic checkpoint runs inside the committing call once the log holds 1000 pages.
// This replaces it with a commit hook (sqlite3_wal_hook) that wakes the checkpointer at that
// size; the checkpointer runs a PASSIVE checkpoint on a connection of its own (it neither waits
// for nor blocks the writer or readers), and the next write after a complete checkpoint starts
// the log over. Should the log still reach kWriterCheckpointPages (the thread starved of CPU),
// the committing call checkpoints itself, as SQLite would: the log stays bounded.
#pragma once

#include <sqlite3.h>

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace srblab::server::sqlite {

// SQLite's own automatic checkpoint threshold, in pages of the log.
inline constexpr int kCheckpointPages = 1000;
// Beyond this the writer checkpoints in its commit (about 40 MiB of 4 KiB pages).
inline constexpr int kWriterCheckpointPages = 10 * kCheckpointPages;

class WalCheckpointer {
 public:
  // Opens a connection of its own to the database file `path` (already in WAL mode) and hooks
  // the commits of `writer`. @throws StoreError naming the path.
  WalCheckpointer(sqlite3* writer, const std::string& path);
  // Unhooks the writer, stops the thread and closes its connection (the writer's own close
  // then checkpoints what is left).
  ~WalCheckpointer();
  WalCheckpointer(const WalCheckpointer&) = delete;
  WalCheckpointer& operator=(const WalCheckpointer&) = delete;

 private:
  static int OnCommit(void* self, sqlite3* db, const char* schema, int log_pages);
  void Loop();

  sqlite3* writer_;
  sqlite3* db_ = nullptr;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool due_ = false;
  bool stopping_ = false;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace srblab::server::sqlite
