// RunStore contract: the same behaviour from both backends, SQLite (a temp directory) and
// PostgreSQL (a real server: SRBLAB_TEST_POSTGRES, set by tests/deploy/with_postgres.sh, which
// ctest runs these through; each test gets a schema of its own). Then what only the shared
// PostgreSQL store has: instance leases across replicas, reconnecting, and messages that never
// show the password.
#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <sqlite3.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <thread>

#include "run_store_fixture.h"
#include "srblab/store/run_store.h"
#include "wait_until.h"

namespace srblab::server {
namespace {

using nlohmann::json;
using testing::MakeRun;
using testing::RunStoreContract;
using testing::TempDir;

TEST_P(RunStoreContract, RoundTripsARunWithItsResult) {
  auto store = Open();
  store->Put(MakeRun("aaaa0001", RunStatus::kDone, 1700000000123));
  auto run = store->Get("aaaa0001");
  ASSERT_TRUE(run);
  EXPECT_EQ(run->route, "force-profile");
  EXPECT_EQ(run->status, RunStatus::kDone);
  EXPECT_EQ(run->progress, 1.0);
  EXPECT_EQ(run->request["speed_rpm"], 750);
  EXPECT_EQ(run->request["note"], "µm ± π");
  EXPECT_EQ(run->created_ms, 1700000000123);
  ASSERT_TRUE(run->result);
  EXPECT_EQ((*run->result)["force"]["y_N"][2].get<double>(), 3e-9);  // doubles kept exactly
  EXPECT_FALSE(run->error);
  EXPECT_FALSE(store->Get("aaaa0001", false)->result);
  EXPECT_FALSE(store->Get("bbbb0000"));
}

TEST_P(RunStoreContract, KeepsExtremeDoublesAndProgressExactly) {
  auto store = Open();
  RunRecord run = MakeRun("aaaa0009", RunStatus::kDone);
  run.result = json::object(
      {{"v", json::array({4.9406564584124654e-324, 1.7976931348623157e308, -0.1, 1.0 / 3.0})}});
  run.progress = 0.1 + 0.2;  // 0.30000000000000004
  store->Put(run);
  auto got = store->Get("aaaa0009");
  ASSERT_TRUE(got && got->result);
  EXPECT_EQ((*got->result)["v"], (*run.result)["v"]);
  EXPECT_EQ(got->progress, 0.1 + 0.2);
}

// Big arrays take the float64 blob (server/stored_result.h), with what JSON text cannot hold.
TEST_P(RunStoreContract, KeepsBigArraysBitForBitWithNaNInfinityAndNegativeZero) {
  auto store = Open();
  RunRecord run = MakeRun("aaaa000a", RunStatus::kDone);
  std::vector<double> values;
  for (int i = 0; i < 1000; ++i) values.push_back(std::sin(i) * std::pow(10.0, i % 40 - 20));
  values[7] = std::numeric_limits<double>::quiet_NaN();
  values[8] = -std::numeric_limits<double>::infinity();
  values[9] = -0.0;
  values[10] = std::numeric_limits<double>::denorm_min();
  run.result = json{{"force", {{"y_N", values}}}, {"scalar", values[7]}};
  store->Put(run);
  auto got = store->Get("aaaa000a");
  ASSERT_TRUE(got && got->result);
  const json& y = (*got->result)["force"]["y_N"];
  ASSERT_EQ(y.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_TRUE(y[i].is_number_float()) << i;
    EXPECT_EQ(std::bit_cast<uint64_t>(y[i].get<double>()), std::bit_cast<uint64_t>(values[i]))
        << "value " << i;
  }
  EXPECT_TRUE(std::isnan((*got->result)["scalar"].get<double>()));
}

TEST_P(RunStoreContract, ProgressOnlyMovesUnfinishedRuns) {
  auto store = Open();
  store->Put(MakeRun("aaaa0002", RunStatus::kQueued));
  EXPECT_TRUE(store->UpdateProgress("aaaa0002", RunStatus::kRunning, 0.25));
  auto running = store->Get("aaaa0002");
  EXPECT_EQ(running->status, RunStatus::kRunning);
  EXPECT_EQ(running->progress, 0.25);
  store->Finish("aaaa0002", RunStatus::kCancelled, std::nullopt, std::nullopt);
  EXPECT_FALSE(store->UpdateProgress("aaaa0002", RunStatus::kRunning, 0.5));
  EXPECT_FALSE(store->UpdateProgress("ffff0000", RunStatus::kRunning, 0.5));  // missing
  auto run = store->Get("aaaa0002");
  EXPECT_EQ(run->status, RunStatus::kCancelled);
  EXPECT_EQ(run->progress, 0.25);  // how far it got
}

TEST_P(RunStoreContract, FinishStoresTheResultOrTheError) {
  auto store = Open();
  store->Put(MakeRun("aaaa0003", RunStatus::kRunning));
  store->Put(MakeRun("aaaa0004", RunStatus::kRunning));
  store->UpdateProgress("aaaa0004", RunStatus::kRunning, 0.4);
  store->Finish("aaaa0003", RunStatus::kDone, json{{"x", 2.5}}, std::nullopt);
  const json error = {{"code", "model_refused"}, {"message", "Newton failed"}, {"field", nullptr}};
  store->Finish("aaaa0004", RunStatus::kFailed, std::nullopt, error);
  auto done = store->Get("aaaa0003");
  EXPECT_EQ(done->status, RunStatus::kDone);
  EXPECT_EQ(done->progress, 1.0);
  EXPECT_EQ((*done->result)["x"], 2.5);
  auto failed = store->Get("aaaa0004");
  EXPECT_EQ(failed->status, RunStatus::kFailed);
  EXPECT_EQ(failed->progress, 0.4);
  EXPECT_FALSE(failed->result);
  EXPECT_EQ(*failed->error, error);
}

TEST_P(RunStoreContract, ReplacingARunKeepsItsCreationTime) {
  auto store = Open();
  store->Put(MakeRun("aaaa0005", RunStatus::kFailed, 1000));
  RunRecord again = MakeRun("aaaa0005", RunStatus::kQueued, 5000);
  again.updated_ms = 6000;
  store->Put(again);
  auto run = store->Get("aaaa0005");
  EXPECT_EQ(run->status, RunStatus::kQueued);
  EXPECT_EQ(run->created_ms, 1000);
  EXPECT_EQ(run->updated_ms, 6000);
  EXPECT_EQ(store->Count(), 1);
}

TEST_P(RunStoreContract, ListsNewestFirstWithPaging) {
  auto store = Open();
  for (int i = 0; i < 5; ++i) {
    store->Put(
        MakeRun(std::string("cccc000").append(std::to_string(i)), RunStatus::kDone, 1000 + i));
  }
  store->Put(MakeRun("cccc0009", RunStatus::kQueued, 1004));  // same time: the later Put first
  auto page = store->List(3, 0);
  ASSERT_EQ(page.size(), 3u);
  EXPECT_EQ(page[0].id, "cccc0009");
  EXPECT_EQ(page[1].id, "cccc0004");
  EXPECT_EQ(page[2].id, "cccc0003");
  EXPECT_FALSE(page[1].result);  // lists never carry results
  page = store->List(2, 4);
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].id, "cccc0001");
  EXPECT_EQ(page[1].id, "cccc0000");
  EXPECT_TRUE(store->List(10, 6).empty());
  EXPECT_EQ(store->Count(), 6);
}

TEST_P(RunStoreContract, CachesPlotsAndDropsThemWhenTheRunIsReplacedOrDeleted) {
  auto store = Open();
  store->Put(MakeRun("dddd0001", RunStatus::kDone));
  std::vector<uint8_t> png(1 << 20);  // 1 MiB with every byte value, NULs included
  for (std::size_t i = 0; i < png.size(); ++i) png[i] = static_cast<uint8_t>(i * 131 % 256);
  store->PutPlot("dddd0001", "spectrum", png);
  store->PutPlot("dddd0001", "force", {0x89, 'P', 'N', 'G'});
  store->PutPlot("dddd0001", "force", {0x89, 'P', 'N', 'G', 0});  // replaces
  EXPECT_EQ(store->GetPlot("dddd0001", "spectrum"), png);
  EXPECT_EQ(store->GetPlot("dddd0001", "force")->size(), 5u);
  EXPECT_FALSE(store->GetPlot("dddd0001", "envelope"));
  store->Put(MakeRun("dddd0001", RunStatus::kDone));
  EXPECT_FALSE(store->GetPlot("dddd0001", "spectrum"));
  store->PutPlot("dddd0001", "spectrum", png);
  EXPECT_TRUE(store->Delete("dddd0001"));
  EXPECT_FALSE(store->GetPlot("dddd0001", "spectrum"));
  EXPECT_FALSE(store->Get("dddd0001"));
  EXPECT_FALSE(store->Delete("dddd0001"));
  EXPECT_THROW(store->PutPlot("dddd0001", "spectrum", png), StoreError);  // no such run
}

TEST_P(RunStoreContract, ReopenMarksInterruptedRunsFailedAndKeepsFinishedOnes) {
  {
    auto store = Open();
    store->Put(MakeRun("eeee0001", RunStatus::kDone));
    store->Put(MakeRun("eeee0002", RunStatus::kRunning));
    store->Put(MakeRun("eeee0003", RunStatus::kQueued));
  }
  auto store = Open();
  EXPECT_EQ(store->MarkUnfinishedFailed("interrupted by server restart"), 2);
  EXPECT_EQ(store->Get("eeee0001")->status, RunStatus::kDone);
  auto run = store->Get("eeee0002");
  EXPECT_EQ(run->status, RunStatus::kFailed);
  EXPECT_EQ((*run->error)["code"], "interrupted");
  EXPECT_EQ((*run->error)["message"], "interrupted by server restart");
  EXPECT_EQ(store->Get("eeee0003")->status, RunStatus::kFailed);
  EXPECT_EQ(store->MarkUnfinishedFailed("again"), 0);
}

TEST_P(RunStoreContract, IsSafeFromManyThreads) {
  auto store = Open();
  constexpr int kThreads = 8;
  constexpr int kRunsPerThread = 25;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&store, t] {
      for (int i = 0; i < kRunsPerThread; ++i) {
        // append, not operator+: GCC 12 reports a false -Wrestrict on "f" + std::string.
        const std::string id =
            std::string("f").append(std::to_string(t)).append("00000").append(std::to_string(i));
        store->Put(MakeRun(id, RunStatus::kQueued));
        EXPECT_TRUE(store->UpdateProgress(id, RunStatus::kRunning, 0.5));
        store->Finish(id, RunStatus::kDone, json{{"t", t}, {"i", i}}, std::nullopt);
        auto run = store->Get(id);
        ASSERT_TRUE(run && run->result);
        EXPECT_EQ((*run->result)["i"], i);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(store->Count(), kThreads * kRunsPerThread);
}

TEST_P(RunStoreContract, RefusesASchemaFromANewerVersion) {
  { Open(); }
  WriteNewerSchemaVersion();
  try {
    Open();
    FAIL() << "expected StoreError";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("newer srblab"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, RunStoreContract, ::testing::Values("SQLite", "PostgreSQL"),
                         [](const auto& info) { return info.param; });

// What only the shared store does. Each test has a schema of its own, as above.
class PostgresRunStore : public RunStoreContract {
 protected:
  // Makes `run_id`'s owner look alive with a fresh heartbeat under `name`, as if its process
  // had been killed a moment ago (a clean exit gives the lease back instead).
  // The run's owner as a registered instance whose last heartbeat was `age_ms` ago.
  void ResurrectOwner(const std::string& run_id, const std::string& name, int64_t age_ms = 0) {
    sql_->Exec(
        "INSERT INTO instances (id, name, started_ms, heartbeat_ms) SELECT owner_instance, '" +
        name + "', 0, (extract(epoch from clock_timestamp()) * 1000)::bigint - " +
        std::to_string(age_ms) + " FROM runs WHERE id = '" + run_id + "'");
  }
  int64_t HeartbeatMs(const std::string& name) {
    return std::stoll(sql_->Exec("SELECT heartbeat_ms FROM instances WHERE name = '" + name + "'"));
  }
  std::string Status(RunStore& store, const std::string& id) {
    return RunStatusName(store.Get(id, false)->status);
  }
};

TEST_P(PostgresRunStore, ARestartLeavesLiveReplicasJobsAloneAndFailsItsPredecessors) {
  auto replica_c = Open({.instance_name = "replica-c"});
  replica_c->Put(MakeRun("abcd0003", RunStatus::kRunning));
  {
    auto replica_a = Open({.instance_name = "replica-a"});
    replica_a->Put(MakeRun("abcd0001", RunStatus::kRunning));
  }
  ResurrectOwner("abcd0001", "replica-a");  // replica-a was killed, not stopped

  // Another replica starting: replica-a's lease is still fresh, replica-c is live.
  auto replica_b = Open({.instance_name = "replica-b"});
  EXPECT_EQ(replica_b->MarkUnfinishedFailed("interrupted by server restart"), 0);
  EXPECT_EQ(Status(*replica_b, "abcd0001"), "running");
  EXPECT_EQ(Status(*replica_b, "abcd0003"), "running");

  // replica-a itself coming back: its predecessor's run fails at once, replica-c's does not.
  auto replica_a2 = Open({.instance_name = "replica-a"});
  EXPECT_EQ(replica_a2->MarkUnfinishedFailed("interrupted by server restart"), 1);
  auto run = replica_a2->Get("abcd0001", false);
  EXPECT_EQ(run->status, RunStatus::kFailed);
  EXPECT_EQ((*run->error)["message"], "interrupted by server restart");
  EXPECT_EQ(Status(*replica_a2, "abcd0003"), "running");
  EXPECT_TRUE(replica_c->UpdateProgress("abcd0003", RunStatus::kRunning, 0.75));
  EXPECT_EQ(sql_->Exec("SELECT count(*) FROM instances WHERE name = 'replica-a'"), "1");
}

TEST_P(PostgresRunStore, AnExpiredLeaseIsReapedByAnotherReplicasHeartbeat) {
  {
    auto dead = Open({.instance_name = "replica-dead"});
    dead->Put(MakeRun("abcd0010", RunStatus::kRunning));
    dead->Put(MakeRun("abcd0011", RunStatus::kDone));
  }
  constexpr auto kLease = std::chrono::milliseconds(3000);
  // Its last heartbeat long past the lease: expired at once, however slow the machine (a fresh
  // lease left alone is ARestartLeavesLiveReplicasJobsAloneAndFailsItsPredecessors).
  ResurrectOwner("abcd0010", "replica-dead", 10 * kLease.count());
  auto live = Open({.instance_name = "replica-live",
                    .heartbeat = std::chrono::milliseconds(100),
                    .lease = kLease});
  live->Put(MakeRun("abcd0012", RunStatus::kRunning));
  // Reaped by the live replica's heartbeat: wait for that event.
  ASSERT_TRUE(testing::WaitUntil([&] { return Status(*live, "abcd0010") == "failed"; }));
  auto run = live->Get("abcd0010", false);
  ASSERT_EQ(run->status, RunStatus::kFailed);
  EXPECT_NE(run->error->at("message").get<std::string>().find("lease"), std::string::npos);
  EXPECT_EQ(Status(*live, "abcd0011"), "done");
  // Its own lease keeps being renewed: after heartbeats spanning two leases, its run still runs.
  const int64_t first = HeartbeatMs("replica-live");
  ASSERT_TRUE(
      testing::WaitUntil([&] { return HeartbeatMs("replica-live") - first > 2 * kLease.count(); }));
  EXPECT_EQ(Status(*live, "abcd0012"), "running");
}

TEST_P(PostgresRunStore, ReconnectsAfterTheServerDropsItsConnections) {
  auto store = Open();
  store->Put(MakeRun("abcd0020", RunStatus::kDone));
  const int killed =
      std::stoi(sql_->Exec("SELECT count(pg_terminate_backend(pid)) FROM pg_stat_activity "
                           "WHERE application_name = 'srblab' AND datname = current_database()"));
  EXPECT_GE(killed, 1);
  auto run = store->Get("abcd0020");
  ASSERT_TRUE(run && run->result);
  EXPECT_EQ((*run->result)["bpfo_hz"], 115.95);
  EXPECT_EQ(store->Count(), 1);
}

TEST_P(PostgresRunStore, TwoStoresOnOneDatabaseSeeEachOthersRuns) {
  auto a = Open({.instance_name = "replica-a"});
  auto b = Open({.instance_name = "replica-b"});
  a->Put(MakeRun("abcd0030", RunStatus::kQueued));
  EXPECT_TRUE(b->UpdateProgress("abcd0030", RunStatus::kRunning, 0.5));
  EXPECT_EQ(a->Get("abcd0030")->progress, 0.5);
  b->Finish("abcd0030", RunStatus::kDone, json{{"ok", true}}, std::nullopt);
  a->PutPlot("abcd0030", "force", {1, 2, 3});
  EXPECT_EQ(b->GetPlot("abcd0030", "force"), (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_EQ((*b->Get("abcd0030")->result)["ok"], true);
}

INSTANTIATE_TEST_SUITE_P(Backends, PostgresRunStore, ::testing::Values("PostgreSQL"),
                         [](const auto& info) { return info.param; });

TEST(OpenRunStore, PicksTheBackendFromTheStoreValue) {
  TempDir dir;
  { OpenRunStore("", dir.path() / "a"); }
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "a" / "srblab.db"));
  { OpenRunStore("sqlite", dir.path() / "b"); }
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "b" / "srblab.db"));
  try {
    OpenRunStore("mysql://root:hunter2@db/x", dir.path());
    FAIL() << "expected StoreError";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("'mysql'"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("hunter2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OpenRunStore("host=db password=hunter2", dir.path()), StoreError);
}

TEST(OpenRunStore, AnUnreachableServerIsNamedWithoutItsPassword) {
  // Port 1 on loopback: nothing listens there, the refusal is immediate.
  try {
    OpenRunStore("postgresql://srblab:hunter2@127.0.0.1:1/runs?connect_timeout=2", "unused");
    FAIL() << "expected StoreError";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("srblab@127.0.0.1:1/runs"), std::string::npos) << what;
    EXPECT_EQ(what.find("hunter2"), std::string::npos) << what;
  }
  EXPECT_THROW(OpenRunStore("postgresql://[bad", "unused"), StoreError);
}

}  // namespace
}  // namespace srblab::server
