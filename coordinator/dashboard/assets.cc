#include "coordinator/dashboard/assets.h"

namespace dpw::dashboard {

const Asset* FindAsset(const std::string& path) {
  for (const Asset& a : Assets())
    if (path == a.path) return &a;
  return nullptr;
}

}  // namespace dpw::dashboard
