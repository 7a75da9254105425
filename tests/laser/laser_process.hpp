// A child process for integration tests: argv, stdin/stdout pipes, read a line with a
// deadline, signal and reap it by its own pid (never by name).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace ramanbench::test {

class ChildProcess {
 public:
  explicit ChildProcess(std::vector<std::string> argv);
  ~ChildProcess();  // SIGKILL + reap if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  [[nodiscard]] bool started() const { return pid_ > 0; }
  [[nodiscard]] int pid() const { return pid_; }
  // The next stdout line, or nullopt at EOF or after `timeout`.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  // Lines until one contains `needle` (returned), within `timeout`.
  std::optional<std::string> wait_for(const std::string& needle, std::chrono::milliseconds timeout);
  void write_stdin(const std::string& text);
  void signal(int sig);
  // Exit code (128 + signal if killed), or nullopt if it did not end within `timeout`.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  [[nodiscard]] const std::string& output() const { return all_; }

 private:
  int pid_ = -1;
  int out_fd_ = -1;
  int in_fd_ = -1;
  std::string buffer_;
  std::string all_;
  std::optional<int> status_;
};

// Runs to completion (bounded); returns exit code and combined stdout+stderr.
struct RunResult {
  int exit_code = -1;
  std::string output;
};
RunResult run_command(const std::vector<std::string>& argv,
                      std::chrono::milliseconds timeout = std::chrono::seconds(10));

}  // namespace ramanbench::test
