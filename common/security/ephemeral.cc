#include "common/security/ephemeral.h"

#include <stdlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace dpw::security {

StatusOr<std::unique_ptr<EphemeralSecurity>> EphemeralSecurity::Create(const std::string& service,
                                                                       const std::string& worker) {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/dpw-security-XXXXXX";
  if (!mkdtemp(templ.data()))  // mode 0700
    return Status::IoError("cannot create a directory for the sweep's security material (" + templ +
                           "): " + std::strerror(errno));
  std::unique_ptr<EphemeralSecurity> e(new EphemeralSecurity());
  e->root_ = templ;
  e->dir_ = templ + "/pki";
  e->worker_ = worker;
  CreateOptions o;
  o.service = service;
  o.workers = {worker};
  o.days = 1;
  if (Status s = CreateSecurityDir(e->dir_, o); !s.ok()) return s;
  // Nothing is signed after this: the CA's key goes at once, so that a coordinator
  // killed before it cleans up leaves no key that could sign another identity.
  if (std::remove((e->dir_ + "/ca/ca.key").c_str()) != 0)
    return Status::IoError("cannot remove " + e->dir_ + "/ca/ca.key: " + std::strerror(errno));
  return e;
}

EphemeralSecurity::~EphemeralSecurity() {
  std::error_code ec;
  std::filesystem::remove_all(root_, ec);
}

}  // namespace dpw::security
