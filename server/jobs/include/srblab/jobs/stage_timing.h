// Stage timing: where the wall time of a request went, by stage, as plain durations. It lives in
// jobs/ because the run service charges its own stages (compute, store, render); http/ turns the
// figures into the Server-Timing header (server/http/server_timing.h), e.g.
//
//   Server-Timing: parse;dur=0.02, validate;dur=0.09, compute;dur=4.1, spectra;dur=0.7,
//                  store;dur=0.6, encode;dur=0.3, render;dur=0, total;dur=5.9
//
// in milliseconds: parse (the body into JSON), validate (schema, defaults, the run id), compute
// (the engine), spectra (spectra, envelope and peak search inside the engine call), store (every
// run store call: reads, writes, the stored form of a result), encode (results into JSON and
// response bytes), render (plots into PNG) and total (the handler's whole time, so what no stage
// covers shows as the difference). docs/API.md "Server-Timing" describes them.
//
// A request is served by one HTTP thread from start to end, so the figures live in that
// thread's storage: BeginRequestTiming in the pre-routing hook, StageTimer scopes (or AddStage
// for durations measured elsewhere, such as api::ComputeTimes) while it runs, and
// FinishRequestTiming when the response is written. Time is charged to the innermost open
// stage only: a StageTimer opened inside another pauses the outer one. On a thread that serves no
// request (a job worker) the calls do nothing.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "srblab/api/service.h"
#include "srblab/store/run_store.h"

namespace srblab::server {

enum class Stage { kParse, kValidate, kCompute, kSpectra, kStore, kEncode, kRender };
inline constexpr int kStageCount = 7;
// "parse", "validate", ...: the stage's name in the Server-Timing header.
const char* StageName(Stage stage);

// What a request's stages took, in s, and its whole time.
struct StageTimes {
  std::array<double, kStageCount> seconds{};
  double total_s = 0;
};

// Starts timing the request this thread serves (clears what the previous one recorded).
void BeginRequestTiming();
// Adds a duration (in s) measured by someone else to a stage of this thread's request.
void AddStage(Stage stage, double seconds);
// api::Compute with its stage times (compute, spectra, encode) added to this thread's request;
// control.times is set here.
nlohmann::json ComputeTimed(const std::string& route, const nlohmann::json& normalized,
                            api::JobControl control = {});
// The stage times of this thread's request, and stops timing it; nullopt when none was begun.
std::optional<StageTimes> FinishRequestTiming();

// Charges its lifetime to `stage` (excluding nested StageTimers' time).
class StageTimer {
 public:
  explicit StageTimer(Stage stage);
  ~StageTimer();
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  int outer_;  // the stage open before this one, or -1
};

// `store` with every call charged to Stage::kStore (reads, writes and the stored form of a
// result, whichever thread serves the request).
std::unique_ptr<RunStore> TimeStoreCalls(std::unique_ptr<RunStore> store);

}  // namespace srblab::server
