// POST /v1/signal through a live server: the run offers its plots, its CSV and its WAV file
// (libsndfile's, read back by the project's reader), and POST /v1/diagnose takes it by run id.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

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

// The datasets job through the server: 202 and a job, done with progress 1, and its archive
// streamed from the parts the job stored is the archive the api makes in one process.
TEST_F(SignalServerTest, ADatasetsJobsArchiveIsTheSingleProcessOne) {
  const json body = {{"draw", "random"},
                     {"count", 40},
                     {"seed", 3},
                     {"duration_s", 0.1},
                     {"sample_rate_hz", 10000}};
  auto posted = PostJson("/v1/datasets", body.dump());
  ASSERT_EQ(posted->status, 202) << posted->body.substr(0, 300);
  const std::string id = Json(posted)["id"];
  json run = json::object();
  testing::WaitUntil([&] {  // the job's end, however long the machine takes
    run = Json(client().Get("/v1/runs/" + id));
    return run.value("status", "") != "queued" && run.value("status", "") != "running";
  });
  ASSERT_EQ(run["status"], "done") << run.dump().substr(0, 300);
  EXPECT_EQ(run["progress"], 1);
  EXPECT_EQ(run["archive"], "/v1/runs/" + id + "/archive.tar");
  auto tar = client().Get("/v1/runs/" + id + "/archive.tar");
  ASSERT_EQ(tar->status, 200);
  EXPECT_EQ(tar->get_header_value("Content-Type"), "application/x-tar");
  const json summary = api::DatasetSummary(api::NormalizeRequest("datasets", body));
  std::string expected;
  for (int p = 0; p < summary["parts"].get<int>(); ++p) {
    expected += api::DatasetArchivePart("datasets", summary, p);
  }
  EXPECT_TRUE(tar->body == expected) << tar->body.size() << " bytes, expected " << expected.size();
  auto manifest = client().Get("/v1/runs/" + id + "/data/manifest.csv");
  EXPECT_EQ(manifest->status, 200);
  EXPECT_EQ(client().Get("/v1/runs/" + id + "/archive.tar?x=1")->status, 200);
  auto bad = PostJson("/v1/datasets", R"({"draw": "random", "count": 100001})");
  EXPECT_EQ(bad->status, 400);
}

}  // namespace
}  // namespace srblab::server
