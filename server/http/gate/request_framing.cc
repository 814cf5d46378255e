// RequestFramer (request_framing.h): the head line by line, then the body by Content-Length or
// by chunks, each scanned once however the bytes arrive.
#include "request_framing.h"

#include <algorithm>
#include <cctype>
#include <string_view>

namespace srblab::server {
namespace {

// A chunk-size line is hex digits and optional extensions; httplib reads it into a small
// buffer. Longer ones are not a real client's.
constexpr std::size_t kMaxChunkLineBytes = 1024;
// 16 hex digits hold any uint64_t; more overflow.
constexpr std::size_t kMaxChunkSizeDigits = 16;

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool RequestFramer::TakeContinueRequest() {
  const bool requested = continue_requested_;
  continue_requested_ = false;
  return requested;
}

RequestFramer::Status RequestFramer::Refuse(int status, const char* code, std::string message) {
  error_ = {status, code, std::move(message)};
  return status_ = Status::kRefused;
}

RequestFramer::Status RequestFramer::Scan(std::string& input) {
  if (status_ != Status::kIncomplete) return status_;
  if (!head_complete()) {
    status_ = ScanHead(input);
    if (status_ != Status::kIncomplete || !head_complete()) return status_;
  }
  return status_ = ScanBody(input);
}

RequestFramer::Status RequestFramer::ScanHead(std::string& input) {
  while (true) {
    const std::size_t newline = input.find('\n', scan_);
    if (newline == std::string::npos) {
      if (input.size() > limits_.max_head_bytes) {
        return Refuse(431, "header_too_large",
                      "the request line and headers are over " +
                          std::to_string(limits_.max_head_bytes) + " bytes");
      }
      return Status::kIncomplete;
    }
    const std::size_t begin = scan_;
    scan_ = newline + 1;
    if (scan_ > limits_.max_head_bytes) {
      return Refuse(431, "header_too_large",
                    "the request line and headers are over " +
                        std::to_string(limits_.max_head_bytes) + " bytes");
    }
    if (!request_line_done_) {
      request_line_done_ = true;
      const std::string_view line(input.data() + begin, newline - begin);
      const std::size_t space = line.find(' ');
      method_ = std::string(line.substr(0, std::min<std::size_t>(space, 16)));
      if (space != std::string_view::npos) {
        const std::string_view rest = line.substr(space + 1);
        target_ = std::string(rest.substr(0, std::min<std::size_t>(rest.find(' '), 256)));
      }
      continue;
    }
    // httplib takes only lines that end in "\r\n"; others it skips.
    if (newline == begin || input[newline - 1] != '\r') continue;
    if (newline - begin == 1) {  // the blank line: end of the head
      head_bytes_ = scan_;
      if (has_length_ && has_transfer_encoding_) {
        return Refuse(400, "bad_request",
                      "a request must not have both Content-Length and Transfer-Encoding");
      }
      if (content_length_ > limits_.max_body_bytes) return Status::kBodyTooLarge;
      return Status::kIncomplete;
    }
    // HeaderLine may remove the line (an answered Expect), moving scan_ back to `begin`.
    if (const Status s = HeaderLine(input, begin, newline - 1); s != Status::kIncomplete) {
      return s;
    }
  }
}

// One header line [begin, end) without its "\r\n", split as httplib splits it.
RequestFramer::Status RequestFramer::HeaderLine(std::string& input, std::size_t begin,
                                                std::size_t end) {
  while (end > begin && IsBlank(input[end - 1])) --end;
  const std::string_view line(input.data() + begin, end - begin);
  const std::size_t colon = line.find(':');
  if (colon == std::string_view::npos) return Status::kIncomplete;
  const std::string_view name = line.substr(0, colon);
  std::string_view value = line.substr(colon + 1);
  while (!value.empty() && IsBlank(value.front())) value.remove_prefix(1);
  if (value.empty()) return Status::kIncomplete;  // httplib drops a header without a value
  const bool length = EqualsIgnoringCase(name, "Content-Length");
  const bool coding = EqualsIgnoringCase(name, "Transfer-Encoding");
  const bool expect = EqualsIgnoringCase(name, "Expect");
  if (!length && !coding && !expect) return Status::kIncomplete;
  if (value.find('%') != std::string_view::npos) {
    return Refuse(400, "bad_request", std::string(name) + " must not be percent-encoded");
  }
  if (length) {
    const bool digits = value.size() <= 19 && std::all_of(value.begin(), value.end(), [](char c) {
                          return c >= '0' && c <= '9';
                        });
    if (!digits) return Refuse(400, "bad_request", "Content-Length is not a number of bytes");
    const uint64_t n = std::stoull(std::string(value));
    if (has_length_ && n != content_length_) {
      return Refuse(400, "bad_request", "two different Content-Length headers");
    }
    has_length_ = true;
    content_length_ = n;
  } else if (coding) {
    if (has_transfer_encoding_) {
      return Refuse(400, "bad_request", "more than one Transfer-Encoding header");
    }
    has_transfer_encoding_ = true;
    if (!EqualsIgnoringCase(value, "chunked")) {
      return Refuse(501, "not_implemented",
                    "Transfer-Encoding '" + std::string(value.substr(0, 32)) +
                        "' is not supported; send chunked or a Content-Length");
    }
    chunked_ = true;
  } else {
    if (expect_seen_) return Refuse(400, "bad_request", "more than one Expect header");
    expect_seen_ = true;
    if (value == "100-continue") {  // httplib compares exactly, so do we
      continue_requested_ = true;
      const std::size_t line_end = scan_;
      input.erase(begin, line_end - begin);
      scan_ = begin;
    }
  }
  return Status::kIncomplete;
}

RequestFramer::Status RequestFramer::ScanBody(const std::string& input) {
  if (chunked_) return ScanChunks(input);
  const std::size_t have = input.size() - head_bytes_;
  body_seen_ = std::min<uint64_t>(have, content_length_);
  if (body_seen_ < content_length_) return Status::kIncomplete;
  request_bytes_ = head_bytes_ + static_cast<std::size_t>(content_length_);
  return Status::kComplete;
}

// The chunked body as httplib 0.11.4 reads it: a size line (hex digits, then anything up to the
// newline), that many bytes, "\r\n"; after the size 0 exactly one "\r\n" (no trailers).
RequestFramer::Status RequestFramer::ScanChunks(const std::string& input) {
  if (scan_ < head_bytes_) scan_ = head_bytes_;
  while (true) {
    if (chunk_state_ == ChunkState::kData) {
      const uint64_t available = input.size() - scan_;
      const uint64_t take = std::min(available, chunk_left_);
      scan_ += static_cast<std::size_t>(take);
      chunk_left_ -= take;
      if (chunk_left_ > 0) return Status::kIncomplete;
      chunk_state_ = ChunkState::kDataEnd;
      continue;
    }
    const std::size_t newline = input.find('\n', scan_);
    if (newline == std::string::npos) {
      if (input.size() - scan_ > kMaxChunkLineBytes) {
        return Refuse(400, "bad_request", "a chunk-size line is too long");
      }
      return Status::kIncomplete;
    }
    const std::string_view line(input.data() + scan_, newline + 1 - scan_);
    scan_ = newline + 1;
    if (chunk_state_ == ChunkState::kDataEnd || chunk_state_ == ChunkState::kLastLine) {
      if (line != "\r\n") {
        return Refuse(400, "bad_request",
                      chunk_state_ == ChunkState::kLastLine ? "chunked trailers are not supported"
                                                            : "a chunk is not followed by CRLF");
      }
      if (chunk_state_ == ChunkState::kLastLine) {
        request_bytes_ = scan_;
        return Status::kComplete;
      }
      chunk_state_ = ChunkState::kSizeLine;
      continue;
    }
    std::size_t digits = 0;
    uint64_t size = 0;
    while (digits < line.size() && HexValue(line[digits]) >= 0) {
      if (digits == kMaxChunkSizeDigits) return Refuse(400, "bad_request", "chunk too large");
      size = size * 16 + static_cast<uint64_t>(HexValue(line[digits]));
      ++digits;
    }
    if (digits == 0 || line.size() < 2 || line[line.size() - 2] != '\r') {
      return Refuse(400, "bad_request", "malformed chunk-size line");
    }
    if (size > limits_.max_body_bytes - body_seen_) return Status::kBodyTooLarge;
    body_seen_ += size;
    chunk_left_ = size;
    chunk_state_ = size == 0 ? ChunkState::kLastLine : ChunkState::kData;
  }
}

}  // namespace srblab::server
