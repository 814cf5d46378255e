// Replays every saved fuzzer finding (tests/testdata/fuzz/regressions/, one file per crash
// found by scripts/fuzz.sh, kept after the fix) and the committed seeds of the diagnose fields and
// recorder-file bodies (tests/testdata/fuzz/seeds/) through the fuzz body: each must finish
// without an exception escaping.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_request.h"

namespace {

namespace fs = std::filesystem;

struct Replayed {
  int inputs = 0;
  int accepted = 0;  // inputs that NormalizeRequest takes, so they reach the engine
};

bool Accepted(const std::vector<uint8_t>& data) {
  try {
    std::string route;
    nlohmann::json body;
    if (data.empty() ||
        !srblab::fuzz::internal::ParseInput(data.data(), data.size(), &route, &body))
      return false;
    srblab::api::NormalizeRequest(route, body, srblab::fuzz::internal::LookUpStandInRun);
    return true;
  } catch (const srblab::api::ApiError&) {
    return false;
  }
}

// Replays every input file of tests/testdata/fuzz/<folder>.
Replayed ReplayFolder(const char* folder) {
  const fs::path dir = fs::path(SRBLAB_TESTDATA_DIR) / "fuzz" / folder;
  Replayed replayed;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<uint8_t> data((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(srblab::fuzz::FuzzRequest(data.data(), data.size())) << entry.path();
    ++replayed.inputs;
    replayed.accepted += Accepted(data);
  }
  return replayed;
}

TEST(FuzzRegressions, EverySavedFindingRunsCleanly) {
  EXPECT_GE(ReplayFolder("regressions").inputs, 1);
}

// WAV, FLAC and CSV bodies (the mode bytes 0x80-0x82) and the diagnose fields, source included:
// most are valid requests that reach the engine, the rest (truncated, mislabelled, unknown or
// unfinished source runs, conflicting fields) are refused.
TEST(FuzzRegressions, EveryDiagnoseAndRecorderFileSeedRunsCleanly) {
  const Replayed r = ReplayFolder("seeds");
  EXPECT_GE(r.inputs, 20);
  EXPECT_GE(r.accepted, 12);
  EXPECT_LT(r.accepted, r.inputs);
}

}  // namespace
