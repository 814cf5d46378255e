// The httplib::Stream a worker serves one request on (connection_gate.h): reads come from the
// request bytes the gate has already buffered, and never from the socket, so a worker cannot
// wait on a slow client while it reads; writes go to the socket under a deadline for the whole
// response (write timeout plus its size at a minimum rate), so a client that reads slowly cannot
// hold a worker for longer either.
#pragma once

#include <httplib.h>

#include <chrono>
#include <cstdint>
#include <string>

namespace srblab::server {

// The numeric address of a socket's peer (or, with peer = false, its own), "" if unknown, and
// its port.
std::string SocketAddress(int fd, bool peer, int* port = nullptr);

class GateStream final : public httplib::Stream {
 public:
  // `input` holds at least `request_bytes` bytes, the request's; it must outlive the stream.
  GateStream(int fd, const std::string& input, std::size_t request_bytes,
             std::chrono::milliseconds write_timeout, uint64_t min_send_bytes_per_s);

  bool is_readable() const override { return consumed_ < request_bytes_; }
  bool is_writable() const override;
  // At most the request's bytes; past them -1, which httplib takes as a read error (a body it
  // wants beyond the framing, such as a POST without Content-Length, is then a 400 at once).
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return fd_; }

  std::size_t consumed() const { return consumed_; }
  bool write_failed() const { return write_failed_; }

 private:
  // Waits until the socket takes more bytes or the response's deadline passes.
  bool WaitWritable() const;

  int fd_;
  const std::string& input_;
  std::size_t request_bytes_;
  std::size_t consumed_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::milliseconds write_timeout_;
  uint64_t min_send_bytes_per_s_;
  uint64_t sent_ = 0;
  bool write_failed_ = false;
};

}  // namespace srblab::server
