// Compression of response bodies, chosen here rather than left to httplib: the Debian build of
// cpp-httplib compresses every text or JSON body at brotli's default quality (11), which took
// 95 s for a 16.9 MB result, and at zlib's default level (6). Fast levels lose little: on a
// force-profile result brotli quality 1 gives 37.5 % of the size against 36.5 % at quality 5 in
// a twentieth of the time (bench/README.md "Response compression").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace srblab::server {

enum class ContentEncoding { kIdentity, kBrotli, kGzip };

struct CompressionChoice {
  ContentEncoding encoding = ContentEncoding::kIdentity;
  int level = 0;  // brotli quality or zlib level
};

// Below this a body is sent as it is: the saving does not pay for the work and the header.
inline constexpr std::size_t kMinCompressedBodyBytes = 1024;
// Above this a body is sent as it is: even the fast levels would hold the HTTP thread for
// seconds (gzip level 1 is about 40 ms per MB on this machine).
inline constexpr std::size_t kMaxCompressedBodyBytes = 64u << 20;
inline constexpr int kBrotliQuality = 1;
inline constexpr int kGzipLevel = 1;

// The encoding for a body of `bytes` of `content_type`, from the client's Accept-Encoding
// (brotli preferred, a coding with q=0 refused; identity when neither is acceptable).
CompressionChoice ChooseCompression(std::string_view accept_encoding, std::string_view content_type,
                                    std::size_t bytes);

// `body` encoded as `choice` says (the body itself for identity). @throws std::runtime_error
// if the encoder fails.
std::string Compress(const CompressionChoice& choice, std::string_view body);

// Takes compression away from httplib for this request (it reads Accept-Encoding after the
// handler) and returns the header's value, for CompressResponse after the handler.
std::string TakeAcceptEncoding(const httplib::Request& req);

// Compresses res.body in place as ChooseCompression says, setting Content-Encoding and Vary.
void CompressResponse(const std::string& accept_encoding, httplib::Response& res);

}  // namespace srblab::server
