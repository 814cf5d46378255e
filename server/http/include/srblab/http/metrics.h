// Prometheus metrics of the HTTP service: requests by route and status, a latency histogram per
// route, gauges read at scrape time (jobs queued/running, runs stored), and the connection
// gate's counters and gauges (connections closed by reason, held by state).
//
// Routes are labelled by their pattern ("/v1/runs/{id}"), never by the raw path, so that the
// number of series stays bounded whatever clients send. Text exposition format 0.0.4.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace srblab::server {

class Metrics {
 public:
  // Upper bounds of the latency histogram, in seconds.
  static constexpr std::array<double, 12> kLatencyBucketsS = {
      0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 10.0};

  void RecordRequest(const std::string& route, const std::string& method, int status,
                     double seconds);

  struct Gauges {
    int64_t jobs_queued = 0;
    int64_t jobs_running = 0;
    int64_t runs_stored = 0;
    int64_t job_workers = 0;
    int64_t job_queue_capacity = 0;
    int64_t store_bytes = 0;   // what the runs occupy (run_store.h: a run's size)
    int64_t runs_evicted = 0;  // by this process's retention, since it started (a counter)
  };
  // The connection gate's figures (server/connection_gate.h), read at scrape time.
  struct Connections {
    uint64_t accepted = 0;
    std::vector<std::pair<std::string, uint64_t>> closed;  // (reason, count)
    int64_t idle = 0;
    int64_t reading = 0;
    int64_t in_worker = 0;
    int64_t buffered_bytes = 0;
    int64_t max_connections = 0;
    int64_t max_connections_per_address = 0;
  };
  // Set once, before the server serves.
  void SetConnectionSource(std::function<Connections()> source) {
    connections_ = std::move(source);
  }

  // The whole exposition, counters first, then the gauges given, then the connections'.
  std::string Render(const Gauges& gauges) const;

 private:
  std::function<Connections()> connections_;
  struct Histogram {
    std::array<uint64_t, kLatencyBucketsS.size()> buckets{};
    uint64_t count = 0;
    double sum = 0;
  };
  mutable std::mutex mutex_;
  // (route, method, status) -> count
  std::map<std::tuple<std::string, std::string, int>, uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
};

}  // namespace srblab::server
