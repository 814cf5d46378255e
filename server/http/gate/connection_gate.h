// The connection gate: one epoll thread that holds every connection while it is idle or while
// its request is still arriving, and hands a connection to a worker only once a whole request is
// buffered (docs/RELIABILITY.md "Slow, idle and many clients").
//
// Why: cpp-httplib 0.11.4 gives each connection a pool thread for as long as it is open, and its
// timeouts are per read, so eight silent or trickling clients stall the pool. Here an idle or
// partial connection costs a file descriptor and a small buffer, not a thread, as in nginx's event
// loop. The gate enforces what a per-read timeout cannot:
// - a deadline for the whole request head from its first byte (nginx's client_header_timeout) and
//   for the body (an allowance plus its size at a minimum rate), answered 408;
// - an idle keep-alive timeout, after which an idle connection is closed without a response;
// - a cap on connections per client address and in all, answered 503 with Retry-After;
// - a bound on the bytes it buffers in all (503 when a body would pass it), a head size (431) and
//   the body size (413, after the body was read and dropped, so the client sees the answer).
// Framing is request_framing.h's; the worker's stream is gate_stream.h's. After a keep-alive
// response the connection comes back to the gate, not to a blocked worker.
//
// Threads: Admit (the accept loop) and the workers' hand-backs talk to the gate thread through
// one mutex and an eventfd; all connection state is the gate thread's alone.
#pragma once

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

namespace srblab::server {

struct GateOptions {
  std::chrono::milliseconds header_timeout{10000};  // whole head, from its first byte
  std::chrono::milliseconds body_timeout{10000};    // a body's allowance, plus its size at:
  uint64_t body_min_bytes_per_s = 64 * 1024;        // also the floor of a response's send rate
  std::chrono::milliseconds idle_timeout{5000};     // keep-alive: no byte of a next request
  std::chrono::milliseconds read_timeout{15000};    // silence in the middle of a request
  std::chrono::milliseconds write_timeout{15000};   // a response's allowance
  int max_connections = 4096;
  int max_connections_per_address = 64;  // 0: no per-address cap
  int max_requests_per_connection = 100;
  std::size_t max_head_bytes = 64 * 1024;
  uint64_t max_body_bytes = 16 << 20;
  uint64_t max_buffered_bytes = 256 << 20;  // all connections' buffered requests together
  int workers = 8;
  std::string extra_headers;  // added to the gate's own responses ("Name: value\r\n" lines)
  bool log = true;            // a line on stderr for each request the gate answers itself
};

// Why the gate closed connections, and what it holds now (/metrics).
struct GateStats {
  enum Reason {
    kIdleTimeout,      // no request within the keep-alive timeout: closed silently
    kHeaderTimeout,    // 408
    kBodyTimeout,      // 408
    kAddressLimit,     // 503 at accept
    kConnectionLimit,  // 503 at accept
    kBufferLimit,      // 503: the body would pass the gate's buffer budget
    kBadFraming,       // 400 / 501 from request_framing.h
    kHeadTooLarge,     // 431
    kBodyTooLarge,     // 413
    kClientClosed,     // the client went away before a whole request
    kAfterResponse,    // Connection: close, the request limit, a drain, or a write that failed
    kReasonCount
  };
  static const char* ReasonName(int reason);

  uint64_t accepted = 0;
  uint64_t closed[kReasonCount] = {};
  int64_t idle = 0;       // waiting for a (next) request
  int64_t reading = 0;    // a request begun, not yet whole
  int64_t in_worker = 0;  // handed to a worker
  int64_t buffered_bytes = 0;
  int64_t max_connections = 0;
  int64_t max_connections_per_address = 0;
};

class ConnectionGate {
 public:
  // Serves the one request buffered on the stream, as httplib's process_request does.
  using ServeRequest =
      std::function<bool(httplib::Stream& stream, bool close_connection, bool& connection_closed)>;

  // Starts the gate thread and `options.workers` workers. @throws std::runtime_error.
  ConnectionGate(GateOptions options, ServeRequest serve);
  ~ConnectionGate();  // drains
  ConnectionGate(const ConnectionGate&) = delete;
  ConnectionGate& operator=(const ConnectionGate&) = delete;

  // Takes an accepted socket; any thread.
  void Admit(int fd);
  // Closes idle connections, lets the ones with a request begun finish it (within their
  // deadlines) and answers them with Connection: close; returns once none is left.
  void Drain();
  GateStats Stats() const;

 private:
  struct Connection;
  void Loop();
  void TakeHandOffs();
  void Accept(int fd);
  void OnReadable(Connection& c);
  void Advance(Connection& c);
  void Dispatch(Connection& c);
  void ServeOnWorker(Connection* c, bool close_connection);
  void Returned(Connection& c);
  void Sweep(std::chrono::steady_clock::time_point now);
  void Answer(Connection& c, int status, const std::string& code, const std::string& message,
              int reason);
  void LogAnswer(const Connection& c, int status, const std::string& code, int reason);
  void Close(Connection& c, int reason);
  void Account(Connection& c, uint64_t want);
  std::chrono::steady_clock::time_point Deadline(const Connection& c) const;
  void Wake();

  GateOptions options_;
  ServeRequest serve_;
  int epoll_fd_ = -1;
  int wake_fd_ = -1;

  // Shared with Admit and the workers, under mutex_.
  mutable std::mutex mutex_;
  std::vector<int> admitted_;
  std::vector<Connection*> returned_;
  bool draining_ = false;

  // The gate thread's own.
  std::unordered_map<int, std::unique_ptr<Connection>> connections_;
  std::unordered_map<std::string, int> per_address_;
  uint64_t buffered_bytes_ = 0;
  bool drain_seen_ = false;
  std::chrono::steady_clock::time_point last_logged_[GateStats::kReasonCount] = {};
  uint64_t unlogged_[GateStats::kReasonCount] = {};

  // Read by Stats from any thread.
  std::atomic<uint64_t> accepted_{0};
  std::atomic<uint64_t> closed_[GateStats::kReasonCount] = {};
  std::atomic<int64_t> idle_{0}, reading_{0}, in_worker_{0}, buffered_{0};

  std::unique_ptr<httplib::ThreadPool> workers_;
  std::thread thread_;
};

}  // namespace srblab::server
