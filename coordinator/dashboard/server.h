// The dashboard's HTTP server (cpp-httplib): the page and its assets from memory, the
// JSON API under /api/, a token on every request when it listens beyond loopback. Runs
// in threads of its own; a slow or vanished client never blocks its caller.
#pragma once

#include <memory>
#include <string>

#include "common/status.h"
#include "coordinator/dashboard/api.h"

namespace dpw::dashboard {

// How to serve. Value type.
struct ServerOptions {
  std::string db;  // the results DB (opened read-only per request)
  std::string bind = "127.0.0.1";
  int port = 8765;  // 0: any free port
  // Required on every request when not empty (?token=, a cookie set from it, or
  // "Authorization: Bearer"); Start() makes one when `bind` is not a loopback address.
  std::string token;
  Api::KeysOf keys_of;  // the key orders of the CLI's reports (cli::KeysOf)
};

// Returns true for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackAddress(const std::string& bind);

// Returns a random token of 32 hex digits from the system's CSPRNG.
StatusOr<std::string> MakeToken();

// A running server. Not copyable; the destructor stops it.
class Server {
 public:
  // Binds and starts serving `opt` (a token is made when `opt.bind` is not loopback and
  // none is given); IoError naming the address when it cannot bind.
  static StatusOr<std::unique_ptr<Server>> Start(ServerOptions opt);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // The URL to open, with the token when there is one.
  std::string url() const;
  // The port it listens on.
  int port() const;
  // Stops serving and joins its threads (idempotent).
  void Stop();

 private:
  struct Impl;
  explicit Server(std::shared_ptr<Impl> impl);
  // Shared with a table refresh under way (it lets go when done; see ReplyCache).
  std::shared_ptr<Impl> impl_;
};

}  // namespace dpw::dashboard
