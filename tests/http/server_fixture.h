// A real srblab server for end-to-end tests: started in-process on a free loopback port with a
// temporary data directory, stopped (drained) in TearDown, like cpp-httplib's own ServerTest.
// Restart() keeps the data directory, which is how persistence is tested.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "srblab/http/http_server.h"
#include "temp_dir.h"
#include "wait_until.h"

namespace srblab::server::testing {

class ServerFixture : public ::testing::Test {
 protected:
  // Request log lines only when asked for (SRBLAB_TEST_LOG=1), to keep test output readable.
  ServerFixture() { options_.log_requests = std::getenv("SRBLAB_TEST_LOG") != nullptr; }

  void SetUp() override { Start(); }
  void TearDown() override { Stop(); }

  // Options every test server gets; tests adjust them before Start() or Restart().
  ServerOptions& options() { return options_; }

  void Start() {
    options_.host = "127.0.0.1";
    options_.port = 0;
    options_.data_dir = dir_.path() / "data";
    options_.drain_timeout = std::chrono::milliseconds(2000);
    server_ = std::make_unique<HttpServer>(options_);
    port_ = server_->Bind();
    thread_ = std::thread([s = server_.get()] { s->Serve(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(30, 0);
  }

  void Stop() {
    if (!server_) return;
    server_->Stop();
    thread_.join();
    server_.reset();
    client_.reset();
  }

  void Restart() {
    Stop();
    Start();
  }

  httplib::Client& client() { return *client_; }
  int port() const { return port_; }
  const std::filesystem::path& data_dir() const { return options_.data_dir; }

  httplib::Result PostJson(const std::string& path, const std::string& body,
                           const httplib::Headers& headers = {}) {
    return client_->Post(path.c_str(), headers, body, "application/json");
  }

  static nlohmann::json Json(const httplib::Result& r) {
    EXPECT_TRUE(r) << "no response: " << httplib::to_string(r.error());
    if (!r) return nullptr;
    try {
      return nlohmann::json::parse(r->body);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << r->body.substr(0, 200);
      return nullptr;
    }
  }

 private:
  TempDir dir_;
  ServerOptions options_;
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
  int port_ = 0;
};

// True if bytes start with the PNG signature and an IHDR chunk; sets width and height.
inline bool IsPng(const std::string& bytes, uint32_t* width = nullptr, uint32_t* height = nullptr) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 33 || bytes.compare(0, 8, reinterpret_cast<const char*>(kSignature), 8) != 0 ||
      bytes.compare(12, 4, "IHDR") != 0) {
    return false;
  }
  auto be32 = [&bytes](std::size_t at) {
    return (uint32_t(uint8_t(bytes[at])) << 24) | (uint32_t(uint8_t(bytes[at + 1])) << 16) |
           (uint32_t(uint8_t(bytes[at + 2])) << 8) | uint32_t(uint8_t(bytes[at + 3]));
  };
  if (width) *width = be32(16);
  if (height) *height = be32(20);
  return true;
}

}  // namespace srblab::server::testing
