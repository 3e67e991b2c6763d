#include "common/partial_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace dpw {

PartialFile::PartialFile(std::string path, bool keep_extension) : path_(std::move(path)) {
  const std::string tag = ".partial-" + std::to_string(::getpid());
  const size_t slash = path_.find_last_of('/');
  const size_t dot = path_.find_last_of('.');
  const bool has_ext =
      dot != std::string::npos && dot > 0 && (slash == std::string::npos || dot > slash + 1);
  temp_ = keep_extension && has_ext ? path_.substr(0, dot) + tag + path_.substr(dot) : path_ + tag;
}

PartialFile::~PartialFile() {
  if (!committed_) std::remove(temp_.c_str());
}

std::string PartialFile::temp_name() const {
  const size_t slash = temp_.find_last_of('/');
  return slash == std::string::npos ? temp_ : temp_.substr(slash + 1);
}

Status PartialFile::Commit() {
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp_.c_str());
    return Status::IoError("cannot rename " + temp_ + " to " + path_ + ": " + why);
  }
  committed_ = true;
  return Status::Ok();
}

}  // namespace dpw
