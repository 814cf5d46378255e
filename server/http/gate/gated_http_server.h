// The HTTP front's narrow interface to cpp-httplib: an httplib::Server whose connections are
// held by the connection gate (connection_gate.h) instead of one pool thread each.
//
// Why it exists: cpp-httplib 0.11.4 gives each connection a pool thread for as long as it is
// open, and its timeouts are per read, so a few idle or trickling clients starved the pool
// (docs/RELIABILITY.md "Slow, idle and many clients"). The gate holds idle and partial
// connections on one epoll thread and hands a worker a connection only once a whole request is
// buffered (request_framing.h frames it; gate_stream.h is the worker's stream over those bytes).
//
// What it relies on in httplib 0.11.4 (tests/http/request_framing_test.cc pins the version and
// checks that httplib reads exactly the bytes framed here):
//   - httplib::Server::process_and_close_socket(socket_t), private and virtual: overridden, so
//     that the accept loop hands each accepted socket to the gate;
//   - httplib::Server::process_request(Stream&, bool close_connection, bool& connection_closed,
//     const std::function<void(Request&)>&), protected: called by the gate's workers on a
//     GateStream holding one whole request, which routes it through the handlers registered on
//     this server (Get/Post/..., the pre/post routing handlers, the error handler and logger);
//   - httplib::Server::new_task_queue and httplib::TaskQueue: the accept loop's hand-off runs
//     inline on the accept thread (it only queues the socket with the gate);
//   - httplib::Stream: the interface GateStream implements.
// An httplib upgrade must re-run tests/http/request_framing_test.cc and connection_gate_test.cc.
#pragma once

#include <httplib.h>

#include <functional>

#include "connection_gate.h"

namespace srblab::server {

// httplib's accept loop hands each socket to process_and_close_socket through its task queue:
// here the hand-off runs on the accept thread itself, since it only queues the socket.
class InlineTaskQueue final : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};

// httplib::Server with its per-connection loop replaced by the connection gate: the (private,
// virtual) process_and_close_socket gives the socket to the gate, and the gate's workers call
// the (protected) process_request on a GateStream holding one whole request.
class GatedHttpServer final : public httplib::Server {
 public:
  explicit GatedHttpServer(const GateOptions& options)
      : gate_(options,
              [this](httplib::Stream& stream, bool close_connection, bool& connection_closed) {
                return process_request(stream, close_connection, connection_closed, nullptr);
              }) {
    new_task_queue = [] { return new InlineTaskQueue; };
  }

  ConnectionGate& gate() { return gate_; }

 private:
  bool process_and_close_socket(socket_t sock) override {
    gate_.Admit(sock);
    return true;
  }

  ConnectionGate gate_;
};

}  // namespace srblab::server
