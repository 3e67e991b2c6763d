#include "tests/support/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace dpw::testing {

ChildProcess::ChildProcess(const std::vector<std::string>& argv,
                           const std::map<std::string, std::string>& env) {
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe2 failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(out[1], 1);
    dup2(err[1], 2);
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::fprintf(stderr, "exec %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  out_fd_ = out[0];
  err_fd_ = err[0];
}

ChildProcess::~ChildProcess() {
  if (!reaped_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    int st;
    waitpid(pid_, &st, 0);
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

void ChildProcess::Signal(int sig) {
  if (!reaped_) kill(pid_, sig);
}

// Reads available output until both pipes close, `needle` shows on stderr (stdout with
// `on_stdout`), or the deadline. Returns true iff the needle was seen (or both pipes
// closed when no needle).
bool ChildProcess::Pump(std::chrono::steady_clock::time_point deadline, const std::string* needle,
                        bool on_stdout) {
  char buf[65536];
  const std::string& watched = on_stdout ? result_.out : result_.err;
  while (out_fd_ >= 0 || err_fd_ >= 0) {
    if (needle && watched.find(*needle) != std::string::npos) return true;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd fds[2];
    int n = 0;
    if (out_fd_ >= 0) fds[n++] = {out_fd_, POLLIN, 0};
    if (err_fd_ >= 0) fds[n++] = {err_fd_, POLLIN, 0};
    const int rc = poll(fds, n, static_cast<int>(left.count()));
    if (rc < 0 && errno == EINTR) continue;
    if (rc <= 0) continue;
    for (int i = 0; i < n; ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t got = read(fds[i].fd, buf, sizeof buf);
      int* fd = fds[i].fd == out_fd_ ? &out_fd_ : &err_fd_;
      std::string& dst = fds[i].fd == out_fd_ ? result_.out : result_.err;
      if (got > 0) {
        dst.append(buf, static_cast<size_t>(got));
      } else if (got == 0 || (errno != EINTR && errno != EAGAIN)) {
        close(*fd);
        *fd = -1;
      }
    }
  }
  return needle ? watched.find(*needle) != std::string::npos : true;
}

bool ChildProcess::WaitForStderr(const std::string& needle, std::chrono::milliseconds timeout) {
  return Pump(std::chrono::steady_clock::now() + timeout, &needle, false);
}

bool ChildProcess::WaitForStdout(const std::string& needle, std::chrono::milliseconds timeout) {
  return Pump(std::chrono::steady_clock::now() + timeout, &needle, true);
}

ProcessResult ChildProcess::Wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!Pump(deadline, nullptr, false)) {
    result_.timed_out = true;
    kill(pid_, SIGKILL);
  }
  int st = 0;
  waitpid(pid_, &st, 0);
  reaped_ = true;
  if (WIFEXITED(st))
    result_.exit_code = WEXITSTATUS(st);
  else if (WIFSIGNALED(st))
    result_.exit_code = 128 + WTERMSIG(st);
  return result_;
}

ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::map<std::string, std::string>& env,
                         std::chrono::milliseconds timeout) {
  ChildProcess child(argv, env);
  return child.Wait(timeout);
}

}  // namespace dpw::testing
