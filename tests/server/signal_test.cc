// POST /v1/signal through a live server: the run offers its plots, its CSV and its WAV file
// (libsndfile's, read back by the project's reader), and POST /v1/diagnose takes it by run id.
#include <gtest/gtest.h>

#include <string>

#include "server_fixture.h"
#include "srblab/api/service.h"

namespace srblab::server {
namespace {

using nlohmann::json;
using testing::IsPng;

class SignalServerTest : public testing::ServerFixture {};

const char* const kInnerSpallSignal = R"({"force_profile": {"defects": [{"race": "inner",
    "shape": "rectangular", "length_mm": 2, "depth_mm": 0.05}]}, "snr_db": 10, "seed": 5,
    "include": []})";

TEST_F(SignalServerTest, ASignalRunOffersItsWavAndIsDiagnosedByItsRunId) {
  auto signal = PostJson("/v1/signal", kInnerSpallSignal);
  ASSERT_EQ(signal->status, 200) << signal->body.substr(0, 300);
  const std::string id = Json(signal)["run_id"];
  const json run = Json(client().Get("/v1/runs/" + id));
  ASSERT_EQ(run["audio"]["signal"], "/v1/runs/" + id + "/audio/signal.wav");
  for (const char* encoding : {"float", "pcm_24"}) {
    auto wav = client().Get("/v1/runs/" + id + "/audio/signal.wav?encoding=" + encoding);
    ASSERT_EQ(wav->status, 200) << wav->body.substr(0, 300);
    EXPECT_EQ(wav->get_header_value("Content-Type"), "audio/wav");
    const api::AudioSignal a = api::ReadAudioSignal(wav->body, api::MediaType::kWav, 0);
    EXPECT_EQ(a.encoding, encoding);
    EXPECT_EQ(a.sample_rate_hz, 20000);
    EXPECT_EQ(a.samples.size(), 20000u);
  }
  EXPECT_EQ(client().Get("/v1/runs/" + id + "/audio/signal.wav?encoding=mp3")->status, 400);
  EXPECT_EQ(client().Get("/v1/runs/" + id + "/audio/force.wav")->status, 404);
  auto png = client().Get("/v1/runs/" + id + "/plots/envelope_spectrum.png");
  EXPECT_TRUE(IsPng(png->body));
  auto d = PostJson("/v1/diagnose",
                    json{{"source", {{"run_id", id}}}, {"include", json::array()}}.dump());
  ASSERT_EQ(d->status, 200) << d->body.substr(0, 300);
  EXPECT_EQ(Json(d)["diagnosis"]["verdict"], "inner_race") << Json(d)["diagnosis"]["summary"];
  EXPECT_EQ(Json(d)["source"]["channel"], "acceleration");
}

}  // namespace
}  // namespace srblab::server
