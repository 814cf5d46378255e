// The connection gate (server/connection_gate.h) in a real server: idle and partial connections
// hold no HTTP thread, deadlines for a whole head and body answer 408 (counted in /metrics), the
// per-address and total caps answer 503, and requests are framed as httplib reads them (chunks,
// Expect: 100-continue, pipelining). Each case would fail on httplib's own connection loop: with
// one HTTP thread, one idle connection there blocks everyone until the keep-alive timeout, and
// a client that trickles within every read timeout is never cut.
//
// Hostile connections come from 127.0.0.2 and up (all of 127.0.0.0/8 is loopback), the normal
// client from 127.0.0.1. No timing is asserted beyond "within a bound far above the deadline";
// latency figures are bench/hostile_clients.py's (ctest Hostile.* and Front.*).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "raw_http.h"
#include "server_fixture.h"
#include "srblab/api/service.h"

namespace srblab::server {
namespace {

using namespace std::chrono_literals;
using testing::RawBody;
using testing::RawConnection;
using testing::RawStatus;

constexpr auto kHeaderTimeout = 1s;
constexpr auto kBodyTimeout = 1s;
// Much longer than the deadlines, so that only the deadlines can cut the trickling clients.
constexpr auto kReadTimeout = 20s;
constexpr auto kKeepAlive = 30s;
// A bounded wait far above every deadline here, so that a loaded sanitizer build does not flake.
constexpr auto kWithin = 60s;
constexpr auto kSweepSlack = 500ms;  // the gate checks deadlines every 50 ms

const std::string kHealthz = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";

class GateTest : public testing::ServerFixture {
 protected:
  void SetUp() override {
    options().http_threads = 1;  // one thread: any connection that held it would stall others
    options().header_timeout = kHeaderTimeout;
    options().body_timeout = kBodyTimeout;
    options().body_min_rate_kib = 1;
    options().read_timeout = kReadTimeout;
    options().write_timeout = kReadTimeout;
    options().keep_alive_timeout = std::chrono::duration_cast<std::chrono::seconds>(kKeepAlive);
  }

  // A request from 127.0.0.1 on its own connection: its status, 0 if none came within kWithin.
  int NormalRequest() {
    return RawStatus(testing::RawRequest(port(), "GET /healthz HTTP/1.1", "", "", kWithin));
  }

  // The counter srblab_http_connections_closed_total{reason=...} from /metrics.
  long ClosedFor(const std::string& reason) {
    const std::string metrics = RawBody(testing::RawRequest(port(), "GET /metrics HTTP/1.1"));
    const std::regex line("srblab_http_connections_closed_total\\{reason=\"" + reason +
                          "\"\\} ([0-9]+)");
    std::smatch m;
    return std::regex_search(metrics, m, line) ? std::stol(m[1].str()) : -1;
  }

  // Sends `bytes` one per `gap` until the server answers or closes; returns the answer and how
  // long from the first byte.
  static std::string Trickle(RawConnection& c, const std::string& bytes,
                             std::chrono::milliseconds gap, std::chrono::milliseconds* took) {
    const auto start = std::chrono::steady_clock::now();
    for (char ch : bytes) {
      if (!c.Send(std::string(1, ch))) break;
      std::string early = c.ReadUntilClosed(gap);
      if (!early.empty()) {
        early += c.ReadUntilClosed(kWithin);
        *took = std::chrono::duration_cast<std::chrono::milliseconds>(
            std::chrono::steady_clock::now() - start);
        return early;
      }
    }
    std::string answer = c.ReadUntilClosed(kWithin);
    *took = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                  start);
    return answer;
  }
};

TEST_F(GateTest, IdleAndSilentConnectionsHoldNoHttpThread) {
  Start();
  constexpr int kIdle = 20;
  std::vector<std::unique_ptr<RawConnection>> kept, silent;
  for (int i = 0; i < kIdle; ++i) {
    kept.push_back(std::make_unique<RawConnection>(port(), "127.0.0.2"));
    ASSERT_TRUE(kept.back()->connected());
    ASSERT_TRUE(kept.back()->Send(kHealthz));
    ASSERT_EQ(RawStatus(kept.back()->ReadOneResponse(kWithin)), 200) << "keep-alive " << i;
    silent.push_back(std::make_unique<RawConnection>(port(), "127.0.0.3"));
    ASSERT_TRUE(silent.back()->connected());
  }
  // 40 idle connections and one HTTP thread: the normal client is still served.
  EXPECT_EQ(NormalRequest(), 200);
  // Every kept connection was handed back to the gate and carries a second request.
  for (int i = 0; i < kIdle; ++i) {
    ASSERT_TRUE(kept[i]->Send(kHealthz));
    EXPECT_EQ(RawStatus(kept[i]->ReadOneResponse(kWithin)), 200) << "second request on " << i;
  }
}

TEST_F(GateTest, AHeadTricklingFasterThanTheReadTimeoutIsCutAtTheHeaderDeadline) {
  Start();
  RawConnection slow(port(), "127.0.0.2");
  ASSERT_TRUE(slow.connected());
  std::chrono::milliseconds took{};
  const std::string answer = Trickle(
      slow, "POST /v1/frequencies HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 2\r\n\r\n{}",
      100ms, &took);
  EXPECT_EQ(RawStatus(answer), 408) << answer.substr(0, 300);
  EXPECT_NE(RawBody(answer).find("\"code\":\"header_timeout\""), std::string::npos) << answer;
  EXPECT_GE(took, kHeaderTimeout - kSweepSlack);
  EXPECT_LT(took, kHeaderTimeout + kWithin / 2);
  EXPECT_EQ(ClosedFor("header_timeout"), 1);
  EXPECT_EQ(NormalRequest(), 200);
}

TEST_F(GateTest, ABodyTricklingFasterThanTheReadTimeoutIsCutAtTheBodyDeadline) {
  Start();
  RawConnection slow(port(), "127.0.0.2");
  ASSERT_TRUE(slow.connected());
  // 200 bytes at the minimum rate of 1 KiB/s earn 0.2 s on top of the 1 s body allowance.
  const std::string body(200, ' ');
  ASSERT_TRUE(
      slow.Send("POST /v1/frequencies HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                "Content-Type: application/json\r\nContent-Length: 200\r\n\r\n"));
  std::chrono::milliseconds took{};
  const std::string answer = Trickle(slow, body, 100ms, &took);
  EXPECT_EQ(RawStatus(answer), 408) << answer.substr(0, 300);
  EXPECT_NE(RawBody(answer).find("\"code\":\"body_timeout\""), std::string::npos) << answer;
  EXPECT_GE(took, kBodyTimeout + 200ms - kSweepSlack);
  EXPECT_EQ(ClosedFor("body_timeout"), 1);
}

TEST_F(GateTest, OneAddressIsCappedWhileOthersAreServed) {
  constexpr int kCap = 4;
  options().max_connections_per_address = kCap;
  Start();
  std::vector<std::unique_ptr<RawConnection>> held;
  for (int i = 0; i < kCap; ++i) {
    held.push_back(std::make_unique<RawConnection>(port(), "127.0.0.2"));
    ASSERT_TRUE(held.back()->connected());
    ASSERT_TRUE(held.back()->Send(kHealthz));  // answered: the gate has counted it
    ASSERT_EQ(RawStatus(held.back()->ReadOneResponse(kWithin)), 200);
  }
  RawConnection over(port(), "127.0.0.2");
  ASSERT_TRUE(over.connected());
  const std::string refusal = over.ReadUntilClosed(kWithin);
  EXPECT_EQ(RawStatus(refusal), 503) << refusal.substr(0, 300);
  EXPECT_NE(refusal.find("Retry-After: 5"), std::string::npos) << refusal.substr(0, 300);
  EXPECT_NE(RawBody(refusal).find("\"code\":\"too_many_connections\""), std::string::npos);
  EXPECT_EQ(NormalRequest(), 200);  // 127.0.0.1 has its own share
  // A closed connection gives its place back (the gate sees the close at its next read).
  held.pop_back();
  int status = 0;
  for (auto until = std::chrono::steady_clock::now() + kWithin;
       status != 200 && std::chrono::steady_clock::now() < until;) {
    RawConnection again(port(), "127.0.0.2");
    again.Send(kHealthz);
    status = RawStatus(again.ReadOneResponse(kWithin));
    if (status != 200) std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(status, 200);
  EXPECT_GE(ClosedFor("address_limit"), 1);
}

TEST_F(GateTest, TheTotalCapAnswers503) {
  constexpr int kCap = 6;
  options().max_connections = kCap;
  options().max_connections_per_address = 0;
  Start();
  std::vector<std::unique_ptr<RawConnection>> held;
  for (int i = 0; i < kCap; ++i) {
    held.push_back(std::make_unique<RawConnection>(port(), i % 2 ? "127.0.0.2" : "127.0.0.3"));
    ASSERT_TRUE(held.back()->Send(kHealthz));
    ASSERT_EQ(RawStatus(held.back()->ReadOneResponse(kWithin)), 200);
  }
  const std::string refusal = testing::RawRequest(port(), "GET /healthz HTTP/1.1", "", "", kWithin);
  EXPECT_EQ(RawStatus(refusal), 503) << refusal.substr(0, 300);
  EXPECT_NE(RawBody(refusal).find("6 connections"), std::string::npos) << refusal;
  held.clear();
  int status = 0;
  for (auto until = std::chrono::steady_clock::now() + kWithin;
       status != 200 && std::chrono::steady_clock::now() < until;) {
    status = NormalRequest();
    if (status != 200) std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(status, 200);
  EXPECT_GE(ClosedFor("connection_limit"), 1);
}

TEST_F(GateTest, PipelinedRequestsAreAnsweredInOrder) {
  Start();
  RawConnection c(port());
  ASSERT_TRUE(
      c.Send("POST /v1/frequencies HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
             "Content-Length: 19\r\n\r\n{\"speed_rpm\": 1500}"
             "POST /v1/frequencies HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
             "Content-Length: 18\r\n\r\n{\"speed_rpm\": 750}"));
  const std::string first = c.ReadOneResponse(kWithin);
  const std::string second = c.ReadOneResponse(kWithin);
  ASSERT_EQ(RawStatus(first), 200) << first;
  ASSERT_EQ(RawStatus(second), 200) << second;
  // BPFO scales with speed (docs/MODEL.md §3): 2 × 115.954 Hz, then 115.954 Hz.
  EXPECT_NEAR(nlohmann::json::parse(RawBody(first))["bpfo_hz"].get<double>(), 231.909, 1e-3);
  EXPECT_NEAR(nlohmann::json::parse(RawBody(second))["bpfo_hz"].get<double>(), 115.954, 1e-3);
}

TEST_F(GateTest, AChunkedBodyIsFramedAndServed) {
  Start();
  RawConnection c(port());
  ASSERT_TRUE(
      c.Send("POST /v1/frequencies HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
             "Transfer-Encoding: chunked\r\n\r\n5\r\n{\"spe\r\ne\r\ned_rpm\": 1500}\r\n0\r\n\r\n"));
  const std::string answer = c.ReadOneResponse(kWithin);
  ASSERT_EQ(RawStatus(answer), 200) << answer;
  EXPECT_NEAR(nlohmann::json::parse(RawBody(answer))["bpfo_hz"].get<double>(), 231.909, 1e-3);
}

TEST_F(GateTest, ExpectContinueIsAnsweredOnceBeforeTheBody) {
  Start();
  RawConnection c(port());
  const std::string body = R"({"speed_rpm": 1500})";
  ASSERT_TRUE(
      c.Send("POST /v1/frequencies HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
             "Content-Type: application/json\r\nExpect: 100-continue\r\n"
             "Content-Length: " +
             std::to_string(body.size()) + "\r\n\r\n"));
  EXPECT_EQ(c.ReadOneResponse(kWithin), "HTTP/1.1 100 Continue\r\n\r\n");
  ASSERT_TRUE(c.Send(body));
  const std::string rest = c.ReadUntilClosed(kWithin);
  EXPECT_EQ(RawStatus(rest), 200) << rest.substr(0, 300);
  EXPECT_EQ(rest.find("100 Continue"), std::string::npos) << "a second 100 Continue";
}

TEST_F(GateTest, ABodyOverTheLimitAnnouncedWithExpectContinueIs413BeforeItIsSent) {
  Start();
  RawConnection c(port());
  ASSERT_TRUE(
      c.Send("POST /v1/frequencies HTTP/1.1\r\nHost: x\r\n"
             "Content-Type: application/json\r\nExpect: 100-continue\r\n"
             "Content-Length: " +
             std::to_string(api::Limits::kMaxBodyBytes + 1) + "\r\n\r\n"));
  const std::string answer = c.ReadUntilClosed(kWithin);
  EXPECT_EQ(RawStatus(answer), 413) << answer.substr(0, 300);
  EXPECT_NE(RawBody(answer).find("\"code\":\"payload_too_large\""), std::string::npos);
  EXPECT_EQ(ClosedFor("body_too_large"), 1);
}

TEST_F(GateTest, APostWithoutContentLengthIs400AtOnceNotAfterTheReadTimeout) {
  Start();
  const auto start = std::chrono::steady_clock::now();
  const std::string answer = testing::RawRequest(port(), "POST /v1/frequencies HTTP/1.1",
                                                 "Content-Type: application/json\r\n", "", kWithin);
  EXPECT_EQ(RawStatus(answer), 400) << answer;
  EXPECT_NE(answer.find("Content-Length"), std::string::npos) << answer;
  EXPECT_LT(std::chrono::steady_clock::now() - start, kReadTimeout / 2);
}

TEST_F(GateTest, AmbiguousFramingIsRefusedAndCounted) {
  Start();
  const std::string both =
      testing::RawRequest(port(), "POST /v1/frequencies HTTP/1.1",
                          "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n", "", kWithin);
  EXPECT_EQ(RawStatus(both), 400) << both;
  const std::string coding = testing::RawRequest(port(), "POST /v1/frequencies HTTP/1.1",
                                                 "Transfer-Encoding: gzip\r\n", "", kWithin);
  EXPECT_EQ(RawStatus(coding), 501) << coding;
  EXPECT_EQ(ClosedFor("bad_framing"), 2);
}

TEST_F(GateTest, StopClosesIdleConnectionsAtOnce) {
  Start();
  RawConnection idle(port(), "127.0.0.2");
  ASSERT_TRUE(idle.Send(kHealthz));
  ASSERT_EQ(RawStatus(idle.ReadOneResponse(kWithin)), 200);
  const auto start = std::chrono::steady_clock::now();
  Stop();  // drains: with httplib's loop this waited for the idle connection's keep-alive timeout
  EXPECT_LT(std::chrono::steady_clock::now() - start, kKeepAlive / 2);
  bool closed = false;
  idle.ReadUntilClosed(kWithin, &closed);
  EXPECT_TRUE(closed);
}

TEST(ConnectionLimits, TheOpenFileLimitIsRaisedToTheHardOneAndTheCapStaysBelowIt) {
  constexpr int kAsked = 1 << 20;
  constexpr uint64_t kReserved = 128;  // descriptors kept for everything but connections
  testing::TempDir dir;
  ServerOptions o;
  o.port = 0;
  o.data_dir = dir.path() / "data";
  o.log_requests = false;
  o.max_connections = kAsked;
  HttpServer server(o);
  rlimit now{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &now), 0);
  const HttpServer::ConnectionLimits limits = server.connection_limits();
  EXPECT_EQ(now.rlim_cur, now.rlim_max);
  EXPECT_EQ(limits.open_files, now.rlim_cur);
  EXPECT_LE(limits.open_files_before, limits.open_files);
  EXPECT_EQ(static_cast<uint64_t>(limits.max_connections),
            std::min<uint64_t>(kAsked, now.rlim_cur - kReserved));
  EXPECT_EQ(limits.max_connections_per_address, 64);
}

}  // namespace
}  // namespace srblab::server
