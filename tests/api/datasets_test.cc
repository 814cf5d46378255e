// POST /v1/datasets through the api (NormalizeRequest + Compute, as the server's job and `srblab
// run --dataset` call it): a seed gives a byte-identical archive; a grid has every combination
// once; each file is the signal route's record of its manifest row; the archive is a ustar
// stream of 512-byte blocks; progress is monotonic; the limits are 400s naming the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;

// A small dataset: short records keep the test fast (0.1 s, 10 kHz).
json Small(json body) {
  body["duration_s"] = 0.1;
  body["sample_rate_hz"] = 10000;
  return NormalizeRequest("datasets", body);
}

std::string Archive(const json& request, std::vector<double>* progress = nullptr) {
  std::string out;
  JobControl control;
  control.store_part = [&](int, const std::string& bytes) { out += bytes; };
  if (progress) control.progress = [progress](double p) { progress->push_back(p); };
  Compute("datasets", request, control);
  return out;
}

const json kRandom = {{"draw", "random"},
                      {"count", 40},
                      {"seed", 11},
                      {"axes",
                       {{"speed_rpm", {{"min", 600}, {"max", 900}}},
                        {"snr_db", {{"min", 0}, {"max", 20}}},
                        {"slip", {0, 0.01}}}}};

TEST(Datasets, TheSameSeedGivesAByteIdenticalArchiveAndAnotherSeedAnother) {
  const json request = Small(kRandom);
  std::vector<double> progress;
  const std::string a = Archive(request, &progress);
  EXPECT_EQ(Archive(Small(kRandom)), a);
  json other = kRandom;
  other["seed"] = 12;
  EXPECT_NE(Archive(Small(other)), a);
  // Parts in any order are the same bytes: each is a function of the request and its index.
  const json summary = DatasetSummary(request);
  std::string reversed_then_sorted;
  std::vector<std::string> parts(summary["parts"].get<int>());
  for (int p = static_cast<int>(parts.size()) - 1; p >= 0; --p) {
    parts[p] = DatasetArchivePart("datasets", summary, p);
  }
  for (const std::string& part : parts) reversed_then_sorted += part;
  EXPECT_EQ(reversed_then_sorted, a);
  ASSERT_FALSE(progress.empty());
  for (std::size_t i = 1; i < progress.size(); ++i) EXPECT_GE(progress[i], progress[i - 1]);
  EXPECT_EQ(progress.back(), 1);
}

// A part's signals made on several threads (JobControl::parallel, as the server's workers make
// them) are the same bytes as made one after the other, and every thread did some of them.
TEST(Datasets, APartMadeOnThreadsIsTheSameBytesAsMadeSerially) {
  const json summary = DatasetSummary(Small(kRandom));
  constexpr int kThreads = 3;
  std::set<std::thread::id> workers;
  std::mutex workers_mutex;
  JobControl control;
  control.parallel = [&](std::size_t n, const std::function<void(std::size_t)>& body) {
    std::vector<std::thread> threads;
    // Thread t takes indices t, t + kThreads, ...: every thread takes some, whatever the
    // scheduling (taking them first come, first served, one thread could take them all).
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (std::size_t i = static_cast<std::size_t>(t); i < n; i += kThreads) {
          {
            std::lock_guard lock(workers_mutex);
            workers.insert(std::this_thread::get_id());
          }
          body(i);
        }
      });
    }
    for (std::thread& t : threads) t.join();
  };
  for (int p = 0; p < 2; ++p) {
    EXPECT_EQ(DatasetArchivePart("datasets", summary, p, control),
              DatasetArchivePart("datasets", summary, p))
        << "part " << p;
  }
  EXPECT_EQ(workers.size(), static_cast<std::size_t>(kThreads));
}

// The archive's entries, read from the ustar headers (name at 0, octal size at 124).
std::vector<std::pair<std::string, std::string>> Entries(const std::string& tar) {
  std::vector<std::pair<std::string, std::string>> out;
  EXPECT_EQ(tar.size() % 512, 0u);
  std::size_t at = 0;
  while (at + 512 <= tar.size() && tar[at] != '\0') {
    const std::string name(tar.c_str() + at);
    EXPECT_EQ(tar.substr(at + 257, 6), std::string("ustar\0", 6)) << name;
    const std::size_t size = std::stoul(tar.substr(at + 124, 11), nullptr, 8);
    out.emplace_back(name, tar.substr(at + 512, size));
    at += 512 + (size + 511) / 512 * 512;
  }
  EXPECT_EQ(tar.size() - at, 1024u);  // the two zero blocks that end an archive
  return out;
}

TEST(Datasets, AGridHasEveryCombinationOnceAndEachFileIsItsRowsSignal) {
  const json request = Small({{"axes",
                               {{"fault", {"none", "outer", "inner"}},
                                {"snr_db", {0, 10}},
                                {"speed_rpm", {600, 750, 900}}}}});
  const auto entries = Entries(Archive(request));
  ASSERT_EQ(entries.size(), 3u * 2 * 3 + 1);
  EXPECT_EQ(entries.back().first, "manifest.csv");
  std::istringstream manifest(entries.back().second);
  std::string line;
  std::getline(manifest, line);
  EXPECT_EQ(line,
            "file,label,fault,position_deg,length_mm,depth_mm,speed_rpm,load_N,slip,snr_db,"
            "resonance_hz,noise_seed");
  std::set<std::string> combinations;
  int row = 0;
  while (std::getline(manifest, line)) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 12u) << line;
    EXPECT_EQ(cells[0], "\"" + entries[row].first + "\"");
    combinations.insert(cells[2] + "/" + cells[9] + "/" + cells[6]);
    ++row;
  }
  EXPECT_EQ(combinations.size(), 18u);
  // Signal 7 is the signal route's record of its request.
  const json summary = DatasetSummary(request);
  EXPECT_EQ(summary["labels"], json({{"healthy", 6}, {"outer_race", 6}, {"inner_race", 6}}));
  const AudioSignal wav = ReadAudioSignal(entries[7].second, MediaType::kWav, 0);
  EXPECT_EQ(wav.sample_rate_hz, 10000);
  EXPECT_EQ(wav.encoding, "float");
  ASSERT_EQ(wav.samples.size(), 1000u);
  EXPECT_GT(std::abs(wav.samples[500]), 0);
}

TEST(Datasets, CsvFilesHoldTimeAndAcceleration) {
  json body = kRandom;
  body["count"] = 2;
  body["format"] = "csv";
  const auto entries = Entries(Archive(Small(body)));
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0].first, "signals/000000.csv");
  const json parsed = ParseCsvSignal(entries[0].second);
  EXPECT_EQ(parsed.size(), 1000u);
}

// count has no effect on a grid (every combination of the axes' values is drawn): given with
// one, it is refused naming both fields; a random draw without a count draws 16.
TEST(Datasets, ACountWithAGridIsAConflictAndARandomDrawDefaultsToSixteen) {
  for (const json& body : {json{{"count", 8}}, json{{"count", 8}, {"draw", "grid"}}}) {
    try {
      NormalizeRequest("datasets", body);
      ADD_FAILURE() << body.dump() << " was accepted";
    } catch (const ApiError& e) {
      EXPECT_EQ(e.status(), 400);
      EXPECT_EQ(e.code(), "conflicting_fields");
      EXPECT_EQ(e.field(), "count");
      EXPECT_EQ(e.ToJson()["error"]["fields"], json::array({"count", "draw"}));
    }
  }
  EXPECT_FALSE(NormalizeRequest("datasets", json::object()).contains("count"));
  EXPECT_EQ(NormalizeRequest("datasets", {{"draw", "random"}})["count"], 16);
}

TEST(Datasets, RefusesOverTheLimitsAndARangeInAGridNamingTheField) {
  auto refusal = [](const json& body) {
    try {
      NormalizeRequest("datasets", body);
    } catch (const ApiError& e) {
      return std::make_pair(e.code(), e.field());
    }
    return std::make_pair(std::string(), std::string());
  };
  EXPECT_EQ(refusal({{"draw", "random"}, {"count", 100001}}),
            std::make_pair(std::string("out_of_range"), std::string("count")));
  EXPECT_EQ(refusal({{"draw", "random"}, {"count", 100000}, {"duration_s", 20}}),
            std::make_pair(std::string("dataset_too_large"), std::string("count")));
  json big_grid = json::object();
  for (const char* axis : {"position_deg", "length_mm", "speed_rpm", "load_N", "snr_db"}) {
    big_grid[axis] = json::array();
    for (int i = 1; i <= 10; ++i) big_grid[axis].push_back(i);
  }
  EXPECT_EQ(refusal({{"axes", big_grid}}),
            std::make_pair(std::string("too_many_signals"), std::string("axes")));
  EXPECT_EQ(refusal({{"axes", {{"speed_rpm", {{"min", 600}, {"max", 900}}}}}}),
            std::make_pair(std::string("wrong_type"), std::string("axes.speed_rpm")));
}

}  // namespace
}  // namespace srblab::api
