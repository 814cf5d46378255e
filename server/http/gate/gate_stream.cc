// GateStream (gate_stream.h).
#include "gate_stream.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace srblab::server {

std::string SocketAddress(int fd, bool peer, int* port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  const int rc = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len)
                      : ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  if (rc != 0) return "";
  char host[NI_MAXHOST];
  char service[NI_MAXSERV];
  if (::getnameinfo(reinterpret_cast<sockaddr*>(&addr), len, host, sizeof host, service,
                    sizeof service, NI_NUMERICHOST | NI_NUMERICSERV) != 0) {
    return "";
  }
  if (port) *port = std::atoi(service);
  return host;
}

GateStream::GateStream(int fd, const std::string& input, std::size_t request_bytes,
                       std::chrono::milliseconds write_timeout, uint64_t min_send_bytes_per_s)
    : fd_(fd),
      input_(input),
      request_bytes_(std::min(request_bytes, input.size())),
      start_(std::chrono::steady_clock::now()),
      write_timeout_(write_timeout),
      min_send_bytes_per_s_(std::max<uint64_t>(1, min_send_bytes_per_s)) {}

ssize_t GateStream::read(char* ptr, size_t size) {
  const std::size_t n = std::min(size, request_bytes_ - consumed_);
  if (n == 0) return -1;
  std::memcpy(ptr, input_.data() + consumed_, n);
  consumed_ += n;
  return static_cast<ssize_t>(n);
}

bool GateStream::WaitWritable() const {
  using namespace std::chrono;
  // Each byte already sent earns time at the minimum rate: a large response to a client that
  // reads at a fair pace is never cut, a trickling reader is.
  const auto deadline =
      start_ + write_timeout_ + microseconds(sent_ * 1'000'000 / min_send_bytes_per_s_);
  while (true) {
    const auto left = duration_cast<milliseconds>(deadline - steady_clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd_, POLLOUT, 0};
    const int rc = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (rc < 0 && errno == EINTR) continue;
    if (rc < 0) return false;
    if (rc == 0) continue;
    return (p.revents & (POLLERR | POLLHUP | POLLNVAL)) == 0;
  }
}

bool GateStream::is_writable() const { return !write_failed_ && WaitWritable(); }

ssize_t GateStream::write(const char* ptr, size_t size) {
  while (!write_failed_) {
    const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n >= 0) {
      sent_ += static_cast<uint64_t>(n);
      return n;
    }
    if (errno == EINTR) continue;
    if ((errno != EAGAIN && errno != EWOULDBLOCK) || !WaitWritable()) write_failed_ = true;
  }
  return -1;
}

void GateStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  ip = SocketAddress(fd_, true, &port);
}

void GateStream::get_local_ip_and_port(std::string& ip, int& port) const {
  ip = SocketAddress(fd_, false, &port);
}

}  // namespace srblab::server
