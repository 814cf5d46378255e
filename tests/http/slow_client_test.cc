// Slow clients, with short timeouts: a connection that sends nothing is closed after
// the keep-alive timeout; one that stops in the middle of its headers or body gets 408 after the
// read timeout and is closed; while they hang, other clients are answered at once. (With
// httplib's own connection loop these stalls were a 400 after the read timeout, each holding an
// HTTP thread meanwhile; the connection gate answers 408 Request Timeout, the status that says
// what happened, and holds them at no thread's cost: docs/RELIABILITY.md. The deadlines for a
// whole head or body are connection_gate_test.cc's.)
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "raw_http.h"
#include "server_fixture.h"

namespace srblab::server {
namespace {

using namespace std::chrono_literals;
using testing::RawConnection;
using testing::RawStatus;

constexpr auto kReadTimeout = 3s;       // far above a normal request's latency on a loaded machine
constexpr auto kKeepAliveTimeout = 1s;  // httplib takes whole seconds
// Bounded waits, far above the timeout so a loaded sanitizer build does not flake.
constexpr auto kCloseWithin = 60s;

class SlowClientTest : public testing::ServerFixture {
 protected:
  void SetUp() override {
    options().read_timeout = kReadTimeout;
    options().write_timeout = kReadTimeout;
    options().keep_alive_timeout = kKeepAliveTimeout;
    Start();
  }

  // A normal request on another connection while the slow one hangs.
  void ExpectOthersAreServed() {
    const auto start = std::chrono::steady_clock::now();
    auto r = PostJson("/v1/frequencies", R"({"speed_rpm": 750})");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_NEAR(Json(r)["bpfo_hz"].get<double>(), 115.954, 1e-3);
    EXPECT_LT(std::chrono::steady_clock::now() - start, kReadTimeout)
        << "a normal request waited for the slow connection";
  }

  // Waits for the server to close `slow`; returns how long it took from `since`.
  static std::chrono::milliseconds WaitClosed(RawConnection& slow,
                                              std::chrono::steady_clock::time_point since,
                                              std::string* received) {
    bool closed = false;
    *received = slow.ReadUntilClosed(kCloseWithin, &closed);
    EXPECT_TRUE(closed) << "the server kept a stalled connection open";
    return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                 since);
  }
};

TEST_F(SlowClientTest, SilentConnectionIsClosedAfterTheKeepAliveTimeout) {
  RawConnection slow(port());
  ASSERT_TRUE(slow.connected());
  const auto opened = std::chrono::steady_clock::now();
  ExpectOthersAreServed();
  std::string received;
  const auto took = WaitClosed(slow, opened, &received);
  EXPECT_GE(took, kKeepAliveTimeout / 2);
  EXPECT_TRUE(received.empty()) << received.substr(0, 200);
}

TEST_F(SlowClientTest, HeadersSentByteByByteDoNotBlockOthersAndGet408WhenTheyStop) {
  RawConnection slow(port());
  ASSERT_TRUE(slow.connected());
  const std::string partial = "POST /v1/frequencies HTTP/1.1\r\nHost: 127.0.0.1\r\nCont";
  for (std::size_t i = 0; i < partial.size(); ++i) {  // ~1 s in all, each gap under the timeout
    ASSERT_TRUE(slow.Send(partial.substr(i, 1)));
    if (i % 8 == 0) ExpectOthersAreServed();
    std::this_thread::sleep_for(20ms);
  }
  const auto stalled = std::chrono::steady_clock::now();
  std::string received;
  const auto took = WaitClosed(slow, stalled, &received);
  EXPECT_GE(took, kReadTimeout / 2);
  EXPECT_EQ(RawStatus(received), 408) << received.substr(0, 200);
  ExpectOthersAreServed();
}

TEST_F(SlowClientTest, BodyThatStopsShortOfContentLengthGets408AndIsClosed) {
  RawConnection slow(port());
  ASSERT_TRUE(slow.connected());
  ASSERT_TRUE(
      slow.Send("POST /v1/frequencies HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                "Content-Type: application/json\r\nContent-Length: 100\r\n\r\n{\"speed"));
  const auto stalled = std::chrono::steady_clock::now();
  ExpectOthersAreServed();
  std::string received;
  const auto took = WaitClosed(slow, stalled, &received);
  EXPECT_GE(took, kReadTimeout / 2);
  EXPECT_EQ(RawStatus(received), 408) << received.substr(0, 200);
}

TEST_F(SlowClientTest, ManySilentConnectionsAtOnceStillLeaveRoomForOthers) {
  // With httplib's own loop each held an HTTP thread until the keep-alive timeout (7 silent ones
  // delayed an 8th client on 8 threads); in the gate they hold none, so more silent connections
  // than HTTP threads still leave the others served at once.
  constexpr int kSilent = 16;
  std::vector<std::unique_ptr<RawConnection>> silent;
  for (int i = 0; i < kSilent; ++i) {
    silent.push_back(std::make_unique<RawConnection>(port()));
    ASSERT_TRUE(silent.back()->connected());
  }
  const auto opened = std::chrono::steady_clock::now();
  {
    SCOPED_TRACE("while silent");
    ExpectOthersAreServed();
  }
  for (auto& c : silent) {
    std::string received;
    WaitClosed(*c, opened, &received);
  }
  ExpectOthersAreServed();
}

}  // namespace
}  // namespace srblab::server
