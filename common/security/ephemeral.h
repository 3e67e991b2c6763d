// Throw-away security material for a local sweep: a fresh CA, a coordinator bundle and
// one bundle shared by the local workers, in a new 0700 directory under $TMPDIR that
// is deleted with the object. The CA's key is deleted as soon as the bundles are signed.
#pragma once

#include <memory>
#include <string>

#include "common/security/bundle.h"

namespace dpw::security {

// Owns the directory. Not copyable.
class EphemeralSecurity {
 public:
  // Creates the material for service `service`, the workers' bundle named `worker`, valid
  // for a day. IoError when the directory cannot be made.
  static StatusOr<std::unique_ptr<EphemeralSecurity>> Create(const std::string& service,
                                                             const std::string& worker = "local");
  ~EphemeralSecurity();
  EphemeralSecurity(const EphemeralSecurity&) = delete;
  EphemeralSecurity& operator=(const EphemeralSecurity&) = delete;

  // Returns the directory (made by CreateSecurityDir).
  const std::string& dir() const { return dir_; }
  // Returns the coordinator's bundle directory.
  std::string coordinator_bundle() const { return dir_ + "/coordinator"; }
  // Returns the local workers' bundle directory.
  std::string worker_bundle() const { return dir_ + "/worker-" + worker_; }

 private:
  EphemeralSecurity() = default;
  std::string root_, dir_, worker_;
};

}  // namespace dpw::security
