// Child processes for integration tests: start with captured output, signal, wait with
// a deadline (never sleep-polling for an event the child reports).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace dpw::testing {

// The outcome of a finished child. exit_code is the exit status, or 128 + signal.
struct ProcessResult {
  int exit_code = -1;
  bool timed_out = false;
  std::string out;
  std::string err;
};

// A child process whose stdout and stderr are captured into memory. Killed (SIGKILL)
// and reaped on destruction if still running. Not copyable.
class ChildProcess {
 public:
  // Starts argv[0] (a path) with `argv`, the parent's environment plus `env`.
  ChildProcess(const std::vector<std::string>& argv,
               const std::map<std::string, std::string>& env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Returns the child's pid.
  pid_t pid() const { return pid_; }
  // Sends `sig` to the child.
  void Signal(int sig);
  // Reads output until `needle` appears on stderr or the deadline passes; returns
  // whether it appeared. Output read so far is kept.
  bool WaitForStderr(const std::string& needle, std::chrono::milliseconds timeout);
  // The same for stdout.
  bool WaitForStdout(const std::string& needle, std::chrono::milliseconds timeout);
  // Returns the output read so far.
  const ProcessResult& output() const { return result_; }
  // Waits for the child to exit (reading its output) up to `timeout`; on timeout kills it
  // and sets timed_out. Returns the result.
  ProcessResult Wait(std::chrono::milliseconds timeout);

 private:
  bool Pump(std::chrono::steady_clock::time_point deadline, const std::string* needle,
            bool on_stdout);
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1;
  bool reaped_ = false;
  ProcessResult result_;
};

// Runs a child to completion (up to `timeout`) and returns its result.
ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::map<std::string, std::string>& env = {},
                         std::chrono::milliseconds timeout = std::chrono::seconds(120));

}  // namespace dpw::testing
