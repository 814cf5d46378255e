// Faults on the real binary as a child process: SIGKILL in the middle of a job and a
// restart on the same data directory; an unusable data directory and a full disk at startup; a
// disk that fills up while serving; SIGTERM while a request is in flight.
//
// A full disk is a 1 MiB tmpfs mounted in a private mount namespace of the child (`unshare -m`),
// so it vanishes with the child; where that is not allowed (not root) those cases skip with the
// reason.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "child_server.h"
#include "raw_http.h"
#include "server_fixture.h"

namespace srblab::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::ChildServer;
using testing::RawConnection;
using testing::RawStatus;
using testing::TempDir;

// A bound on each wait for an event below (a port, an exit, a response), not a timing: far
// beyond a sanitizer build on a loaded 2-core machine.
constexpr auto kDeadline = 120s;

json Parse(const httplib::Result& r) {
  EXPECT_TRUE(r) << "no response: " << httplib::to_string(r.error());
  if (!r) return nullptr;
  return json::parse(r->body, nullptr, false);
}

std::unique_ptr<httplib::Client> ClientFor(int port) {
  auto c = std::make_unique<httplib::Client>("127.0.0.1", port);
  c->set_read_timeout(60, 0);
  return c;
}

class FaultTest : public ::testing::Test {
 protected:
  std::filesystem::path data() const { return dir_.path() / "data"; }
  std::filesystem::path log() const { return dir_.path() / "stderr.log"; }
  TempDir dir_;
};

TEST_F(FaultTest, SigkillMidJobThenRestartKeepsFinishedRunsAndFailsTheJob) {
  std::string plot, csv, done_id, job_id;
  {
    // The job holds at its first progress of 10 % or more while `hold` exists (the binary's
    // test-only --test-hold-jobs): it is killed there, however fast it would have run.
    const std::filesystem::path hold = dir_.path() / "hold-jobs";
    std::ofstream(hold).put('\n');
    ChildServer srv(
        ChildServer::ServeArgs(data(), {"--workers", "1", "--test-hold-jobs", hold.string()}),
        log());
    const int port = srv.WaitForPort();
    ASSERT_GT(port, 0) << srv.Stderr();
    auto c = ClientFor(port);
    const json done = Parse(
        c->Post("/v1/force-profile", R"({"duration_s": 0.1, "include": []})", "application/json"));
    done_id = done["run_id"];
    auto png = c->Get(("/v1/runs/" + done_id + "/plots/spectrum.png").c_str());
    ASSERT_TRUE(png && png->status == 200);
    plot = png->body;
    auto table = c->Get(("/v1/runs/" + done_id + "/data/force.csv").c_str());
    ASSERT_TRUE(table && table->status == 200);
    csv = table->body;

    // A transient held at 10 % or more: kill it there (progress is stored at least every 5 %,
    // so some of it is on disk).
    auto submitted = c->Post("/v1/transient", R"({"duration_s": 20})", "application/json");
    ASSERT_TRUE(submitted);
    ASSERT_EQ(submitted->status, 202) << submitted->body.substr(0, 300);
    job_id = Parse(submitted)["id"];
    json run;
    testing::WaitUntil([&] {
      run = Parse(c->Get(("/v1/runs/" + job_id).c_str()));
      return run["status"] == "running" && run["progress"].get<double>() >= 0.05;
    });
    ASSERT_EQ(run["status"], "running") << run.dump().substr(0, 300);
    srv.Signal(SIGKILL);
    EXPECT_EQ(srv.Wait(kDeadline), 128 + SIGKILL);
  }

  ChildServer again(ChildServer::ServeArgs(data(), {"--workers", "1"}), log());
  const int port = again.WaitForPort();
  ASSERT_GT(port, 0) << again.Stderr();
  auto c = ClientFor(port);
  const json job = Parse(c->Get(("/v1/runs/" + job_id).c_str()));
  EXPECT_EQ(job["status"], "failed");
  EXPECT_EQ(job["error"]["message"], "interrupted by server restart");
  EXPECT_GT(job["progress"].get<double>(), 0.0) << "the last stored progress is kept";
  const json finished = Parse(c->Get(("/v1/runs/" + done_id).c_str()));
  EXPECT_EQ(finished["status"], "done");
  auto png = c->Get(("/v1/runs/" + done_id + "/plots/spectrum.png").c_str());
  ASSERT_TRUE(png);
  EXPECT_EQ(png->status, 200);
  EXPECT_EQ(png->body, plot);
  auto table = c->Get(("/v1/runs/" + done_id + "/data/force.csv").c_str());
  ASSERT_TRUE(table);
  EXPECT_EQ(table->body, csv);
  EXPECT_EQ(Parse(c->Get("/v1/runs"))["total"], 2);
  again.Signal(SIGTERM);
  EXPECT_EQ(again.Wait(kDeadline), 0) << again.Stderr();
}

TEST_F(FaultTest, DataDirUnderARegularFileIsAStartupError) {
  std::ofstream(dir_.path() / "file") << "not a directory";
  const auto bad = dir_.path() / "file" / "data";
  ChildServer srv(ChildServer::ServeArgs(bad), log());
  EXPECT_EQ(srv.WaitForPort(), 0) << "it must not listen";
  EXPECT_EQ(srv.Wait(kDeadline), 1);
  const std::string err = srv.Stderr();
  EXPECT_NE(err.find(bad.string()), std::string::npos) << err;
}

TEST_F(FaultTest, DataDirThatIsARegularFileIsAStartupError) {
  const auto bad = dir_.path() / "file";
  std::ofstream(bad) << "not a directory";
  ChildServer srv(ChildServer::ServeArgs(bad), log());
  EXPECT_EQ(srv.WaitForPort(), 0);
  EXPECT_EQ(srv.Wait(kDeadline), 1);
  EXPECT_NE(srv.Stderr().find(bad.string()), std::string::npos) << srv.Stderr();
}

TEST_F(FaultTest, DatabaseFileThatIsNotADatabaseIsAStartupError) {
  std::filesystem::create_directories(data());
  std::ofstream(data() / "srblab.db") << std::string(8192, 'x');
  ChildServer srv(ChildServer::ServeArgs(data()), log());
  EXPECT_EQ(srv.WaitForPort(), 0);
  EXPECT_EQ(srv.Wait(kDeadline), 1);
  EXPECT_NE(srv.Stderr().find((data() / "srblab.db").string()), std::string::npos) << srv.Stderr();
}

// `sh -c "mount a 1 MiB tmpfs on DISK; SETUP; exec srblab serve --data-dir DISK/data"` in a
// private mount namespace. Empty if this machine does not allow it (then the test skips).
std::vector<std::string> OnTinyDisk(const std::filesystem::path& disk, const std::string& setup) {
  std::filesystem::create_directories(disk);
  for (const char* unshare : {"/usr/bin/unshare", "/bin/unshare"}) {
    if (!std::filesystem::exists(unshare)) continue;
    const std::string probe = std::string(unshare) +
                              " -m --propagation private sh -c 'mount -t tmpfs -o size=1m tmpfs " +
                              disk.string() + "' 2>/dev/null";
    if (std::system(probe.c_str()) != 0) return {};
    std::string script =
        "mount -t tmpfs -o size=1m tmpfs '" + disk.string() + "' && " + setup + " exec";
    for (const auto& a : ChildServer::ServeArgs(disk / "data")) script += " '" + a + "'";
    return {unshare, "-m", "--propagation", "private", "sh", "-c", script};
  }
  return {};
}

TEST_F(FaultTest, FullDiskAtStartupIsAStartupError) {
  const auto disk = dir_.path() / "disk";
  const auto argv =
      OnTinyDisk(disk, "head -c 2000000 /dev/zero > '" + disk.string() + "/fill' 2>/dev/null;");
  if (argv.empty()) GTEST_SKIP() << "cannot mount a tmpfs in a private namespace (needs root)";
  ChildServer srv(argv, log());
  EXPECT_EQ(srv.WaitForPort(), 0);
  EXPECT_EQ(srv.Wait(kDeadline), 1);
  const std::string err = srv.Stderr();
  EXPECT_NE(err.find((disk / "data").string()), std::string::npos) << err;
  EXPECT_NE(err.find("full"), std::string::npos) << err;
}

TEST_F(FaultTest, DiskFillingUpWhileServingIs503AndRecovers) {
  const auto disk = dir_.path() / "disk";
  const auto argv = OnTinyDisk(disk, "");
  if (argv.empty()) GTEST_SKIP() << "cannot mount a tmpfs in a private namespace (needs root)";
  ChildServer srv(argv, log());
  const int port = srv.WaitForPort();
  ASSERT_GT(port, 0) << srv.Stderr();
  auto c = ClientFor(port);
  auto post = [&](int rpm) {
    return c->Post(
        "/v1/force-profile",
        json{{"speed_rpm", rpm}, {"duration_s", 0.05}, {"include", json::array()}}.dump(),
        "application/json");
  };
  auto first = post(500);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body.substr(0, 300);
  const std::string first_id = Parse(first)["run_id"];

  // The child's tmpfs, seen through its root in /proc (the mount is in its namespace only).
  const auto fill = "/proc/" + std::to_string(srv.pid()) + "/root" + (disk / "fill").string();
  {
    std::ofstream out(fill, std::ios::binary);
    const std::string block(1 << 16, '\0');
    for (int i = 0; i < 64 && out; ++i) out.write(block.data(), block.size());  // ≤ 4 MiB
  }
  auto full = post(600);
  ASSERT_TRUE(full);
  EXPECT_EQ(full->status, 503) << full->body.substr(0, 300);
  EXPECT_EQ(Parse(full)["error"]["code"], "store_unavailable");
  EXPECT_EQ(full->get_header_value("Retry-After"), "5");
  EXPECT_EQ(Parse(c->Get(("/v1/runs/" + first_id).c_str()))["status"], "done")
      << "what is stored stays readable";

  std::filesystem::remove(fill);
  auto again = post(600);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200) << again->body.substr(0, 300);
  EXPECT_EQ(Parse(c->Get("/v1/runs"))["total"], 2);
  srv.Signal(SIGTERM);
  EXPECT_EQ(srv.Wait(kDeadline), 0) << srv.Stderr();
}

TEST_F(FaultTest, SigtermLetsTheRequestInFlightFinishAndExitsZero) {
  ChildServer srv(ChildServer::ServeArgs(data()), log());
  const int port = srv.WaitForPort();
  ASSERT_GT(port, 0) << srv.Stderr();
  EXPECT_EQ(srv.host(), "127.0.0.1") << "loopback by default";

  // A keep-alive connection the server has accepted (one answered request), then a second
  // request sent up to half its body: it is in flight when SIGTERM arrives.
  RawConnection conn(port);
  ASSERT_TRUE(conn.connected());
  ASSERT_TRUE(conn.Send("GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  ASSERT_EQ(RawStatus(conn.ReadOneResponse(kDeadline)), 200);
  const std::string body = R"({"speed_rpm": 1500})";
  ASSERT_TRUE(
      conn.Send("POST /v1/frequencies HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                "Content-Type: application/json\r\nContent-Length: " +
                std::to_string(body.size()) + "\r\n\r\n" + body.substr(0, 5)));
  // SIGTERM once the server holds the partial request (a connection in state "reading"; an
  // idle one it would close at once): wait for that, not for a while.
  ASSERT_TRUE(testing::WaitUntil([&] {
    const std::string metrics =
        testing::RawBody(testing::RawRequest(port, "GET /metrics HTTP/1.1"));
    return metrics.find("srblab_http_connections{state=\"reading\"} 1") != std::string::npos;
  }));
  srv.Signal(SIGTERM);

  // New connections are refused once it stops listening (bounded wait).
  bool refused = false;
  const auto deadline = std::chrono::steady_clock::now() + kDeadline;
  while (!refused && std::chrono::steady_clock::now() < deadline) {
    refused = !RawConnection(port).connected();
    if (!refused) std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(refused);

  ASSERT_TRUE(conn.Send(body.substr(5)));
  const std::string response = conn.ReadOneResponse(kDeadline);
  ASSERT_EQ(RawStatus(response), 200) << response.substr(0, 300);
  const json j = json::parse(testing::RawBody(response), nullptr, false);
  EXPECT_NEAR(j["bpfo_hz"].get<double>(), 2 * 115.954, 0.01) << j.dump();
  EXPECT_EQ(srv.Wait(kDeadline), 0) << srv.Stderr();
  EXPECT_NE(srv.Stderr().find("srblab: stopped"), std::string::npos) << srv.Stderr();
}

}  // namespace
}  // namespace srblab::server
