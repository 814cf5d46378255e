// Where the next HTTP/1.1 request on a connection ends, found incrementally as its bytes arrive,
// so that the connection gate (connection_gate.h) hands a worker one whole request and never a
// part of one.
//
// The framing follows how cpp-httplib 0.11.4 reads a request, so that what is framed here is
// exactly what httplib then consumes: the head ends at the first line that is exactly "\r\n"
// after the request line (a header line ending in a bare "\n" is skipped, as httplib skips it);
// a header's name is everything before its ':' (no trimming) and its value has leading blanks
// and trailing spaces or tabs removed; the body is Content-Length bytes, or chunks when
// Transfer-Encoding is "chunked" (no trailers: httplib refuses them), or nothing. Where httplib
// would be lenient in a way that lets the two disagree (a Content-Length that is not a number, a
// percent sign, which httplib would decode, both Content-Length and Transfer-Encoding, another
// transfer coding, junk after a chunk), the framer refuses the request instead: stricter is safe,
// and these are the request-smuggling cases RFC 9112 §6.3 tells a server to reject.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace srblab::server {

struct FramingLimits {
  std::size_t max_head_bytes;  // request line and headers, "\r\n\r\n" included
  uint64_t max_body_bytes;     // over it: kBodyTooLarge (the caller answers 413)
};

// A refusal of the framer: the HTTP status and the one error format's code and message.
struct FramingError {
  int status = 0;
  std::string code;
  std::string message;
};

class RequestFramer {
 public:
  enum class Status {
    kIncomplete,    // more bytes needed
    kComplete,      // request_bytes() bytes from the start make one whole request
    kBodyTooLarge,  // head complete; its Content-Length is over the limit
    kRefused,       // error() says why
  };

  explicit RequestFramer(FramingLimits limits) : limits_(limits) {}

  // Scans what was added to `input` since the last call; `input` holds the request from its
  // first byte and only grows in between, except that the framer itself removes an
  // "Expect: 100-continue" line from the head (the gate answers it, and httplib must not answer
  // it a second time). Once the status is not kIncomplete it stays the same.
  Status Scan(std::string& input);

  bool head_complete() const { return head_bytes_ > 0; }
  std::size_t head_bytes() const { return head_bytes_; }
  // Valid when kComplete: head plus body framing.
  std::size_t request_bytes() const { return request_bytes_; }
  // The announced body size (Content-Length), 0 for none or chunked; valid once the head is.
  uint64_t content_length() const { return content_length_; }
  bool chunked() const { return chunked_; }
  // Body bytes received so far (chunk payloads only, for chunked).
  uint64_t body_bytes_seen() const { return body_seen_; }
  // True once, when the head asked for "100 Continue" (the line is already removed).
  bool TakeContinueRequest();
  const FramingError& error() const { return error_; }
  // The request line's method and target, for log lines ("" until the line is complete).
  const std::string& method() const { return method_; }
  const std::string& target() const { return target_; }

 private:
  Status ScanHead(std::string& input);
  Status ScanBody(const std::string& input);
  Status ScanChunks(const std::string& input);
  Status HeaderLine(std::string& input, std::size_t begin, std::size_t end);
  Status Refuse(int status, const char* code, std::string message);

  enum class ChunkState { kSizeLine, kData, kDataEnd, kLastLine };

  FramingLimits limits_;
  Status status_ = Status::kIncomplete;
  std::size_t scan_ = 0;  // next unscanned byte (the start of a line in the head)
  bool request_line_done_ = false;
  std::size_t head_bytes_ = 0;
  std::size_t request_bytes_ = 0;
  bool has_length_ = false;
  uint64_t content_length_ = 0;
  bool chunked_ = false;
  bool has_transfer_encoding_ = false;
  bool expect_seen_ = false;
  bool continue_requested_ = false;
  ChunkState chunk_state_ = ChunkState::kSizeLine;
  uint64_t chunk_left_ = 0;
  uint64_t body_seen_ = 0;
  FramingError error_;
  std::string method_, target_;
};

}  // namespace srblab::server
