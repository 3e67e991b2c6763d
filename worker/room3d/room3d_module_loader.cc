// Loads the room3d module (room3d_module.h) on the first room3d job.
#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "common/sanitizer.h"
#include "common/self_path.h"
#include "worker/room3d/room3d_module.h"

// Under -DDPW_SANITIZE=ON: the module's libOSMesa leaks a record per context (see
// envs/room3d/renderer.cc); LSan reads its suppressions from the executable, which is
// where this file is linked. Weak: renderer.cc defines the same for in-process renderers.
#if defined(DPW_ADDRESS_SANITIZER)
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}
#endif

namespace dpw {
namespace {

constexpr const char* kModuleName = "libdpw_room3d_runner.so";

std::atomic<bool> g_loaded{false};

// The files to try, in order.
std::vector<std::string> Candidates() {
  if (const char* e = std::getenv("DPW_ROOM3D_MODULE"); e && *e) return {e};
  std::vector<std::string> c;
  if (const std::string dir = ExecutableDir(); !dir.empty()) {
    c.push_back(dir + "/" + kModuleName);
    c.push_back(dir + "/../lib/" + kModuleName);
    c.push_back(dir + "/../worker/" + kModuleName);
  }
#ifdef DPW_ROOM3D_MODULE_PATH
  c.push_back(DPW_ROOM3D_MODULE_PATH);
#endif
  return c;
}

Room3dModule Load() {
  Room3dModule m;
  void* h = nullptr;
  std::string tried, why;
  for (const std::string& path : Candidates()) {
    tried += (tried.empty() ? "" : ", ") + path;
    if (access(path.c_str(), R_OK) != 0) continue;
    h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (h) {
      m.path = path;
      break;
    }
    why = dlerror();
  }
  if (!h) {
    m.error =
        "room3d: cannot load the room3d module " + std::string(kModuleName) + ": " +
        (why.empty() ? "not found (looked for " + tried + "; $DPW_ROOM3D_MODULE names the file)"
                     : why);
    return m;
  }
  auto abi = reinterpret_cast<decltype(&dpw_room3d_module_abi)>(dlsym(h, "dpw_room3d_module_abi"));
  m.run_job = reinterpret_cast<decltype(m.run_job)>(dlsym(h, "dpw_room3d_run_job"));
  m.render = reinterpret_cast<decltype(m.render)>(dlsym(h, "dpw_room3d_render"));
  const std::string path = m.path;
  if (!abi || !m.run_job || !m.render) {
    m = Room3dModule{};
    m.error = "room3d: " + path + ": not a room3d module (missing entry points)";
    return m;
  }
  if (const std::string want = Room3dModuleAbi(); want != abi()) {
    m = Room3dModule{};
    m.error = "room3d: " + path + " is of another build (" + abi() + ", this program " + want +
              "): install the dpw-worker and the module together";
    return m;
  }
  g_loaded.store(true);
  return m;
}

}  // namespace

const Room3dModule& LoadRoom3dModule() {
  static std::once_flag once;
  static Room3dModule m;
  std::call_once(once, [] { m = Load(); });
  return m;
}

bool Room3dModuleLoaded() { return g_loaded.load(); }

}  // namespace dpw
