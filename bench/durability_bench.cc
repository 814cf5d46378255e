// What durability costs the SQLite run store (docs/RELIABILITY.md "Durability: a power cut"):
// the commits of one run in a WAL database in this machine's temp directory, three ways.
// NORMAL: no sync (the store's --durability relaxed). FULL: synchronous=FULL, every commit
// synced. WalSync: NORMAL and one explicit sync of the log's file after the commits that must
// be durable (how the store does --durability strict, server/sqlite_run_store.cc SyncLog). An
// instant run is one commit of a 10 kB row; a job is that row queued, 19 progress updates (one
// per 5 %, as run_service.cc writes them) and the 10 kB result: two commits that must be
// durable, 19 that need not be.
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

constexpr int kRowBytes = 10000;      // the 10 kB append
constexpr int kProgressUpdates = 19;  // 5 % ... 95 %

enum Mode { kNormal = 0, kFull = 1, kWalSync = 2 };

void Exec(sqlite3* db, const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string why = error ? error : "?";
    sqlite3_free(error);
    throw std::runtime_error(why);
  }
}

void SyncLog(sqlite3* db) {
  sqlite3_file* log = nullptr;
  sqlite3_file_control(db, "main", SQLITE_FCNTL_JOURNAL_POINTER, &log);
  if (log && log->pMethods) log->pMethods->xSync(log, SQLITE_SYNC_NORMAL);
}

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) { sqlite3_prepare_v2(db, sql, -1, &s_, nullptr); }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() { return s_; }
  void Run() {
    sqlite3_step(s_);
    sqlite3_reset(s_);
  }

 private:
  sqlite3_stmt* s_ = nullptr;
};

void BM_RunCommits(benchmark::State& state) {
  const auto mode = static_cast<Mode>(state.range(0));
  const bool job = state.range(1) != 0;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("srblab-bench-durability-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  sqlite3* db = nullptr;
  sqlite3_open((dir / "bench.db").string().c_str(), &db);
  Exec(db, "PRAGMA journal_mode=WAL");
  Exec(db, mode == kFull ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
  Exec(db, "CREATE TABLE runs (id INTEGER PRIMARY KEY, progress REAL, body BLOB)");
  {
    const std::string row(kRowBytes, 'x');
    Statement insert(db, "INSERT INTO runs VALUES (?1, 0, ?2)");
    Statement progress(db, "UPDATE runs SET progress = ?2 WHERE id = ?1");
    Statement finish(db, "UPDATE runs SET body = ?2, progress = 1 WHERE id = ?1");
    int64_t id = 0;
    for (auto _ : state) {
      ++id;
      sqlite3_bind_int64(insert.get(), 1, id);
      sqlite3_bind_blob(insert.get(), 2, row.data(), kRowBytes, SQLITE_STATIC);
      insert.Run();
      if (mode == kWalSync) SyncLog(db);
      if (!job) continue;
      for (int k = 1; k <= kProgressUpdates; ++k) {
        sqlite3_bind_int64(progress.get(), 1, id);
        sqlite3_bind_double(progress.get(), 2, 0.05 * k);
        progress.Run();
      }
      sqlite3_bind_int64(finish.get(), 1, id);
      sqlite3_bind_blob(finish.get(), 2, row.data(), kRowBytes, SQLITE_STATIC);
      finish.Run();
      if (mode == kWalSync) SyncLog(db);
    }
  }
  sqlite3_close(db);
  std::filesystem::remove_all(dir);
}
// Args: {mode, job}: mode 0 NORMAL, 1 FULL, 2 WalSync; job 0 an instant run, 1 a job.
BENCHMARK(BM_RunCommits)
    ->ArgsProduct({{kNormal, kFull, kWalSync}, {0, 1}})
    ->ArgNames({"mode", "job"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
