// Loads the media module (media_io.h) on first use.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "common/self_path.h"
#include "envs/room3d/media_io.h"

namespace dpw::room3d {
namespace {

constexpr const char* kModuleName = "libdpw_room3d_media_io.so";

std::vector<std::string> Candidates() {
  std::vector<std::string> c;
  if (const char* e = std::getenv("DPW_MEDIA_MODULE"); e && *e) return {e};
#ifdef DPW_MEDIA_MODULE_PATH
  c.push_back(DPW_MEDIA_MODULE_PATH);
#endif
  if (const std::string dir = ExecutableDir(); !dir.empty()) {
    c.push_back(dir + "/" + kModuleName);
    c.push_back(dir + "/../envs/room3d/" + kModuleName);
    c.push_back(dir + "/../lib/" + kModuleName);
  }
  c.push_back(kModuleName);
  return c;
}

MediaIo Load() {
  MediaIo m;
  static std::string why;
  void* h = nullptr;
  for (const std::string& path : Candidates()) {
    if (path.find('/') != std::string::npos && access(path.c_str(), R_OK) != 0) continue;
    h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (h) break;
    why = dlerror();
  }
  if (!h) {
    if (why.empty()) why = std::string(kModuleName) + " not found (set $DPW_MEDIA_MODULE)";
    m.error = why.c_str();
    return m;
  }
  m.video_open = reinterpret_cast<decltype(m.video_open)>(dlsym(h, "dpw_media_video_open"));
  m.video_write = reinterpret_cast<decltype(m.video_write)>(dlsym(h, "dpw_media_video_write"));
  m.video_close = reinterpret_cast<decltype(m.video_close)>(dlsym(h, "dpw_media_video_close"));
  m.image_write = reinterpret_cast<decltype(m.image_write)>(dlsym(h, "dpw_media_image_write"));
  if (!m.video_open || !m.video_write || !m.video_close || !m.image_write) {
    why = std::string(kModuleName) + ": missing entry points";
    m = MediaIo{};
    m.error = why.c_str();
  }
  return m;
}

}  // namespace

const MediaIo& LoadMediaIo() {
  static std::once_flag once;
  static MediaIo m;
  std::call_once(once, [] { m = Load(); });
  return m;
}

}  // namespace dpw::room3d
