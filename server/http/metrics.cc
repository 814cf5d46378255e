// Metrics: counters under one mutex (a request records once, a scrape reads once).
#include "srblab/http/metrics.h"

#include <sstream>
#include <tuple>

namespace srblab::server {
namespace {

// Label values are our own route patterns and method names, but escape anyway.
std::string EscapeLabel(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

void RenderConnections(std::ostringstream& out, const Metrics::Connections& c) {
  out << "# HELP srblab_http_connections_accepted_total Connections accepted.\n"
         "# TYPE srblab_http_connections_accepted_total counter\n"
         "srblab_http_connections_accepted_total "
      << c.accepted << "\n";
  out << "# HELP srblab_http_connections_closed_total Connections closed, by reason "
         "(header_timeout and body_timeout answered 408, the limits 503).\n"
         "# TYPE srblab_http_connections_closed_total counter\n";
  for (const auto& [reason, count] : c.closed) {
    out << "srblab_http_connections_closed_total{reason=\"" << EscapeLabel(reason) << "\"} "
        << count << "\n";
  }
  out << "# HELP srblab_http_connections Connections held, by state.\n"
         "# TYPE srblab_http_connections gauge\n"
         "srblab_http_connections{state=\"idle\"} "
      << c.idle << "\nsrblab_http_connections{state=\"reading\"} " << c.reading
      << "\nsrblab_http_connections{state=\"in_worker\"} " << c.in_worker << "\n";
  const auto gauge = [&out](const char* name, const char* help, int64_t value) {
    out << "# HELP " << name << " " << help << "\n# TYPE " << name << " gauge\n"
        << name << " " << value << "\n";
  };
  gauge("srblab_http_buffered_bytes", "Bytes of requests the connection gate buffers.",
        c.buffered_bytes);
  gauge("srblab_http_max_connections", "Connections held at most.", c.max_connections);
  gauge("srblab_http_max_connections_per_address",
        "Connections held at most from one client address (0: no cap).",
        c.max_connections_per_address);
}

}  // namespace

void Metrics::RecordRequest(const std::string& route, const std::string& method, int status,
                            double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, method, status}];
  Histogram& h = latency_[route];
  for (std::size_t i = 0; i < kLatencyBucketsS.size(); ++i) {
    if (seconds <= kLatencyBucketsS[i]) ++h.buckets[i];
  }
  ++h.count;
  h.sum += seconds;
}

std::string Metrics::Render(const Gauges& gauges) const {
  std::ostringstream out;
  out.precision(9);
  std::lock_guard lock(mutex_);
  out << "# HELP srblab_http_requests_total HTTP requests by route pattern, method and status.\n"
         "# TYPE srblab_http_requests_total counter\n";
  for (const auto& [key, count] : requests_) {
    const auto& [route, method, status] = key;
    out << "srblab_http_requests_total{route=\"" << EscapeLabel(route) << "\",method=\""
        << EscapeLabel(method) << "\",status=\"" << status << "\"} " << count << "\n";
  }
  out << "# HELP srblab_http_request_duration_seconds Time from request line to response.\n"
         "# TYPE srblab_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) {
    const std::string label = "route=\"" + EscapeLabel(route) + "\"";
    for (std::size_t i = 0; i < kLatencyBucketsS.size(); ++i) {
      out << "srblab_http_request_duration_seconds_bucket{" << label << ",le=\""
          << kLatencyBucketsS[i] << "\"} " << h.buckets[i] << "\n";
    }
    out << "srblab_http_request_duration_seconds_bucket{" << label << ",le=\"+Inf\"} " << h.count
        << "\n";
    out << "srblab_http_request_duration_seconds_sum{" << label << "} " << h.sum << "\n";
    out << "srblab_http_request_duration_seconds_count{" << label << "} " << h.count << "\n";
  }
  auto gauge = [&out](const char* name, const char* help, int64_t value) {
    out << "# HELP " << name << " " << help << "\n# TYPE " << name << " gauge\n"
        << name << " " << value << "\n";
  };
  gauge("srblab_jobs_queued", "Jobs waiting for a worker.", gauges.jobs_queued);
  gauge("srblab_jobs_running", "Jobs being computed.", gauges.jobs_running);
  gauge("srblab_job_workers", "Job worker threads.", gauges.job_workers);
  gauge("srblab_job_queue_capacity", "Jobs that may wait before 503.", gauges.job_queue_capacity);
  gauge("srblab_runs_stored", "Runs in the run store.", gauges.runs_stored);
  gauge("srblab_store_bytes", "Bytes of requests, results, errors and plots stored.",
        gauges.store_bytes);
  out << "# HELP srblab_runs_evicted_total Runs this process evicted by retention.\n"
         "# TYPE srblab_runs_evicted_total counter\n"
         "srblab_runs_evicted_total "
      << gauges.runs_evicted << "\n";
  if (connections_) RenderConnections(out, connections_());
  return out.str();
}

}  // namespace srblab::server
