#include "coordinator/service/local_workers.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "common/self_path.h"

namespace dpw {

LocalWorkers::~LocalWorkers() { Stop(std::chrono::seconds(5)); }

Status LocalWorkers::Start(int n, const std::string& bin, const std::vector<std::string>& args,
                           const std::map<std::string, std::string>& env) {
  const pid_t parent = getpid();
  for (int i = 0; i < n; ++i) {
    const pid_t pid = fork();
    if (pid < 0) return Status::IoError(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(bin.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      // Stop with the coordinator, whatever ends it (SIGKILL included); a terminal's ^C
      // goes to the coordinator, which stops the workers itself.
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(0);  // the coordinator died before prctl
      signal(SIGINT, SIG_IGN);
      execv(bin.c_str(), argv.data());
      std::fprintf(stderr, "error: exec %s: %s\n", bin.c_str(), std::strerror(errno));
      _exit(127);
    }
    pids_.push_back(pid);
    ++started_;
  }
  return Status::Ok();
}

int LocalWorkers::Reap() {
  for (auto it = pids_.begin(); it != pids_.end();) {
    int st;
    const pid_t r = waitpid(*it, &st, WNOHANG);
    if (r == *it || (r < 0 && errno == ECHILD)) {
      it = pids_.erase(it);
    } else {
      ++it;
    }
  }
  return static_cast<int>(pids_.size());
}

void LocalWorkers::Stop(std::chrono::milliseconds timeout, std::chrono::milliseconds grace) {
  if (pids_.empty()) return;
  // Children exit within a job episode of SIGTERM (or of a shutdown message); wait for
  // each with the deadline, polling every 2 ms.
  auto wait_until = [&](std::chrono::steady_clock::time_point deadline) {
    while (Reap() > 0 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  if (grace.count() > 0) wait_until(std::chrono::steady_clock::now() + grace);
  for (pid_t p : pids_) kill(p, SIGTERM);
  wait_until(std::chrono::steady_clock::now() + timeout);
  for (pid_t p : pids_) kill(p, SIGKILL);
  for (pid_t p : pids_) {
    int st;
    waitpid(p, &st, 0);
  }
  pids_.clear();
}

StatusOr<std::string> FindWorkerBinary() {
  if (const char* e = std::getenv("DPW_WORKER"); e && *e) {
    if (access(e, X_OK) == 0) return std::string(e);
    return Status::NotFound(std::string("$DPW_WORKER=") + e + " is not an executable");
  }
  if (const std::string dir = ExecutableDir(); !dir.empty()) {
    for (const std::string& c : {dir + "/dpw-worker", dir + "/../worker/dpw-worker"})
      if (access(c.c_str(), X_OK) == 0) return c;
  }
  if (const char* path = std::getenv("PATH")) {
    std::string p(path);
    size_t start = 0;
    while (start <= p.size()) {
      const size_t end = std::min(p.find(':', start), p.size());
      const std::string c = p.substr(start, end - start) + "/dpw-worker";
      if (access(c.c_str(), X_OK) == 0) return c;
      start = end + 1;
    }
  }
  return Status::NotFound("dpw-worker not found (set $DPW_WORKER)");
}

}  // namespace dpw
