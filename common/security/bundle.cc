#include "common/security/bundle.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/security/pki.h"

namespace dpw::security {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOrg = "dpwsweep";
constexpr const char* kInfo = "bundle.txt";

Status Errno(const std::string& what) {
  return Status::IoError(what + ": " + std::strerror(errno));
}

// Creates directory `path` with mode 0700 (whatever the umask).
Status MakeDir(const std::string& path) {
  if (mkdir(path.c_str(), 0700) != 0) {
    if (errno == EEXIST) return Status::InvalidArgument(path + " exists already");
    return Errno("cannot create " + path);
  }
  if (chmod(path.c_str(), 0700) != 0) return Errno("chmod " + path);
  return Status::Ok();
}

// Writes `text` to the new file `path` with `mode` (whatever the umask).
Status WriteNew(const std::string& path, const std::string& text, mode_t mode) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) return Errno("cannot create " + path);
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const Status s = Errno("writing " + path);
      close(fd);
      return s;
    }
    done += static_cast<size_t>(n);
  }
  if (fchmod(fd, mode) != 0 || close(fd) != 0) return Errno("closing " + path);
  return Status::Ok();
}

// Returns `t` as `YYYY-MM-DDTHH:MM:SS` (UTC).
std::string IsoTime(const ASN1_TIME* t) {
  struct tm tm {};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// Reads `key = value` lines.
std::map<std::string, std::string> ReadInfo(const std::string& path) {
  std::map<std::string, std::string> kv;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string s) {
      const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    kv[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return kv;
}

// Writes the bundle of `role` (`name` for a worker) into the new directory `dir`.
Status WriteBundle(const std::string& dir, const KeyPair& ca, const std::string& ca_pem, Role role,
                   const std::string& name, const std::string& service, int days) {
  const bool coord = role == Role::kCoordinator;
  auto id = MakeIdentity(ca, kOrg, service, coord ? "coordinator" : "worker-" + name, days);
  if (!id.ok()) return id.status();
  const std::string subject = SubjectRfc2253(id->cert.get());
  if (subject.empty()) return Status::Internal("cannot print the subject of " + dir);
  auto governance = SignSmime(ca, GovernanceXml());
  if (!governance.ok()) return governance.status();
  auto permissions = SignSmime(
      ca, PermissionsXml(role, subject, service, name, IsoTime(X509_get0_notBefore(id->cert.get())),
                         IsoTime(X509_get0_notAfter(id->cert.get()))));
  if (!permissions.ok()) return permissions.status();
  auto cert_pem = CertPem(id->cert.get());
  if (!cert_pem.ok()) return cert_pem.status();
  auto key_pem = KeyPem(id->key.get());
  if (!key_pem.ok()) return key_pem.status();
  if (Status s = MakeDir(dir); !s.ok()) return s;
  const std::string info = std::string("role = ") + (coord ? "coordinator" : "worker") +
                           "\nname = " + name + "\nservice = " + service +
                           "\nsubject = " + subject + "\n";
  for (auto [file, text, mode] :
       {std::tuple<const char*, const std::string*, mode_t>{"identity.key", &*key_pem, 0600},
        {"identity.pem", &*cert_pem, 0644},
        {"ca.pem", &ca_pem, 0644},
        {"governance.p7s", &*governance, 0644},
        {"permissions.p7s", &*permissions, 0644},
        {kInfo, &info, 0644}})
    if (Status s = WriteNew(dir + "/" + file, *text, mode); !s.ok()) return s;
  return Status::Ok();
}

}  // namespace

Status CheckName(const std::string& what, const std::string& v) {
  bool ok = !v.empty() && v.size() <= 64 && v[0] != '-' && v[0] != '.';
  for (const char c : v)
    ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                c == '.' || c == '_' || c == '-');
  if (ok) return Status::Ok();
  return Status::InvalidArgument(what + " '" + v +
                                 "' is not a valid name (1 to 64 of A-Z a-z 0-9 . _ -, not "
                                 "starting with - or .)");
}

Status CreateSecurityDir(const std::string& dir, const CreateOptions& o) {
  if (Status s = CheckName("--service", o.service); !s.ok()) return s;
  for (const auto& w : o.workers)
    if (Status s = CheckName("--worker", w); !s.ok()) return s;
  for (size_t i = 0; i < o.workers.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (o.workers[i] == o.workers[j])
        return Status::InvalidArgument("--worker '" + o.workers[i] + "' is given twice");
  if (o.days < 1 || o.days > 36500)
    return Status::InvalidArgument("--days " + std::to_string(o.days) +
                                   " is out of range (must be in [1, 36500])");
  std::error_code ec;
  if (fs::exists(dir, ec)) return Status::InvalidArgument(dir + " exists already");
  auto ca = MakeCa(kOrg, "dpwsweep CA " + o.service, o.days);
  if (!ca.ok()) return ca.status();
  auto ca_pem = CertPem(ca->cert.get());
  if (!ca_pem.ok()) return ca_pem.status();
  auto ca_key = KeyPem(ca->key.get());
  if (!ca_key.ok()) return ca_key.status();
  if (Status s = MakeDir(dir); !s.ok()) return s;
  if (Status s = MakeDir(dir + "/ca"); !s.ok()) return s;
  if (Status s = WriteNew(dir + "/ca/ca.key", *ca_key, 0600); !s.ok()) return s;
  if (Status s = WriteNew(dir + "/ca/ca.pem", *ca_pem, 0644); !s.ok()) return s;
  if (Status s = WriteNew(
          dir + "/ca/" + kInfo,
          "role = ca\nservice = " + o.service + "\ndays = " + std::to_string(o.days) + "\n", 0644);
      !s.ok())
    return s;
  if (Status s = WriteBundle(dir + "/coordinator", *ca, *ca_pem, Role::kCoordinator, "", o.service,
                             o.days);
      !s.ok())
    return s;
  for (const auto& w : o.workers)
    if (Status s =
            WriteBundle(dir + "/worker-" + w, *ca, *ca_pem, Role::kWorker, w, o.service, o.days);
        !s.ok())
      return s;
  return Status::Ok();
}

Status AddWorkerBundle(const std::string& dir, const std::string& name) {
  if (Status s = CheckName("worker name", name); !s.ok()) return s;
  const auto info = ReadInfo(dir + "/ca/" + kInfo);
  auto it = info.find("service");
  if (info.count("role") == 0 || info.at("role") != "ca" || it == info.end())
    return Status::NotFound(dir + "/ca/" + kInfo +
                            " is missing or not a CA's (made by 'security create'?)");
  const std::string service = it->second;
  std::error_code ec;
  const std::string bundle = dir + "/worker-" + name;
  if (fs::exists(bundle, ec)) return Status::InvalidArgument(bundle + " exists already");
  auto ca = LoadKeyPair(dir + "/ca/ca.pem", dir + "/ca/ca.key");
  if (!ca.ok()) return ca.status();
  auto ca_pem = CertPem(ca->cert.get());
  if (!ca_pem.ok()) return ca_pem.status();
  return WriteBundle(bundle, *ca, *ca_pem, Role::kWorker, name, service, 36500);
}

StatusOr<Bundle> ReadBundle(const std::string& dir) {
  std::error_code ec;
  const fs::path abs = fs::absolute(dir, ec);
  if (ec || !fs::is_directory(abs, ec))
    return Status::NotFound("security bundle " + dir + " is not a directory");
  Bundle b;
  b.dir = abs.lexically_normal().string();
  if (!b.dir.empty() && b.dir.back() == '/') b.dir.pop_back();
  const std::string info_path = b.dir + "/" + kInfo;
  if (!fs::exists(info_path, ec))
    return Status::NotFound(info_path + " is missing (not a bundle made by 'security create'?)");
  const auto info = ReadInfo(info_path);
  auto get = [&](const char* k) {
    auto it = info.find(k);
    return it == info.end() ? std::string() : it->second;
  };
  const std::string role = get("role");
  if (role == "coordinator") {
    b.role = Role::kCoordinator;
  } else if (role == "worker") {
    b.role = Role::kWorker;
  } else {
    return Status::Corruption(info_path + ": role '" + role + "' is not coordinator or worker" +
                              (role == "ca" ? " (give a bundle, not the CA)" : ""));
  }
  b.name = get("name");
  b.service = get("service");
  if (Status s = CheckName(info_path + ": service", b.service); !s.ok()) return s;
  if (b.role == Role::kWorker)
    if (Status s = CheckName(info_path + ": name", b.name); !s.ok()) return s;
  b.ca_cert = b.dir + "/ca.pem";
  b.identity_cert = b.dir + "/identity.pem";
  b.private_key = b.dir + "/identity.key";
  b.governance = b.dir + "/governance.p7s";
  b.permissions = b.dir + "/permissions.p7s";
  for (const std::string* f :
       {&b.ca_cert, &b.identity_cert, &b.private_key, &b.governance, &b.permissions})
    if (!fs::exists(*f, ec))
      return Status::NotFound("security bundle " + dir + ": " + *f + " is missing");
  return b;
}

namespace {

// Returns `s` escaped for an XML text node.
std::string XmlEscape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// Returns the <Library> element of plugin libdds_security_`file`.so, whose init and
// finalize functions end in `fn`.
std::string Library(const char* file, const char* fn) {
  return std::string("<Library path=\"") + kPluginDir + "/libdds_security_" + file +
         ".so\" initFunction=\"init_" + fn + "\" finalizeFunction=\"finalize_" + fn + "\"/>";
}

}  // namespace

std::string CycloneSecurityXml(const Bundle& b) {
  auto uri = [](const std::string& p) { return "file:" + XmlEscape(p); };
  return "<CycloneDDS><Domain Id=\"any\"><Security><Authentication>" +
         Library("auth", "authentication") + "<IdentityCA>" + uri(b.ca_cert) +
         "</IdentityCA><IdentityCertificate>" + uri(b.identity_cert) +
         "</IdentityCertificate><PrivateKey>" + uri(b.private_key) +
         "</PrivateKey></Authentication><AccessControl>" + Library("ac", "access_control") +
         "<PermissionsCA>" + uri(b.ca_cert) + "</PermissionsCA><Governance>" + uri(b.governance) +
         "</Governance><Permissions>" + uri(b.permissions) +
         "</Permissions></AccessControl><Cryptographic>" + Library("crypto", "crypto") +
         "</Cryptographic></Security></Domain></CycloneDDS>";
}

}  // namespace dpw::security
