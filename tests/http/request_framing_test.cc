// RequestFramer (server/request_framing.h): where a request ends, however its bytes arrive, and
// the refusals. The reference for "where it ends" is cpp-httplib itself, a second reader: each
// framed request is served by httplib's own process_request on a GateStream holding exactly the
// framed bytes, and httplib must consume all of them, no more, and see the expected body.
#include "gate/request_framing.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <random>
#include <string>
#include <vector>

#include "gate/gate_stream.h"

namespace srblab::server {
namespace {

// The framing follows httplib 0.11.4's reader (request_framing.h), and the gate relies on its
// private and protected members (gate/gated_http_server.h): another version must be checked
// against these tests before it is used.
TEST(RequestFraming, IsPinnedToTheHttplibVersionItWasCheckedAgainst) {
  EXPECT_STREQ(CPPHTTPLIB_VERSION, "0.11.4");
}

using Status = RequestFramer::Status;

constexpr FramingLimits kLimits{.max_head_bytes = 1024, .max_body_bytes = 64};
const std::string kNext = "GET /next HTTP/1.1\r\nHost: x\r\n\r\n";  // a pipelined request after

// Frames `bytes` fed all at once; the framer may edit them (an answered Expect line).
struct Framed {
  Status status;
  std::size_t request_bytes;
  std::string input;
  RequestFramer framer;
};

Framed FrameAtOnce(std::string bytes, FramingLimits limits = kLimits) {
  RequestFramer framer(limits);
  const Status status = framer.Scan(bytes);
  return {status, framer.request_bytes(), bytes, framer};
}

// The same bytes fed one at a time, as a trickling client sends them.
Framed FrameByteByByte(const std::string& bytes, FramingLimits limits = kLimits) {
  RequestFramer framer(limits);
  std::string input;
  Status status = Status::kIncomplete;
  for (char c : bytes) {
    input.push_back(c);
    status = framer.Scan(input);
    if (status != Status::kIncomplete) break;
  }
  return {status, framer.request_bytes(), input, framer};
}

// httplib::Server's own request reader, on the framed bytes only.
class HttplibReader : public httplib::Server {
 public:
  HttplibReader() {
    const auto record = [this](const httplib::Request& req, httplib::Response& res) {
      body = req.body;
      res.set_content("ok", "text/plain");
    };
    Get(".*", record);
    Post(".*", record);
  }

  // Serves the request; returns the status line's code and sets *consumed.
  int Read(const std::string& input, std::size_t request_bytes, std::size_t* consumed) {
    int pair[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM, 0, pair) != 0) return -1;
    GateStream stream(pair[0], input, request_bytes, std::chrono::seconds(1), 1 << 20);
    bool closed = false;
    process_request(stream, false, closed, nullptr);
    *consumed = stream.consumed();
    char buf[4096];
    const ssize_t n = ::recv(pair[1], buf, sizeof buf, MSG_DONTWAIT);
    ::close(pair[0]);
    ::close(pair[1]);
    const std::string response(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    return response.size() > 12 ? std::stoi(response.substr(9, 3)) : 0;
  }

  std::string body;
};

struct AgreementCase {
  const char* name;
  std::string request;  // one whole request (kNext follows it on the wire)
  std::string body;     // what httplib must see as the body
  int status;
};

class FramingAgreesWithHttplib : public ::testing::TestWithParam<AgreementCase> {};

TEST_P(FramingAgreesWithHttplib, HttplibConsumesExactlyTheFramedBytes) {
  const AgreementCase& c = GetParam();
  for (const bool trickled : {false, true}) {
    SCOPED_TRACE(trickled ? "byte by byte" : "at once");
    Framed f = trickled ? FrameByteByByte(c.request + kNext) : FrameAtOnce(c.request + kNext);
    ASSERT_EQ(f.status, Status::kComplete);
    HttplibReader reader;
    std::size_t consumed = 0;
    EXPECT_EQ(reader.Read(f.input, f.request_bytes, &consumed), c.status);
    EXPECT_EQ(consumed, f.request_bytes) << "httplib read a different length than framed";
    // Fed byte by byte, the framer is done at the request's last byte; fed at once, the
    // pipelined request after it is left intact.
    EXPECT_EQ(f.input.substr(f.request_bytes), trickled ? "" : kNext);
    if (c.status == 200) {
      EXPECT_EQ(reader.body, c.body);
    }
  }
}

const std::string kPost = "POST /v1/x HTTP/1.1\r\nHost: x\r\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, FramingAgreesWithHttplib,
    ::testing::Values(
        AgreementCase{"ContentLength", kPost + "Content-Length: 5\r\n\r\nhello", "hello", 200},
        AgreementCase{"LeadingZerosInContentLength", kPost + "Content-Length: 0005\r\n\r\nhello",
                      "hello", 200},
        AgreementCase{"ZeroContentLength", kPost + "Content-Length: 0\r\n\r\n", "", 200},
        AgreementCase{"Chunked",
                      kPost + "Transfer-Encoding: chunked\r\n\r\n5\r\nhello\r\n6;ext=1\r\n "
                              "world\r\n0\r\n\r\n",
                      "hello world", 200},
        AgreementCase{"ChunkedUpperCaseHex",
                      kPost + "Transfer-Encoding: CHUNKED\r\n\r\nA\r\n0123456789\r\n0\r\n\r\n",
                      "0123456789", 200},
        // The gate answers 100 Continue itself and removes the line: httplib must not send a
        // second one (the status is that of the first line httplib writes).
        AgreementCase{"ExpectContinue",
                      kPost + "Expect: 100-continue\r\nContent-Length: 3\r\n\r\nabc", "abc", 200},
        // httplib takes the name up to ':' untrimmed, so this is no Content-Length to it: a POST
        // without one is a 400 at once (nothing more is read), and so it is framed.
        AgreementCase{"SpaceBeforeTheColonIsNotContentLength", kPost + "Content-Length : 5\r\n\r\n",
                      "", 400},
        // httplib skips a header line that ends in a bare LF.
        AgreementCase{"BareLfHeaderLineIsSkipped",
                      "GET /v1/x HTTP/1.1\r\nHost: x\r\nContent-Length: 5\n\r\n", "", 200},
        AgreementCase{"EmptyContentLengthIsDropped",
                      "GET /v1/x HTTP/1.1\r\nHost: x\r\nContent-Length:\r\n\r\n", "", 200},
        AgreementCase{"NoBody", "GET /v1/x HTTP/1.1\r\nHost: x\r\n\r\n", "", 200}),
    [](const ::testing::TestParamInfo<AgreementCase>& info) { return info.param.name; });

// Requests built at random from the pieces a client may send (framing headers in any order and
// case, Expect, chunks of random sizes), cut into random pieces: the frame never depends on how
// the bytes arrive, and httplib consumes exactly every frame.
TEST(RequestFramer, RandomRequestsInRandomPiecesFrameAlikeAndAsHttplibReadsThem) {
  constexpr int kRequests = 300;
  std::mt19937 random(20261215);  // fixed: a failure is reproducible
  const auto pick = [&random](int n) { return static_cast<int>(random() % n); };
  for (int i = 0; i < kRequests; ++i) {
    std::string body;
    std::string head = kPost + "X-Pad: " + std::string(pick(40), 'p') + "\r\n";
    std::string encoded;
    const bool chunked = pick(2) == 0;
    const int length = pick(60);
    for (int b = 0; b < length; ++b) body.push_back(static_cast<char>('a' + pick(26)));
    if (pick(3) == 0) head += "Expect: 100-continue\r\n";
    if (chunked) {
      head += std::string(pick(2) ? "transfer-encoding" : "Transfer-Encoding") + ": chunked\r\n";
      for (std::size_t at = 0; at < body.size();) {
        const std::size_t n = std::min<std::size_t>(body.size() - at, 1 + pick(20));
        char size[16];
        std::snprintf(size, sizeof size, pick(2) ? "%zx" : "%zX", n);
        encoded += std::string(size) + "\r\n" + body.substr(at, n) + "\r\n";
        at += n;
      }
      encoded += "0\r\n\r\n";
    } else {
      head += std::string(pick(2) ? "content-length" : "Content-Length") + ": " +
              std::to_string(body.size()) + "\r\n";
      encoded = body;
    }
    const std::string wire = head + "\r\n" + encoded + kNext;
    SCOPED_TRACE(wire);
    Framed whole = FrameAtOnce(wire);
    ASSERT_EQ(whole.status, Status::kComplete);
    // The same bytes in random pieces.
    RequestFramer framer(kLimits);
    std::string input;
    Status status = Status::kIncomplete;
    for (std::size_t at = 0; at < wire.size() && status == Status::kIncomplete;) {
      const std::size_t n = std::min<std::size_t>(wire.size() - at, 1 + pick(30));
      input += wire.substr(at, n);
      at += n;
      status = framer.Scan(input);
    }
    ASSERT_EQ(status, Status::kComplete);
    EXPECT_EQ(framer.request_bytes(), whole.request_bytes);
    EXPECT_EQ(input.substr(0, framer.request_bytes()), whole.input.substr(0, whole.request_bytes));
    HttplibReader reader;
    std::size_t consumed = 0;
    EXPECT_EQ(reader.Read(whole.input, whole.request_bytes, &consumed), 200);
    EXPECT_EQ(consumed, whole.request_bytes);
    EXPECT_EQ(reader.body, body);
    EXPECT_EQ(whole.input.substr(whole.request_bytes), kNext);
  }
}

TEST(RequestFramer, AnExpectContinueLineIsRemovedAndAskedForOnce) {
  Framed f = FrameAtOnce(kPost + "Expect: 100-continue\r\nContent-Length: 3\r\n\r\n");
  EXPECT_EQ(f.status, Status::kIncomplete);
  EXPECT_TRUE(f.framer.head_complete());
  EXPECT_EQ(f.input.find("Expect"), std::string::npos);
  EXPECT_TRUE(f.framer.TakeContinueRequest());
  EXPECT_FALSE(f.framer.TakeContinueRequest());
}

TEST(RequestFramer, TheHeadIsCompleteBeforeTheBodyAndCountsTheBody) {
  RequestFramer framer(kLimits);
  std::string input = kPost + "Content-Length: 10\r\n\r\n0123";
  EXPECT_EQ(framer.Scan(input), Status::kIncomplete);
  EXPECT_EQ(framer.head_bytes(), input.size() - 4);
  EXPECT_EQ(framer.content_length(), 10u);
  EXPECT_EQ(framer.body_bytes_seen(), 4u);
  input += "456789";
  EXPECT_EQ(framer.Scan(input), Status::kComplete);
  EXPECT_EQ(framer.request_bytes(), input.size());
}

TEST(RequestFramer, MethodAndTargetAreKeptForTheLog) {
  Framed f = FrameAtOnce("DELETE /v1/runs/abc HTTP/1.1\r\n");
  EXPECT_EQ(f.framer.method(), "DELETE");
  EXPECT_EQ(f.framer.target(), "/v1/runs/abc");
}

struct RefusalCase {
  const char* name;
  std::string request;
  int status;
};

class FramingRefuses : public ::testing::TestWithParam<RefusalCase> {};

TEST_P(FramingRefuses, WithItsStatusAtOnceAndByteByByte) {
  const RefusalCase& c = GetParam();
  for (const bool trickled : {false, true}) {
    SCOPED_TRACE(trickled ? "byte by byte" : "at once");
    Framed f = trickled ? FrameByteByByte(c.request) : FrameAtOnce(c.request);
    ASSERT_EQ(f.status, Status::kRefused);
    EXPECT_EQ(f.framer.error().status, c.status) << f.framer.error().message;
    EXPECT_FALSE(f.framer.error().message.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, FramingRefuses,
    ::testing::Values(
        RefusalCase{"LengthAndChunked",
                    kPost + "Content-Length: 3\r\nTransfer-Encoding: chunked\r\n\r\n", 400},
        RefusalCase{"TwoDifferentLengths", kPost + "Content-Length: 3\r\nContent-Length: 4\r\n\r\n",
                    400},
        RefusalCase{"LengthNotANumber", kPost + "Content-Length: 3x\r\n\r\n", 400},
        RefusalCase{"NegativeLength", kPost + "Content-Length: -1\r\n\r\n", 400},
        RefusalCase{"PercentEncodedLength", kPost + "Content-Length: %35\r\n\r\n", 400},
        RefusalCase{"GzipCoding", kPost + "Transfer-Encoding: gzip\r\n\r\n", 501},
        RefusalCase{"ChunkedAfterGzip", kPost + "Transfer-Encoding: gzip, chunked\r\n\r\n", 501},
        RefusalCase{"TwoCodings",
                    kPost + "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n",
                    400},
        RefusalCase{"TwoExpects", kPost + "Expect: 100-continue\r\nExpect: 100-continue\r\n\r\n",
                    400},
        RefusalCase{"ChunkSizeNotHex", kPost + "Transfer-Encoding: chunked\r\n\r\nzz\r\n", 400},
        RefusalCase{"ChunkWithoutCrlf",
                    kPost + "Transfer-Encoding: chunked\r\n\r\n3\r\nabcX\r\n0\r\n\r\n", 400},
        RefusalCase{"Trailers",
                    kPost + "Transfer-Encoding: chunked\r\n\r\n1\r\na\r\n0\r\nX-T: 1\r\n\r\n", 400},
        RefusalCase{"HeadOverTheLimit", kPost + "X-Big: " + std::string(2000, 'a') + "\r\n\r\n",
                    431},
        RefusalCase{"NoEndOfHeadWithinTheLimit", std::string(2000, 'a'), 431}),
    [](const ::testing::TestParamInfo<RefusalCase>& info) { return info.param.name; });

TEST(RequestFramer, ABodyOverTheLimitIsReportedOnceTheHeadIsWhole) {
  Framed length = FrameAtOnce(kPost + "Content-Length: 65\r\n\r\n");
  EXPECT_EQ(length.status, Status::kBodyTooLarge);
  EXPECT_EQ(length.framer.content_length(), 65u);
  Framed at_limit = FrameAtOnce(kPost + "Content-Length: 64\r\n\r\n");
  EXPECT_EQ(at_limit.status, Status::kIncomplete);
  // Chunks: the first chunk that would pass the limit (40 + 25 > 64).
  Framed chunks = FrameByteByByte(kPost + "Transfer-Encoding: chunked\r\n\r\n28\r\n" +
                                  std::string(40, 'a') + "\r\n19\r\n");
  EXPECT_EQ(chunks.status, Status::kBodyTooLarge);
  EXPECT_EQ(chunks.framer.body_bytes_seen(), 40u);
}

}  // namespace
}  // namespace srblab::server
