// RunStore retention, pins, tombstones and the cancel flag, the same from both backends (the
// fixture of run_store_fixture.h), and the migrations of version-1 and version-2 stores that
// hold runs (their CBOR results stay readable).
// Sizes are checked against the bytes the test itself puts in: request JSON text, the stored
// form of the result (stored_result.h) and PNGs (run_store.h defines a run's size so).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run_store_fixture.h"
#include "srblab/store/run_store.h"
#include "stored_result.h"

namespace srblab::server {
namespace {

using nlohmann::json;
using testing::MakeRun;

// The tables of schema version 1 as an older srblab left them (server/store/sqlite_run_store.cc and
// server/postgres_run_store.cc before retention).
constexpr const char* kSqliteVersionOne = R"sql(
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version VALUES (1);
CREATE TABLE runs (id TEXT PRIMARY KEY, route TEXT NOT NULL, status TEXT NOT NULL
  CHECK (status IN ('queued', 'running', 'done', 'failed', 'cancelled')),
  progress REAL NOT NULL DEFAULT 0, request TEXT NOT NULL, result BLOB, error TEXT,
  created_ms INTEGER NOT NULL, updated_ms INTEGER NOT NULL);
CREATE INDEX runs_by_created ON runs (created_ms DESC);
CREATE TABLE plots (run_id TEXT NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  name TEXT NOT NULL, png BLOB NOT NULL, created_ms INTEGER NOT NULL, PRIMARY KEY (run_id, name));
)sql";
constexpr const char* kPostgresVersionOne = R"sql(
CREATE TABLE schema_migrations (version integer PRIMARY KEY, description text NOT NULL,
  applied_ms bigint NOT NULL);
INSERT INTO schema_migrations VALUES (1, 'runs, plots, instances', 0);
CREATE TABLE runs (id text PRIMARY KEY, seq bigserial NOT NULL, route text NOT NULL,
  status text NOT NULL CHECK (status IN ('queued', 'running', 'done', 'failed', 'cancelled')),
  progress double precision NOT NULL DEFAULT 0, request jsonb NOT NULL, result bytea,
  error jsonb, created_ms bigint NOT NULL, updated_ms bigint NOT NULL, owner_instance text);
CREATE INDEX runs_by_created ON runs (created_ms DESC, seq DESC);
CREATE INDEX runs_unfinished ON runs (owner_instance) WHERE status IN ('queued', 'running');
CREATE TABLE plots (run_id text NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  name text NOT NULL, png bytea NOT NULL, created_ms bigint NOT NULL, PRIMARY KEY (run_id, name));
CREATE TABLE instances (id text PRIMARY KEY, name text NOT NULL, started_ms bigint NOT NULL,
  heartbeat_ms bigint NOT NULL);
)sql";

// Schema version 2 (retention, pins, the cancel flag; results CBOR in `result`), as the srblab
// before the stored-result columns left it.
constexpr const char* kSqliteVersionTwo = R"sql(
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version VALUES (2);
CREATE TABLE runs (id TEXT PRIMARY KEY, route TEXT NOT NULL, status TEXT NOT NULL
  CHECK (status IN ('queued', 'running', 'done', 'failed', 'cancelled')),
  progress REAL NOT NULL DEFAULT 0, pinned INTEGER NOT NULL DEFAULT 0,
  cancel_requested INTEGER NOT NULL DEFAULT 0, size_bytes INTEGER NOT NULL DEFAULT 0,
  created_ms INTEGER NOT NULL, updated_ms INTEGER NOT NULL, error TEXT, request TEXT NOT NULL,
  result BLOB);
CREATE INDEX runs_by_created ON runs (created_ms DESC);
CREATE INDEX runs_evictable ON runs (created_ms, size_bytes)
  WHERE pinned = 0 AND status IN ('done', 'failed', 'cancelled');
CREATE TABLE plots (run_id TEXT NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  name TEXT NOT NULL, png BLOB NOT NULL, created_ms INTEGER NOT NULL, PRIMARY KEY (run_id, name));
CREATE TABLE evicted_runs (id TEXT PRIMARY KEY, route TEXT NOT NULL, evicted_ms INTEGER NOT NULL);
CREATE INDEX evicted_by_time ON evicted_runs (evicted_ms);
)sql";
constexpr const char* kPostgresMigrationTwo = R"sql(
INSERT INTO schema_migrations VALUES (2, 'retention and the cancel flag', 0);
ALTER TABLE runs ADD COLUMN pinned boolean NOT NULL DEFAULT false;
ALTER TABLE runs ADD COLUMN cancel_requested boolean NOT NULL DEFAULT false;
ALTER TABLE runs ADD COLUMN size_bytes bigint NOT NULL DEFAULT 0;
CREATE INDEX runs_evictable ON runs (created_ms, seq)
  WHERE NOT pinned AND status IN ('done', 'failed', 'cancelled');
CREATE TABLE evicted_runs (id text PRIMARY KEY, route text NOT NULL, evicted_ms bigint NOT NULL);
CREATE INDEX evicted_by_time ON evicted_runs (evicted_ms);
)sql";

std::string Hex(const std::vector<uint8_t>& bytes) {
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (uint8_t b : bytes) {
    hex += kHex[b >> 4];
    hex += kHex[b & 15];
  }
  return hex;
}

class RunStoreRetention : public testing::RunStoreContract {
 protected:
  // Writes a version-1 store with a done run (and a cached plot) and a failed one; sets
  // version_one_bytes_ to what they hold, counted as run_store.h defines a run's size.
  void WriteVersionOneStore() {
    const std::string request = R"({"speed_rpm":750})";
    const std::string cbor_hex = Hex(json::to_cbor(json{{"bpfo_hz", 115.95}}));
    const bool sqlite = GetParam() == "SQLite";
    // PostgreSQL keeps the error as jsonb: its size is that of jsonb's own text form.
    const std::string error = sqlite ? R"({"code":"x","field":null,"message":"y"})"
                                     : R"({"code": "x", "field": null, "message": "y"})";
    const std::string blob = sqlite ? "X'" + cbor_hex + "'" : "'\\x" + cbor_hex + "'::bytea";
    const std::string png = sqlite ? "X'01020304'" : "'\\x01020304'::bytea";
    const std::string rows =
        "INSERT INTO runs (id, route, status, progress, request, result, created_ms, updated_ms) "
        "VALUES ('01d00001', 'force-profile', 'done', 1, '" +
        request + "', " + blob +
        ", 1000, 1000);"
        "INSERT INTO runs (id, route, status, progress, request, error, created_ms, updated_ms) "
        "VALUES ('01d00002', 'transient', 'failed', 0.5, '" +
        request + "', '" + error +
        "', 2000, 2000);"
        "INSERT INTO plots VALUES ('01d00001', 'force', " +
        png + ", 1000);";
    // The migration of PostgreSQL can only measure what jsonb gives back: its text form.
    const std::size_t request_bytes = sqlite ? request.size() : request.size() + 1;  // ": "
    version_one_bytes_ =
        static_cast<int64_t>(2 * request_bytes + cbor_hex.size() / 2 + error.size() + 4);
    if (sqlite) {
      ExecSqlite(std::string(kSqliteVersionOne) + rows);
    } else {
      sql_->Exec(std::string(kPostgresVersionOne) + rows);
    }
  }

  // Runs `sql` on the SQLite file of the store directory (an older schema the store must migrate).
  void ExecSqlite(const std::string& sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir_.path() / "srblab.db").c_str(), &db), SQLITE_OK);
    char* err = nullptr;
    const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
    const std::string why = err ? err : "";
    sqlite3_free(err);
    sqlite3_close(db);
    ASSERT_EQ(rc, SQLITE_OK) << why;
  }

  // Writes a version-2 store holding a done run whose result is CBOR of `result`, `bytes` big.
  void WriteVersionTwoStore(const json& result, int64_t bytes) {
    const bool sqlite = GetParam() == "SQLite";
    const std::string hex = Hex(json::to_cbor(result));
    const std::string row =
        "INSERT INTO runs (id, route, status, progress, request, result, created_ms, updated_ms, "
        "size_bytes) VALUES ('02d00001', 'force-profile', 'done', 1, '{}', " +
        (sqlite ? "X'" + hex + "'" : "'\\x" + hex + "'::bytea") + ", 1000, 1000, " +
        std::to_string(bytes) + ");";
    if (sqlite) {
      ExecSqlite(std::string(kSqliteVersionTwo) + row);
    } else {
      sql_->Exec(std::string(kPostgresVersionOne) + kPostgresMigrationTwo + row);
    }
  }

  int64_t version_one_bytes_ = 0;
};

// What a done run from MakeRun occupies: its request text and its stored result.
int64_t DoneRunBytes(const RunRecord& run) {
  return static_cast<int64_t>(run.request.dump().size()) + EncodeStoredResult(*run.result).Bytes();
}

TEST_P(RunStoreRetention, EvictsTheOldestFinishedUnpinnedRunsBeyondMaxRuns) {
  auto store = Open();
  RunRecord pinned = MakeRun("ab000001", RunStatus::kDone, 1000);
  pinned.pinned = true;
  store->Put(pinned);
  store->Put(MakeRun("ab000002", RunStatus::kRunning, 1001));
  store->Put(MakeRun("ab000003", RunStatus::kQueued, 1002));
  for (int i = 4; i <= 8; ++i) {
    store->Put(MakeRun("ab00000" + std::to_string(i),
                       i == 5 ? RunStatus::kFailed : RunStatus::kDone, 1000 + i));
  }
  EXPECT_TRUE(store->Evict({}, "").empty()) << "no limits, nothing evicted";
  EXPECT_TRUE(store->Evict({.max_runs = 8}, "").empty()) << "8 runs fit a limit of 8";

  // 8 runs, a limit of 3: five must go, but only ab000004..ab000008 may (pinned, running and
  // queued ones stay), and ab000008 is the run just written.
  const std::vector<std::string> evicted = store->Evict({.max_runs = 3}, "ab000008");
  EXPECT_EQ(evicted, (std::vector<std::string>{"ab000004", "ab000005", "ab000006", "ab000007"}));
  EXPECT_EQ(store->Count(), 4);
  for (const char* kept : {"ab000001", "ab000002", "ab000003", "ab000008"}) {
    EXPECT_TRUE(store->Get(kept, false)) << kept;
    EXPECT_FALSE(store->EvictedAt(kept)) << kept;
  }
  for (const std::string& gone : evicted) {
    EXPECT_FALSE(store->Get(gone, false)) << gone;
    EXPECT_FALSE(store->GetState(gone)) << gone;
    EXPECT_TRUE(store->EvictedAt(gone)) << gone;
  }
  EXPECT_FALSE(store->EvictedAt("ffff0000")) << "never stored";
  // Nothing else may go: the limit stays exceeded rather than touching the protected runs.
  EXPECT_TRUE(store->Evict({.max_runs = 1}, "ab000008").empty());
}

TEST_P(RunStoreRetention, CountsTheBytesItWroteAndEvictsByThem) {
  auto store = Open();
  std::vector<RunRecord> runs;
  int64_t expected = 0;
  for (int i = 0; i < 4; ++i) {
    RunRecord run = MakeRun("cd00000" + std::to_string(i), RunStatus::kDone, 2000 + i);
    run.request["pad"] = std::string(1000 * (i + 1), 'x');  // runs of different sizes
    store->Put(run);
    expected += DoneRunBytes(run);
    runs.push_back(run);
  }
  EXPECT_EQ(store->StoredBytes(), expected);
  const std::vector<uint8_t> png(5000, 7), smaller(1200, 9);
  store->PutPlot("cd000000", "spectrum", png);
  EXPECT_EQ(store->StoredBytes(), expected + 5000);
  store->PutPlot("cd000000", "spectrum", smaller);  // a replaced plot counts once
  EXPECT_EQ(store->StoredBytes(), expected + 1200);
  expected += 1200;

  // At the limit nothing goes; one byte over it, the oldest run (with its plot), only it.
  const int64_t oldest = DoneRunBytes(runs[0]) + 1200;
  EXPECT_EQ(store->Evict({.max_bytes = expected}, ""), std::vector<std::string>{});
  EXPECT_EQ(store->Evict({.max_bytes = expected - 1}, ""), std::vector<std::string>{"cd000000"});
  EXPECT_EQ(store->StoredBytes(), expected - oldest);
  EXPECT_FALSE(store->GetPlot("cd000000", "spectrum"));
  // Both limits: the stricter one decides (bytes here need two more to go, runs only one).
  const int64_t next_two = DoneRunBytes(runs[1]) + DoneRunBytes(runs[2]);
  EXPECT_EQ(store->Evict({.max_runs = 2, .max_bytes = expected - oldest - next_two}, ""),
            (std::vector<std::string>{"cd000001", "cd000002"}));
  EXPECT_EQ(store->StoredBytes(), DoneRunBytes(runs[3]));
}

TEST_P(RunStoreRetention, FinishingARunUpdatesItsSize) {
  auto store = Open();
  RunRecord run = MakeRun("cd000010", RunStatus::kQueued);
  store->Put(run);
  const int64_t request = static_cast<int64_t>(run.request.dump().size());
  EXPECT_EQ(store->StoredBytes(), request);
  const json result = {{"x", json::array({1.5, 2.5, 3.5})}};
  store->Finish("cd000010", RunStatus::kDone, result, std::nullopt);
  EXPECT_EQ(store->StoredBytes(), request + EncodeStoredResult(result).Bytes());
  store->Put(run);  // submitted again: back to the request alone
  EXPECT_EQ(store->StoredBytes(), request);
  store->Finish("cd000010", RunStatus::kFailed, std::nullopt,
                json{{"code", "model_refused"}, {"message", "Newton failed"}, {"field", nullptr}});
  EXPECT_GT(store->StoredBytes(), request) << "the error is stored";
}

TEST_P(RunStoreRetention, AnEvictedRunStoredAgainLosesItsTombstone) {
  auto store = Open();
  store->Put(MakeRun("ef000001", RunStatus::kDone, 1000));
  store->Put(MakeRun("ef000002", RunStatus::kDone, 1001));
  ASSERT_EQ(store->Evict({.max_runs = 1}, ""), std::vector<std::string>{"ef000001"});
  const std::optional<int64_t> when = store->EvictedAt("ef000001");
  ASSERT_TRUE(when);
  EXPECT_LE(*when, NowMs());
  EXPECT_GT(*when, NowMs() - 60000);
  store->Put(MakeRun("ef000001", RunStatus::kDone, 1002));
  EXPECT_FALSE(store->EvictedAt("ef000001"));
  EXPECT_TRUE(store->Get("ef000001"));
}

TEST_P(RunStoreRetention, PinsSurviveAResubmissionAndShowInEveryRead) {
  auto store = Open();
  EXPECT_FALSE(store->SetPinned("ab0000ff", true)) << "no such run";
  store->Put(MakeRun("ab000010", RunStatus::kFailed, 1000));
  EXPECT_TRUE(store->SetPinned("ab000010", true));
  EXPECT_TRUE(store->GetState("ab000010")->pinned);
  EXPECT_TRUE(store->Get("ab000010", false)->pinned);
  EXPECT_TRUE(store->List(10, 0).at(0).pinned);
  store->Put(MakeRun("ab000010", RunStatus::kQueued, 5000));  // a failed job submitted again
  EXPECT_TRUE(store->GetState("ab000010")->pinned);
  EXPECT_TRUE(store->SetPinned("ab000010", false));
  EXPECT_FALSE(store->Get("ab000010")->pinned);
}

TEST_P(RunStoreRetention, TheCancelFlagIsForUnfinishedRunsAndAResubmissionClearsIt) {
  auto store = Open();
  store->Put(MakeRun("ca000001", RunStatus::kRunning));
  store->Put(MakeRun("ca000002", RunStatus::kQueued));
  store->Put(MakeRun("ca000003", RunStatus::kDone));
  EXPECT_TRUE(store->RequestCancel("ca000001"));
  EXPECT_FALSE(store->RequestCancel("ca000003")) << "finished";
  EXPECT_FALSE(store->RequestCancel("ca0000ff")) << "missing";
  EXPECT_EQ(store->CancelRequested({"ca000001", "ca000002", "ca000003", "ca0000ff"}),
            std::vector<std::string>{"ca000001"});
  EXPECT_TRUE(store->GetState("ca000001")->cancel_requested);
  EXPECT_FALSE(store->GetState("ca000002")->cancel_requested);
  EXPECT_TRUE(store->CancelRequested({}).empty());
  store->Finish("ca000001", RunStatus::kCancelled, std::nullopt, std::nullopt);
  store->Put(MakeRun("ca000001", RunStatus::kQueued));  // submitted again after the cancel
  EXPECT_TRUE(store->CancelRequested({"ca000001"}).empty());
}

TEST_P(RunStoreRetention, AVersionOneStoreIsMigratedWithItsRuns) {
  WriteVersionOneStore();
  auto store = Open();
  auto done = store->Get("01d00001");
  ASSERT_TRUE(done && done->result);
  EXPECT_EQ((*done->result)["bpfo_hz"], 115.95);
  EXPECT_FALSE(done->pinned);
  EXPECT_EQ(store->GetPlot("01d00001", "force"), (std::vector<uint8_t>{1, 2, 3, 4}));
  EXPECT_EQ(store->Count(), 2);
  // Back-filled sizes: request text + result bytes + error text + plots, as written above.
  EXPECT_EQ(store->StoredBytes(), version_one_bytes_);
  EXPECT_EQ(store->List(10, 0).at(0).id, "01d00002");  // newest first, as before
  EXPECT_EQ(store->Get("01d00002", false)->error->at("message"), "y");
  EXPECT_TRUE(store->SetPinned("01d00002", true));
}

TEST_P(RunStoreRetention, AVersionTwoStoreKeepsItsCborResultsReadableBesideNewOnes) {
  const json old_result = {{"force", {{"y_N", {1.5, -2.25, 3e-9}}}}, {"bpfo_hz", 115.95}};
  const int64_t old_bytes = 2 + static_cast<int64_t>(json::to_cbor(old_result).size());
  WriteVersionTwoStore(old_result, old_bytes);
  auto store = Open();
  auto old_run = store->Get("02d00001");
  ASSERT_TRUE(old_run && old_run->result);
  EXPECT_EQ(*old_run->result, old_result);
  EXPECT_EQ(store->StoredBytes(), old_bytes) << "the migration leaves stored sizes as they were";

  // A new run beside it is stored in the new form and sized by it.
  RunRecord fresh = MakeRun("02d00002", RunStatus::kDone, 2000);
  json big = json::array();
  for (int i = 0; i < 1000; ++i) big.push_back(i / 7.0);
  (*fresh.result)["force"]["y_N"] = big;
  store->Put(fresh);
  EXPECT_EQ(*store->Get("02d00002")->result, *fresh.result);
  EXPECT_EQ(store->StoredBytes(), old_bytes + DoneRunBytes(fresh));
  // The old run finished again (a resubmitted job) loses its CBOR bytes for the new form's.
  store->Finish("02d00001", RunStatus::kDone, *fresh.result, std::nullopt);
  EXPECT_EQ(*store->Get("02d00001")->result, *fresh.result);
  EXPECT_EQ(store->StoredBytes(), 2 + 2 * EncodeStoredResult(*fresh.result).Bytes() +
                                      static_cast<int64_t>(fresh.request.dump().size()));
}

INSTANTIATE_TEST_SUITE_P(Backends, RunStoreRetention, ::testing::Values("SQLite", "PostgreSQL"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace srblab::server
