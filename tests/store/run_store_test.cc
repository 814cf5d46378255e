// SQLite RunStore: round trips, progress rules, newest-first listing, plot cache, restart
// recovery of interrupted runs, and a clear error for an unusable data directory.
#include "srblab/store/run_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <thread>

#include "temp_dir.h"

namespace srblab::server {
namespace {

using nlohmann::json;
using testing::TempDir;

RunRecord MakeRun(const std::string& id, RunStatus status, int64_t created_ms = 0) {
  RunRecord run;
  run.id = id;
  run.route = "force-profile";
  run.status = status;
  run.request = {{"speed_rpm", 750}};
  run.created_ms = created_ms;
  if (status == RunStatus::kDone) {
    run.progress = 1;
    run.result = {{"bpfo_hz", 115.95}, {"force", {{"y_N", {1.5, -2.25, 3e-9}}}}};
  }
  return run;
}

TEST(SqliteRunStore, RoundTripsARunWithItsResult) {
  TempDir dir;
  auto store = OpenSqliteRunStore(dir.path());
  store->Put(MakeRun("aaaa0001", RunStatus::kDone));
  auto run = store->Get("aaaa0001");
  ASSERT_TRUE(run);
  EXPECT_EQ(run->route, "force-profile");
  EXPECT_EQ(run->status, RunStatus::kDone);
  EXPECT_EQ(run->request["speed_rpm"], 750);
  ASSERT_TRUE(run->result);
  EXPECT_EQ((*run->result)["force"]["y_N"][2].get<double>(), 3e-9);  // CBOR keeps doubles exact
  EXPECT_FALSE(store->Get("aaaa0001", false)->result);
  EXPECT_FALSE(store->Get("bbbb0000"));
}

TEST(SqliteRunStore, ProgressOnlyMovesUnfinishedRuns) {
  TempDir dir;
  auto store = OpenSqliteRunStore(dir.path());
  store->Put(MakeRun("aaaa0002", RunStatus::kQueued));
  EXPECT_TRUE(store->UpdateProgress("aaaa0002", RunStatus::kRunning, 0.25));
  EXPECT_EQ(store->Get("aaaa0002")->progress, 0.25);
  store->Finish("aaaa0002", RunStatus::kCancelled, std::nullopt, std::nullopt);
  EXPECT_FALSE(store->UpdateProgress("aaaa0002", RunStatus::kRunning, 0.5));
  auto run = store->Get("aaaa0002");
  EXPECT_EQ(run->status, RunStatus::kCancelled);
  EXPECT_EQ(run->progress, 0.25);  // how far it got
}

TEST(SqliteRunStore, ListsNewestFirstWithPaging) {
  TempDir dir;
  auto store = OpenSqliteRunStore(dir.path());
  for (int i = 0; i < 5; ++i) {
    store->Put(
        MakeRun(std::string("cccc000").append(std::to_string(i)), RunStatus::kDone, 1000 + i));
  }
  auto page = store->List(2, 1);
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].id, "cccc0003");
  EXPECT_EQ(page[1].id, "cccc0002");
  EXPECT_EQ(store->Count(), 5);
}

TEST(SqliteRunStore, CachesPlotsAndDropsThemWhenTheRunIsReplaced) {
  TempDir dir;
  auto store = OpenSqliteRunStore(dir.path());
  store->Put(MakeRun("dddd0001", RunStatus::kDone));
  store->PutPlot("dddd0001", "spectrum", {0x89, 'P', 'N', 'G'});
  ASSERT_TRUE(store->GetPlot("dddd0001", "spectrum"));
  EXPECT_EQ(store->GetPlot("dddd0001", "spectrum")->size(), 4u);
  EXPECT_FALSE(store->GetPlot("dddd0001", "force"));
  store->Put(MakeRun("dddd0001", RunStatus::kDone));
  EXPECT_FALSE(store->GetPlot("dddd0001", "spectrum"));
  EXPECT_TRUE(store->Delete("dddd0001"));
  EXPECT_FALSE(store->Delete("dddd0001"));
}

TEST(SqliteRunStore, ReopenMarksInterruptedRunsFailedAndKeepsFinishedOnes) {
  TempDir dir;
  {
    auto store = OpenSqliteRunStore(dir.path());
    store->Put(MakeRun("eeee0001", RunStatus::kDone));
    store->Put(MakeRun("eeee0002", RunStatus::kRunning));
    store->Put(MakeRun("eeee0003", RunStatus::kQueued));
  }
  auto store = OpenSqliteRunStore(dir.path());
  EXPECT_EQ(store->MarkUnfinishedFailed("interrupted by server restart"), 2);
  EXPECT_EQ(store->Get("eeee0001")->status, RunStatus::kDone);
  auto run = store->Get("eeee0002");
  EXPECT_EQ(run->status, RunStatus::kFailed);
  EXPECT_EQ((*run->error)["message"], "interrupted by server restart");
}

TEST(SqliteRunStore, IsSafeFromManyThreads) {
  TempDir dir;
  auto store = OpenSqliteRunStore(dir.path());
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&store, t] {
      for (int i = 0; i < 25; ++i) {
        const std::string id =
            std::string("f").append(std::to_string(t)).append("00000").append(std::to_string(i));
        store->Put(MakeRun(id, RunStatus::kDone));
        EXPECT_TRUE(store->Get(id));
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(store->Count(), 200);
}

TEST(SqliteRunStore, UnusableDataDirGivesAnErrorNamingThePath) {
  TempDir dir;
  const auto file = dir.path() / "a-file";
  std::ofstream(file) << "not a directory";
  try {
    OpenSqliteRunStore(file / "data");
    FAIL() << "expected StoreError";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find((file / "data").string()), std::string::npos) << e.what();
  }
  // A file that is not a database.
  const auto bad = dir.path() / "bad";
  std::filesystem::create_directories(bad);
  std::ofstream(bad / "srblab.db") << std::string(4096, 'x');
  EXPECT_THROW(OpenSqliteRunStore(bad), StoreError);
}

TEST(SqliteRunStore, RefusesASchemaFromANewerVersion) {
  TempDir dir;
  { OpenSqliteRunStore(dir.path()); }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir.path() / "srblab.db").c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "INSERT INTO schema_version VALUES (99)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  EXPECT_THROW(OpenSqliteRunStore(dir.path()), StoreError);
}

}  // namespace
}  // namespace srblab::server
