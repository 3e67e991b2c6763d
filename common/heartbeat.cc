#include "common/heartbeat.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace dpw {

Heartbeat::Heartbeat(std::string path, std::chrono::milliseconds interval)
    : path_(std::move(path)), interval_(interval) {}

Status Heartbeat::Beat() {
  if (path_.empty()) return Status::Ok();
  const auto now = std::chrono::steady_clock::now();
  if (beaten_ && now - last_ < interval_) return Status::Ok();
  beaten_ = true;
  last_ = now;
  const int fd = open(path_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Status::IoError("heartbeat " + path_ + ": " + std::strerror(errno));
  const int rc = futimens(fd, nullptr);  // mtime = now
  const int err = errno;
  close(fd);
  if (rc != 0) return Status::IoError("heartbeat " + path_ + ": " + std::strerror(err));
  return Status::Ok();
}

}  // namespace dpw
