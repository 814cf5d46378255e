// POST /v1/diagnose through a live server: recorder files (WAV, FLAC, written by independent tools
// into tests/testdata/audio/) with the other fields as query parameters, their refusals, and a
// stored run's signal as the source, with the store's 404/409/410. The measured records through
// every media type are tests/http/measured_records_test.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "server_fixture.h"

namespace srblab::server {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using testing::IsPng;

std::string AudioFile(const std::string& name) {
  std::ifstream in(std::string(SRBLAB_TESTDATA_DIR) + "/audio/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// tests/testdata/audio/make_audio.py's 24-bit sequence.
int64_t Pcm24(int64_t i) { return (i * 104729 + 17) % (int64_t{1} << 24) - (int64_t{1} << 23); }
constexpr int kAudioFrames = 2400;

// The SKF 6205 by its kinematic dimensions as query parameters (tests/testdata/measured/README.md).
const char* const kSkf6205Query =
    "speed_rpm=1796&bearing.name=SKF6205&bearing.rows=1&bearing.rollers_per_row=9"
    "&bearing.roller_diameter_mm=7.94&bearing.pitch_diameter_mm=39.04&bearing.contact_angle_deg=0";

class DiagnoseServerTest : public testing::ServerFixture {
 protected:
  httplib::Result Post(const std::string& path, const std::string& body, const char* type,
                       const httplib::Headers& headers = {}) {
    return client().Post(path.c_str(), headers, body, type);
  }
  json Error(const httplib::Result& r) { return Json(r)["error"]; }
};

TEST_F(DiagnoseServerTest, WavAndFlacBodiesTakeTheHeaderRateAndTheQueryFields) {
  for (const auto& [file, type] :
       {std::pair{"pcm16_mono.wav", "audio/wav"}, std::pair{"pcm16_mono.wav", "audio/x-wav"},
        std::pair{"pcm16_mono.flac", "audio/flac"}}) {
    auto r = Post(std::string("/v1/diagnose?") + kSkf6205Query, AudioFile(file), type);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << type << ": " << r->body.substr(0, 300);
    const json j = Json(r);
    EXPECT_EQ(j["samples"], kAudioFrames) << type;
    EXPECT_EQ(j["sample_rate_hz"], 12000) << type;
    EXPECT_EQ(j["signal_unit"], "FS") << type;
    EXPECT_EQ(j["bearing"], "SKF6205") << type;
    // BPFO = (N/2)(1 − d/D cos φ) f_R with the query's dimensions.
    EXPECT_NEAR(j["frequencies"]["bpfo_hz"].get<double>(), 4.5 * (1 - 7.94 / 39.04) * 1796 / 60,
                1e-9);
    EXPECT_TRUE(j["diagnosis"].contains("verdict")) << type;
  }
}

TEST_F(DiagnoseServerTest, TheChannelQueryPicksOneChannel) {
  double mean = 0;  // of channel 1, −s − 1 over 2^23
  for (int i = 0; i < kAudioFrames; ++i) mean += (-Pcm24(i) - 1) / 8388608.0;
  mean /= kAudioFrames;
  auto r = Post("/v1/diagnose?channel=1", AudioFile("pcm24_stereo.flac"), "audio/flac");
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 300);
  EXPECT_NEAR(Json(r)["statistics"]["mean"].get<double>(), mean, 1e-12);
  auto out = Post("/v1/diagnose?channel=2", AudioFile("pcm24_stereo.wav"), "audio/wav");
  EXPECT_EQ(out->status, 400);
  EXPECT_EQ(Error(out)["field"], "channel");
}

TEST_F(DiagnoseServerTest, BadRecorderFilesGetA4xxNamingWhatIsWrong) {
  struct Case {
    const char* file;
    const char* type;
    int status;
    const char* code;
  };
  const Case cases[] = {
      {"truncated.wav", "audio/wav", 400, "bad_audio"},
      {"truncated.flac", "audio/flac", 400, "bad_audio"},
      {"header_only.wav", "audio/wav", 400, "bad_audio"},
      {"zero_frames.wav", "audio/wav", 400, "bad_audio"},
      {"mislabelled_flac.wav", "audio/wav", 400, "media_type_mismatch"},
      {"pcm16_mono.wav", "audio/flac", 400, "media_type_mismatch"},
      {"pcm16_mono.wav", "text/csv", 400, "media_type_mismatch"},
      {"pcm16_mono.wav", "application/octet-stream", 415, "unsupported_media_type"},
      {"ulaw_mono.wav", "audio/wav", 415, "unsupported_encoding"},
  };
  for (const Case& c : cases) {
    auto r = Post("/v1/diagnose", AudioFile(c.file), c.type);
    ASSERT_TRUE(r) << c.file;
    EXPECT_EQ(r->status, c.status) << c.file << " as " << c.type << ": " << r->body;
    EXPECT_EQ(Error(r)["code"], c.code) << c.file << " as " << c.type;
  }
  auto octet = Post("/v1/diagnose", AudioFile("pcm16_mono.wav"), "application/octet-stream");
  EXPECT_THAT(Error(octet)["message"].get<std::string>(), HasSubstr("audio/wav"));
  // A route that takes no signal refuses audio like any other type it does not take.
  EXPECT_EQ(Post("/v1/force-profile", AudioFile("pcm16_mono.wav"), "audio/wav")->status, 415);
  auto rate = Post("/v1/diagnose?sample_rate_hz=20000", AudioFile("pcm16_mono.wav"), "audio/wav");
  EXPECT_EQ(rate->status, 400);
  EXPECT_EQ(Error(rate)["field"], "sample_rate_hz");
  auto dotted = Post("/v1/diagnose?bearing=22216-EK&bearing.rows=1", AudioFile("pcm16_mono.wav"),
                     "audio/wav");
  EXPECT_EQ(dotted->status, 400);
  EXPECT_EQ(Error(dotted)["code"], "conflicting_fields");
}

TEST_F(DiagnoseServerTest, AStoredForceProfileIsDiagnosedByItsRunId) {
  auto profile = PostJson("/v1/force-profile", R"({"defects": [{"race": "outer", "semi_axis_a_mm":
      10, "semi_axis_b_mm": 5, "depth_mm": 0.05}], "include": []})");
  ASSERT_EQ(profile->status, 200);
  const std::string id = Json(profile)["run_id"];
  const std::string body = json{{"source", {{"run_id", id}}}, {"include", json::array()}}.dump();
  auto r = PostJson("/v1/diagnose", body);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 300);
  const json j = Json(r);
  EXPECT_EQ(j["diagnosis"]["verdict"], "outer_race") << j["diagnosis"]["summary"];
  EXPECT_EQ(j["source"]["channel"], "force.y");
  EXPECT_NEAR(j["diagnosis"]["faults"][0]["found_hz"].get<double>(), 115.95, 1.0);  // one bin
  const std::string diagnosis_id = j["run_id"];
  for (const char* plot : {"envelope_spectrum", "kurtogram", "spectrum", "signal"}) {
    auto png = client().Get("/v1/runs/" + diagnosis_id + "/plots/" + plot + ".png");
    ASSERT_TRUE(png);
    EXPECT_EQ(png->status, 200) << plot;
    EXPECT_TRUE(IsPng(png->body)) << plot;
  }
  auto direct = PostJson("/v1/diagnose", body, {{"Accept", "image/png"}});
  EXPECT_EQ(direct->status, 200);
  EXPECT_TRUE(IsPng(direct->body));
  // The same source is the same request: the same run.
  EXPECT_EQ(Json(PostJson("/v1/diagnose", body))["run_id"], diagnosis_id);
}

TEST_F(DiagnoseServerTest, AMissingOrUnfinishedSourceRunIsTheStoresAnswer) {
  auto unknown = PostJson("/v1/diagnose", R"({"source": {"run_id": "0123456789abcdef01234567"}})");
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(Error(unknown)["field"], "source.run_id");
  // A transient job of 3 s of simulated time takes seconds: queued or running when asked.
  auto job = PostJson("/v1/transient", R"({"duration_s": 3})");
  ASSERT_EQ(job->status, 202);
  const std::string id = Json(job)["id"];
  auto running = PostJson("/v1/diagnose", json{{"source", {{"run_id", id}}}}.dump());
  EXPECT_EQ(running->status, 409);
  EXPECT_EQ(Error(running)["code"], "run_not_done");
  EXPECT_EQ(Error(running)["field"], "source.run_id");
  client().Delete("/v1/runs/" + id);
}

class DiagnoseEvictedSourceTest : public testing::ServerFixture {
 protected:
  void SetUp() override {
    options().max_runs = 1;
    Start();
  }
};

TEST_F(DiagnoseEvictedSourceTest, AnEvictedSourceRunIsGone) {
  auto first = PostJson("/v1/force-profile", R"({"duration_s": 0.1, "include": []})");
  ASSERT_EQ(first->status, 200);
  const std::string id = Json(first)["run_id"];
  ASSERT_EQ(PostJson("/v1/force-profile", R"({"duration_s": 0.2, "include": []})")->status, 200);
  auto gone = PostJson("/v1/diagnose", json{{"source", {{"run_id", id}}}}.dump());
  EXPECT_EQ(gone->status, 410);
  EXPECT_EQ(Json(gone)["error"]["field"], "source.run_id");
}

}  // namespace
}  // namespace srblab::server
