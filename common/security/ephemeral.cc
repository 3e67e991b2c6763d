#include "common/security/ephemeral.h"

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace dpw::security {

StatusOr<std::unique_ptr<EphemeralSecurity>> EphemeralSecurity::Create(const std::string& service,
                                                                       const std::string& worker) {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/dpw-security-XXXXXX";
  if (!mkdtemp(templ.data()))  // mode 0700
    return Status::IoError("cannot create a directory for the sweep's security material (" +
                           templ + "): " + std::strerror(errno));
  std::unique_ptr<EphemeralSecurity> e(new EphemeralSecurity());
  e->root_ = templ;
  e->dir_ = templ + "/pki";
  e->worker_ = worker;
  CreateOptions o;
  o.service = service;
  o.workers = {worker};
  o.days = 1;
  if (Status s = CreateSecurityDir(e->dir_, o); !s.ok()) return s;
  return e;
}

EphemeralSecurity::~EphemeralSecurity() {
  std::error_code ec;
  std::filesystem::remove_all(root_, ec);
}

}  // namespace dpw::security
