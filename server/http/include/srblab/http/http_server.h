// The HTTP face of srblab: cpp-httplib routes over RunService, with one error format
// ({"error": {"code", "message", "field"}}), one exception handler, one request logger, the
// optional bearer token and CORS header, and Prometheus metrics. The routes themselves are one
// table (server/route_table.h); docs/API.md describes them.
//
// Lifecycle: construct (opens the run store: StoreError on an unusable data dir or database), Bind
// (port 0 picks a free one), Serve on some thread until Stop (from any thread, e.g. the signal
// thread), after which Serve drains: in-flight requests finish, queued jobs are failed, running
// jobs get `drain_timeout` before they are cancelled.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "srblab/jobs/run_service.h"

namespace srblab::server {

struct ServerOptions {
  // Loopback unless asked, so that a lab machine does not expose the service by accident:
  // --host 0.0.0.0 in containers.
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (see HttpServer::port())
  std::filesystem::path data_dir = "data";
  // Run store: "" or "sqlite" (data_dir/srblab.db), or "postgresql://..." shared by replicas.
  std::string store;
  // When a SQLite commit is on disk (run_store.h Durability): strict, the default, syncs a run
  // before the response that names its URL; relaxed may lose recent runs on a power cut.
  Durability durability = Durability::kStrict;
  std::string instance;    // this replica's stable name on PostgreSQL; "": the hostname
  int workers = 0;         // job workers; 0: one per core
  std::size_t queue = 64;  // jobs that may wait for a worker before 503
  // Retention (docs/API.md "Retention"): the oldest finished, unpinned runs are evicted beyond
  // this many runs or this many MiB of stored data; 0: no limit.
  int64_t max_runs = 0;
  int64_t max_store_mb = 0;
  int http_threads = 0;     // threads that serve whole requests; 0: max(8, 4 × cores)
  std::string token;        // if set, "Authorization: Bearer <token>" on all but /healthz
  std::string cors_origin;  // if set, Access-Control-Allow-Origin value ("*" or an origin)
  std::chrono::milliseconds drain_timeout{30000};  // running jobs' grace on shutdown
  // Connections (docs/RELIABILITY.md "Slow, idle and many clients"): an idle or partial
  // connection waits in the connection gate at no HTTP thread's cost, and a request reaches an
  // HTTP thread only once it is whole. A client silent for read_timeout in the middle of a
  // request, or whose head is not whole within header_timeout of its first byte, or whose body
  // is not whole within body_timeout plus its size at body_min_rate_kib, gets 408.
  std::chrono::milliseconds read_timeout{15000};
  std::chrono::milliseconds header_timeout{10000};
  std::chrono::milliseconds body_timeout{10000};
  int64_t body_min_rate_kib = 64;  // KiB/s; also the floor of a response's send rate
  // A response must be sent within write_timeout plus its size at body_min_rate_kib.
  std::chrono::milliseconds write_timeout{15000};
  // An idle connection (a new one that sends nothing, or one between keep-alive requests) is
  // closed after this.
  std::chrono::seconds keep_alive_timeout{5};
  // Connections held at once, in all (0: min(4096, the open-file limit - 128)) and from one
  // client address (0: no per-address cap, for a server behind a front such as nginx, where
  // every connection comes from the front's address). Beyond either, 503 with Retry-After.
  int max_connections = 0;
  int max_connections_per_address = 64;
  bool log_requests = true;  // one line per request on stderr
  // Replaces api::Compute for jobs; empty means api::Compute. Tests use it to drive progress,
  // cancel and a full queue deterministically.
  JobCompute job_compute;
};

class HttpServer {
 public:
  // @throws StoreError when the data directory or its database cannot be used.
  explicit HttpServer(ServerOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds the listening socket; returns the port. @throws std::runtime_error naming host:port.
  int Bind();
  // Accepts requests until Stop(), then drains (see above). Call Bind first.
  void Serve();
  // Stops accepting; Serve returns once drained. Safe from any thread, idempotent.
  void Stop();

  int port() const { return port_; }
  // What the connection gate holds at most, as resolved at construction: `max_connections`
  // lowered below the open-file limit (raised to its hard limit first), and that limit.
  struct ConnectionLimits {
    int max_connections = 0;
    int max_connections_per_address = 0;
    uint64_t open_files_before = 0;  // the soft RLIMIT_NOFILE found at start
    uint64_t open_files = 0;         // after raising it to the hard limit
  };
  ConnectionLimits connection_limits() const;
  const ServerOptions& options() const { return options_; }

 private:
  class Impl;
  ServerOptions options_;
  int port_ = 0;
  std::atomic<bool> serving_{false}, stop_requested_{false}, listen_done_{false};
  std::unique_ptr<Impl> impl_;
};

// Version string of this build ("0.1.0").
const char* Version();

}  // namespace srblab::server
