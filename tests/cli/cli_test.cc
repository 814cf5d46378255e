// The command line: serve flags and environment fallbacks, and `srblab run` writing the same
// result, CSVs and PNGs as the HTTP routes without a server.
#include "srblab/cli/cli.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "server_fixture.h"
#include "srblab/api/service.h"

namespace srblab::server {
namespace {

using nlohmann::json;

GetEnv FakeEnv(std::map<std::string, std::string> vars) {
  auto shared = std::make_shared<std::map<std::string, std::string>>(std::move(vars));
  return [shared](const char* name) -> const char* {
    auto it = shared->find(name);
    return it == shared->end() ? nullptr : it->second.c_str();
  };
}

TEST(ParseServeOptions, DefaultsBindLoopback) {
  const ServerOptions o = ParseServeOptions({}, FakeEnv({}));
  EXPECT_EQ(o.host, "127.0.0.1");
  EXPECT_EQ(o.port, 8080);
  EXPECT_EQ(o.data_dir, "data");
  EXPECT_TRUE(o.token.empty());
  EXPECT_TRUE(o.cors_origin.empty());
  EXPECT_EQ(o.read_timeout, std::chrono::seconds(15));
  EXPECT_EQ(o.write_timeout, std::chrono::seconds(15));
}

TEST(ParseServeOptions, ReadAndWriteTimeoutsAreConfigurable) {
  const ServerOptions o = ParseServeOptions(
      {"--read-timeout", "2", "--write-timeout=3", "--keep-alive-timeout", "4"}, FakeEnv({}));
  EXPECT_EQ(o.read_timeout, std::chrono::seconds(2));
  EXPECT_EQ(o.write_timeout, std::chrono::seconds(3));
  EXPECT_EQ(o.keep_alive_timeout, std::chrono::seconds(4));
  EXPECT_THROW(ParseServeOptions({"--read-timeout", "0"}, FakeEnv({})), UsageError);
}

TEST(ParseServeOptions, ConnectionGateSettingsComeFromFlagsOrTheEnvironment) {
  const ServerOptions defaults = ParseServeOptions({}, FakeEnv({}));
  EXPECT_EQ(defaults.header_timeout, std::chrono::seconds(10));
  EXPECT_EQ(defaults.body_timeout, std::chrono::seconds(10));
  EXPECT_EQ(defaults.body_min_rate_kib, 64);
  EXPECT_EQ(defaults.keep_alive_timeout, std::chrono::seconds(5));
  EXPECT_EQ(defaults.max_connections, 0);
  EXPECT_EQ(defaults.max_connections_per_address, 64);
  const auto env = FakeEnv({{"SRBLAB_HEADER_TIMEOUT", "3"},
                            {"SRBLAB_BODY_TIMEOUT", "4"},
                            {"SRBLAB_BODY_MIN_RATE", "16"},
                            {"SRBLAB_KEEP_ALIVE_TIMEOUT", "7"},
                            {"SRBLAB_MAX_CONNECTIONS", "500"},
                            {"SRBLAB_MAX_CONNECTIONS_PER_ADDRESS", "0"}});
  const ServerOptions from_env = ParseServeOptions({}, env);
  EXPECT_EQ(from_env.header_timeout, std::chrono::seconds(3));
  EXPECT_EQ(from_env.body_timeout, std::chrono::seconds(4));
  EXPECT_EQ(from_env.body_min_rate_kib, 16);
  EXPECT_EQ(from_env.keep_alive_timeout, std::chrono::seconds(7));
  EXPECT_EQ(from_env.max_connections, 500);
  EXPECT_EQ(from_env.max_connections_per_address, 0);
  const ServerOptions flags =
      ParseServeOptions({"--header-timeout", "2", "--body-timeout=5", "--body-min-rate", "8",
                         "--max-connections", "100", "--max-connections-per-address=6"},
                        env);
  EXPECT_EQ(flags.header_timeout, std::chrono::seconds(2));
  EXPECT_EQ(flags.body_timeout, std::chrono::seconds(5));
  EXPECT_EQ(flags.body_min_rate_kib, 8);
  EXPECT_EQ(flags.keep_alive_timeout, std::chrono::seconds(7));  // env, no flag
  EXPECT_EQ(flags.max_connections, 100);
  EXPECT_EQ(flags.max_connections_per_address, 6);
  EXPECT_THROW(ParseServeOptions({"--header-timeout", "0"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({"--body-min-rate", "0"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({}, FakeEnv({{"SRBLAB_MAX_CONNECTIONS", "-1"}})), UsageError);
}

TEST(ParseServeOptions, FlagsOverrideEnvironment) {
  const auto env = FakeEnv({{"SRBLAB_PORT", "9000"},
                            {"SRBLAB_HOST", "0.0.0.0"},
                            {"SRBLAB_TOKEN", "t1"},
                            {"SRBLAB_WORKERS", "3"},
                            {"SRBLAB_DATA_DIR", "/var/lib/srblab"}});
  ServerOptions o = ParseServeOptions({}, env);
  EXPECT_EQ(o.port, 9000);
  EXPECT_EQ(o.host, "0.0.0.0");
  EXPECT_EQ(o.token, "t1");
  EXPECT_EQ(o.workers, 3);
  EXPECT_EQ(o.data_dir, "/var/lib/srblab");
  o = ParseServeOptions({"--port", "0", "--host=127.0.0.1", "--workers", "1", "--queue", "1",
                         "--cors", "*", "--data-dir", "/tmp/x", "--quiet"},
                        env);
  EXPECT_EQ(o.port, 0);
  EXPECT_EQ(o.host, "127.0.0.1");
  EXPECT_EQ(o.workers, 1);
  EXPECT_EQ(o.queue, 1u);
  EXPECT_EQ(o.cors_origin, "*");
  EXPECT_EQ(o.data_dir, "/tmp/x");
  EXPECT_FALSE(o.log_requests);
}

TEST(ParseServeOptions, StoreAndInstanceFromFlagsOrEnvironment) {
  EXPECT_EQ(ParseServeOptions({}, FakeEnv({})).store, "");  // SQLite in --data-dir
  const auto env =
      FakeEnv({{"SRBLAB_STORE", "postgresql://u:p@db/srblab"}, {"SRBLAB_INSTANCE", "pod-1"}});
  ServerOptions o = ParseServeOptions({}, env);
  EXPECT_EQ(o.store, "postgresql://u:p@db/srblab");
  EXPECT_EQ(o.instance, "pod-1");
  o = ParseServeOptions({"--store=sqlite", "--instance", "lab-2"}, env);
  EXPECT_EQ(o.store, "sqlite");
  EXPECT_EQ(o.instance, "lab-2");
  EXPECT_THROW(ParseServeOptions({"--store", ""}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({"--instance="}, FakeEnv({})), UsageError);
}

TEST(ParseServeOptions, DurabilityIsStrictUnlessRelaxedByFlagOrEnvironment) {
  EXPECT_EQ(ParseServeOptions({}, FakeEnv({})).durability, Durability::kStrict);
  const auto env = FakeEnv({{"SRBLAB_DURABILITY", "relaxed"}});
  EXPECT_EQ(ParseServeOptions({}, env).durability, Durability::kRelaxed);
  EXPECT_EQ(ParseServeOptions({"--durability=strict"}, env).durability, Durability::kStrict);
  EXPECT_EQ(ParseServeOptions({"--durability", "relaxed"}, FakeEnv({})).durability,
            Durability::kRelaxed);
  EXPECT_THROW(ParseServeOptions({"--durability", "full"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({}, FakeEnv({{"SRBLAB_DURABILITY", "off"}})), UsageError);
}

// Test only: --test-hold-jobs FILE makes the job computation wait while FILE exists.
TEST(ParseServeOptions, TestHoldJobsReplacesTheJobComputation) {
  EXPECT_FALSE(ParseServeOptions({}, FakeEnv({})).job_compute);
  EXPECT_TRUE(ParseServeOptions({"--test-hold-jobs", "/tmp/hold"}, FakeEnv({})).job_compute);
  EXPECT_THROW(ParseServeOptions({"--test-hold-jobs="}, FakeEnv({})), UsageError);
}

TEST(ParseServeOptions, RetentionLimitsFromFlagsOrEnvironment) {
  ServerOptions o = ParseServeOptions({}, FakeEnv({}));
  EXPECT_EQ(o.max_runs, 0) << "no limit by default";
  EXPECT_EQ(o.max_store_mb, 0);
  const auto env = FakeEnv({{"SRBLAB_MAX_RUNS", "500"}, {"SRBLAB_MAX_STORE_MB", "2048"}});
  o = ParseServeOptions({}, env);
  EXPECT_EQ(o.max_runs, 500);
  EXPECT_EQ(o.max_store_mb, 2048);
  o = ParseServeOptions({"--max-runs", "7", "--max-store-mb=0"}, env);
  EXPECT_EQ(o.max_runs, 7);
  EXPECT_EQ(o.max_store_mb, 0);
  EXPECT_THROW(ParseServeOptions({"--max-runs", "-1"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({"--max-store-mb", "lots"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({}, FakeEnv({{"SRBLAB_MAX_RUNS", "1e3"}})), UsageError);
}

TEST(ParseServeOptions, RefusesBadValues) {
  EXPECT_THROW(ParseServeOptions({"--port", "70000"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({"--port", "eighty"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({"--workers", "0"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({"--port"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({"--frobnicate"}, FakeEnv({})), UsageError);
  EXPECT_THROW(ParseServeOptions({}, FakeEnv({{"SRBLAB_PORT", "-1"}})), UsageError);
}

TEST(ParseRunOptions, NeedsAFileAndAnOutputDirectory) {
  const RunOptions o = ParseRunOptions({"req.json", "--out", "out", "--route", "force-profile"});
  EXPECT_EQ(o.request_file, "req.json");
  EXPECT_EQ(o.out_dir, "out");
  EXPECT_EQ(o.route, "force-profile");
  EXPECT_THROW(ParseRunOptions({"req.json"}), UsageError);
  EXPECT_THROW(ParseRunOptions({"--out", "x"}), UsageError);
  EXPECT_THROW(ParseRunOptions({"a.json", "b.json", "--out", "x"}), UsageError);
}

TEST(ParseRunOptions, SetTakesNameEqualsValue) {
  const RunOptions o = ParseRunOptions(
      {"rec.wav", "--out", "out", "--set", "speed_rpm=1796", "--set=bearing.rows=1"});
  EXPECT_EQ(o.fields, (std::multimap<std::string, std::string>{{"bearing.rows", "1"},
                                                               {"speed_rpm", "1796"}}));
  EXPECT_THROW(ParseRunOptions({"rec.wav", "--out", "out", "--set", "speed_rpm"}), UsageError);
  EXPECT_THROW(ParseRunOptions({"rec.wav", "--out", "out", "--set", "=1"}), UsageError);
}

TEST(RunRequestFile, WritesResultCsvsAndPngs) {
  testing::TempDir dir;
  const auto request = dir.path() / "request.json";
  std::ofstream(request) << R"({"route": "equilibrium", "request": {}})";
  RunOptions o;
  o.request_file = request;
  o.out_dir = dir.path() / "out";
  const auto files = RunRequestFile(o, {});
  ASSERT_GE(files.size(), 3u);
  EXPECT_EQ(files[0], o.out_dir / "result.json");
  std::ifstream in(files[0]);
  const json result = json::parse(in);
  EXPECT_EQ(result["route"], "equilibrium");
  EXPECT_TRUE(result.contains("run_id"));
  bool png = false, csv = false;
  for (const auto& f : files) {
    ASSERT_TRUE(std::filesystem::exists(f)) << f;
    EXPECT_GT(std::filesystem::file_size(f), 0u);
    if (f.extension() == ".png") {
      std::ifstream p(f, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(p)), {});
      EXPECT_TRUE(testing::IsPng(bytes)) << f;
      png = true;
    }
    csv = csv || f.extension() == ".csv";
  }
  EXPECT_TRUE(png);
  EXPECT_TRUE(csv);
}

TEST(RunRequestFile, BareBodyNeedsARoute) {
  testing::TempDir dir;
  const auto request = dir.path() / "body.json";
  std::ofstream(request) << R"({"speed_rpm": 900})";
  RunOptions o;
  o.request_file = request;
  o.out_dir = dir.path() / "out";
  EXPECT_THROW(RunRequestFile(o, {}), UsageError);
  o.route = "frequencies";
  const auto files = RunRequestFile(o, {});
  ASSERT_EQ(files.size(), 1u);  // frequencies has neither plots nor tables
  std::ifstream in(files[0]);
  EXPECT_EQ(json::parse(in)["result"]["speed_rpm"], 900);
}

// A recorder file (tests/testdata/audio/, written by Python's wave module) as a diagnose request,
// its other fields from --set as the HTTP route takes them from the query.
TEST(RunRequestFile, AWavFileIsADiagnoseRequestWithTheSetFields) {
  testing::TempDir dir;
  const auto wav = dir.path() / "recorder.WAV";
  std::filesystem::copy_file(std::string(SRBLAB_TESTDATA_DIR) + "/audio/pcm24_stereo.wav", wav);
  RunOptions o;
  o.request_file = wav;
  o.out_dir = dir.path() / "out";
  EXPECT_THROW(RunRequestFile(o, {}), UsageError);  // which route?
  o.route = "diagnose";
  o.fields = {{"speed_rpm", "1796"}, {"bearing.rows", "1"}, {"channel", "1"}};
  const auto files = RunRequestFile(o, {});
  std::ifstream in(files[0]);
  const json doc = json::parse(in);
  EXPECT_EQ(doc["request"]["sample_rate_hz"], 12000);  // the WAV header's
  EXPECT_EQ(doc["request"]["speed_rpm"], 1796);
  EXPECT_EQ(doc["request"]["bearing"]["rows"], 1);
  EXPECT_EQ(doc["request"]["signal"].size(), 2400u);
  EXPECT_TRUE(doc["result"]["diagnosis"].contains("verdict"));
  EXPECT_TRUE(std::filesystem::exists(o.out_dir / "kurtogram.png"));
}

TEST(RunRequestFile, AMislabelledOrFieldedFileIsRefused) {
  testing::TempDir dir;
  const auto wav = dir.path() / "flac.wav";
  std::filesystem::copy_file(std::string(SRBLAB_TESTDATA_DIR) + "/audio/mislabelled_flac.wav", wav);
  RunOptions o;
  o.request_file = wav;
  o.out_dir = dir.path() / "out";
  o.route = "diagnose";
  try {
    RunRequestFile(o, {});
    ADD_FAILURE() << "a FLAC file named .wav was read";
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.code(), "media_type_mismatch");
  }
  const auto request = dir.path() / "request.json";
  std::ofstream(request) << R"({"route": "frequencies", "request": {}})";
  o.request_file = request;
  o.route = "";
  o.fields = {{"speed_rpm", "900"}};
  EXPECT_THROW(RunRequestFile(o, {}), UsageError);  // --set is for signal files
}

TEST(RunRequestFile, RefusedRequestThrowsTheApiError) {
  testing::TempDir dir;
  const auto request = dir.path() / "bad.json";
  std::ofstream(request) << R"({"route": "frequencies", "request": {"speed_rpm": "x"}})";
  RunOptions o;
  o.request_file = request;
  o.out_dir = dir.path() / "out";
  EXPECT_THROW(RunRequestFile(o, {}), api::ApiError);
  EXPECT_FALSE(std::filesystem::exists(o.out_dir)) << "nothing written for a refused request";
}

}  // namespace
}  // namespace srblab::server
