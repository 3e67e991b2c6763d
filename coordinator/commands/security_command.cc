#include "coordinator/commands/security_command.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/security/bundle.h"

namespace dpw {
namespace {

struct SecurityArgs {
  std::string dir, name;
  security::CreateOptions create;
};

int Done(const Status& s, const std::string& what) {
  if (!s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.message().c_str());
    return s.code() == Status::Code::kInvalidArgument || s.code() == Status::Code::kNotFound ? 2
                                                                                             : 1;
  }
  std::fprintf(stdout, "%s\n", what.c_str());
  return 0;
}

int CreateCmd(const SecurityArgs& a) {
  const Status s = security::CreateSecurityDir(a.dir, a.create);
  std::string msg = "security material for service '" + a.create.service + "' in " + a.dir +
                    ":\n  " + a.dir + "/ca/  the CA (its key never leaves this machine)\n  " +
                    a.dir + "/coordinator/  for dpw-coordinator sweep --service " +
                    a.create.service + " --security " + a.dir + "/coordinator";
  for (const auto& w : a.create.workers)
    msg += "\n  " + a.dir + "/worker-" + w + "/  copy to worker host '" + w +
           "', then: dpw-worker --security DIR";
  return Done(s, msg);
}

int AddWorkerCmd(const SecurityArgs& a) {
  return Done(security::AddWorkerBundle(a.dir, a.name), a.dir + "/worker-" + a.name +
                                                            "/  copy to worker host '" + a.name +
                                                            "', then: dpw-worker --security DIR");
}

}  // namespace

CLI::App* AddSecurityCommand(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<SecurityArgs>();
  SecurityArgs& a = *args;
  auto* sec =
      app.add_subcommand("security",
                         "Make DDS Security material (CA, identities, signed governance and "
                         "permissions) for a secure multi-host sweep; see docs/security.md");
  sec->require_subcommand(1);
  auto* create = sec->add_subcommand(
      "create",
      "Make DIR/ca/ (the CA: keep it here), DIR/coordinator/ and a DIR/worker-NAME/ bundle per "
      "--worker; copy each worker bundle (one directory) to its host");
  create->add_option("DIR", a.dir, "directory to create (must not exist)")->required();
  create
      ->add_option("--service", a.create.service,
                   "service instance (DDS partition) the permissions are for")
      ->capture_default_str();
  create
      ->add_option("--worker", a.create.workers,
                   "make a bundle for worker NAME (dpw-worker's --name); repeat for each")
      ->allow_extra_args(false);
  create->add_option("--days", a.create.days, "validity of the CA and the identities, in days")
      ->capture_default_str();
  auto* add = sec->add_subcommand(
      "add-worker", "Add the bundle DIR/worker-NAME/ signed by DIR's CA, for its service");
  add->add_option("DIR", a.dir, "directory made by 'security create'")->required();
  add->add_option("NAME", a.name, "worker name (dpw-worker's --name)")->required();
  *run = [=]() { return create->parsed() ? CreateCmd(*args) : AddWorkerCmd(*args); };
  return sec;
}

}  // namespace dpw
