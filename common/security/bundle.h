// A dpwsweep security directory (`dpw-coordinator security create`): DIR/ca/ holds the
// CA certificate and key (never copied to a host), DIR/coordinator/ and DIR/worker-NAME/
// are bundles, each self-contained: identity certificate, its private key, the CA
// certificate, the signed governance and permissions, and bundle.txt (role, name,
// service). Directories are 0700, keys 0600. Plain files; nothing DDS-typed.
#pragma once

#include <string>
#include <vector>

#include "common/security/policy.h"
#include "common/status.h"

namespace dpw::security {

// What `CreateSecurityDir` makes. Value type.
struct CreateOptions {
  std::string service = "default";   // the service instance the permissions are for
  std::vector<std::string> workers;  // a worker bundle for each name
  int days = 365;                    // validity of the CA and the identities
};

// One bundle, read back. Value type.
struct Bundle {
  Role role = Role::kWorker;
  std::string name;     // the worker name ("" for the coordinator)
  std::string service;  // the service instance
  std::string dir;      // absolute path of the bundle directory
  // Absolute paths of its files.
  std::string ca_cert, identity_cert, private_key, governance, permissions;
};

// Ok if `v` is a valid worker or service name (1 to 64 of A-Z a-z 0-9 . _ -, not
// starting with - or .), else InvalidArgument naming `what` and the value.
Status CheckName(const std::string& what, const std::string& v);

// Creates `dir` (which must not exist) with a new CA, the coordinator's bundle and one
// bundle per worker name. InvalidArgument for a bad name, an existing `dir` or `days`
// outside [1, 36500]; IoError when a file cannot be written.
Status CreateSecurityDir(const std::string& dir, const CreateOptions& options);

// Adds the bundle of worker `name` to `dir` (made by CreateSecurityDir), signed by its
// CA, for its service, valid as long as the CA. InvalidArgument for a bad or existing
// name; NotFound when `dir` has no CA.
Status AddWorkerBundle(const std::string& dir, const std::string& name);

// Reads and checks the bundle in `dir`: bundle.txt and every file present. NotFound or
// Corruption naming the missing or bad file.
StatusOr<Bundle> ReadBundle(const std::string& dir);

// Returns the `<Security>` section of a Cyclone DDS configuration (a complete
// <CycloneDDS> fragment) for `b`: the Debian plugins by full path and `b`'s files as
// file: URIs.
std::string CycloneSecurityXml(const Bundle& b);

// The directory holding Cyclone's DDS Security plugins (Debian's libddsc0debian).
inline constexpr const char* kPluginDir = "/usr/lib/x86_64-linux-gnu/libddsc0debian";

}  // namespace dpw::security
