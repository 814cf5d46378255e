// The srblab binary (SRBLAB_BINARY, from CMake) as a child process, for what an in-process
// server cannot show: SIGKILL, SIGTERM and the exit status, startup errors. Started with
// `serve --port 0 --quiet`; the port is read from the "listening on http://HOST:PORT" line on
// its stdout; stderr goes to a file. The destructor SIGKILLs a child still alive.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace srblab::server::testing {

class ChildServer {
 public:
  // `srblab serve --port 0 --quiet --data-dir DATA_DIR ARGS...` as an argument vector.
  static std::vector<std::string> ServeArgs(const std::filesystem::path& data_dir,
                                            const std::vector<std::string>& args = {}) {
    std::vector<std::string> argv = {SRBLAB_BINARY, "serve",      "--port",         "0",
                                     "--quiet",     "--data-dir", data_dir.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

  // Starts argv[0] (a path, not looked up in PATH) with stderr to `stderr_file`.
  ChildServer(std::vector<std::string> argv, const std::filesystem::path& stderr_file) {
    std::vector<char*> cargv;
    for (auto& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    int out[2];
    if (::pipe(out) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, argv[0].c_str(), &actions, nullptr, cargv.data(), environ) != 0) {
      pid_ = -1;
    }
    posix_spawn_file_actions_destroy(&actions);
    ::close(out[1]);
    stdout_fd_ = out[0];
    stderr_file_ = stderr_file;
  }
  ~ChildServer() {
    if (pid_ > 0 && !exit_status_) {
      ::kill(pid_, SIGKILL);
      Wait(std::chrono::seconds(10));
    }
    if (stdout_fd_ >= 0) ::close(stdout_fd_);
  }
  ChildServer(const ChildServer&) = delete;
  ChildServer& operator=(const ChildServer&) = delete;

  // The port from the "listening on" line, or 0 if none came within `timeout` (startup error).
  int WaitForPort(std::chrono::milliseconds timeout = std::chrono::seconds(120)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    static const std::regex kListening("listening on http://([0-9.]+):([0-9]+)");
    while (stdout_fd_ >= 0) {
      std::smatch m;
      if (std::regex_search(stdout_, m, kListening)) {
        host_ = m[1].str();
        return std::stoi(m[2].str());
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return 0;
      pollfd p{stdout_fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return 0;
      char buf[512];
      const ssize_t n = ::read(stdout_fd_, buf, sizeof buf);
      if (n <= 0) return 0;  // the child closed stdout: it exited
      stdout_.append(buf, static_cast<std::size_t>(n));
    }
    return 0;
  }

  // The exit code (or 128 + signal) once the child ended, nullopt if not within `timeout`.
  std::optional<int> Wait(std::chrono::milliseconds timeout) {
    if (exit_status_) return exit_status_;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (pid_ > 0) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_status_;
      }
      if (r < 0 || std::chrono::steady_clock::now() > deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return std::nullopt;
  }

  void Signal(int sig) {
    if (pid_ > 0 && !exit_status_) ::kill(pid_, sig);
  }

  pid_t pid() const { return pid_; }
  const std::string& host() const { return host_; }
  std::string Stderr() const {
    std::ifstream in(stderr_file_);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::string stdout_, host_;
  std::filesystem::path stderr_file_;
  std::optional<int> exit_status_;
};

}  // namespace srblab::server::testing
