#include "response_compression.h"

#include <gtest/gtest.h>

#include <string>

#include "server_fixture.h"

namespace srblab::server {
namespace {

constexpr std::size_t kBig = 100000;  // well inside [kMinCompressedBodyBytes, kMax...]

TEST(ChooseCompression, PrefersBrotliAtItsFastQualityThenGzip) {
  const CompressionChoice br = ChooseCompression("gzip, deflate, br", "application/json", kBig);
  EXPECT_EQ(br.encoding, ContentEncoding::kBrotli);
  EXPECT_EQ(br.level, kBrotliQuality);
  const CompressionChoice gz = ChooseCompression("gzip", "text/csv; charset=utf-8", kBig);
  EXPECT_EQ(gz.encoding, ContentEncoding::kGzip);
  EXPECT_EQ(gz.level, kGzipLevel);
  EXPECT_EQ(ChooseCompression("*", "text/html", kBig).encoding, ContentEncoding::kBrotli);
}

TEST(ChooseCompression, RefusedCodingsSmallBodiesHugeBodiesAndBinaryTypesStayAsTheyAre) {
  EXPECT_EQ(ChooseCompression("br;q=0, gzip;q=0", "application/json", kBig).encoding,
            ContentEncoding::kIdentity);
  EXPECT_EQ(ChooseCompression("br;q=0, gzip", "application/json", kBig).encoding,
            ContentEncoding::kGzip);
  EXPECT_EQ(ChooseCompression("identity", "application/json", kBig).encoding,
            ContentEncoding::kIdentity);
  EXPECT_EQ(ChooseCompression("br", "application/json", kMinCompressedBodyBytes - 1).encoding,
            ContentEncoding::kIdentity);
  EXPECT_EQ(ChooseCompression("br", "application/json", kMaxCompressedBodyBytes + 1).encoding,
            ContentEncoding::kIdentity);
  EXPECT_EQ(ChooseCompression("br", "image/png", kBig).encoding, ContentEncoding::kIdentity);
}

class ResponseCompressionTest : public testing::ServerFixture {};

// The client (httplib, built with brotli and zlib) decodes the body: what arrives must be the
// bytes an identity response carries.
TEST_F(ResponseCompressionTest, EveryEncodingDecodesToTheIdentityBody) {
  const std::string body = R"({"duration_s": 0.1, "include": ["all"]})";
  const httplib::Headers identity = {{"Accept-Encoding", "identity"}};
  auto plain = client().Post("/v1/force-profile", identity, body, "application/json");
  ASSERT_TRUE(plain);
  ASSERT_EQ(plain->status, 200);
  EXPECT_FALSE(plain->has_header("Content-Encoding"));
  for (const char* coding : {"br", "gzip"}) {
    httplib::Client c("127.0.0.1", port());
    auto r = c.Post("/v1/force-profile", {{"Accept-Encoding", coding}}, body, "application/json");
    ASSERT_TRUE(r) << coding;
    EXPECT_EQ(r->get_header_value("Content-Encoding"), coding);
    EXPECT_EQ(r->body, plain->body) << coding;
    const std::string csv_url = Json(plain)["data"]["force"];
    auto csv = c.Get(csv_url.c_str(), {{"Accept-Encoding", coding}});
    ASSERT_TRUE(csv);
    EXPECT_EQ(csv->get_header_value("Content-Encoding"), coding);
    EXPECT_EQ(csv->body, client().Get(csv_url.c_str(), identity)->body) << coding;
  }
}

}  // namespace
}  // namespace srblab::server
