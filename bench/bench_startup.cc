// dpw-bench-startup: what starting a process costs, against the floor of an empty program
// linked with libddsc only. For each case, the median of N starts (interleaved: one start
// of every case per round) of the wall time and the peak resident memory (wait4's
// ru_maxrss), with the CPU time (user + system, less disturbed by a loaded machine than
// the wall time), and their ratios to the floor:
//   hello                    bench/startup_hello.c
//   hello + participant      bench/startup_hello_participant.c (for reference)
//   dpw-worker --version
//   run-one, Treasure Hunt   a Figure-1 job: plain, λ = 0.5, init 1, 300 episodes
//   idle worker              `dpw-worker --loopback` until it logs "serving" (the time to
//                            that line; its VmRSS then), then SIGTERM
//   run-one, room3d          one 1-episode job: the cost of loading the room3d module
// With --baseline-worker OTHER, the four dpw-worker cases again with another build (e.g.
// one from before the room3d module), in the same rounds.
// Usage: dpw-bench-startup [--runs N] [--worker PATH] [--hello PATH] [--baseline-worker PATH]
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_util.h"
#include "idl/protocol.h"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

// One measured start. Value type.
struct Sample {
  double wall_ms = 0.0;
  double cpu_ms = 0.0;  // user + system, all threads
  double rss_mib = 0.0;
  bool ok = false;
};

// One kind of start: its argv and whether it is a server measured at its "serving" line.
struct Case {
  Case(std::string n, std::vector<std::string> a, bool idle = false)
      : name(std::move(n)), argv(std::move(a)), idle_server(idle) {}
  std::string name;
  std::vector<std::string> argv;
  bool idle_server = false;
  std::vector<double> wall, cpu, rss;  // the successful starts' samples
  int failures = 0;
};

std::vector<char*> Argv(const std::vector<std::string>& args) {
  std::vector<char*> v;
  for (const auto& a : args) v.push_back(const_cast<char*>(a.c_str()));
  v.push_back(nullptr);
  return v;
}

// Returns VmRSS of `pid` in MiB (0 when unreadable).
double VmRssMib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return 0.0;
}

// Returns the CPU time of every thread of the running `pid` so far, ms (schedstat: ns).
double CpuMsSoFar(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  double ns = 0.0;
  std::error_code ec;
  for (const auto& t : std::filesystem::directory_iterator(dir, ec)) {
    std::ifstream in(t.path() / "schedstat");
    double on_cpu = 0.0;
    if (in >> on_cpu) ns += on_cpu;
  }
  return ns / 1e6;
}

double Ms(const timeval& t) {
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_usec);
}

// Runs `argv` to its end (stdout and stderr to /dev/null).
Sample RunToEnd(const std::vector<std::string>& argv) {
  Sample s;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  auto args = Argv(argv);
  pid_t pid = -1;
  const auto t0 = Clock::now();
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return s;
  int status = 0;
  rusage ru{};
  if (wait4(pid, &status, 0, &ru) != pid) return s;
  s.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  s.cpu_ms = Ms(ru.ru_utime) + Ms(ru.ru_stime);
  s.rss_mib = static_cast<double>(ru.ru_maxrss) / 1024.0;
  s.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return s;
}

// Starts the server `argv`, waits (30 s at most) for "serving" on its stderr, takes its
// VmRSS, then stops it with SIGTERM.
Sample RunUntilServing(const std::vector<std::string>& argv) {
  Sample s;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return s;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  auto args = Argv(argv);
  pid_t pid = -1;
  const auto t0 = Clock::now();
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    return s;
  }
  const auto deadline = t0 + std::chrono::seconds(30);
  std::string err;
  bool serving = false;
  while (!serving && Clock::now() < deadline) {
    pollfd p{fds[0], POLLIN, 0};
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (poll(&p, 1, static_cast<int>(left > 0 ? left : 0)) <= 0) continue;
    char buf[4096];
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n <= 0) break;
    err.append(buf, static_cast<size_t>(n));
    serving = err.find("serving") != std::string::npos;
  }
  if (serving) {
    s.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    s.rss_mib = VmRssMib(pid);
    s.cpu_ms = CpuMsSoFar(pid);
    s.ok = s.rss_mib > 0.0;
  } else {
    std::fprintf(stderr, "bench: %s did not log \"serving\" within 30 s: %s\n", args[0],
                 err.c_str());
  }
  kill(pid, SIGTERM);
  close(fds[0]);  // a late log line gets EPIPE, not a stall
  int status = 0;
  waitpid(pid, &status, 0);
  return s;
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::vector<Case> WorkerCases(const std::string& worker, const std::string& tag, int domain) {
  std::vector<Case> c;
  c.emplace_back("dpw-worker --version" + tag, std::vector<std::string>{worker, "--version"});
  c.emplace_back("run-one, Treasure Hunt fig-1 job" + tag,
                 std::vector<std::string>{worker, "run-one", "--task", "treasure_hunt", "--variant",
                                          "plain", "--lambda", "0.5", "--init", "1", "--seed", "1",
                                          "--episodes", "300", "-q"});
  c.emplace_back("idle worker, at \"serving\"" + tag,
                 std::vector<std::string>{worker, "--loopback", "--domain", std::to_string(domain),
                                          "--service", "bench-startup-" + std::to_string(getpid())},
                 true);
  c.emplace_back("run-one, room3d 1-episode job" + tag,
                 std::vector<std::string>{worker, "run-one", "--task", "room3d", "--lambda", "0.5",
                                          "--seed", "1", "--episodes", "1", "-q"});
  return c;
}

// The command line: starts per case and the programs to start.
struct Flags {
  int runs = 15;
  std::string worker = DPW_WORKER_BIN, hello = DPW_HELLO_BIN, hello_dds = DPW_HELLO_DDS_BIN,
              baseline;
};

// Reads the flags into *f; false (after the usage line) on an unknown or incomplete one.
bool ParseFlags(int argc, char** argv, Flags* f) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--runs" && has) {
      f->runs = std::atoi(argv[++i]);
    } else if (a == "--worker" && has) {
      f->worker = argv[++i];
    } else if (a == "--hello" && has) {
      f->hello = argv[++i];
    } else if (a == "--baseline-worker" && has) {
      f->baseline = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: dpw-bench-startup [--runs N] [--worker PATH] [--hello PATH] "
                   "[--baseline-worker PATH]\n");
      return false;
    }
  }
  return true;
}

// Starts every case once a round for `runs` rounds, keeping each start's figures.
void RunRounds(int runs, std::vector<Case>* cases) {
  for (int r = 0; r < runs; ++r) {
    for (Case& c : *cases) {
      const Sample s = c.idle_server ? RunUntilServing(c.argv) : RunToEnd(c.argv);
      if (!s.ok) {
        ++c.failures;
        continue;
      }
      c.wall.push_back(s.wall_ms);
      c.cpu.push_back(s.cpu_ms);
      c.rss.push_back(s.rss_mib);
    }
  }
}

// Prints a line per case (medians and their ratios to the first case, the floor); returns
// the number of cases with a failed start, or -1 when the floor never ran.
int PrintCases(const std::vector<Case>& cases, int runs) {
  const Case& h = cases[0];
  if (h.wall.empty()) return -1;
  const double hw = dpw::bench::Median(h.wall), hc = dpw::bench::Median(h.cpu),
               hr = dpw::bench::Median(h.rss);
  int failed = 0;
  for (const Case& c : cases) {
    if (c.wall.empty()) {
      std::printf("%-46s  failed every start\n", c.name.c_str());
      ++failed;
      continue;
    }
    const double w = dpw::bench::Median(c.wall), u = dpw::bench::Median(c.cpu),
                 m = dpw::bench::Median(c.rss);
    std::printf("%-46s %8.1f %7.2f %8.1f %7.2f %8.1f %7.2f", c.name.c_str(), w, w / hw, u,
                hc > 0.0 ? u / hc : 0.0, m, m / hr);
    if (c.failures > 0) std::printf("   (%d of %d starts failed)", c.failures, runs);
    std::printf("\n");
    failed += c.failures > 0;
  }
  return failed;
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  if (!ParseFlags(argc, argv, &f)) return 2;
  if (f.runs < 1) {
    std::fprintf(stderr, "error: --runs must be >= 1\n");
    return 2;
  }
  // Loopback only, in a domain of this run's own (no coordinator sends it jobs).
  const std::string dds = dpw::dds::LoopbackConfig(8);
  setenv("CYCLONEDDS_URI", dds.c_str(), 1);
  const int domain = 1 + static_cast<int>(getpid() % 200);

  std::vector<Case> cases;
  cases.emplace_back("libddsc-only hello", std::vector<std::string>{f.hello});
  // For reference: what joining a DDS domain alone costs (an idle worker does that too).
  cases.emplace_back("hello + one DDS participant",
                     std::vector<std::string>{f.hello_dds, std::to_string(domain)});
  for (auto& c : WorkerCases(f.worker, "", domain)) cases.push_back(c);
  if (!f.baseline.empty())
    for (auto& c : WorkerCases(f.baseline, "  [baseline]", domain)) cases.push_back(c);

  const std::string load0 = LoadAverage();
  RunRounds(f.runs, &cases);
  const std::string load1 = LoadAverage();

  std::printf(
      "dpw-bench-startup: median of %d starts per case, interleaved; %ld cores, "
      "load average %s (start) / %s (end)\n",
      f.runs, sysconf(_SC_NPROCESSORS_ONLN), load0.c_str(), load1.c_str());
  std::printf("worker: %s\n", f.worker.c_str());
  if (!f.baseline.empty()) std::printf("baseline: %s\n", f.baseline.c_str());
  std::printf("%-46s %8s %7s %8s %7s %8s %7s\n", "case", "wall ms", "x hello", "CPU ms", "x hello",
              "RSS MiB", "x hello");
  const int failed = PrintCases(cases, f.runs);
  if (failed < 0) {
    std::fprintf(stderr, "error: %s never ran\n", f.hello.c_str());
    return 1;
  }
  std::printf(
      "(idle worker: wall = start to its \"serving\" line, CPU and RSS = its CPU time and "
      "VmRSS then; others: start to exit, RSS = peak)\n");
  return failed > 0 ? 1 : 0;
}
