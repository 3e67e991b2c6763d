#include "common/self_path.h"

#include <unistd.h>

#include <climits>

namespace dpw {

std::string ExecutableDir() {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "";
  self[n] = '\0';
  const std::string path(self);
  return path.substr(0, path.rfind('/'));
}

}  // namespace dpw
