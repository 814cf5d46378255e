// A run whose URL was answered survives a power cut (docs/RELIABILITY.md "Durability: a power
// cut"): runs are answered by the real server and its SQLite store over HTTP while its files go
// through PowerCutVfs (power_cut_vfs.h), which keeps every write not yet synced in memory and
// drops it when the power fails. The power fails at a seeded random write, truncate or sync
// once at least kAnswered runs were answered; the server is stopped (nothing it writes after
// the cut reaches the disk), the power comes back, a new server opens the same files, and every
// run answered before the cut must be there: an instant run done with the result it was
// answered with, a job (answered 202) with its row; the same once the log was checkpointed
// into the database and started over (large runs). With --durability relaxed the same cut after
// kAnswered instant runs, before any checkpoint, loses runs: the test can fail.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "power_cut_vfs.h"
#include "server_fixture.h"
#include "srblab/api/service.h"

namespace srblab::server {
namespace {

using nlohmann::json;

constexpr int kAnswered = 50;  // runs answered before the power may fail (the N >= 50)
// The power fails within this many file calls after kAnswered runs: about 25 more instant
// runs' worth (a run's commit is a few pages of the log, two writes each, and one sync).
constexpr int kCutWithinCalls = 300;
constexpr int kJobEvery = 10;  // every tenth submission is a job (its row is what is answered)
constexpr int kMaxSubmissions = kAnswered + 1000;  // far beyond kCutWithinCalls: a broken arm
constexpr double kLargeRunDurationS = 0.2;         // a force profile of about 200 kB stored

struct AnsweredRun {
  std::string id;
  json result;  // an instant run's result as answered; null for a job
};

class PowerCutTest : public testing::ServerFixture {
 protected:
  void SetUp() override {
    options().workers = 1;
    // A job that finishes at once: its Finish is one more synced commit among the runs.
    options().job_compute = [](const std::string&, const json& request,
                               const api::JobControl&) -> json {
      return json{{"echo", request}};
    };
  }

  // Submission i: an instant stored run with its own request (an equilibrium, a few kB, or with
  // `large` a 0.2 s force profile, about 200 kB: the log passes SQLite's 1000 pages every
  // twenty runs or so and is checkpointed), or every kJobEvery-th a job. Returns the run if it
  // was answered (200 or 202) before the power failed.
  std::optional<AnsweredRun> Submit(int i, bool large) {
    const bool job = i % kJobEvery == kJobEvery - 1;
    json body;
    std::string path = large ? "/v1/force-profile" : "/v1/equilibrium";
    if (job) {  // the transient route, a job; a new speed, a new run id
      body = api::FindRoute("transient").example_request;
      body["speed_rpm"] = 600 + i;
      path = "/v1/transient";
    } else if (large) {
      body = json{{"speed_rpm", 600 + i}, {"duration_s", kLargeRunDurationS}};
    } else {
      body = json{{"load_N", {{"x", 0}, {"y", -5000 - 10 * i}, {"z", 0}}}};
    }
    httplib::Result r = PostJson(path, body.dump());
    // A response read after the cut may have been sent after it: not counted as answered.
    if (vfs_.cut() || !r || (r->status != 200 && r->status != 202)) return std::nullopt;
    json answer = json::parse(r->body);
    if (job) return AnsweredRun{answer["id"], nullptr};
    // An instant run is answered with its result and its links (the stored run has them apart).
    const std::string id = answer["run_id"];
    for (const char* link : {"run_id", "plots", "data"}) answer.erase(link);
    return AnsweredRun{id, answer};
  }

  // Stops the server (its last writes fail: the power is off), powers on, starts a new one.
  void RebootAfterCut() {
    ASSERT_TRUE(vfs_.cut());
    Stop();
    vfs_.PowerOn();
    Start();
  }

  // How many of `answered` the new server has as answered; each missing one is reported when
  // `expect_all`.
  int Present(const std::vector<AnsweredRun>& answered, bool expect_all) {
    int present = 0;
    for (const AnsweredRun& run : answered) {
      auto r = client().Get(("/v1/runs/" + run.id).c_str());
      const bool there = r && r->status == 200;
      if (expect_all) {
        EXPECT_TRUE(there) << run.id << ": " << (r ? r->body : "no response");
      }
      if (!there) continue;
      const json stored = json::parse(r->body);
      if (run.result.is_null()) {  // a job: its row is there, whatever became of it
        ++present;
        continue;
      }
      const bool done = stored["status"] == "done" && stored["result"] == run.result;
      if (expect_all) {
        EXPECT_EQ(stored["status"], "done") << run.id;
        EXPECT_EQ(stored["result"], run.result) << run.id;
      }
      present += done ? 1 : 0;
    }
    return present;
  }

  // One seed: kAnswered runs answered (with `large`, until the log was checkpointed too), a cut
  // at a seeded random file call within the next kCutWithinCalls, a reboot, every answered run
  // there. Leaves an empty data directory for the next seed.
  void AnswerCutAndCheck(unsigned seed, bool large) {
    SCOPED_TRACE("seed " + std::to_string(seed) + (large ? ", large runs" : ""));
    std::mt19937 random(seed);
    Start();
    const int64_t database_syncs = vfs_.SyncsOf(".db");
    std::vector<AnsweredRun> answered;
    int submitted = 0;
    while (submitted < kAnswered || (large && vfs_.SyncsOf(".db") == database_syncs)) {
      ASSERT_LT(submitted, kMaxSubmissions) << "the log was never checkpointed";
      auto run = Submit(submitted++, large);
      ASSERT_TRUE(run) << "submission " << submitted - 1 << " before any cut";
      answered.push_back(*run);
    }
    vfs_.ArmCut(std::uniform_int_distribution<int>(1, kCutWithinCalls)(random));
    while (!vfs_.cut() && submitted < kMaxSubmissions) {
      if (auto run = Submit(submitted, large)) answered.push_back(*run);
      ++submitted;
    }
    RebootAfterCut();
    EXPECT_GE(static_cast<int>(answered.size()), kAnswered);
    EXPECT_EQ(Present(answered, true), static_cast<int>(answered.size()));
    Stop();
    std::filesystem::remove_all(data_dir());  // the next seed starts from an empty store
    vfs_.Forget();
  }

  testing::PowerCutVfs vfs_;
};

TEST_F(PowerCutTest, EveryRunAnsweredBeforeAPowerCutAtARandomPointIsThereAfterIt) {
  for (const unsigned seed : {1u, 2u, 3u, 4u}) AnswerCutAndCheck(seed, false);
}

// The same after the log was checkpointed into the database and started over (its header
// rewritten, new frames over old ones), with cuts that may land in the next checkpoint.
TEST_F(PowerCutTest, EveryRunAnsweredIsThereAfterACutOnceTheLogWasCheckpointed) {
  for (const unsigned seed : {5u, 6u}) AnswerCutAndCheck(seed, true);
}

TEST_F(PowerCutTest, RelaxedDurabilityLosesRunsToACutBeforeAnyCheckpoint) {
  options().durability = Durability::kRelaxed;
  Start();
  // Opening a new store syncs the database's header and the log's (SQLite syncs a new log's
  // header); from here on a sync of either would be a checkpoint.
  const int64_t log_syncs = vfs_.SyncsOf("-wal"), database_syncs = vfs_.SyncsOf(".db");
  std::vector<AnsweredRun> answered;
  for (int i = 0; static_cast<int>(answered.size()) < kAnswered; ++i) {
    if (i % kJobEvery == kJobEvery - 1) continue;  // instant runs only
    auto run = Submit(i, false);
    ASSERT_TRUE(run) << "submission " << i;
    answered.push_back(*run);
  }
  // No checkpoint ran: a checkpoint syncs the log before it copies it, the database after.
  ASSERT_EQ(vfs_.SyncsOf("-wal"), log_syncs);
  ASSERT_EQ(vfs_.SyncsOf(".db"), database_syncs);
  vfs_.Cut();
  RebootAfterCut();
  EXPECT_LT(Present(answered, false), kAnswered) << "a cut with relaxed durability lost no run";
}

}  // namespace
}  // namespace srblab::server
