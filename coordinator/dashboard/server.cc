#include "coordinator/dashboard/server.h"

#include <httplib.h>
#include <sys/random.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <thread>
#include <utility>

#include "coordinator/dashboard/api.h"
#include "coordinator/dashboard/assets.h"

namespace dpw::dashboard {
namespace {

constexpr char kTokenCookie[] = "dpw_token";
// Threads serving connections: enough for many open pages holding keep-alive connections
// (an idle one waits in poll(), costing nothing); answers are computed once for all of
// them (ReplyCache).
constexpr size_t kServerThreads = 32;
// How much nicer than the process the serving threads run: on a busy machine the sweep
// they share it with (in the same process, or another) comes first.
constexpr int kServerNice = 10;

// Lowers the calling thread's priority by kServerNice, once per thread (Linux: the nice
// value is a thread's own; the threads it starts inherit it).
void YieldToTheSweep() {
  thread_local bool lowered = false;
  if (lowered) return;
  lowered = true;
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int nice = getpriority(PRIO_PROCESS, tid);
  if (errno == 0) (void)setpriority(PRIO_PROCESS, tid, std::min(19, nice + kServerNice));
}

// Returns the token a request carries (query, bearer header or cookie), "" when none.
std::string RequestToken(const httplib::Request& req) {
  if (req.has_param("token")) return req.get_param_value("token");
  const std::string auth = req.get_header_value("Authorization");
  if (auth.rfind("Bearer ", 0) == 0) return auth.substr(7);
  const std::string cookies = req.get_header_value("Cookie");
  const std::string key = std::string(kTokenCookie) + "=";
  for (size_t i = 0; i < cookies.size();) {
    size_t j = cookies.find(';', i);
    if (j == std::string::npos) j = cookies.size();
    size_t b = cookies.find_first_not_of(' ', i);
    if (b != std::string::npos && b < j && cookies.compare(b, key.size(), key) == 0)
      return cookies.substr(b + key.size(), j - b - key.size());
    i = j + 1;
  }
  return "";
}

// Compares in time independent of where the strings differ.
bool SameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

void Send(httplib::Response& res, const Reply& r) {
  res.status = r.status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(r.body, r.content_type + "; charset=utf-8");
}

}  // namespace

bool IsLoopbackAddress(const std::string& bind) {
  return bind == "localhost" || bind == "::1" || bind.rfind("127.", 0) == 0;
}

StatusOr<std::string> MakeToken() {
  unsigned char b[16];
  if (getrandom(b, sizeof b, 0) != static_cast<ssize_t>(sizeof b))
    return Status::IoError("getrandom failed: cannot make a dashboard token");
  static const char hex[] = "0123456789abcdef";
  std::string t;
  for (unsigned char c : b) {
    t += hex[c >> 4];
    t += hex[c & 15];
  }
  return t;
}

struct Server::Impl {
  ServerOptions opt;
  Api api;
  httplib::Server http;
  std::thread thread;
  int port = 0;

  explicit Impl(ServerOptions o) : opt(std::move(o)), api(opt.db, opt.keys_of) {}

  // False (and a 401 sent) when a token is required and the request lacks it.
  bool Authorized(const httplib::Request& req, httplib::Response& res) {
    YieldToTheSweep();
    if (opt.token.empty()) return true;
    if (SameToken(RequestToken(req), opt.token)) {
      if (req.has_param("token"))
        res.set_header("Set-Cookie", std::string(kTokenCookie) + "=" + opt.token +
                                         "; HttpOnly; SameSite=Strict; Path=/");
      return true;
    }
    Send(res, ErrorReply(401, "a token is required: open the URL the dashboard printed"));
    return false;
  }

  void Routes() {
    http.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                              {"Referrer-Policy", "no-referrer"},
                              {"Content-Security-Policy",
                               "default-src 'self'; img-src 'self' data:; style-src 'self'"}});
    http.Get(R"(/api/.*)", [this](const httplib::Request& req, httplib::Response& res) {
      if (!Authorized(req, res)) return;
      Query q;
      for (const auto& [k, v] : req.params)
        if (k != "token") q.emplace(k, v);
      Send(res, api.Handle(req.path, q));
    });
    auto page = [this](const httplib::Request& req, httplib::Response& res) {
      if (!Authorized(req, res)) return;
      const Asset* a = FindAsset(req.path.rfind("/static/", 0) == 0 ? req.path : "/");
      if (!a) {
        Send(res, ErrorReply(404, "no such file: " + req.path));
        return;
      }
      res.set_header("Cache-Control", "no-cache");
      res.set_content(reinterpret_cast<const char*>(a->data), a->size,
                      std::string(a->mime) + "; charset=utf-8");
    };
    // Every page is the same document; its script draws what the path names.
    http.Get("/", page);
    http.Get(R"(/sweep/[^/]+)", page);
    http.Get(R"(/job/[^/]+)", page);
    http.Get(R"(/static/[A-Za-z0-9._-]+)", page);
    http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
      if (res.status == 404 && res.body.empty())
        Send(res, ErrorReply(404, "no such page: " + req.path));
    });
  }
};

Server::Server(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

Server::~Server() { Stop(); }

StatusOr<std::unique_ptr<Server>> Server::Start(ServerOptions opt) {
  if (opt.token.empty() && !IsLoopbackAddress(opt.bind)) {
    auto t = MakeToken();
    if (!t.ok()) return t.status();
    opt.token = *t;
  }
  auto impl = std::make_shared<Impl>(std::move(opt));
  Impl& m = *impl;
  // The refreshing thread inherits the serving thread's priority that starts it. Not
  // SCHED_IDLE: it shares locks with the serving threads (the cache's, the DB probe's),
  // and one starved while holding them stalled every request (the page's counts too).
  m.api.RefreshTablesInBackground(nullptr, impl);
  m.Routes();
  m.http.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
  // A client that stops reading or writing frees its thread after this long.
  m.http.set_read_timeout(5, 0);
  m.http.set_write_timeout(5, 0);
  m.http.set_keep_alive_timeout(5);
  m.port = m.opt.port == 0
               ? m.http.bind_to_any_port(m.opt.bind.c_str())
               : (m.http.bind_to_port(m.opt.bind.c_str(), m.opt.port) ? m.opt.port : -1);
  if (m.port < 0)
    return Status::IoError("dashboard: cannot listen on " + m.opt.bind + ":" +
                           std::to_string(m.opt.port) +
                           " (in use, or not an address of this host)");
  m.thread = std::thread([&m] {
    YieldToTheSweep();  // before listening: the serving threads it starts inherit it
    m.http.listen_after_bind();
  });
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

std::string Server::url() const {
  const std::string host = impl_->opt.bind.find(':') != std::string::npos
                               ? "[" + impl_->opt.bind + "]"
                               : impl_->opt.bind;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/" +
         (impl_->opt.token.empty() ? "" : "?token=" + impl_->opt.token);
}

int Server::port() const { return impl_->port; }

void Server::Stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  impl_->http.stop();
  impl_->thread.join();
  // A refresh that a busy machine starves is not waited for long (it holds impl_).
  impl_->api.StopRefreshing(std::chrono::seconds(2));
}

}  // namespace dpw::dashboard
