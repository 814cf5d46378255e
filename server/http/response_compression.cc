#include "response_compression.h"

#include <brotli/encode.h>
#include <httplib.h>
#include <zlib.h>

#include <cctype>
#include <cstdint>
#include <stdexcept>

#include "srblab/jobs/stage_timing.h"

namespace srblab::server {
namespace {

// zlib's windowBits for a gzip wrapper (15 bits of window, +16 selects gzip over zlib).
constexpr int kGzipWindowBits = 15 + 16;
constexpr int kZlibMemLevel = 8;  // zlib's default

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

// Whether Accept-Encoding lists `coding` (or *) with a q above zero (RFC 9110 §12.5.3).
bool Accepts(std::string_view header, std::string_view coding) {
  bool star = false;
  while (!header.empty()) {
    const std::size_t comma = header.find(',');
    std::string_view item = header.substr(0, comma);
    header = comma == std::string_view::npos ? std::string_view() : header.substr(comma + 1);
    const std::size_t semi = item.find(';');
    const std::string_view name = Trim(item.substr(0, semi));
    bool refused = false;
    if (semi != std::string_view::npos) {
      std::string_view param = Trim(item.substr(semi + 1));
      if (param.size() > 2 && (param[0] == 'q' || param[0] == 'Q') && param[1] == '=') {
        refused = std::strtod(std::string(param.substr(2)).c_str(), nullptr) <= 0.0;
      }
    }
    if (EqualsIgnoringCase(name, coding)) return !refused;
    if (name == "*") star = !refused;
  }
  return star;
}

// The types httplib would have compressed: text, JSON, JavaScript, SVG and XML.
bool Compressible(std::string_view type) {
  type = type.substr(0, type.find(';'));
  return type.starts_with("text/") || type == "application/json" ||
         type == "application/javascript" || type == "image/svg+xml" || type == "application/xml" ||
         type == "application/xhtml+xml";
}

std::string Brotli(int quality, std::string_view body) {
  std::string out(BrotliEncoderMaxCompressedSize(body.size()), '\0');
  std::size_t size = out.size();
  if (!BrotliEncoderCompress(quality, BROTLI_DEFAULT_WINDOW, BROTLI_MODE_TEXT, body.size(),
                             reinterpret_cast<const uint8_t*>(body.data()), &size,
                             reinterpret_cast<uint8_t*>(out.data()))) {
    throw std::runtime_error("brotli: compression failed");
  }
  out.resize(size);
  return out;
}

std::string Gzip(int level, std::string_view body) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, kGzipWindowBits, kZlibMemLevel, Z_DEFAULT_STRATEGY) !=
      Z_OK) {
    throw std::runtime_error("gzip: deflateInit2 failed");
  }
  std::string out(deflateBound(&z, body.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(body.data()));
  z.avail_in = static_cast<uInt>(body.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (status != Z_STREAM_END) throw std::runtime_error("gzip: deflate failed");
  return out;
}

}  // namespace

CompressionChoice ChooseCompression(std::string_view accept_encoding, std::string_view content_type,
                                    std::size_t bytes) {
  if (bytes < kMinCompressedBodyBytes || bytes > kMaxCompressedBodyBytes ||
      !Compressible(content_type)) {
    return {};
  }
  if (Accepts(accept_encoding, "br")) return {ContentEncoding::kBrotli, kBrotliQuality};
  if (Accepts(accept_encoding, "gzip")) return {ContentEncoding::kGzip, kGzipLevel};
  return {};
}

std::string Compress(const CompressionChoice& choice, std::string_view body) {
  switch (choice.encoding) {
    case ContentEncoding::kBrotli:
      return Brotli(choice.level, body);
    case ContentEncoding::kGzip:
      return Gzip(choice.level, body);
    case ContentEncoding::kIdentity:
      break;
  }
  return std::string(body);
}

std::string TakeAcceptEncoding(const httplib::Request& req) {
  std::string value = req.get_header_value("Accept-Encoding");
  // httplib hands handlers a const view of the Request it owns for the whole exchange; without
  // the header its own compressor, which cannot be told a level, stays out.
  const_cast<httplib::Request&>(req).headers.erase("Accept-Encoding");
  return value;
}

void CompressResponse(const std::string& accept_encoding, httplib::Response& res) {
  if (res.body.empty() || res.has_header("Content-Encoding")) return;
  const std::string type = res.get_header_value("Content-Type");
  const CompressionChoice choice = ChooseCompression(accept_encoding, type, res.body.size());
  if (choice.encoding == ContentEncoding::kIdentity) {
    // Another client's Accept-Encoding would have had it compressed: caches must know.
    if (ChooseCompression("br", type, res.body.size()).encoding != ContentEncoding::kIdentity) {
      res.set_header("Vary", "Accept-Encoding");
    }
    return;
  }
  StageTimer timer(Stage::kEncode);
  res.body = Compress(choice, res.body);
  res.set_header("Content-Encoding", choice.encoding == ContentEncoding::kBrotli ? "br" : "gzip");
  res.set_header("Vary", "Accept-Encoding");
}

}  // namespace srblab::server
