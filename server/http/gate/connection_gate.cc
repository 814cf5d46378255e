// ConnectionGate (connection_gate.h): accept, read, frame, time out, dispatch, take back.
#include "connection_gate.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "gate_stream.h"
#include "http_util.h"
#include "request_framing.h"

namespace srblab::server {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Deadlines are checked this often: their precision, and the gate's idle wake-up rate.
constexpr milliseconds kSweepInterval{50};
constexpr int kMaxEvents = 256;
// Read at most this much of one connection per readiness event, so that one fast sender cannot
// starve the others (level-triggered epoll reports the rest at the next wait).
constexpr std::size_t kReadChunkBytes = 64 * 1024;
constexpr std::size_t kMaxReadPerEvent = 4 * kReadChunkBytes;
// What is left unread at close is dropped first, so that the kernel ends the connection with a
// FIN after the gate's answer rather than a reset that may destroy it in flight.
constexpr std::size_t kMaxDrainAtClose = 64 * 1024;
// At most one log line per second for each kind of refusal: a flood must not flood the log.
constexpr auto kLogInterval = std::chrono::seconds(1);

const char* StatusText(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 408:
      return "Request Timeout";
    case 413:
      return "Payload Too Large";
    case 431:
      return "Request Header Fields Too Large";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

double Seconds(milliseconds t) { return static_cast<double>(t.count()) / 1000.0; }

std::string SecondsText(milliseconds t) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", Seconds(t));
  return text;
}

void SendBestEffort(int fd, const std::string& bytes) {
  // Small answers fit the socket buffer; one the client does not read is not waited for.
  (void)::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

}  // namespace

const char* GateStats::ReasonName(int reason) {
  static const char* const kNames[kReasonCount] = {
      "idle_timeout",     "header_timeout", "body_timeout",  "address_limit",
      "connection_limit", "buffer_limit",   "bad_framing",   "head_too_large",
      "body_too_large",   "client_closed",  "after_response"};
  return reason >= 0 && reason < kReasonCount ? kNames[reason] : "unknown";
}

struct ConnectionGate::Connection {
  enum class Phase { kIdle, kHead, kBody, kDiscard, kWorker };

  Connection(int fd_in, std::string peer_in, FramingLimits limits)
      : fd(fd_in), peer(std::move(peer_in)), framer(limits) {}

  int fd;
  std::string peer;
  Phase phase = Phase::kIdle;
  std::string input;  // bytes received and not yet served: the request, then any pipelined
  RequestFramer framer;
  Clock::time_point idle_since, request_start, body_start, last_read;
  uint64_t discard_left = 0;  // a body over the limit, read and dropped before the 413
  uint64_t reserve = 0;       // buffer budget held for an announced body
  uint64_t accounted = 0;     // what this connection counts in buffered_bytes_
  int served = 0;
  bool tracked = false;  // in connections_ and per_address_
  bool in_epoll = false;
  bool peer_closed = false;
  bool keep = false;  // set by the worker: the connection may carry another request
};

ConnectionGate::ConnectionGate(GateOptions options, ServeRequest serve)
    : options_(std::move(options)), serve_(std::move(serve)) {
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_fd_ < 0 || wake_fd_ < 0) {
    if (epoll_fd_ >= 0) ::close(epoll_fd_);
    if (wake_fd_ >= 0) ::close(wake_fd_);
    throw std::runtime_error(std::string("connection gate: ") + std::strerror(errno));
  }
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.ptr = nullptr;  // the wake-up eventfd
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wake_fd_, &ev);
  workers_ = std::make_unique<httplib::ThreadPool>(static_cast<size_t>(options_.workers));
  thread_ = std::thread([this] { Loop(); });
}

ConnectionGate::~ConnectionGate() {
  Drain();
  ::close(epoll_fd_);
  ::close(wake_fd_);
}

void ConnectionGate::Admit(int fd) {
  {
    std::lock_guard lock(mutex_);
    if (!draining_) {
      admitted_.push_back(fd);
      fd = -1;
    }
  }
  if (fd >= 0) {
    ::close(fd);
    return;
  }
  Wake();
}

void ConnectionGate::Drain() {
  {
    std::lock_guard lock(mutex_);
    draining_ = true;
  }
  Wake();
  if (thread_.joinable()) thread_.join();
  if (workers_) {
    workers_->shutdown();
    workers_.reset();
  }
}

GateStats ConnectionGate::Stats() const {
  GateStats s;
  s.accepted = accepted_;
  for (int i = 0; i < GateStats::kReasonCount; ++i) s.closed[i] = closed_[i];
  s.idle = idle_;
  s.reading = reading_;
  s.in_worker = in_worker_;
  s.buffered_bytes = buffered_;
  s.max_connections = options_.max_connections;
  s.max_connections_per_address = options_.max_connections_per_address;
  return s;
}

void ConnectionGate::Wake() {
  const uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
}

void ConnectionGate::Loop() {
  epoll_event events[kMaxEvents];
  auto next_sweep = Clock::now() + kSweepInterval;
  while (true) {
    const auto wait = std::chrono::duration_cast<milliseconds>(next_sweep - Clock::now());
    const int n = ::epoll_wait(epoll_fd_, events, kMaxEvents,
                               static_cast<int>(std::max<int64_t>(0, wait.count())));
    for (int i = 0; i < n; ++i) {
      if (events[i].data.ptr == nullptr) {
        uint64_t count = 0;
        (void)!::read(wake_fd_, &count, sizeof count);
      } else {
        OnReadable(*static_cast<Connection*>(events[i].data.ptr));
      }
    }
    const bool drain_was_seen = drain_seen_;
    TakeHandOffs();
    const auto now = Clock::now();
    if (now >= next_sweep || drain_seen_ != drain_was_seen) {
      Sweep(now);
      next_sweep = now + kSweepInterval;
    }
    if (drain_seen_ && connections_.empty()) {
      std::lock_guard lock(mutex_);
      if (admitted_.empty() && returned_.empty()) break;
    }
  }
}

void ConnectionGate::TakeHandOffs() {
  std::vector<int> admitted;
  std::vector<Connection*> returned;
  {
    std::lock_guard lock(mutex_);
    admitted.swap(admitted_);
    returned.swap(returned_);
    drain_seen_ = draining_;
  }
  for (int fd : admitted) Accept(fd);
  for (Connection* c : returned) Returned(*c);
}

void ConnectionGate::Accept(int fd) {
  ++accepted_;
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL, 0) | O_NONBLOCK);
  // Headers and body are written separately: without TCP_NODELAY, Nagle and delayed ACK add
  // ~40 ms to every keep-alive response.
  int yes = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  auto owned =
      std::make_unique<Connection>(fd, SocketAddress(fd, true),
                                   FramingLimits{.max_head_bytes = options_.max_head_bytes,
                                                 .max_body_bytes = options_.max_body_bytes});
  Connection& c = *owned;
  c.idle_since = c.last_read = Clock::now();
  if (drain_seen_) {
    Close(c, GateStats::kAfterResponse);
    return;
  }
  if (static_cast<int>(connections_.size()) >= options_.max_connections) {
    Answer(c, 503, "too_many_connections",
           "the server holds its limit of " + std::to_string(options_.max_connections) +
               " connections; retry later",
           GateStats::kConnectionLimit);
    return;
  }
  int& from_address = per_address_[c.peer];
  if (options_.max_connections_per_address > 0 &&
      from_address >= options_.max_connections_per_address) {
    Answer(c, 503, "too_many_connections",
           "this address holds its limit of " +
               std::to_string(options_.max_connections_per_address) +
               " connections; close some or retry later",
           GateStats::kAddressLimit);
    return;
  }
  ++from_address;
  c.tracked = true;
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP;
  ev.data.ptr = &c;
  c.in_epoll = ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev) == 0;
  connections_.emplace(fd, std::move(owned));
  if (!c.in_epoll) Close(c, GateStats::kClientClosed);
}

void ConnectionGate::OnReadable(Connection& c) {
  char buffer[kReadChunkBytes];
  std::size_t total = 0;
  while (total < kMaxReadPerEvent) {
    const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n == 0) {
      c.peer_closed = true;
      break;
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      Close(c, GateStats::kClientClosed);
      return;
    }
    total += static_cast<std::size_t>(n);
    c.last_read = Clock::now();
    if (c.phase == Connection::Phase::kDiscard) {
      c.discard_left -= std::min<uint64_t>(c.discard_left, static_cast<uint64_t>(n));
      if (c.discard_left == 0) break;
      continue;
    }
    if (c.phase == Connection::Phase::kIdle) {
      c.phase = Connection::Phase::kHead;
      c.request_start = c.last_read;
    }
    c.input.append(buffer, static_cast<std::size_t>(n));
    Account(c, std::max<uint64_t>(c.input.size(), c.reserve));
    if (buffered_bytes_ > options_.max_buffered_bytes) {
      Answer(c, 503, "server_busy", "the server buffers too many requests; retry later",
             GateStats::kBufferLimit);
      return;
    }
  }
  if (c.peer_closed && c.in_epoll) {
    // Level-triggered epoll would report the end of input again and again.
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, c.fd, nullptr);
    c.in_epoll = false;
  }
  Advance(c);
}

void ConnectionGate::Advance(Connection& c) {
  using Phase = Connection::Phase;
  if (c.phase == Phase::kWorker) return;
  if (c.phase == Phase::kDiscard) {
    if (c.discard_left == 0) {
      Answer(
          c, 413, "payload_too_large",
          "request body is over the limit of " + std::to_string(options_.max_body_bytes) + " bytes",
          GateStats::kBodyTooLarge);
    } else if (c.peer_closed) {
      Close(c, GateStats::kClientClosed);
    }
    return;
  }
  if (c.input.empty()) {
    if (c.peer_closed) Close(c, GateStats::kClientClosed);
    return;
  }
  if (c.phase == Phase::kIdle) {  // pipelined bytes that came with the last request
    c.phase = Phase::kHead;
    c.request_start = c.last_read = Clock::now();
  }
  const bool had_head = c.framer.head_complete();
  const RequestFramer::Status status = c.framer.Scan(c.input);
  if (!had_head && c.framer.head_complete()) {
    c.phase = Phase::kBody;
    c.body_start = Clock::now();
    if (status != RequestFramer::Status::kBodyTooLarge && !c.framer.chunked()) {
      c.reserve = c.framer.head_bytes() + c.framer.content_length();
      Account(c, std::max<uint64_t>(c.input.size(), c.reserve));
      if (buffered_bytes_ > options_.max_buffered_bytes) {
        Answer(c, 503, "server_busy", "the server buffers too many requests; retry later",
               GateStats::kBufferLimit);
        return;
      }
    }
  }
  switch (status) {
    case RequestFramer::Status::kRefused:
      Answer(c, c.framer.error().status, c.framer.error().code, c.framer.error().message,
             c.framer.error().status == 431 ? GateStats::kHeadTooLarge : GateStats::kBadFraming);
      return;
    case RequestFramer::Status::kBodyTooLarge:
      // A client waiting for 100 Continue has not sent the body: answer now, and it never
      // will. Chunks have no length to read to: answer now too.
      if (c.framer.TakeContinueRequest() || c.framer.chunked()) {
        c.discard_left = 0;
      } else {
        const uint64_t have = c.input.size() - c.framer.head_bytes();
        c.discard_left = c.framer.content_length() - std::min(have, c.framer.content_length());
      }
      c.phase = Phase::kDiscard;
      c.input.clear();
      c.reserve = 0;
      Account(c, 0);
      Advance(c);
      return;
    case RequestFramer::Status::kComplete:
      Dispatch(c);
      return;
    case RequestFramer::Status::kIncomplete:
      if (c.framer.TakeContinueRequest()) SendBestEffort(c.fd, "HTTP/1.1 100 Continue\r\n\r\n");
      if (c.peer_closed) Close(c, GateStats::kClientClosed);
      return;
  }
}

void ConnectionGate::Dispatch(Connection& c) {
  if (c.in_epoll) {
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, c.fd, nullptr);
    c.in_epoll = false;
  }
  c.phase = Connection::Phase::kWorker;
  const bool close_connection =
      drain_seen_ || c.peer_closed || c.served + 1 >= options_.max_requests_per_connection;
  Connection* connection = &c;
  workers_->enqueue(
      [this, connection, close_connection] { ServeOnWorker(connection, close_connection); });
}

void ConnectionGate::ServeOnWorker(Connection* c, bool close_connection) {
  const std::size_t request_bytes = c->framer.request_bytes();
  bool keep = false;
  try {
    GateStream stream(c->fd, c->input, request_bytes, options_.write_timeout,
                      options_.body_min_bytes_per_s);
    bool connection_closed = false;
    const bool ok = serve_(stream, close_connection, connection_closed);
    // A request httplib read differently from the framing (it stopped early on an error, or
    // left a GET's body unread) leaves the connection's position unknown: close it.
    keep = ok && !connection_closed && !close_connection && !stream.write_failed() &&
           stream.consumed() == request_bytes;
  } catch (...) {
    keep = false;
  }
  c->keep = keep;
  {
    std::lock_guard lock(mutex_);
    returned_.push_back(c);
  }
  Wake();
}

void ConnectionGate::Returned(Connection& c) {
  if (!c.keep || drain_seen_) {
    Close(c, GateStats::kAfterResponse);
    return;
  }
  c.input.erase(0, c.framer.request_bytes());
  c.reserve = 0;
  Account(c, c.input.size());
  c.framer = RequestFramer(FramingLimits{.max_head_bytes = options_.max_head_bytes,
                                         .max_body_bytes = options_.max_body_bytes});
  ++c.served;
  c.phase = Connection::Phase::kIdle;
  c.idle_since = c.last_read = Clock::now();
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP;
  ev.data.ptr = &c;
  c.in_epoll = ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, c.fd, &ev) == 0;
  if (!c.in_epoll) {
    Close(c, GateStats::kClientClosed);
    return;
  }
  Advance(c);
}

Clock::time_point ConnectionGate::Deadline(const Connection& c) const {
  using Phase = Connection::Phase;
  switch (c.phase) {
    case Phase::kIdle:
      return c.idle_since + options_.idle_timeout;
    case Phase::kHead:
      return std::min(c.request_start + options_.header_timeout,
                      c.last_read + options_.read_timeout);
    case Phase::kBody:
    case Phase::kDiscard: {
      // The allowance plus the body's size at the minimum rate: the announced length, or for
      // chunks what has come so far (each chunk earns its own time), bounded by the limit.
      const uint64_t size = std::min<uint64_t>(
          options_.max_body_bytes,
          c.framer.chunked() ? c.framer.body_bytes_seen() : c.framer.content_length());
      const auto earned = std::chrono::microseconds(
          size * 1'000'000 / std::max<uint64_t>(1, options_.body_min_bytes_per_s));
      return std::min(c.body_start + options_.body_timeout + earned,
                      c.last_read + options_.read_timeout);
    }
    case Phase::kWorker:
      break;
  }
  return Clock::time_point::max();
}

void ConnectionGate::Sweep(Clock::time_point now) {
  using Phase = Connection::Phase;
  int64_t idle = 0, reading = 0, in_worker = 0;
  std::vector<Connection*> expired;
  for (auto& [fd, owned] : connections_) {
    Connection& c = *owned;
    if (c.phase == Phase::kWorker) {
      ++in_worker;
      continue;
    }
    ++(c.phase == Phase::kIdle ? idle : reading);
    if ((drain_seen_ && c.phase == Phase::kIdle) || now >= Deadline(c)) expired.push_back(&c);
  }
  idle_ = idle;
  reading_ = reading;
  in_worker_ = in_worker;
  for (Connection* c : expired) {
    const bool stalled = now >= c->last_read + options_.read_timeout;
    const std::string stall =
        "stalled: nothing came for " + SecondsText(options_.read_timeout) + " (read timeout)";
    switch (c->phase) {
      case Phase::kIdle:
        Close(*c, drain_seen_ ? GateStats::kAfterResponse : GateStats::kIdleTimeout);
        break;
      case Phase::kHead:
        Answer(*c, 408, "header_timeout",
               "the request head " +
                   (stalled ? stall
                            : "was not complete within " + SecondsText(options_.header_timeout) +
                                  " (header timeout)"),
               GateStats::kHeaderTimeout);
        break;
      default:
        Answer(*c, 408, "body_timeout",
               "the request body " +
                   (stalled ? stall
                            : "was not complete within " + SecondsText(options_.body_timeout) +
                                  " plus its size at " +
                                  std::to_string(options_.body_min_bytes_per_s / 1024) +
                                  " KiB/s (body timeout and minimum rate)"),
               GateStats::kBodyTimeout);
        break;
    }
  }
}

void ConnectionGate::Answer(Connection& c, int status, const std::string& code,
                            const std::string& message, int reason) {
  const nlohmann::json error = {
      {"error", {{"code", code}, {"message", message}, {"field", nullptr}}}};
  const std::string body =
      error.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::string head = "HTTP/1.1 " + std::to_string(status) + " " + StatusText(status) +
                     "\r\nContent-Type: " + kJsonType +
                     "\r\nContent-Length: " + std::to_string(body.size()) +
                     "\r\nConnection: close\r\n";
  if (status == 503) head += "Retry-After: " + std::to_string(kRetryAfterS) + "\r\n";
  SendBestEffort(c.fd, head + options_.extra_headers + "\r\n" + body);
  if (options_.log) LogAnswer(c, status, code, reason);
  Close(c, reason);
}

void ConnectionGate::LogAnswer(const Connection& c, int status, const std::string& code,
                               int reason) {
  const auto now = Clock::now();
  if (now - last_logged_[reason] < kLogInterval) {
    ++unlogged_[reason];
    return;
  }
  std::string more;
  if (unlogged_[reason] > 0) {
    more = " (and " + std::to_string(unlogged_[reason]) + " more since the last such line)";
  }
  const std::string& method = c.framer.method();
  const std::string& target = c.framer.target();
  std::fprintf(stderr, "%s %s %d gate: %s from %s%s\n",
               method.empty() ? "-" : LogSafe(method).c_str(),
               target.empty() ? "-" : LogSafe(target).c_str(), status, code.c_str(), c.peer.c_str(),
               more.c_str());
  last_logged_[reason] = now;
  unlogged_[reason] = 0;
}

void ConnectionGate::Close(Connection& c, int reason) {
  ++closed_[reason];
  if (c.in_epoll) ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, c.fd, nullptr);
  char sink[4096];
  for (std::size_t dropped = 0; dropped < kMaxDrainAtClose;) {
    const ssize_t n = ::recv(c.fd, sink, sizeof sink, MSG_DONTWAIT);
    if (n <= 0) break;
    dropped += static_cast<std::size_t>(n);
  }
  ::close(c.fd);
  c.input.clear();
  c.reserve = 0;
  Account(c, 0);
  if (c.tracked) {
    auto it = per_address_.find(c.peer);
    if (it != per_address_.end() && --it->second <= 0) per_address_.erase(it);
    connections_.erase(c.fd);  // destroys c: nothing may touch it after this
  }
}

void ConnectionGate::Account(Connection& c, uint64_t want) {
  buffered_bytes_ = buffered_bytes_ - c.accounted + want;
  c.accounted = want;
  buffered_ = static_cast<int64_t>(buffered_bytes_);
}

}  // namespace srblab::server
